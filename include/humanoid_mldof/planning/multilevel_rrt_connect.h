// The bidirectional multi-level DOF RRT (the paper's Fig. 8 planner, in RRT-Connect form,
// Kuffner & LaValle 2000): "multilevel-connect"; with full_dof = true "full-connect", which
// controls all DOFs of the last level all the time (the paper's comparison).
#pragma once

#include "humanoid_mldof/planning/multilevel_planner.h"

namespace humanoid_mldof {
namespace planning {

/// Two trees, from the start and from the goal; the goal tree grows with the reversed inputs.
/// Each iteration one tree EXTENDs toward a RAND_STATE sample and the other CONNECTs to the new
/// node; they join when NEAR_ENOUGH and the gap is bridged by one collision-checked command.
class MultiLevelRRTConnect : public MultiLevelPlannerBase {
 public:
  MultiLevelRRTConnect(const ompl::base::SpaceInformationPtr& si, PlanningContextPtr context,
                       bool full_dof = false);

  ompl::base::PlannerStatus solve(const ompl::base::PlannerTerminationCondition& ptc) override;
};

}  // namespace planning
}  // namespace humanoid_mldof
