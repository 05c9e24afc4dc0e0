#include "humanoid_mldof/planning/multilevel_rrt.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <unordered_map>

#include <ompl/base/PlannerData.h>
#include <ompl/base/goals/GoalState.h>
#include <ompl/datastructures/GreedyKCenters.h>
#include <ompl/datastructures/NearestNeighborsGNATNoThreadSafety.h>
#include <ompl/geometric/PathGeometric.h>

#include "humanoid_mldof/collision/whole_body_checker.h"

namespace humanoid_mldof {
namespace planning {

namespace ob = ompl::base;

namespace {

// Half-width of the square around the goal that goal-zoom samples are drawn from [m].
constexpr double kGoalZoom = 0.5;

// GNAT picks its first pivot with an RNG seeded from OMPL's global seed sequence, so two solves
// in one process would build different GNATs and break ties differently. Seed it from ours.
class SeededKCenters : public ompl::GreedyKCenters<TreeNode*> {
 public:
  explicit SeededKCenters(std::uint_fast32_t seed) { rng_.setLocalSeed(seed); }
};

class SeededGNAT : public ompl::NearestNeighborsGNATNoThreadSafety<TreeNode*> {
 public:
  explicit SeededGNAT(std::uint_fast32_t seed) { pivotSelector_ = SeededKCenters(seed); }
};

collision::BodyPart partOf(const std::string& trigger) {
  if (trigger == "head") return collision::BodyPart::Head;
  if (trigger == "torso") return collision::BodyPart::Torso;
  if (trigger == "left_hand") return collision::BodyPart::LeftHand;
  if (trigger == "right_hand") return collision::BodyPart::RightHand;
  throw PlanningError("unknown trigger body part '" + trigger + "'");
}

}  // namespace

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

// --- SearchTree -------------------------------------------------------------------------------

SearchTree::SearchTree(const Metric& metric, std::uint_fast32_t seed, bool goal_tree)
    : metric_(metric), seed_(seed), goal_tree_(goal_tree) {
  clear();
}

SearchTree::~SearchTree() = default;

void SearchTree::clear() {
  nodes_.clear();
  nn_ = std::make_unique<SeededGNAT>(seed_);
  const Metric m = metric_;
  nn_->setDistanceFunction([m](TreeNode* const& a, TreeNode* const& b) {
    return m.distance(a->state.data(), b->state.data(), static_cast<int>(a->state.size()));
  });
}

TreeNode* SearchTree::add(TreeNode node) {
  nodes_.push_back(std::make_unique<TreeNode>(std::move(node)));
  TreeNode* n = nodes_.back().get();
  nn_->add(n);
  return n;
}

const TreeNode* SearchTree::nearestNeighbor(const GlobalState& x) const {
  if (nodes_.empty()) return nullptr;
  query_.state = x;
  return nn_->nearest(&query_);
}

// --- MultiLevelPlannerBase --------------------------------------------------------------------

MultiLevelPlannerBase::MultiLevelPlannerBase(const ob::SpaceInformationPtr& si,
                                             PlanningContextPtr context, const std::string& name,
                                             bool full_dof)
    : ob::Planner(si, name), context_(std::move(context)), full_dof_(full_dof) {
  if (!context_) throw PlanningError(name + ": no planning context");
  const PlannerConfig& c = context_->config;
  if (c.levels.empty()) throw PlanningError(c.source + ": levels: no DOF level");
  std::size_t max_inputs = 0;
  for (std::size_t i = 0; i < c.levels.size(); ++i) {
    if (c.levels[i].inputs.empty())
      throw PlanningError(c.source + ": levels[" + std::to_string(i) + "].inputs: empty input set");
    if (!c.levels[i].trigger.empty())
      parts_.push_back(partOf(c.levels[i].trigger));
    else
      parts_.push_back(collision::BodyPart::Head);  // unused: the base level has no trigger
    max_inputs = std::max(max_inputs, c.levels[i].inputs.size());
  }
  candidates_.assign(max_inputs, GlobalState(context_->dimension(), 0.0));
  order_.reserve(max_inputs);
  specs_.approximateSolutions = false;
  specs_.directed = true;
}

MultiLevelPlannerBase::~MultiLevelPlannerBase() { freePlannerDataStates(); }

void MultiLevelPlannerBase::freePlannerDataStates() const {
  for (ob::State* s : pd_states_) si_->freeState(s);
  pd_states_.clear();
}

void MultiLevelPlannerBase::clear() {
  ob::Planner::clear();
  start_tree_.reset();
  goal_tree_.reset();
  solution_.clear();
  stats_ = PlannerStats{};
  last_error_.clear();
  freePlannerDataStates();
}

void MultiLevelPlannerBase::setup() { ob::Planner::setup(); }

int MultiLevelPlannerBase::levelAt(const GlobalState& x) {
  const auto& levels = context_->config.levels;
  const int last = static_cast<int>(levels.size()) - 1;
  if (full_dof_) return last;
  if (last == 0) return 0;
  const model::BodyState body = context_->toBodyState(x);
  for (int li = last; li >= 1; --li)
    if (context_->checker->previewFires(body, parts_[li])) return li;
  return 0;
}

const std::vector<std::vector<double>>& MultiLevelPlannerBase::getInputs(int level) const {
  return context_->config.levels.at(level).inputs;
}

std::vector<double> MultiLevelPlannerBase::convertState(const GlobalState& x, int level) const {
  const DofLevel& lv = context_->config.levels.at(level);
  std::vector<double> xc(lv.dof_indices.size());
  for (std::size_t k = 0; k < xc.size(); ++k) xc[k] = x[lv.dof_indices[k]];
  return xc;
}

GlobalState MultiLevelPlannerBase::globalState(const std::vector<double>& xc, int level,
                                               const GlobalState& base) const {
  const DofLevel& lv = context_->config.levels.at(level);
  if (xc.size() != lv.dof_indices.size())
    throw PlanningError("globalState: x^c has " + std::to_string(xc.size()) + " values, level '" +
                        lv.name + "' controls " + std::to_string(lv.dof_indices.size()));
  GlobalState g = base;
  for (std::size_t k = 0; k < xc.size(); ++k) g[lv.dof_indices[k]] = xc[k];
  g[kDofTheta] = wrapAngle(g[kDofTheta]);
  return g;
}

void MultiLevelPlannerBase::applyInput(const GlobalState& x, int level, int input, bool reversed,
                                       GlobalState& out) const {
  // Works on the controlled components x^c of the level, in place on a copy of x^G: the
  // uncontrolled ones keep their values (GLOBAL_STATE).
  const DofLevel& lv = context_->config.levels[level];
  const std::vector<double>& u = lv.inputs[input];
  const double scale = context_->config.step_scale;
  out = x;
  double dx = 0.0, dy = 0.0, dth = 0.0;
  for (std::size_t k = 0; k < u.size(); ++k) {
    const int idx = lv.dof_indices[k];
    const double v = u[k] * scale;
    if (idx == kDofX)
      dx = v;
    else if (idx == kDofY)
      dy = v;
    else if (idx == kDofTheta)
      dth = v;
    else
      out[idx] += reversed ? -v : v;  // z stops walking and moves the waist; joints step
  }
  if (dx == 0.0 && dy == 0.0 && dth == 0.0) return;
  // The walking model: a relative move (dx, dy) in the robot frame, then the turn dθ.
  // Goal tree: the parent P = C ⊕ u, so the child is C = P ⊕ u⁻¹.
  if (!reversed) {
    const double c = std::cos(x[kDofTheta]), s = std::sin(x[kDofTheta]);
    out[kDofX] = x[kDofX] + c * dx - s * dy;
    out[kDofY] = x[kDofY] + s * dx + c * dy;
    out[kDofTheta] = wrapAngle(x[kDofTheta] + dth);
  } else {
    const double th = wrapAngle(x[kDofTheta] - dth);
    const double c = std::cos(th), s = std::sin(th);
    out[kDofX] = x[kDofX] - (c * dx - s * dy);
    out[kDofY] = x[kDofY] - (s * dx + c * dy);
    out[kDofTheta] = th;
  }
}

bool MultiLevelPlannerBase::genState(const TreeNode& near, const GlobalState& target, bool reversed,
                                     TreeNode& out, double max_distance) {
  const Metric& m = context_->space->metric();
  const int n_inputs = static_cast<int>(getInputs(near.level).size());
  order_.clear();
  for (int i = 0; i < n_inputs; ++i) {
    GlobalState& cand = candidates_[i];
    applyInput(near.state, near.level, i, reversed, cand);
    if (!context_->inBounds(cand)) continue;
    // Stepping straight back onto the parent adds nothing to the tree.
    if (near.parent && m.distance(cand, near.parent->state) < 1e-9) continue;
    const double d = m.distance(cand, target);
    if (d >= max_distance) continue;
    order_.emplace_back(d, i);
  }
  // Nearest first; collision-check in that order, so the first free one is the answer.
  std::sort(order_.begin(), order_.end());
  for (const auto& di : order_) {
    if (!context_->checker->isFree(context_->toBodyState(candidates_[di.second]))) continue;
    if (!stepFree(near.state, candidates_[di.second])) continue;
    out.state = candidates_[di.second];
    out.parent = &near;
    out.input = di.second;
    out.input_level = near.level;
    return true;
  }
  return false;  // Trapped
}

bool MultiLevelPlannerBase::nearEnough(const GlobalState& a, const GlobalState& b) const {
  return context_->space->metric().distance(a, b) <= context_->config.near_enough;
}

ExtendResult MultiLevelPlannerBase::extendStateMultiDof(SearchTree& tree, const GlobalState& x,
                                                        TreeNode** added) {
  const TreeNode* near = tree.nearestNeighbor(x);  // NEAREST_NEIGHBOR
  if (added) *added = nullptr;
  if (!near) return ExtendResult::Trapped;
  return extendFrom(tree, *near, x, added);
}

ExtendResult MultiLevelPlannerBase::extendFrom(SearchTree& tree, const TreeNode& near,
                                               const GlobalState& x, TreeNode** added,
                                               double max_distance) {
  if (added) *added = nullptr;
  ++stats_.extensions;
  TreeNode node;
  node.goal_tree = tree.goalTree();
  // GET_INPUTS(x_near) and CONVERT_STATE happen inside GEN_STATE via near.level.
  if (!genState(near, x, tree.goalTree(), node, max_distance)) return ExtendResult::Trapped;
  node.level = levelAt(node.state);  // the level rule, evaluated at the new state
  if (node.level != near.level) ++stats_.level_switches;
  TreeNode* n = tree.add(std::move(node));
  if (added) *added = n;
  return nearEnough(n->state, x) ? ExtendResult::Reached : ExtendResult::Advanced;
}

ExtendResult MultiLevelPlannerBase::connect(SearchTree& tree, const GlobalState& x,
                                            const TreeNode** last,
                                            const ob::PlannerTerminationCondition& ptc,
                                            const std::function<bool(const TreeNode&)>& stop) {
  const Metric& m = context_->space->metric();
  const TreeNode* near = tree.nearestNeighbor(x);
  *last = near;
  if (nearEnough(near->state, x)) return ExtendResult::Reached;
  // Repeat EXTEND while Advanced; each step continues from the node just added (it is the
  // tree's nearest to x, as every step gets strictly closer) and must get closer, so the
  // discrete inputs cannot oscillate.
  for (int step = 0; step < context_->config.max_connect_steps && !ptc; ++step) {
    TreeNode* added = nullptr;
    const ExtendResult r = extendFrom(tree, *near, x, &added, m.distance(near->state, x));
    if (r == ExtendResult::Trapped) return r;
    *last = near = added;
    if (r == ExtendResult::Reached) return r;
    if (stop && stop(*added)) return ExtendResult::Advanced;
  }
  return ExtendResult::Advanced;
}

void MultiLevelPlannerBase::randState(GlobalState& out) {
  const ob::RealVectorBounds& b = context_->space->getBounds();
  out.resize(context_->dimension());
  for (int i = 0; i < context_->dimension(); ++i) out[i] = rng_.uniformReal(b.low[i], b.high[i]);
  out[kDofTheta] = wrapAngle(out[kDofTheta]);
}

bool MultiLevelPlannerBase::motionFree(const GlobalState& a, const GlobalState& b) {
  return context_->motionFree(a, b);
}

bool MultiLevelPlannerBase::stepFree(const GlobalState& a, const GlobalState& b) {
  ++stats_.sweep_checks;
  return context_->stepFree(a, b);
}

double MultiLevelPlannerBase::poseDistance(const GlobalState& a, const GlobalState& b) const {
  const Metric& m = context_->space->metric();
  const double dx = a[kDofX] - b[kDofX], dy = a[kDofY] - b[kDofY];
  const double dq2 = 2.0 - 2.0 * std::fabs(std::cos(0.5 * (a[kDofTheta] - b[kDofTheta])));
  return std::sqrt(dx * dx + dy * dy + m.w_q * dq2);
}

bool MultiLevelPlannerBase::readProblem(GlobalState& start, GlobalState& goal, std::string& error) {
  if (!pdef_ || pdef_->getStartStateCount() == 0) {
    error = "no start state";
    return false;
  }
  const auto* goal_state = dynamic_cast<const ob::GoalState*>(pdef_->getGoal().get());
  if (!goal_state || !goal_state->getState()) {
    error = "the goal must be an ompl::base::GoalState";
    return false;
  }
  start = context_->space->toGlobal(pdef_->getStartState(0));
  goal = context_->space->toGlobal(goal_state->getState());
  auto check = [&](const GlobalState& g, const char* what) {
    for (double v : g)
      if (!std::isfinite(v)) {
        error = std::string(what) + " state is not finite (NaN or infinity)";
        return false;
      }
    if (!context_->inBounds(g)) {
      error = std::string(what) + " state is outside the bounds or the waist-height range";
      return false;
    }
    if (!context_->isFree(g)) {
      error = std::string(what) + " state is in collision";
      return false;
    }
    return true;
  };
  return check(start, "start") && check(goal, "goal");
}

void MultiLevelPlannerBase::beginStats() {
  stats_ = PlannerStats{};
  checks_at_begin_ = context_->checker->collisionChecks();
  previews_at_begin_ = context_->checker->previewChecks();
}

bool MultiLevelPlannerBase::beginSolve(GlobalState& start, GlobalState& goal,
                                       ob::PlannerStatus& status) {
  solution_.clear();
  last_error_.clear();
  beginStats();
  rng_.setLocalSeed(seed_);
  if (readProblem(start, goal, last_error_)) return true;
  endStats();
  status = last_error_.rfind("goal", 0) == 0 ? ob::PlannerStatus::INVALID_GOAL
                                             : ob::PlannerStatus::INVALID_START;
  return false;
}

TreeNode MultiLevelPlannerBase::rootAt(const GlobalState& x, bool goal_tree) {
  TreeNode root;
  root.state = x;
  root.level = levelAt(x);
  root.goal_tree = goal_tree;
  return root;
}

void MultiLevelPlannerBase::endStats() {
  stats_.collision_checks = context_->checker->collisionChecks() - checks_at_begin_;
  stats_.preview_checks = context_->checker->previewChecks() - previews_at_begin_;
}

void MultiLevelPlannerBase::publishSolution() {
  auto path = std::make_shared<ompl::geometric::PathGeometric>(si_);
  ob::State* s = si_->allocState();
  for (const TreeNode* n : solution_) {
    context_->space->fromGlobal(n->state, s);
    path->append(s);
  }
  si_->freeState(s);
  pdef_->addSolutionPath(path, false, 0.0, getName());
}

void MultiLevelPlannerBase::getPlannerData(ob::PlannerData& data) const {
  ob::Planner::getPlannerData(data);
  auto vertex = [&](const TreeNode* n) {
    ob::State* s = si_->allocState();
    context_->space->fromGlobal(n->state, s);
    pd_states_.push_back(s);
    return ob::PlannerDataVertex(s, n->level);
  };
  for (const SearchTree* tree : {start_tree_.get(), goal_tree_.get()}) {
    if (!tree) continue;
    std::unordered_map<const TreeNode*, unsigned int> index;
    for (const auto& node : tree->nodes()) {
      const ob::PlannerDataVertex v = vertex(node.get());
      unsigned int i;
      if (!node->parent)
        i = tree->goalTree() ? data.addGoalVertex(v) : data.addStartVertex(v);
      else
        i = data.addVertex(v);
      index[node.get()] = i;
    }
    for (const auto& node : tree->nodes()) {
      if (!node->parent) continue;
      const unsigned int a = index[node->parent], b = index[node.get()];
      if (tree->goalTree())
        data.addEdge(b, a);
      else
        data.addEdge(a, b);
    }
  }
}

// --- MultiLevelRRT ----------------------------------------------------------------------------

MultiLevelRRT::MultiLevelRRT(const ob::SpaceInformationPtr& si, PlanningContextPtr context,
                             bool full_dof)
    : MultiLevelPlannerBase(si, std::move(context), full_dof ? "full-rrt" : "multilevel-rrt",
                            full_dof) {}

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
  bool solved = poseDistance(last->state, goal) <= context_->config.near_enough;
  while (!solved && !ptc) {
    // RAND_STATE; at the goal bias the goal pose, its waist height (and joints) random: the goal
    // is a pose, and a tree that went under a beam may only reach it crouched.
    randState(target);
    const bool goal_biased = rng_.uniform01() < context_->config.goal_bias;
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
      connect(*start_tree_, target, &reached, ptc, [&](const TreeNode& n) {
        return poseDistance(n.state, goal) <= context_->config.near_enough;
      });
      if (reached && poseDistance(reached->state, goal) <= context_->config.near_enough) {
        last = reached;
        solved = true;
      }
      continue;
    }
    TreeNode* added = nullptr;
    extendStateMultiDof(*start_tree_, target, &added);
    if (added && poseDistance(added->state, goal) <= context_->config.near_enough) {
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
  // End exactly at the goal when the remaining NEAR_ENOUGH gap is free: one move at the node's
  // waist height, then (if the tree arrived crouched) one waist change back to the goal's.
  GlobalState at_goal = last->state;
  at_goal[kDofX] = goal[kDofX];
  at_goal[kDofY] = goal[kDofY];
  at_goal[kDofTheta] = goal[kDofTheta];
  const Metric& m = context_->space->metric();
  auto append = [&](const GlobalState& x) {
    TreeNode g;
    g.state = x;
    g.level = levelAt(x);
    g.parent = solution_.back();
    g.input = -1;  // a bridge, not one of the inputs
    g.input_level = g.parent->level;
    solution_.push_back(start_tree_->add(std::move(g)));
  };
  if (m.distance(last->state, at_goal) > 1e-12 && context_->isFree(at_goal) &&
      motionFree(last->state, at_goal))
    append(at_goal);
  if (m.distance(solution_.back()->state, at_goal) <= 1e-12 && m.distance(at_goal, goal) > 1e-12 &&
      motionFree(at_goal, goal))
    append(goal);
  endStats();
  publishSolution();
  return ob::PlannerStatus::EXACT_SOLUTION;
}

// --- MultiLevelRRTConnect ---------------------------------------------------------------------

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
        if ((same_z || same_pose) && motionFree(s->state, g->state)) {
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

// --- factory ----------------------------------------------------------------------------------

const std::vector<std::string>& plannerNames() {
  static const std::vector<std::string> names = {"multilevel-connect", "multilevel-rrt",
                                                 "full-connect", "full-rrt"};
  return names;
}

std::shared_ptr<MultiLevelPlannerBase> makePlanner(const std::string& name,
                                                   PlanningContextPtr context,
                                                   std::uint_fast32_t seed) {
  std::shared_ptr<MultiLevelPlannerBase> p;
  if (!context) throw PlanningError("makePlanner: no planning context");
  if (name == "multilevel-connect")
    p = std::make_shared<MultiLevelRRTConnect>(context->si, context, false);
  else if (name == "full-connect")
    p = std::make_shared<MultiLevelRRTConnect>(context->si, context, true);
  else if (name == "multilevel-rrt")
    p = std::make_shared<MultiLevelRRT>(context->si, context, false);
  else if (name == "full-rrt")
    p = std::make_shared<MultiLevelRRT>(context->si, context, true);
  else
    throw PlanningError("unknown planner '" + name +
                        "' (multilevel-connect, multilevel-rrt, full-connect, full-rrt)");
  p->setSeed(seed);
  return p;
}

}  // namespace planning
}  // namespace humanoid_mldof
