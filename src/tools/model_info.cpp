// model_info [URDF]: loads the robot model and prints its joints, height and mass.
#include <cstdio>
#include <string>

#include "cli_args.h"

#include "humanoid_mldof/model/robot_model.h"

using humanoid_mldof::model::RobotModel;

namespace {

const char* kUsage = "usage: model_info [URDF]   (default: the package's urdf/hrp2_class.urdf)\n";

void printModel(const RobotModel& model) {
  const auto q = model.halfSitting();
  std::printf("robot '%s' from %s\n", model.name().c_str(), model.source().c_str());
  std::printf("%zu actuated joints:\n", model.numJoints());
  std::printf("  %-24s %9s %9s %8s %8s  %s\n", "joint", "lower", "upper", "vel", "effort",
              "half-sitting [deg]");
  for (std::size_t i = 0; i < model.numJoints(); ++i) {
    const auto& j = model.joints()[i];
    std::printf("  %-24s %9.3f %9.3f %8.2f %8.1f  %6.1f\n", j.name.c_str(), j.lower, j.upper,
                j.velocity, j.effort, q[i] * 180.0 / M_PI);
  }
  const auto com = model.centerOfMass(q);
  const double waist = model.halfSittingWaistHeight();
  std::printf("total mass            %.2f kg over %zu links\n", model.totalMass(),
              model.links().size());
  std::printf("height (half-sitting) %.3f m\n", model.height(q));
  std::printf("waist height          %.3f m (half-sitting), range [%.3f, %.3f] m\n", waist,
              model.minWaistHeight(), model.maxWaistHeight());
  std::printf("CoM height            %.3f m above the soles\n", com.z() + waist);
}

int run(humanoid_mldof::tools::Args& args) {
  std::string urdf;
  while (args.next()) {
    if (args.positional() && urdf.empty())
      urdf = args.arg();
    else
      args.unknown();
  }
  printModel(*(urdf.empty() ? RobotModel::loadDefault() : RobotModel::loadFile(urdf)));
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  return humanoid_mldof::tools::runTool("model_info", kUsage, argc, argv, run);
}
