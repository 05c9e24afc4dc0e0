// The single-tree multi-level DOF RRT of Yoshida 2005 (Fig. 5, BUILD_RRT_STATE): "multilevel-rrt";
// with full_dof = true "full-rrt", which controls all DOFs of the last level all the time (the
// paper's comparison).
#pragma once

#include "humanoid_mldof/planning/multilevel_planner.h"

namespace humanoid_mldof {
namespace planning {

/// One tree from the start, EXTEND_STATE_MULTIDOF toward RAND_STATE samples; at the goal bias
/// the goal pose (CONNECT toward it, or a sample near it). The goal is a pose: a node within
/// NEAR_ENOUGH of it ends the search only when the bridge from it to the goal state (a move onto
/// the goal pose at the node's waist height, then a waist change to the goal's) is free, so the
/// path always ends exactly at the goal.
///
/// Parameter (besides the base's): "goal_bias", the probability of a goal-biased sample
/// (starts at the config's goal_bias).
class MultiLevelRRT : public MultiLevelPlannerBase {
 public:
  MultiLevelRRT(const ompl::base::SpaceInformationPtr& si, PlanningContextPtr context,
                bool full_dof = false);

  ompl::base::PlannerStatus solve(const ompl::base::PlannerTerminationCondition& ptc) override;

  void setGoalBias(double goal_bias) { goal_bias_ = goal_bias; }
  double getGoalBias() const { return goal_bias_; }

 protected:
  /// The bridge from n to the goal (0, 1 or 2 states, in `bridge`); false when blocked.
  bool bridgeToGoal(const TreeNode& n, const GlobalState& goal, std::vector<GlobalState>& bridge);

  double goal_bias_;
};

}  // namespace planning
}  // namespace humanoid_mldof
