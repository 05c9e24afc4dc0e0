#include "humanoid_mldof/walking/walking_config.h"

#include <cmath>
#include <map>
#include <set>

#include "humanoid_mldof/common/yaml_reader.h"
#include "humanoid_mldof/walking/walking_error.h"

namespace humanoid_mldof {
namespace walking {

namespace {

// True when t is a whole number of periods dt (phase boundaries must fall on ticks).
bool multipleOf(double t, double dt) {
  const double n = t / dt;
  return std::abs(n - std::round(n)) < 1e-6;
}

}  // namespace

int WalkingConfig::previewSamples() const {
  return static_cast<int>(std::lround(preview_time / dt));
}

void WalkingConfig::validate(const std::string& source) const {
  common::rethrowAs<WalkingError>([&] {
    const common::RangeCheck c(source);
    auto ticks = [&](const char* field, double v) {
      if (!multipleOf(v, dt))
        c.fail(field, "must be a whole number of dt = " + std::to_string(dt) + " s (got " +
                          std::to_string(v) + ")");
    };
    c.positive("dt", dt);
    c.positive("preview_time", preview_time);
    ticks("preview_time", preview_time);
    c.positive("step_period", step_period);
    ticks("step_period", step_period);
    c.finite("double_support_ratio", double_support_ratio);
    if (double_support_ratio <= 0.0 || double_support_ratio >= 1.0)
      c.fail("double_support_ratio",
             "must be in (0, 1) (got " + std::to_string(double_support_ratio) + ")");
    ticks("double support time (step_period * double_support_ratio)", doubleSupportTime());
    c.nonNegative("initial_standing_time", initial_standing_time);
    ticks("initial_standing_time", initial_standing_time);
    c.nonNegative("final_standing_time", final_standing_time);
    ticks("final_standing_time", final_standing_time);
    c.nonNegative("stop_standing_time", stop_standing_time);
    ticks("stop_standing_time", stop_standing_time);
    c.positive("start_stop_transfer_time", start_stop_transfer_time);
    ticks("start_stop_transfer_time", start_stop_transfer_time);
    c.nonNegative("zmp_inward_offset", zmp_inward_offset);
    common::checkStepLimits(*this, source);
    c.positive("waist_change_speed", waist_change_speed);
    c.positive("min_waist_change_time", min_waist_change_time);
    c.positive("joint_speed_ratio", joint_speed_ratio);
    if (joint_speed_ratio > 1.0)
      c.fail("joint_speed_ratio", "must be <= 1 (a share of the URDF velocity limit; got " +
                                      std::to_string(joint_speed_ratio) + ")");
    c.positive("min_joint_motion_time", min_joint_motion_time);
    c.positive("gravity", gravity);
    c.nonNegative("Qe", Qe);
    if (Qe == 0.0) c.fail("Qe", "must be > 0 (the ZMP error must be weighted)");
    c.nonNegative("Qx", Qx);
    c.positive("R", R);
    c.positive("gain_height_quantum", gain_height_quantum);
  });
}

WalkingConfig WalkingConfig::load(const std::string& yaml_path) {
  const std::string text = common::rethrowAs<WalkingError>(
      [&] { return common::readTextFile(yaml_path, "the walking configuration file"); });
  return loadString(text, yaml_path);
}

WalkingConfig WalkingConfig::loadString(const std::string& yaml_text, const std::string& source) {
  WalkingConfig c;
  common::rethrowAs<WalkingError>([&] {
    // key -> field (seconds, metres or SI weights: no unit conversion); the step limits are
    // common::readStepLimits' keys.
    const std::map<std::string, double WalkingConfig::*> fields = {
        {"dt", &WalkingConfig::dt},
        {"preview_time", &WalkingConfig::preview_time},
        {"step_period", &WalkingConfig::step_period},
        {"double_support_ratio", &WalkingConfig::double_support_ratio},
        {"initial_standing_time", &WalkingConfig::initial_standing_time},
        {"final_standing_time", &WalkingConfig::final_standing_time},
        {"stop_standing_time", &WalkingConfig::stop_standing_time},
        {"start_stop_transfer_time", &WalkingConfig::start_stop_transfer_time},
        {"zmp_inward_offset", &WalkingConfig::zmp_inward_offset},
        {"waist_change_speed", &WalkingConfig::waist_change_speed},
        {"min_waist_change_time", &WalkingConfig::min_waist_change_time},
        {"joint_speed_ratio", &WalkingConfig::joint_speed_ratio},
        {"min_joint_motion_time", &WalkingConfig::min_joint_motion_time},
        {"gravity", &WalkingConfig::gravity},
        {"Qe", &WalkingConfig::Qe},
        {"Qx", &WalkingConfig::Qx},
        {"R", &WalkingConfig::R},
        {"gain_height_quantum", &WalkingConfig::gain_height_quantum},
    };
    const common::YamlReader r(source);
    const YAML::Node root = r.load(yaml_text, "walking configuration", true);
    if (root.IsNull()) return;  // an empty file: every default
    std::set<std::string> allowed = common::stepLimitKeys();
    for (const auto& f : fields) allowed.insert(f.first);
    r.checkKeys(root, "", allowed);
    for (const auto& f : fields) c.*f.second = r.number(root, "", f.first, c.*f.second);
    common::readStepLimits(r, root, &c);
  });
  c.validate(source);
  return c;
}

std::string WalkingConfig::defaultPath() { return common::defaultWalkingConfigPath(); }

}  // namespace walking
}  // namespace humanoid_mldof
