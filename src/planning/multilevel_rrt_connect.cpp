#include "humanoid_mldof/planning/multilevel_rrt_connect.h"

#include <algorithm>
#include <cmath>

namespace humanoid_mldof {
namespace planning {

namespace ob = ompl::base;

namespace {

// Area of the xy bounding box of a tree's states.
double xyArea(const SearchTree& t) {
  double x0 = 1e300, x1 = -1e300, y0 = 1e300, y1 = -1e300;
  for (const auto& n : t.nodes()) {
    x0 = std::min(x0, n->state[kDofX]);
    x1 = std::max(x1, n->state[kDofX]);
    y0 = std::min(y0, n->state[kDofY]);
    y1 = std::max(y1, n->state[kDofY]);
  }
  return t.size() ? (x1 - x0) * (y1 - y0) : 0.0;
}

}  // namespace

MultiLevelRRTConnect::MultiLevelRRTConnect(const ob::SpaceInformationPtr& si,
                                           PlanningContextPtr context, bool full_dof)
    : MultiLevelPlannerBase(si, std::move(context),
                            full_dof ? "full-connect" : "multilevel-connect", full_dof) {}

// BUILD_RRT_STATE in RRT-Connect form (the paper's Fig. 8 planner, Kuffner & LaValle 2000): the
// trees swap roles each iteration; one EXTENDs toward a RAND_STATE sample, the other CONNECTs to
// the new node; the goal tree grows with reversed inputs.
ob::PlannerStatus MultiLevelRRTConnect::solve(const ob::PlannerTerminationCondition& ptc) {
  checkValidity();
  const Metric& metric = context_->space->metric();
  start_tree_ = std::make_unique<SearchTree>(metric, seed_, false);
  goal_tree_ = std::make_unique<SearchTree>(metric, seed_ + 1, true);
  GlobalState start, goal;
  ob::PlannerStatus status;
  if (!beginSolve(start, goal, status)) return status;
  start_tree_->add(rootAt(start, false));
  goal_tree_->add(rootAt(goal, true));

  SearchTree* ta = start_tree_.get();
  SearchTree* tb = goal_tree_.get();
  GlobalState target(context_->dimension());
  const TreeNode* join_start = nullptr;
  const TreeNode* join_goal = nullptr;
  // Trivial problem: the roots are NEAR_ENOUGH already.
  if (nearEnough(start, goal) && motionFree(start, goal)) {
    join_start = start_tree_->nodes()[0].get();
    join_goal = goal_tree_->nodes()[0].get();
  }
  while (!join_start && !ptc) {
    randState(target);
    TreeNode* a_new = nullptr;
    if (extendStateMultiDof(*ta, target, &a_new) != ExtendResult::Trapped && a_new) {
      const TreeNode* b_last = nullptr;
      if (connect(*tb, a_new->state, &b_last, ptc) == ExtendResult::Reached) {
        const TreeNode* s = ta->goalTree() ? b_last : a_new;
        const TreeNode* g = ta->goalTree() ? a_new : b_last;
        // The gap is bridged by one command: a move (same z) or a waist change (same pose).
        const bool same_z = std::fabs(s->state[kDofZ] - g->state[kDofZ]) < 1e-9;
        const bool same_pose =
            std::hypot(s->state[kDofX] - g->state[kDofX], s->state[kDofY] - g->state[kDofY]) <
                1e-9 &&
            std::fabs(wrapAngle(s->state[kDofTheta] - g->state[kDofTheta])) < 1e-9;
        // The goal tree's first edge after the bridge walks with the bridge's steps lagging.
        if ((same_z || same_pose) && motionFree(s->state, g->state) &&
            (!g->parent || motionFree(g->state, g->parent->state))) {
          join_start = s;
          join_goal = g;
        }
      }
    }
    std::swap(ta, tb);
  }
  if (!join_start) {
    endStats();
    last_error_ = "no path found within the time limit (start tree " +
                  std::to_string(start_tree_->size()) + " states, goal tree " +
                  std::to_string(goal_tree_->size()) + " states";
    // An enclosed end: its tree stays in a small region while the other one spreads.
    const double area_s = xyArea(*start_tree_), area_g = xyArea(*goal_tree_);
    if (area_g < 0.25 * area_s)
      last_error_ +=
          "; the goal looks enclosed: its tree stayed in " + std::to_string(area_g) + " m^2";
    else if (area_s < 0.25 * area_g)
      last_error_ +=
          "; the start looks enclosed: its tree stayed in " + std::to_string(area_s) + " m^2";
    last_error_ += ")";
    return ob::PlannerStatus::TIMEOUT;
  }
  for (const TreeNode* n = join_start; n; n = n->parent) solution_.push_back(n);
  std::reverse(solution_.begin(), solution_.end());
  for (const TreeNode* n = join_goal; n; n = n->parent)
    if (n != join_start) solution_.push_back(n);
  endStats();
  publishSolution();
  return ob::PlannerStatus::EXACT_SOLUTION;
}

}  // namespace planning
}  // namespace humanoid_mldof
