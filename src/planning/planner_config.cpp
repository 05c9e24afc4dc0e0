#include "humanoid_mldof/planning/planner_config.h"

#include <cmath>
#include <fstream>
#include <set>
#include <sstream>

#include <yaml-cpp/yaml.h>

namespace humanoid_mldof {
namespace planning {
namespace {

constexpr double kDegToRad = M_PI / 180.0;

class Parser {
 public:
  explicit Parser(std::string source) : source_(std::move(source)) {}

  [[noreturn]] void fail(const std::string& key, const std::string& why) const {
    throw PlanningError(source_ + ": " + key + ": " + why);
  }

  void checkKeys(const YAML::Node& node, const std::string& key,
                 const std::set<std::string>& allowed) const {
    if (!node.IsMap()) fail(key.empty() ? "(top level)" : key, "expected a mapping");
    for (const auto& kv : node) {
      const std::string name = kv.first.as<std::string>();
      if (!allowed.count(name)) fail(join(key, name), "unknown key");
    }
  }

  YAML::Node require(const YAML::Node& node, const std::string& key,
                     const std::string& name) const {
    const YAML::Node child = node[name];
    if (!child) fail(join(key, name), "missing");
    return child;
  }

  double number(const YAML::Node& node, const std::string& key) const {
    if (!node.IsScalar()) fail(key, "expected a number");
    double v = 0.0;
    try {
      v = node.as<double>();
    } catch (const YAML::Exception&) {
      fail(key, "expected a number, got '" + node.Scalar() + "'");
    }
    if (!std::isfinite(v)) fail(key, "must be finite");
    return v;
  }

  double positive(const YAML::Node& node, const std::string& key) const {
    const double v = number(node, key);
    if (v <= 0.0) fail(key, "must be > 0");
    return v;
  }

  std::string string(const YAML::Node& node, const std::string& key) const {
    if (!node.IsScalar()) fail(key, "expected a string");
    return node.Scalar();
  }

  bool boolean(const YAML::Node& node, const std::string& key) const {
    try {
      return node.as<bool>();
    } catch (const YAML::Exception&) {
      fail(key, "expected true or false");
    }
  }

  static std::string join(const std::string& a, const std::string& b) {
    return a.empty() ? b : a + "." + b;
  }

 private:
  std::string source_;
};

const std::set<std::string> kTriggers = {"head", "torso", "left_hand", "right_hand"};

}  // namespace

PlannerConfig parsePlannerConfig(const std::string& yaml_text, const std::string& source_name) {
  Parser p(source_name);
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::Exception& e) {
    throw PlanningError(source_name + ": not valid YAML: " + e.what());
  }
  if (!root || root.IsNull()) throw PlanningError(source_name + ": empty configuration");
  p.checkKeys(
      root, "",
      {"metric", "preview_distance", "waist_height", "near_enough", "goal_bias", "step_scale",
       "max_connect_steps", "check_step", "shortcut", "joint_groups", "levels"});
  PlannerConfig c;
  c.source = source_name;

  const YAML::Node metric = p.require(root, "", "metric");
  p.checkKeys(metric, "metric", {"w_z", "w_q", "w_joint"});
  c.w_z = p.positive(p.require(metric, "metric", "w_z"), "metric.w_z");
  c.w_q = p.positive(p.require(metric, "metric", "w_q"), "metric.w_q");
  c.w_joint = p.positive(p.require(metric, "metric", "w_joint"), "metric.w_joint");

  c.preview_distance = p.positive(p.require(root, "", "preview_distance"), "preview_distance");

  const YAML::Node waist = p.require(root, "", "waist_height");
  p.checkKeys(waist, "waist_height", {"min", "max", "nominal"});
  c.waist_min = p.positive(p.require(waist, "waist_height", "min"), "waist_height.min");
  c.waist_max = p.positive(p.require(waist, "waist_height", "max"), "waist_height.max");
  if (c.waist_max <= c.waist_min) p.fail("waist_height", "max must be greater than min");
  c.nominal_waist_height =
      p.number(p.require(waist, "waist_height", "nominal"), "waist_height.nominal");
  if (c.nominal_waist_height > 0.0 &&
      (c.nominal_waist_height < c.waist_min || c.nominal_waist_height > c.waist_max))
    p.fail("waist_height.nominal", "outside [min, max] (use 0 for the half-sitting height)");

