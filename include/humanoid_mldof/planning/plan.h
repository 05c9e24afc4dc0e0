// The planning facade used by the `plan` CLI and the ROS node: scenario + request in, path and
// walking commands out. Never throws for bad input: PlanResult::error says why.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "humanoid_mldof/common/walk_command.h"
#include "humanoid_mldof/model/robot_model.h"
#include "humanoid_mldof/planning/planner_config.h"
#include "humanoid_mldof/world/scenario.h"

namespace octomap {
class OcTree;
}

namespace humanoid_mldof {
namespace collision {
class MapSnapshot;
}
namespace planning {

class MultiLevelPlannerBase;
struct PlanningContext;

/// The posture the robot stands in at the start pose (walking_node's walk_state.stop_*): the
/// walker starts the next walk in it.
struct StartPosture {
  double waist_height = 0.0;  // [m] base_link above the soles
  /// Upper-body joints by URDF name [rad]; joints not named are at half-sitting.
  std::vector<std::pair<std::string, double>> joints;
};

struct PlanRequest {
  world::Scenario scenario;  // bounds, start, goal (and the map if `map` is null)
  /// Absent ⇒ the robot stands at the nominal posture. Otherwise, where it differs from nominal,
  /// the plan begins standing at the start pose with a Waist and/or Joints command back to the
  /// nominal waist height and half-sitting upper body, checked as the walker executes them (waist
  /// first; joints first when that collides); a return that collides in both orders fails.
  std::optional<StartPosture> start_posture;
  /// The map; null ⇒ world::buildOctree(scenario).
  std::shared_ptr<const collision::MapSnapshot> map;
  model::RobotModelConstPtr robot;  // null ⇒ RobotModel::loadDefault()
  PlannerConfig config;             // e.g. loadPlannerConfig(defaultPlannerConfigPath())
  /// A context built once by makePlanningContext() for the scenario's bounds and a map, robot
  /// and config, reused by every request on them (a tool planning many seeds, a benchmark); then
  /// `map`, `robot` and `config` are ignored: the context's are used. Null ⇒ built per call.
  /// Not shared between threads at the same time (see PlanningContext).
  std::shared_ptr<PlanningContext> context;
  std::string planner = "multilevel-connect";
  std::uint32_t seed = 1;
  double time_limit_s = 1.0;
  bool keep_trees = false;  // fill PlanResult::planner_object (for drawing the trees)
  /// Polled between planner iterations (in the planning thread) with the trees' node count;
  /// returning true stops planning at once (PlanResult::cancelled). Must be cheap.
  std::function<bool(std::uint64_t nodes)> cancel;
};

struct PathState {
  double x = 0, y = 0, theta = 0, z = 0;
  std::vector<double> joints;  // planned joint groups, GlobalDof order
  int level = 0;
  std::string level_name;
};

struct PlanResult {
  bool solved = false;
  std::string planner;
  std::uint32_t seed = 0;
  double time_s = 0.0;
  std::uint64_t nodes = 0;             // all trees
  std::uint64_t collision_checks = 0;  // whole-body checks, motion sub-steps and shortcuts included
  /// Proximity queries: the level rule's head previews plus the step-sweep queries of GEN_STATE.
  std::uint64_t preview_checks = 0;
  std::uint64_t level_switches = 0;  // tree edges joining states of different levels
  /// Shape queries that went to FCL's octree because the map is too large for the collision
  /// grid (collision::MapSnapshot::usesFallback(); ~1000x slower). 0 on every map that fits.
  std::uint64_t map_fallback_queries = 0;
  double path_length_m = 0.0;        // xy length of the state path
  /// The walk: the tree's path post-processed by shortenWalk() when the config's `shortcut` is
  /// on (the default), else the tree's path itself.
  std::vector<PathState> path;
  /// The tree's path before post-processing (empty when `shortcut` is off).
  std::vector<PathState> tree_path;
  common::WalkCommands commands;  // one per path edge; equal consecutive inputs merged
  std::string error;              // empty when solved
  bool cancelled = false;         // PlanRequest::cancel stopped it
  /// The planner after solve (trees, context), when keep_trees.
  std::shared_ptr<MultiLevelPlannerBase> planner_object;
};

/// Plans. Bad input (start/goal in collision, outside bounds, NaN, time limit <= 0, unknown
/// planner, unusable config, enclosed goal that no tree reaches in time; a start posture with an
/// unknown or leg joint, a value that is not finite or out of limits, a waist height outside the
/// robot's range, or whose return to nominal collides) gives solved = false and an error naming
/// the reason, within the time limit. With a non-nominal start posture, PlanResult::path begins
/// with the start state in it (planned joints only) and commands with the return to nominal.
PlanResult plan(const PlanRequest& request);

/// The relative command taking the robot from state a to state b (robot frame of a): a waist
/// command when only z differs, else a move (z must be equal).
common::WalkCommand relativeCommand(const PathState& a, const PathState& b);
/// The commands taking the robot from a to b: one move, or standing a waist change and/or a joint
/// motion (Joints: absolute targets of the joints that change, named by joint_names, x^G order).
/// Throws PlanningError when a and b differ in pose and posture at once.
common::WalkCommands relativeCommands(const PathState& a, const PathState& b,
                                      const std::vector<std::string>& joint_names);
/// The planned joints' URDF names in x^G order (the joint groups expanded).
std::vector<std::string> plannedJointNames(const PlannerConfig& config);
/// Merges equal consecutive commands (pure translations and pure turns sum exactly).
common::WalkCommands mergeCommands(const common::WalkCommands& commands);
/// The same path with runs of moves along one line (pure translations in one direction at one
/// heading and posture) or turns in place (one sign) joined into single moves of at most
/// `max_length` [m] (turns unbounded): the states it drops lie on the moves that replace them, so
/// the motion is the same. What plan() hands to shortenWalk (fewer poses to shorten from; the cap
/// leaves it poses along long runs to end shortcuts at).
std::vector<PathState> mergeCollinearMoves(const std::vector<PathState>& path, double max_length);

}  // namespace planning
}  // namespace humanoid_mldof
