#include "humanoid_mldof/walking/walking_config.h"

#include <cmath>
#include <fstream>
#include <functional>
#include <map>
#include <sstream>

#include <yaml-cpp/yaml.h>

#include "humanoid_mldof/common/share_directory.h"
#include "humanoid_mldof/walking/walking_error.h"

namespace humanoid_mldof {
namespace walking {

namespace {

constexpr double kDegToRad = M_PI / 180.0;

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
  auto fail = [&](const std::string& field, const std::string& why) {
    throw WalkingError(source + ": " + field + " " + why);
  };
  auto finite = [&](const char* field, double v) {
    if (!std::isfinite(v)) fail(field, "must be a finite number");
  };
  auto positive = [&](const char* field, double v) {
    finite(field, v);
    if (v <= 0.0) fail(field, "must be > 0 (got " + std::to_string(v) + ")");
  };
  auto nonneg = [&](const char* field, double v) {
    finite(field, v);
    if (v < 0.0) fail(field, "must be >= 0 (got " + std::to_string(v) + ")");
  };
  auto ticks = [&](const char* field, double v) {
    if (!multipleOf(v, dt))
      fail(field, "must be a whole number of dt = " + std::to_string(dt) + " s (got " +
                      std::to_string(v) + ")");
  };
  positive("dt", dt);
  positive("preview_time", preview_time);
  ticks("preview_time", preview_time);
  positive("step_period", step_period);
  ticks("step_period", step_period);
  finite("double_support_ratio", double_support_ratio);
  if (double_support_ratio <= 0.0 || double_support_ratio >= 1.0)
    fail("double_support_ratio",
         "must be in (0, 1) (got " + std::to_string(double_support_ratio) + ")");
  ticks("double support time (step_period * double_support_ratio)", doubleSupportTime());
  nonneg("initial_standing_time", initial_standing_time);
  ticks("initial_standing_time", initial_standing_time);
  nonneg("final_standing_time", final_standing_time);
  ticks("final_standing_time", final_standing_time);
  nonneg("stop_standing_time", stop_standing_time);
  ticks("stop_standing_time", stop_standing_time);
  positive("start_stop_transfer_time", start_stop_transfer_time);
  ticks("start_stop_transfer_time", start_stop_transfer_time);
  positive("max_forward", max_forward);
  nonneg("max_backward", max_backward);
  nonneg("max_lateral", max_lateral);
  positive("max_turn (YAML max_turn_deg)", max_turn);
  if (max_turn >= M_PI / 2) fail("max_turn (YAML max_turn_deg)", "must be below 90 deg");
  nonneg("max_turn_inward (YAML max_turn_inward_deg)", max_turn_inward);
  if (max_turn_inward >= M_PI / 2)
    fail("max_turn_inward (YAML max_turn_inward_deg)", "must be below 90 deg");
  positive("min_foot_separation", min_foot_separation);
  nonneg("sole_clearance", sole_clearance);
  nonneg("reach_margin", reach_margin);
  nonneg("joint_limit_margin (YAML joint_limit_margin_deg)", joint_limit_margin);
  if (joint_limit_margin >= 0.5)
    fail("joint_limit_margin (YAML joint_limit_margin_deg)", "must be below 0.5 rad");
  nonneg("swing_height", swing_height);
  positive("waist_change_speed", waist_change_speed);
  positive("min_waist_change_time", min_waist_change_time);
  positive("gravity", gravity);
  nonneg("Qe", Qe);
  if (Qe == 0.0) fail("Qe", "must be > 0 (the ZMP error must be weighted)");
  nonneg("Qx", Qx);
  positive("R", R);
  positive("gain_height_quantum", gain_height_quantum);
}

WalkingConfig WalkingConfig::load(const std::string& yaml_path) {
  std::ifstream in(yaml_path);
  if (!in) throw WalkingError(yaml_path + ": cannot open the walking configuration file");
  std::stringstream ss;
  ss << in.rdbuf();
  return loadString(ss.str(), yaml_path);
}

WalkingConfig WalkingConfig::loadString(const std::string& yaml_text, const std::string& source) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::Exception& e) {
    throw WalkingError(source + ": not valid YAML: " + e.what());
  }
  WalkingConfig c;
  if (root.IsNull()) {
    c.validate(source);
    return c;
  }
  if (!root.IsMap()) throw WalkingError(source + ": the top level must be a mapping of keys");
  // key -> (destination, scale applied to the YAML value)
  const std::map<std::string, std::pair<double*, double>> fields = {
      {"dt", {&c.dt, 1.0}},
      {"preview_time", {&c.preview_time, 1.0}},
      {"step_period", {&c.step_period, 1.0}},
      {"double_support_ratio", {&c.double_support_ratio, 1.0}},
      {"initial_standing_time", {&c.initial_standing_time, 1.0}},
      {"final_standing_time", {&c.final_standing_time, 1.0}},
      {"stop_standing_time", {&c.stop_standing_time, 1.0}},
      {"start_stop_transfer_time", {&c.start_stop_transfer_time, 1.0}},
      {"max_forward", {&c.max_forward, 1.0}},
      {"max_backward", {&c.max_backward, 1.0}},
      {"max_lateral", {&c.max_lateral, 1.0}},
      {"max_turn_deg", {&c.max_turn, kDegToRad}},
      {"max_turn_inward_deg", {&c.max_turn_inward, kDegToRad}},
      {"min_foot_separation", {&c.min_foot_separation, 1.0}},
      {"sole_clearance", {&c.sole_clearance, 1.0}},
      {"reach_margin", {&c.reach_margin, 1.0}},
      {"joint_limit_margin_deg", {&c.joint_limit_margin, kDegToRad}},
      {"swing_height", {&c.swing_height, 1.0}},
      {"waist_change_speed", {&c.waist_change_speed, 1.0}},
      {"min_waist_change_time", {&c.min_waist_change_time, 1.0}},
      {"gravity", {&c.gravity, 1.0}},
      {"Qe", {&c.Qe, 1.0}},
      {"Qx", {&c.Qx, 1.0}},
      {"R", {&c.R, 1.0}},
      {"gain_height_quantum", {&c.gain_height_quantum, 1.0}},
  };
  for (const auto& kv : root) {
    std::string key;
    try {
      key = kv.first.as<std::string>();
    } catch (const YAML::Exception&) {
      throw WalkingError(source + ": a key is not a string");
    }
    auto it = fields.find(key);
    if (it == fields.end()) throw WalkingError(source + ": unknown key '" + key + "'");
    double v;
    try {
      v = kv.second.as<double>();
    } catch (const YAML::Exception&) {
      throw WalkingError(source + ": " + key + " must be a number");
    }
    *it->second.first = v * it->second.second;
  }
  c.validate(source);
  return c;
}

std::string WalkingConfig::defaultPath() {
  return common::shareDirectory() + "/config/walking.yaml";
}

}  // namespace walking
}  // namespace humanoid_mldof