  c.near_enough = p.positive(p.require(root, "", "near_enough"), "near_enough");
  c.goal_bias = p.number(p.require(root, "", "goal_bias"), "goal_bias");
  if (c.goal_bias < 0.0 || c.goal_bias >= 1.0) p.fail("goal_bias", "must be in [0, 1)");
  c.step_scale = p.positive(p.require(root, "", "step_scale"), "step_scale");
  const double steps = p.positive(p.require(root, "", "max_connect_steps"), "max_connect_steps");
  if (steps != std::floor(steps) || steps > 1e9) p.fail("max_connect_steps", "expected an integer");
  c.max_connect_steps = static_cast<int>(steps);
  const YAML::Node check = p.require(root, "", "check_step");
  p.checkKeys(check, "check_step", {"translation", "rotation_deg"});
  c.check_step_m =
      p.positive(p.require(check, "check_step", "translation"), "check_step.translation");
  c.check_step_rad = kDegToRad * p.positive(p.require(check, "check_step", "rotation_deg"),
                                            "check_step.rotation_deg");
  c.shortcut = p.boolean(p.require(root, "", "shortcut"), "shortcut");

  // Joint groups (optional).
  std::vector<std::pair<std::string, std::vector<std::string>>> groups;
  if (const YAML::Node jg = root["joint_groups"]) {
    if (!jg.IsMap() && !jg.IsNull()) p.fail("joint_groups", "expected a mapping");
    std::set<std::string> seen_joints;
    for (const auto& kv : jg) {
      const std::string name = kv.first.as<std::string>();
      const std::string key = "joint_groups." + name;
      if (name == "x" || name == "y" || name == "theta" || name == "z")
        p.fail(key, "a joint group cannot be named like a base DOF");
      if (!kv.second.IsSequence() || kv.second.size() == 0)
        p.fail(key, "expected a non-empty list of joint names");
      std::vector<std::string> joints;
      for (std::size_t i = 0; i < kv.second.size(); ++i) {
        const std::string j = p.string(kv.second[i], key + "[" + std::to_string(i) + "]");
        if (!seen_joints.insert(j).second) p.fail(key, "joint '" + j + "' listed twice");
        joints.push_back(j);
      }
      groups.emplace_back(name, joints);
    }
  }

  const YAML::Node levels = p.require(root, "", "levels");
  if (!levels.IsSequence() || levels.size() == 0) p.fail("levels", "expected a non-empty list");
  std::set<std::string> used_groups, level_names;
  for (std::size_t li = 0; li < levels.size(); ++li) {
    const std::string key = "levels[" + std::to_string(li) + "]";
    const YAML::Node ln = levels[li];
    p.checkKeys(ln, key, {"name", "trigger", "dofs", "inputs", "free_space_inputs"});
    DofLevel level;
    level.name = p.string(p.require(ln, key, "name"), key + ".name");
    if (!level_names.insert(level.name).second) p.fail(key + ".name", "duplicate level name");
    std::string trigger = p.string(p.require(ln, key, "trigger"), key + ".trigger");
    if (trigger == "none") trigger.clear();
    if (li == 0 && !trigger.empty())
      p.fail(key + ".trigger", "the base level (first) must have trigger: none");
    if (li > 0 && trigger.empty())
      p.fail(key + ".trigger", "only the first level may have trigger: none");
    if (!trigger.empty() && !kTriggers.count(trigger))
      p.fail(key + ".trigger",
             "unknown body part '" + trigger + "' (head, torso, left_hand, right_hand, none)");
    level.trigger = trigger;

    const YAML::Node dofs = p.require(ln, key, "dofs");
    if (!dofs.IsSequence() || dofs.size() == 0) p.fail(key + ".dofs", "expected a non-empty list");
    std::set<std::string> seen;
    for (std::size_t i = 0; i < dofs.size(); ++i) {
      const std::string d = p.string(dofs[i], key + ".dofs[" + std::to_string(i) + "]");
      if (!seen.insert(d).second) p.fail(key + ".dofs", "DOF '" + d + "' listed twice");
      const bool base = d == "x" || d == "y" || d == "theta" || d == "z";
      bool group = false;
      for (const auto& g : groups) group = group || g.first == d;
      if (!base && !group)
        p.fail(key + ".dofs[" + std::to_string(i) + "]",
               "unknown DOF '" + d + "' (x, y, theta, z or a joint_groups name)");
      if (group) used_groups.insert(d);
      level.dofs.push_back(d);
    }
    const YAML::Node inputs = p.require(ln, key, "inputs");
    if (!inputs.IsSequence()) p.fail(key + ".inputs", "expected a list of inputs");
    if (inputs.size() == 0) p.fail(key + ".inputs", "empty input set");
    for (std::size_t i = 0; i < inputs.size(); ++i) {
      const std::string ikey = key + ".inputs[" + std::to_string(i) + "]";
      if (!inputs[i].IsSequence()) p.fail(ikey, "expected a list of numbers");
      std::vector<double> raw;
      for (std::size_t k = 0; k < inputs[i].size(); ++k)
        raw.push_back(p.number(inputs[i][k], ikey + "[" + std::to_string(k) + "]"));
      level.inputs.push_back(raw);  // expanded to dof_indices below
    }
    if (const YAML::Node fs = ln["free_space_inputs"]) {
      if (!fs.IsSequence()) p.fail(key + ".free_space_inputs", "expected a list of inputs");
      level.free_space_begin = level.inputs.size();
      for (std::size_t i = 0; i < fs.size(); ++i) {
        const std::string ikey = key + ".free_space_inputs[" + std::to_string(i) + "]";
        if (!fs[i].IsSequence()) p.fail(ikey, "expected a list of numbers");
        std::vector<double> raw;
        for (std::size_t k = 0; k < fs[i].size(); ++k)
          raw.push_back(p.number(fs[i][k], ikey + "[" + std::to_string(k) + "]"));
        level.inputs.push_back(raw);
      }
    }
    c.levels.push_back(level);
  }

