// The single-tree multi-level DOF RRT of Yoshida 2005 (Fig. 5, BUILD_RRT_STATE): "multilevel-rrt";
// with full_dof = true "full-rrt", which controls all DOFs of the last level all the time (the
// paper's comparison).
#pragma once

#include "humanoid_mldof/planning/multilevel_planner.h"

namespace humanoid_mldof {
namespace planning {

/// One tree from the start, EXTEND_STATE_MULTIDOF toward RAND_STATE samples; at the goal bias
/// the goal pose (CONNECT toward it, or a sample near it). The goal is a pose: the path ends at
/// the goal's (x, y, θ) and, when the bridge is free, at its waist height.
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
  double goal_bias_;
};

}  // namespace planning
}  // namespace humanoid_mldof
