// sway: measures how far the executed walk strays from the planned path, per kind of motion and
// per waist height (walking/sway.h), with the walking pattern generator.
//
//   sway [--config walking.yaml] [--yaml | --transitions]
//
// Prints one row per (kind, waist height): the largest lateral and fore-aft deviation of
// base_link from the commands' arcs in the robot frame [m], and the yaw deviation [deg], over a
// fixed set of walks of that kind (short planner inputs and long moves). --yaml prints the
// per-kind maxima over every waist height in config/sway.yaml's form instead (without the safety
// margin, which that file adds; `any` also covers the maxima of every kind). The table's last
// column is the least multibody-ZMP margin in the support polygon over those walks [m].
// --transitions measures the walks in which moves of one kind flow into moves of another (the
// short walk's legs) against config/sway.yaml: each part of the path is checked with a kind (Any
// over the first sub-moves after a change of kind, the move's own kind beyond:
// collision/motion_kind.h); per waist height it prints, per kind, the largest deviation of the
// frames that kind's margins cover (walking/sway.h, KindSway), and the frames no checked point
// covers (exit status 2 when there are any). Plain C++ (no ROS master needed).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <limits>
#include <map>
#include <string>
#include <vector>

#include "humanoid_mldof/model/robot_model.h"
#include "humanoid_mldof/walking/pattern_generator.h"
#include "humanoid_mldof/walking/sway.h"
#include "humanoid_mldof/walking/walking_config.h"

namespace hm = humanoid_mldof;
namespace hw = humanoid_mldof::walking;

namespace {
constexpr double kDeg = M_PI / 180.0;
}  // namespace

int main(int argc, char** argv) {
  std::string config_path;
  bool yaml = false, transitions = false;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--config" && i + 1 < argc) {
      config_path = argv[++i];
    } else if (a == "--yaml") {
      yaml = true;
    } else if (a == "--transitions") {
      transitions = true;
    } else {
      std::cerr << "usage: sway [--config walking.yaml] [--yaml | --transitions]\n";
      return 1;
    }
  }
  try {
    auto robot = hm::model::RobotModel::loadDefault();
    const hw::WalkingConfig cfg =
        config_path.empty() ? hw::WalkingConfig::defaults() : hw::WalkingConfig::load(config_path);
    hw::PatternGenerator gen(robot, cfg);
    const std::vector<double> heights = hw::swayMeasurementHeights(robot->halfSittingWaistHeight());
    std::map<std::string, hw::SwayDeviation> per_kind;
    double min_margin = std::numeric_limits<double>::infinity();
    if (transitions) {
      const hm::collision::SwayMargins margins = hm::collision::loadSwayMargins();
      std::printf("%-9s %7s %9s %9s %8s %9s\n", "kind", "waist", "lateral", "fore_aft", "yaw_deg",
                  "uncovered");
      const auto walks = hw::swayTransitionWalks();
      int uncovered = 0;
      for (double z : heights) {
        const hw::KindSway k = hw::measureTransitions(gen, walks, z, margins);
        uncovered += k.uncovered;
        for (hm::collision::MotionKind kind : hm::collision::kAllMotionKinds) {
          const hw::SwayDeviation& d = k[kind];
          std::printf("%-9s %7.3f %9.4f %9.4f %8.3f\n", hm::collision::toString(kind).c_str(), z,
                      d.lateral, d.fore_aft, d.yaw / kDeg);
        }
        std::printf("%-9s %7.3f %9.4f %9.4f %8.3f %9d\n", "uncovered", z,
                    k.worst_uncovered.lateral, k.worst_uncovered.fore_aft,
                    k.worst_uncovered.yaw / kDeg, k.uncovered);
      }
      std::printf("frames outside the margins of every checked point: %d\n", uncovered);
      return uncovered == 0 ? 0 : 2;
    }
    if (!yaml)
      std::printf("%-9s %7s %9s %9s %8s %10s\n", "kind", "waist", "lateral", "fore_aft", "yaw_deg",
                  "zmp_margin");
    for (const auto& kw : hw::swayMeasurementWalks()) {
      const std::string name = hm::collision::toString(kw.first);
      for (double z : heights) {
        double margin = 0.0;
        const hw::SwayDeviation worst =
            hw::measureKind(gen, kw.second, z, yaml ? nullptr : &margin);
        per_kind[name].max(worst);
        min_margin = std::min(min_margin, margin);
        if (!yaml)
          std::printf("%-9s %7.3f %9.4f %9.4f %8.3f %10.4f\n", name.c_str(), z, worst.lateral,
                      worst.fore_aft, worst.yaw / kDeg, margin);
      }
    }
    for (const auto& k : per_kind) per_kind["any"].max(k.second);
    if (!yaml)
      std::printf("least multibody ZMP margin in the support polygon: %.4f m\n", min_margin);
    if (yaml) {
      for (const auto& k : per_kind)
        std::printf("%s: {lateral: %.4f, fore_aft: %.4f, yaw_deg: %.3f}\n", k.first.c_str(),
                    k.second.lateral, k.second.fore_aft, k.second.yaw / kDeg);
    }
  } catch (const std::exception& e) {
    std::cerr << "sway: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