  // Planned joint groups (used ones, config order) fix the global-state layout.
  int next = kNumBaseDofs;
  std::vector<std::pair<std::string, int>> group_offset;
  for (const auto& g : groups) {
    if (!used_groups.count(g.first)) continue;
    group_offset.emplace_back(g.first, next);
    next += static_cast<int>(g.second.size());
    c.joint_groups.push_back(g);
  }
  for (std::size_t li = 0; li < c.levels.size(); ++li) {
    DofLevel& level = c.levels[li];
    const std::string key = "levels[" + std::to_string(li) + "]";
    // Per written DOF: global indices and whether values are angles (degrees in the YAML).
    std::vector<std::vector<int>> expanded;
    std::vector<bool> angular;
    for (const std::string& d : level.dofs) {
      if (d == "x")
        expanded.push_back({kDofX}), angular.push_back(false);
      else if (d == "y")
        expanded.push_back({kDofY}), angular.push_back(false);
      else if (d == "theta")
        expanded.push_back({kDofTheta}), angular.push_back(true);
      else if (d == "z")
        expanded.push_back({kDofZ}), angular.push_back(false);
      else {
        for (std::size_t gi = 0; gi < c.joint_groups.size(); ++gi) {
          if (c.joint_groups[gi].first != d) continue;
          std::vector<int> idx;
          for (std::size_t j = 0; j < c.joint_groups[gi].second.size(); ++j)
            idx.push_back(group_offset[gi].second + static_cast<int>(j));
          for (std::size_t j = 0; j < idx.size(); ++j) angular.push_back(true);
          expanded.push_back(idx);
        }
      }
    }
    level.dof_indices.clear();
    for (const auto& e : expanded)
      level.dof_indices.insert(level.dof_indices.end(), e.begin(), e.end());
    for (std::size_t i = 0; i < level.inputs.size(); ++i) {
      std::vector<double>& in = level.inputs[i];
      const std::string ikey =
          level.freeSpaceOnly(i)
              ? key + ".free_space_inputs[" + std::to_string(i - level.free_space_begin) + "]"
              : key + ".inputs[" + std::to_string(i) + "]";
      if (in.size() != level.dof_indices.size())
        p.fail(ikey, "expected " + std::to_string(level.dof_indices.size()) +
                         " numbers (one per DOF of " + key + ".dofs, joint groups expanded), got " +
                         std::to_string(in.size()));
      bool nonzero = false;
      for (std::size_t k = 0; k < in.size(); ++k) {
        if (angular[k]) in[k] *= kDegToRad;
        nonzero = nonzero || in[k] != 0.0;
      }
      if (!nonzero) p.fail(ikey, "all-zero input");
    }
  }
  // Levels are nested: a later level controls (at least) the DOFs of the base level, so a
  // preview never takes away walking.
  for (std::size_t li = 1; li < c.levels.size(); ++li) {
    for (int d : c.levels[0].dof_indices) {
      bool found = false;
      for (int e : c.levels[li].dof_indices) found = found || e == d;
      if (!found)
        p.fail("levels[" + std::to_string(li) + "].dofs",
               "must contain every DOF of the base level levels[0]");
    }
  }
  return c;
}

PlannerConfig loadPlannerConfig(const std::string& yaml_path) {
  std::ifstream in(yaml_path);
  if (!in) throw PlanningError(yaml_path + ": cannot open planner configuration");
  std::stringstream ss;
  ss << in.rdbuf();
  return parsePlannerConfig(ss.str(), yaml_path);
}

std::string defaultPlannerConfigPath() {
  return std::string(HUMANOID_MLDOF_SHARE_DIR) + "/config/planner.yaml";
}

int numGlobalDofs(const PlannerConfig& config) {
  int n = kNumBaseDofs;
  for (const auto& g : config.joint_groups) n += static_cast<int>(g.second.size());
  return n;
}

}  // namespace planning
}  // namespace humanoid_mldof
