// The planner's parameters (the paper's Table I by default), loaded from config/planner.yaml.
// Plain C++: no ROS headers. Angles are degrees in the YAML, radians here.
#pragma once

#include <cstddef>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "humanoid_mldof/collision/sway_margins.h"
#include "humanoid_mldof/common/step_limits.h"

namespace humanoid_mldof {
namespace planning {

/// Thrown for a bad planner configuration or planning request. what() names the source and key.
class PlanningError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Fixed layout of the global state x^G as a vector: base (x, y, θ), waist height z, then the
/// joints of every planned joint group (groups in config order, joints in group order).
enum GlobalDof : int { kDofX = 0, kDofY = 1, kDofTheta = 2, kDofZ = 3, kNumBaseDofs = 4 };

/// One DOF level: the controlled state x^c and its discrete inputs (the paper's Fig. 4).
struct DofLevel {
  std::string name;
  /// Body part whose collision preview activates this level ("head", "torso", "left_hand",
  /// "right_hand", "left_elbow", "right_elbow"), or empty for the base level (levels[0], always
  /// active). The first of `triggers`.
  std::string trigger;
  /// Every trigger part: the level is active where ANY of them previews an obstacle.
  std::vector<std::string> triggers;
  /// This level's preview distance D [m] (the config's preview_distance unless given).
  double preview_distance = 0.2;
  /// A joint-group level (its dofs name a joint group): ADDITIVE. Several can be active at once;
  /// each adds its DOFs and inputs to the base-type level in force (see PlannerConfig::levels).
  bool joint_level = false;
  /// The controlled DOFs as written in the config: "x", "y", "theta", "z" or a joint-group name.
  std::vector<std::string> dofs;
  /// The same DOFs as global-state indices (joint groups expanded to their joints).
  std::vector<int> dof_indices;
  /// Inputs: each one value per dof_indices entry (m, rad), applied over one step Δt.
  std::vector<std::vector<double>> inputs;
  /// inputs[i] with i >= free_space_begin came from the config's free_space_inputs: the planner
  /// uses them only where the whole swept volume of the step is clear of obstacles (unless
  /// PlannerConfig::free_space_inputs_near_obstacles).
  std::size_t free_space_begin = std::numeric_limits<std::size_t>::max();
  bool freeSpaceOnly(std::size_t input) const { return input >= free_space_begin; }
};

/// The walker's timing a waist ramp needs (config/walking.yaml's keys of these names).
using WaistRampTiming = common::WalkTiming;

struct PlannerConfig {
  std::string source;  // file it came from (for messages)
  /// Ordered levels. Rule: among the base-type levels (DOFs x, y, theta, z only) the active one at
  /// a state is the LAST whose trigger previews an obstacle there, else levels[0]; every
  /// joint-group level whose trigger previews is active too (the union: planning/level_set.h).
  /// Later levels are therefore configuration, not code.
  std::vector<DofLevel> levels;
  /// Planned joint groups {name, joint names}, those referenced by some level's dofs.
  std::vector<std::pair<std::string, std::vector<std::string>>> joint_groups;

  // Metric √(Δx² + Δy² + w_z Δz² + w_q Σ Δq_i² + w_joint Σ Δjoint²), q the yaw quaternion.
  double w_z = 400.0;
  double w_q = 2.0;
  double w_joint = 1.0;

  double preview_distance = 0.2;  // D [m]
  double waist_min = 0.39;        // [m] base_link above the soles
  double waist_max = 0.67;
  /// Start and goal waist height [m]; <= 0 means the model's half-sitting height.
  double nominal_waist_height = 0.0;
  /// NEAR_ENOUGH tolerance, in metric units.
  double near_enough = 0.1;
  double goal_bias = 0.05;       // probability of sampling the goal (single-tree RRT)
  double step_scale = 1.0;       // Δt scale: every input is multiplied by this
  int max_connect_steps = 1000;  // CONNECT gives up after this many Advanced steps
  /// Gap-bridge and path re-check interpolation: max translation [m] / rotation [rad] per
  /// sub-step.
  double check_step_m = 0.02;
  double check_step_rad = 0.0873;
  bool shortcut = false;  // post-process the path (keeps the command form, re-checks)
  /// The free-space inputs near obstacles too: where their sweep is not clear, GEN_STATE checks
  /// their step like a Table I input's (PlanningContext::bisectedMotionFree) instead of dropping
  /// them, from nodes whose own step showed some clearance around them (not in tight spots).
  /// false: only where the whole sweep is clear (one proximity query, no sub-steps).
  bool free_space_inputs_near_obstacles = false;
  /// A standing waist change that the walker can walk instead (a Move with dz: the height
  /// changes while walking) becomes a ramp on the leg before it (lowering) or after it
  /// (raising), checked at every height in between (planning/waist_ramp.h). Optional, default
  /// false (config/planner_table1.yaml: the paper's stops).
  bool waist_change_while_walking = false;
  /// Which path plan() post-processes. The skeleton (planning/path_skeleton.h) is OMPL's
  /// PathSimplifier on each run of the tree's path at one waist height, its segments walked
  /// facing their way where that is free. Only: the skeleton instead of the tree's path (the
  /// tree's where shortenWalk finds no walk along the skeleton or the path moves joints); Both:
  /// both post-processed, the walk estimated cheaper kept. YAML `path_skeleton`: false (Off),
  /// true (Only) or both. Optional, default Off (config/planner.yaml: both).
  enum class PathSkeleton { Off, Only, Both };
  PathSkeleton path_skeleton = PathSkeleton::Off;
  /// The walker's timing of a waist ramp (not planner.yaml keys: config/walking.yaml's).
  WaistRampTiming waist_ramp_timing;
  /// The walking generator's step limits the collision step envelope covers (not a planner.yaml
  /// key): parsePlannerConfig/loadPlannerConfig read them from the packaged config/walking.yaml
  /// (common::loadStepLimits()); whoever walks with another walking.yaml sets them from it.
  common::StepLimits step_limits;
  /// How far the walk strays from the planned path per kind of motion (not a planner.yaml key:
  /// read from the packaged config/sway.yaml, measured with the tool `sway`).
  collision::SwayMargins sway;
};

/// Loads and validates the YAML (common/yaml_reader.h's policy; every key is required except
/// joint_groups, default none, free_space_inputs, free_space_inputs_near_obstacles,
/// waist_change_while_walking and path_skeleton). Throws PlanningError naming the file and key.
PlannerConfig loadPlannerConfig(const std::string& yaml_path);
PlannerConfig parsePlannerConfig(const std::string& yaml_text, const std::string& source_name);
/// config/planner.yaml of this package.
std::string defaultPlannerConfigPath();

/// Number of global DOFs (4 + joints of the joint groups).
int numGlobalDofs(const PlannerConfig& config);

}  // namespace planning
}  // namespace humanoid_mldof
