#include "humanoid_mldof/planning/planner_config.h"

#include <cmath>
#include <set>

#include "humanoid_mldof/common/angles.h"
#include "humanoid_mldof/common/body_part.h"
#include "humanoid_mldof/common/yaml_reader.h"

#include "humanoid_mldof/common/share_directory.h"

namespace humanoid_mldof {
namespace planning {
namespace {

using common::kDegToRad;
using common::YamlReader;
using JointGroups = std::vector<std::pair<std::string, std::vector<std::string>>>;

bool isBaseDof(const std::string& d) { return d == "x" || d == "y" || d == "theta" || d == "z"; }

void readMetric(const YamlReader& r, const YAML::Node& root, PlannerConfig* c) {
  const YAML::Node metric = r.required(root, "", "metric");
  r.checkKeys(metric, "metric", {"w_z", "w_q", "w_joint"});
  c->w_z = r.positive(r.required(metric, "metric", "w_z"), "metric.w_z");
  c->w_q = r.positive(r.required(metric, "metric", "w_q"), "metric.w_q");
  c->w_joint = r.positive(r.required(metric, "metric", "w_joint"), "metric.w_joint");
}

void readWaist(const YamlReader& r, const YAML::Node& root, PlannerConfig* c) {
  const YAML::Node waist = r.required(root, "", "waist_height");
  r.checkKeys(waist, "waist_height", {"min", "max", "nominal"});
  c->waist_min = r.positive(r.required(waist, "waist_height", "min"), "waist_height.min");
  c->waist_max = r.positive(r.required(waist, "waist_height", "max"), "waist_height.max");
  if (c->waist_max <= c->waist_min) r.fail("waist_height", "max must be greater than min", waist);
  const YAML::Node nominal = r.required(waist, "waist_height", "nominal");
  c->nominal_waist_height = r.number(nominal, "waist_height.nominal");
  if (c->nominal_waist_height > 0.0 &&
      (c->nominal_waist_height < c->waist_min || c->nominal_waist_height > c->waist_max))
    r.fail("waist_height.nominal", "outside [min, max] (use 0 for the half-sitting height)",
           nominal);
}

void readSearch(const YamlReader& r, const YAML::Node& root, PlannerConfig* c) {
  c->preview_distance = r.positive(r.required(root, "", "preview_distance"), "preview_distance");
  c->near_enough = r.positive(r.required(root, "", "near_enough"), "near_enough");
  const YAML::Node bias = r.required(root, "", "goal_bias");
  c->goal_bias = r.number(bias, "goal_bias");
  if (c->goal_bias < 0.0 || c->goal_bias >= 1.0) r.fail("goal_bias", "must be in [0, 1)", bias);
  c->step_scale = r.positive(r.required(root, "", "step_scale"), "step_scale");
  const YAML::Node steps_node = r.required(root, "", "max_connect_steps");
  const double steps = r.positive(steps_node, "max_connect_steps");
  if (steps != std::floor(steps) || steps > 1e9)
    r.fail("max_connect_steps", "expected an integer", steps_node);
  c->max_connect_steps = static_cast<int>(steps);
  const YAML::Node check = r.required(root, "", "check_step");
  r.checkKeys(check, "check_step", {"translation", "rotation_deg"});
  c->check_step_m =
      r.positive(r.required(check, "check_step", "translation"), "check_step.translation");
  c->check_step_rad = kDegToRad * r.positive(r.required(check, "check_step", "rotation_deg"),
                                             "check_step.rotation_deg");
  c->shortcut = r.boolean(r.required(root, "", "shortcut"), "shortcut");
  // free_space_inputs_near_obstacles (optional, default false: only where the sweep is clear).
  if (const YAML::Node n = r.optional(root, "", "free_space_inputs_near_obstacles"); n.IsDefined())
    c->free_space_inputs_near_obstacles = r.boolean(n, "free_space_inputs_near_obstacles");
  // waist_change_while_walking (optional, default false: every waist change standing).
  if (const YAML::Node n = r.optional(root, "", "waist_change_while_walking"); n.IsDefined())
    c->waist_change_while_walking = r.boolean(n, "waist_change_while_walking");
  // path_skeleton (optional, default false: shortenWalk on the tree's path).
  if (const YAML::Node n = r.optional(root, "", "path_skeleton"); n.IsDefined()) {
    using PathSkeleton = PlannerConfig::PathSkeleton;
    const std::string v = n.IsScalar() ? n.Scalar() : "";
    if (v == "both")
      c->path_skeleton = PathSkeleton::Both;
    else if (v == "true")
      c->path_skeleton = PathSkeleton::Only;
    else if (v == "false")
      c->path_skeleton = PathSkeleton::Off;
    else
      r.fail("path_skeleton", "expected true, false or both, got '" + v + "'", n);
  }
}

// joint_groups (optional, default none): every group the config declares, in file order.
JointGroups readJointGroups(const YamlReader& r, const YAML::Node& root) {
  JointGroups groups;
  const YAML::Node jg = root["joint_groups"];
  if (!jg || jg.IsNull()) return groups;
  if (!jg.IsMap()) r.fail("joint_groups", "expected a mapping", jg);
  std::set<std::string> seen_joints, seen_groups;
  for (const auto& kv : jg) {
    const std::string name = kv.first.as<std::string>();
    const std::string key = "joint_groups." + name;
    if (!seen_groups.insert(name).second) r.fail(key, "duplicate key", kv.first);
    if (isBaseDof(name)) r.fail(key, "a joint group cannot be named like a base DOF", kv.first);
    if (!kv.second.IsSequence() || kv.second.size() == 0)
      r.fail(key, "expected a non-empty list of joint names", kv.second);
    std::vector<std::string> joints;
    for (std::size_t i = 0; i < kv.second.size(); ++i) {
      const std::string j = r.string(kv.second[i], YamlReader::index(key, i));
      if (!seen_joints.insert(j).second)
        r.fail(key, "joint '" + j + "' listed twice", kv.second[i]);
      joints.push_back(j);
    }
    groups.emplace_back(name, joints);
  }
  return groups;
}

// A list of inputs as written (numbers; checked against the DOFs by expandLevels).
void readInputs(const YamlReader& r, const YAML::Node& inputs, const std::string& key,
                std::vector<std::vector<double>>* out) {
  if (!inputs.IsSequence()) r.fail(key, "expected a list of inputs", inputs);
  for (std::size_t i = 0; i < inputs.size(); ++i) {
    const std::string ikey = YamlReader::index(key, i);
    if (!inputs[i].IsSequence()) r.fail(ikey, "expected a list of numbers", inputs[i]);
    std::vector<double> raw;
    for (std::size_t k = 0; k < inputs[i].size(); ++k)
      raw.push_back(r.number(inputs[i][k], YamlReader::index(ikey, k)));
    out->push_back(raw);
  }
}

// One entry of `levels`, inputs as written (expanded and converted by expandLevels).
DofLevel readLevel(const YamlReader& r, const YAML::Node& ln, std::size_t li,
                   const JointGroups& groups, std::set<std::string>* used_groups) {
  const std::string key = YamlReader::index("levels", li);
  r.checkKeys(ln, key,
              {"name", "trigger", "preview_distance", "dofs", "inputs", "free_space_inputs"});
  DofLevel level;
  level.name = r.string(r.required(ln, key, "name"), key + ".name");
  // trigger: one body part, a list of them (any previews), or none (the base level only).
  const YAML::Node trigger_node = r.required(ln, key, "trigger");
  std::vector<std::string> triggers;
  if (trigger_node.IsSequence()) {
    if (trigger_node.size() == 0)
      r.fail(key + ".trigger", "empty list of body parts", trigger_node);
    for (std::size_t i = 0; i < trigger_node.size(); ++i)
      triggers.push_back(r.string(trigger_node[i], YamlReader::index(key + ".trigger", i)));
  } else {
    const std::string t = r.string(trigger_node, key + ".trigger");
    if (t != "none") triggers.push_back(t);
  }
  if (li == 0 && !triggers.empty())
    r.fail(key + ".trigger", "the base level (first) must have trigger: none", trigger_node);
  if (li > 0 && triggers.empty())
    r.fail(key + ".trigger", "only the first level may have trigger: none", trigger_node);
  for (const std::string& t : triggers) {
    common::BodyPart part;
    if (!common::bodyPartFromName(t, &part))
      r.fail(key + ".trigger",
             "unknown body part '" + t + "' (" + common::bodyPartNames() + ", none)", trigger_node);
  }
  level.triggers = triggers;
  level.trigger = triggers.empty() ? std::string() : triggers.front();
  // preview_distance (optional): this level's own D, default the config's.
  level.preview_distance = -1.0;
  if (const YAML::Node pd = r.optional(ln, key, "preview_distance"); pd.IsDefined())
    level.preview_distance = r.positive(pd, key + ".preview_distance");

  const YAML::Node dofs = r.required(ln, key, "dofs");
  if (!dofs.IsSequence() || dofs.size() == 0)
    r.fail(key + ".dofs", "expected a non-empty list", dofs);
  std::set<std::string> seen;
  for (std::size_t i = 0; i < dofs.size(); ++i) {
    const std::string dkey = YamlReader::index(key + ".dofs", i);
    const std::string d = r.string(dofs[i], dkey);
    if (!seen.insert(d).second) r.fail(key + ".dofs", "DOF '" + d + "' listed twice", dofs[i]);
    bool group = false;
    for (const auto& g : groups) group = group || g.first == d;
    if (!isBaseDof(d) && !group)
      r.fail(dkey, "unknown DOF '" + d + "' (x, y, theta, z or a joint_groups name)", dofs[i]);
    if (group) used_groups->insert(d);
    level.joint_level = level.joint_level || group;
    level.dofs.push_back(d);
  }
  const YAML::Node inputs = r.required(ln, key, "inputs");
  if (inputs.IsSequence() && inputs.size() == 0) r.fail(key + ".inputs", "empty input set", inputs);
  readInputs(r, inputs, key + ".inputs", &level.inputs);
  // free_space_inputs (optional, default none): used only where the step's sweep is clear, or
  // everywhere with free_space_inputs_near_obstacles.
  if (const YAML::Node fs = r.optional(ln, key, "free_space_inputs"); fs.IsDefined()) {
    level.free_space_begin = level.inputs.size();
    readInputs(r, fs, key + ".free_space_inputs", &level.inputs);
  }
  return level;
}

// Fixes the global-state layout (the used joint groups, config order) and turns each level's
// DOF names into global indices and its inputs into SI units.
void expandLevels(const YamlReader& r, const YAML::Node& levels_node, const JointGroups& groups,
                  const std::set<std::string>& used_groups, PlannerConfig* c) {
  int next = kNumBaseDofs;
  std::vector<int> group_offset;
  for (const auto& g : groups) {
    if (!used_groups.count(g.first)) continue;
    group_offset.push_back(next);
    next += static_cast<int>(g.second.size());
    c->joint_groups.push_back(g);
  }
  for (std::size_t li = 0; li < c->levels.size(); ++li) {
    DofLevel& level = c->levels[li];
    const std::string key = YamlReader::index("levels", li);
    // Per global index of the level: whether its values are angles (degrees in the YAML).
    std::vector<bool> angular;
    level.dof_indices.clear();
    for (const std::string& d : level.dofs) {
      const int base = d == "x"       ? kDofX
                       : d == "y"     ? kDofY
                       : d == "theta" ? kDofTheta
                       : d == "z"     ? kDofZ
                                      : -1;
      if (base >= 0) {
        level.dof_indices.push_back(base);
        angular.push_back(base == kDofTheta);
        continue;
      }
      for (std::size_t gi = 0; gi < c->joint_groups.size(); ++gi) {
        if (c->joint_groups[gi].first != d) continue;
        for (std::size_t j = 0; j < c->joint_groups[gi].second.size(); ++j) {
          level.dof_indices.push_back(group_offset[gi] + static_cast<int>(j));
          angular.push_back(true);
        }
      }
    }
    for (std::size_t i = 0; i < level.inputs.size(); ++i) {
      std::vector<double>& in = level.inputs[i];
      const bool fs = level.freeSpaceOnly(i);
      const std::size_t k_in = fs ? i - level.free_space_begin : i;
      const std::string ikey =
          YamlReader::index(key + (fs ? ".free_space_inputs" : ".inputs"), k_in);
      const YAML::Node in_node = levels_node[li][fs ? "free_space_inputs" : "inputs"][k_in];
      if (in.size() != level.dof_indices.size())
        r.fail(ikey,
               "expected " + std::to_string(level.dof_indices.size()) +
                   " numbers (one per DOF of " + key + ".dofs, joint groups expanded), got " +
                   std::to_string(in.size()),
               in_node);
      bool nonzero = false;
      for (std::size_t k = 0; k < in.size(); ++k) {
        if (angular[k]) in[k] *= kDegToRad;
        nonzero = nonzero || in[k] != 0.0;
      }
      if (!nonzero) r.fail(ikey, "all-zero input", in_node);
    }
  }
  // Base-type levels are nested: a later one controls (at least) the DOFs of the base level, so
  // a preview never takes away walking. Joint-group levels add to the base-type level in force.
  if (c->levels[0].joint_level)
    r.fail("levels[0].dofs", "the base level cannot control a joint group", levels_node[0]["dofs"]);
  for (DofLevel& level : c->levels)
    if (level.preview_distance < 0.0) level.preview_distance = c->preview_distance;
  for (std::size_t li = 1; li < c->levels.size(); ++li) {
    if (c->levels[li].joint_level) continue;
    for (int d : c->levels[0].dof_indices) {
      bool found = false;
      for (int e : c->levels[li].dof_indices) found = found || e == d;
      if (!found)
        r.fail(YamlReader::index("levels", li) + ".dofs",
               "must contain every DOF of the base level levels[0]", levels_node[li]["dofs"]);
    }
  }
}

PlannerConfig parse(const std::string& yaml_text, const std::string& source_name) {
  const YamlReader r(source_name);
  const YAML::Node root = r.load(yaml_text, "planner configuration");
  r.checkKeys(
      root, "",
      {"metric", "preview_distance", "waist_height", "near_enough", "goal_bias", "step_scale",
       "max_connect_steps", "check_step", "shortcut", "free_space_inputs_near_obstacles",
       "waist_change_while_walking", "path_skeleton", "joint_groups", "levels"});
  PlannerConfig c;
  c.source = source_name;
  readMetric(r, root, &c);
  readWaist(r, root, &c);
  readSearch(r, root, &c);
  const JointGroups groups = readJointGroups(r, root);

  const YAML::Node levels = r.required(root, "", "levels");
  if (!levels.IsSequence() || levels.size() == 0)
    r.fail("levels", "expected a non-empty list", levels);
  std::set<std::string> used_groups, level_names;
  for (std::size_t li = 0; li < levels.size(); ++li) {
    c.levels.push_back(readLevel(r, levels[li], li, groups, &used_groups));
    if (!level_names.insert(c.levels.back().name).second)
      r.fail(YamlReader::index("levels", li) + ".name", "duplicate level name", levels[li]["name"]);
  }
  expandLevels(r, levels, groups, used_groups, &c);
  c.step_limits = common::loadStepLimits();
  c.waist_ramp_timing = common::loadWalkTiming();
  c.sway = collision::loadSwayMargins();
  return c;
}

}  // namespace

PlannerConfig parsePlannerConfig(const std::string& yaml_text, const std::string& source_name) {
  return common::rethrowAs<PlanningError>([&] { return parse(yaml_text, source_name); });
}

PlannerConfig loadPlannerConfig(const std::string& yaml_path) {
  const std::string text = common::rethrowAs<PlanningError>(
      [&] { return common::readTextFile(yaml_path, "planner configuration"); });
  return parsePlannerConfig(text, yaml_path);
}

std::string defaultPlannerConfigPath() { return common::shareDirectory() + "/config/planner.yaml"; }

int numGlobalDofs(const PlannerConfig& config) {
  int n = kNumBaseDofs;
  for (const auto& g : config.joint_groups) n += static_cast<int>(g.second.size());
  return n;
}

}  // namespace planning
}  // namespace humanoid_mldof
