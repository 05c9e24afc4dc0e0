#include "humanoid_mldof/common/step_limits.h"

#include <cmath>

#include "humanoid_mldof/common/angles.h"
#include "humanoid_mldof/common/share_directory.h"
#include "humanoid_mldof/common/yaml_reader.h"

namespace humanoid_mldof {
namespace common {
namespace {

// walking.yaml key -> (field, scale from the YAML's unit).
struct Field {
  const char* key;
  double StepLimits::*field;
  double scale;
};
constexpr Field kFields[] = {
    {"max_forward", &StepLimits::max_forward, 1.0},
    {"max_backward", &StepLimits::max_backward, 1.0},
    {"max_lateral", &StepLimits::max_lateral, 1.0},
    {"max_turn_deg", &StepLimits::max_turn, kDegToRad},
    {"max_turn_inward_deg", &StepLimits::max_turn_inward, kDegToRad},
    {"min_foot_separation", &StepLimits::min_foot_separation, 1.0},
    {"uneven_min_separation", &StepLimits::uneven_min_separation, 1.0},
    {"sole_clearance", &StepLimits::sole_clearance, 1.0},
    {"reach_margin", &StepLimits::reach_margin, 1.0},
    {"joint_limit_margin_deg", &StepLimits::joint_limit_margin, kDegToRad},
    {"swing_height", &StepLimits::swing_height, 1.0},
};

}  // namespace

std::string defaultWalkingConfigPath() { return shareDirectory() + "/config/walking.yaml"; }

const std::set<std::string>& stepLimitKeys() {
  static const std::set<std::string> keys = [] {
    std::set<std::string> k;
    for (const Field& f : kFields) k.insert(f.key);
    return k;
  }();
  return keys;
}

void readStepLimits(const YamlReader& reader, const YAML::Node& root, StepLimits* limits) {
  for (const Field& f : kFields) {
    const YAML::Node n = reader.optional(root, "", f.key);
    if (n.IsDefined()) limits->*f.field = reader.number(n, f.key) * f.scale;
  }
}

void checkStepLimits(const StepLimits& l, const std::string& source) {
  const RangeCheck c(source);
  c.positive("max_forward", l.max_forward);
  c.nonNegative("max_backward", l.max_backward);
  c.nonNegative("max_lateral", l.max_lateral);
  c.positive("max_turn (YAML max_turn_deg)", l.max_turn);
  if (l.max_turn >= M_PI / 2) c.fail("max_turn (YAML max_turn_deg)", "must be below 90 deg");
  c.nonNegative("max_turn_inward (YAML max_turn_inward_deg)", l.max_turn_inward);
  if (l.max_turn_inward >= M_PI / 2)
    c.fail("max_turn_inward (YAML max_turn_inward_deg)", "must be below 90 deg");
  c.positive("min_foot_separation", l.min_foot_separation);
  if (!(l.uneven_min_separation >= l.min_foot_separation))
    c.fail("uneven_min_separation", "must be at least min_foot_separation");
  c.nonNegative("sole_clearance", l.sole_clearance);
  c.nonNegative("reach_margin", l.reach_margin);
  c.nonNegative("joint_limit_margin (YAML joint_limit_margin_deg)", l.joint_limit_margin);
  if (l.joint_limit_margin >= 0.5)
    c.fail("joint_limit_margin (YAML joint_limit_margin_deg)", "must be below 0.5 rad");
  c.nonNegative("swing_height", l.swing_height);
}

// The file's top level: a mapping, or null for an empty file.
YAML::Node loadWalkingYaml(const YamlReader& reader, const std::string& walking_yaml) {
  const YAML::Node root = reader.load(readTextFile(walking_yaml, "the walking configuration file"),
                                      "walking configuration", true);
  if (!root.IsNull() && !root.IsMap()) reader.fail("", "expected a mapping", root);
  return root;
}

StepLimits loadStepLimits(const std::string& walking_yaml) {
  const YamlReader reader(walking_yaml);
  const YAML::Node root = loadWalkingYaml(reader, walking_yaml);
  StepLimits limits;
  if (!root.IsNull()) readStepLimits(reader, root, &limits);
  checkStepLimits(limits, walking_yaml);
  return limits;
}

WalkTiming loadWalkTiming(const std::string& walking_yaml) {
  const YamlReader reader(walking_yaml);
  const YAML::Node root = loadWalkingYaml(reader, walking_yaml);
  WalkTiming t;
  if (root.IsNull()) return t;
  auto read = [&](const char* key, double* v) {
    if (const YAML::Node n = reader.optional(root, "", key); n.IsDefined())
      *v = reader.positive(n, key);
  };
  read("step_period", &t.step_period);
  read("waist_change_speed", &t.waist_change_speed);
  read("min_waist_change_time", &t.min_waist_change_time);
  return t;
}

}  // namespace common
}  // namespace humanoid_mldof
