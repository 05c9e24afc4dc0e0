#include "humanoid_mldof/planning/multilevel_rrt.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace humanoid_mldof {
namespace planning {

namespace ob = ompl::base;

namespace {

// Half-width of the square around the goal that goal-zoom samples are drawn from [m].
constexpr double kGoalZoom = 0.5;

}  // namespace

MultiLevelRRT::MultiLevelRRT(const ob::SpaceInformationPtr& si, PlanningContextPtr context,
                             bool full_dof)
    : MultiLevelPlannerBase(si, std::move(context), full_dof ? "full-rrt" : "multilevel-rrt",
                            full_dof),
      goal_bias_(context_->config.goal_bias) {
  declareParam<double>("goal_bias", this, &MultiLevelRRT::setGoalBias, &MultiLevelRRT::getGoalBias,
                       "0.:.05:1.");
}

bool MultiLevelRRT::bridgeToGoal(const TreeNode& n, const GlobalState& goal,
                                 std::vector<GlobalState>& bridge) {
  // One move at the node's posture onto the goal pose, then (if the tree arrived crouched or
  // with joints off nominal) one waist change and one joint motion back to the goal's; each
  // collision-checked.
  const Metric& m = context_->space->metric();
  bridge.clear();
  GlobalState at_goal = n.state;
  at_goal[kDofX] = goal[kDofX];
  at_goal[kDofY] = goal[kDofY];
  at_goal[kDofTheta] = goal[kDofTheta];
  if (m.distance(n.state, at_goal) > 1e-12) {
    if (!context_->isFree(at_goal) || !motionFree(n.state, at_goal)) return false;
    bridge.push_back(at_goal);
  }
  // The waist first, then the joints (the walker makes them one command after the other).
  const GlobalState waist = [&] {
    GlobalState w = at_goal;
    w[kDofZ] = goal[kDofZ];
    return w;
  }();

  for (const GlobalState* next : {&waist, &goal}) {
    if (m.distance(bridge.empty() ? n.state : bridge.back(), *next) <= 1e-12) continue;
    if (!motionFree(bridge.empty() ? n.state : bridge.back(), *next)) return false;
    bridge.push_back(*next);
  }
  return true;
}

// BUILD_RRT_STATE (Fig. 5): one tree from x_init, EXTEND_STATE_MULTIDOF toward RAND_STATE
// samples, the goal pose at the goal bias.
ob::PlannerStatus MultiLevelRRT::solve(const ob::PlannerTerminationCondition& ptc) {
  checkValidity();
  start_tree_ = std::make_unique<SearchTree>(context_->space->metric(), seed_, false);
  goal_tree_.reset();
  GlobalState start, goal;
  ob::PlannerStatus status;
  if (!beginSolve(start, goal, status)) return status;
  const TreeNode* last = start_tree_->add(rootAt(start, false));
  GlobalState target(context_->dimension());
  // Arrived: at the goal pose within NEAR_ENOUGH, and the rest of the way to the goal state
  // bridged (else the search goes on: the path must end at the goal, not merely near it).
  std::vector<GlobalState> bridge;
  auto arrived = [&](const TreeNode* n) {
    return n && poseDistance(n->state, goal) <= near_enough_ && bridgeToGoal(*n, goal, bridge);
  };
  bool solved = arrived(last);
  while (!solved && !ptc) {
    // RAND_STATE; at the goal bias the goal pose, its waist height (and joints) random: the goal
    // is a pose, and a tree that went under a beam may only reach it crouched.
    randState(target);
    const bool goal_biased = rng_.uniform01() < goal_bias_;
    if (goal_biased) {
      target[kDofX] = goal[kDofX];
      target[kDofY] = goal[kDofY];
      target[kDofTheta] = goal[kDofTheta];
      if (rng_.uniform01() < 0.5) target[kDofZ] = goal[kDofZ];
    }
    if (goal_biased && rng_.uniform01() < 0.5) {
      // Half of the goal-biased samples zoom in: a random state near the goal pose, extended
      // normally. Greedy descent alone can stall in a local minimum of the metric (e.g. the goal
      // just behind a node that faces it away: there is no backward input).
      if (rng_.uniform01() < 0.5) {
        target[kDofX] += rng_.uniformReal(-kGoalZoom, kGoalZoom);
        target[kDofY] += rng_.uniformReal(-kGoalZoom, kGoalZoom);
        target[kDofTheta] = rng_.uniformReal(-M_PI, M_PI);  // the way out may face elsewhere
      } else {
        // On the goal's approach line, facing the goal: the inputs walk forward (and sideways)
        // only, so a pose is reached from behind.
        const double back = rng_.uniformReal(0.0, 2.0 * kGoalZoom);
        target[kDofX] -= back * std::cos(goal[kDofTheta]);
        target[kDofY] -= back * std::sin(goal[kDofTheta]);
      }
    } else if (goal_biased) {
      // Toward the goal, greedily: CONNECT while it gets closer.
      const TreeNode* reached = nullptr;
      connect(*start_tree_, target, &reached, ptc,
              [&](const TreeNode& n) { return poseDistance(n.state, goal) <= near_enough_; });
      if (arrived(reached)) {
        last = reached;
        solved = true;
      }
      continue;
    }
    TreeNode* added = nullptr;
    extendStateMultiDof(*start_tree_, target, &added);
    if (arrived(added)) {
      last = added;
      solved = true;
    }
  }
  if (!solved) {
    endStats();
    double closest = std::numeric_limits<double>::infinity();
    const TreeNode* best = nullptr;
    for (const auto& n : start_tree_->nodes()) {
      const double d = poseDistance(n->state, goal);
      if (d < closest) closest = d, best = n.get();
    }
    last_error_ = "no path found within the time limit (tree of " +
                  std::to_string(start_tree_->size()) + " states; closest to the goal pose: " +
                  std::to_string(std::hypot(best->state[kDofX] - goal[kDofX],
                                            best->state[kDofY] - goal[kDofY])) +
                  " m, " +
                  std::to_string(std::fabs(wrapAngle(best->state[kDofTheta] - goal[kDofTheta])) *
                                 180.0 / M_PI) +
                  " deg off)";
    return ob::PlannerStatus::TIMEOUT;
  }
  for (const TreeNode* n = last; n; n = n->parent) solution_.push_back(n);
  std::reverse(solution_.begin(), solution_.end());
  for (const GlobalState& x : bridge) {
    TreeNode g;
    g.state = x;
    g.level = levelAt(x);
    g.parent = solution_.back();
    g.input = -1;  // a bridge, not one of the inputs
    g.input_level = g.parent->level;
    solution_.push_back(start_tree_->add(std::move(g)));
  }
  endStats();
  publishSolution();
  return ob::PlannerStatus::EXACT_SOLUTION;
}

}  // namespace planning
}  // namespace humanoid_mldof
