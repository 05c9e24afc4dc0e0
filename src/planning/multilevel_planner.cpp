#include "humanoid_mldof/planning/multilevel_planner.h"

#include "humanoid_mldof/common/body_part.h"

#include <algorithm>
#include <cmath>
#include <unordered_map>

#include <ompl/base/PlannerData.h>
#include <ompl/base/goals/GoalState.h>
#include <ompl/geometric/PathGeometric.h>

namespace humanoid_mldof {
namespace planning {

namespace ob = ompl::base;

namespace {

collision::BodyPart partOf(const std::string& trigger) {
  common::BodyPart part;
  if (!common::bodyPartFromName(trigger, &part))
    throw PlanningError("unknown trigger body part '" + trigger + "' (" + common::bodyPartNames() +
                        ")");
  return part;
}

using collision::horizontalReach;

}  // namespace

MultiLevelPlannerBase::MultiLevelPlannerBase(const ob::SpaceInformationPtr& si,
                                             PlanningContextPtr context, const std::string& name,
                                             bool full_dof)
    : ob::Planner(si, name), context_(std::move(context)), full_dof_(full_dof) {
  if (!context_) throw PlanningError(name + ": no planning context");
  const PlannerConfig& c = context_->config;
  near_enough_ = c.near_enough;
  max_connect_steps_ = c.max_connect_steps;
  if (c.levels.empty()) throw PlanningError(c.source + ": levels: no DOF level");
  std::size_t max_inputs = 0;
  for (std::size_t i = 0; i < c.levels.size(); ++i) {
    if (c.levels[i].inputs.empty())
      throw PlanningError(c.source + ": levels[" + std::to_string(i) + "].inputs: empty input set");
    std::vector<collision::BodyPart> parts;
    for (const std::string& t : c.levels[i].triggers) parts.push_back(partOf(t));
    parts_.push_back(parts);  // empty for the base level: it has no trigger
    max_inputs = std::max(max_inputs, c.levels[i].inputs.size());
    max_preview_ = std::max(max_preview_, c.levels[i].preview_distance);
  }
  max_preview_ = std::max(max_preview_, c.preview_distance);
  if (!context_->levels) throw PlanningError(name + ": the planning context has no level set");
  if (full_dof_) full_level_ = context_->levels->full();
  candidates_.assign(max_inputs, GlobalState(context_->dimension(), 0.0));
  order_.reserve(max_inputs);
  specs_.approximateSolutions = false;
  specs_.directed = true;
  declareParam<double>("near_enough", this, &MultiLevelPlannerBase::setNearEnough,
                       &MultiLevelPlannerBase::getNearEnough, "0.:.01:1.");
  declareParam<int>("max_connect_steps", this, &MultiLevelPlannerBase::setMaxConnectSteps,
                    &MultiLevelPlannerBase::getMaxConnectSteps, "1:1:10000");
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
  verdicts_.clear();
  solution_.clear();
  stats_ = PlannerStats{};
  last_error_.clear();
  freePlannerDataStates();
}

bool MultiLevelPlannerBase::triggered(const model::BodyState& body, int level) {
  const double d = context_->config.levels[level].preview_distance;
  for (collision::BodyPart part : parts_[level])
    if (context_->checker->previewFires(body, part, d)) return true;
  return false;
}

int MultiLevelPlannerBase::levelAt(const GlobalState& x, double clearance) {
  const auto& levels = context_->config.levels;
  LevelSet& set = *context_->levels;
  if (full_dof_) return full_level_;
  const int last = static_cast<int>(levels.size()) - 1;
  if (last == 0) return 0;
  // Returning levels: joint groups off nominal whose trigger does not fire (no preview needed
  // to know they are off nominal).
  std::uint32_t off = 0;
  for (int j : set.jointLevels())
    if (set.offNominal(x, j)) off |= 1u << j;
  // The trigger parts are upper-body shapes, which the checked body contains (grown by the
  // sway): nothing within the largest D of it, so nothing within D of any trigger part.
  if (clearance >= max_preview_) {
    ++stats_.previews_reused;
    return set.hasJointLevels() ? set.index(0, 0, off) : 0;
  }
  const model::BodyState body = context_->toBodyState(x);
  int base = 0;
  for (auto it = set.baseLevels().rbegin(); it != set.baseLevels().rend() && *it > 0; ++it)
    if (triggered(body, *it)) {
      base = *it;
      break;
    }
  if (!set.hasJointLevels()) return base;
  std::uint32_t active = 0;
  for (int j : set.jointLevels())
    if (triggered(body, j)) active |= 1u << j;
  return set.index(base, active, off & ~active);
}

const std::vector<std::vector<double>>& MultiLevelPlannerBase::getInputs(int level) const {
  return context_->levels->level(level).inputs;
}

std::vector<double> MultiLevelPlannerBase::convertState(const GlobalState& x, int level) const {
  const DofLevel& lv = context_->levels->level(level);
  std::vector<double> xc(lv.dof_indices.size());
  for (std::size_t k = 0; k < xc.size(); ++k) xc[k] = x[lv.dof_indices[k]];
  return xc;
}

GlobalState MultiLevelPlannerBase::globalState(const std::vector<double>& xc, int level,
                                               const GlobalState& base) const {
  const DofLevel& lv = context_->levels->level(level);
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
  const DofLevel& lv = context_->levels->level(level);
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
    double c, s;
    cosSin(x[kDofTheta], &c, &s);
    out[kDofX] = x[kDofX] + c * dx - s * dy;
    out[kDofY] = x[kDofY] + s * dx + c * dy;
    out[kDofTheta] = wrapAngle(x[kDofTheta] + dth);
  } else {
    const double th = wrapAngle(x[kDofTheta] - dth);
    double c, s;
    cosSin(th, &c, &s);
    out[kDofX] = x[kDofX] - (c * dx - s * dy);
    out[kDofY] = x[kDofY] - (s * dx + c * dy);
    out[kDofTheta] = th;
  }
}

void MultiLevelPlannerBase::cosSin(double angle, double* c, double* s) const {
  for (const TrigEntry& e : trig_)
    if (e.angle == angle && std::signbit(e.angle) == std::signbit(angle)) {  // -0 is not +0
      *c = e.c;
      *s = e.s;
      return;
    }
  TrigEntry& e = trig_[trig_next_];
  trig_next_ = (trig_next_ + 1) % trig_.size();
  e = {angle, std::cos(angle), std::sin(angle)};
  *c = e.c;
  *s = e.s;
}

bool MultiLevelPlannerBase::genState(const TreeNode& near, const GlobalState& target, bool reversed,
                                     TreeNode& out, double max_distance) {
  const Metric& m = context_->space->metric();
  const LevelSet& set = *context_->levels;
  const LevelCombo& combo = set.combo(near.level);
  const DofLevel& lv = combo.level;
  const int n_inputs = static_cast<int>(lv.inputs.size());
  if (candidates_.size() < lv.inputs.size())
    candidates_.resize(lv.inputs.size(), GlobalState(context_->dimension(), 0.0));
  order_.clear();
  for (int i = 0; i < n_inputs; ++i) {
    GlobalState& cand = candidates_[i];
    applyInput(near.state, near.level, i, reversed, cand);
    if (!context_->inBounds(cand)) continue;
    // A returning level's inputs only bring its joints back toward nominal.
    if (!reversed && combo.returning_input[i] && !set.towardNominal(near.state, cand, combo, i))
      continue;
    // Stepping straight back onto the parent adds nothing to the tree. (The metric's first
    // terms, not below 1e-17, already put the parent more than 1e-9 away.)
    if (near.parent) {
      const GlobalState& ps = near.parent->state;
      const double dx = cand[kDofX] - ps[kDofX], dy = cand[kDofY] - ps[kDofY],
                   dz = cand[kDofZ] - ps[kDofZ];
      if (dx * dx + dy * dy + m.w_z * dz * dz < 1e-17 && m.distance(cand, ps) < 1e-9) continue;
    }
    const double d = m.distance(cand, target);
    if (d >= max_distance) continue;
    order_.emplace_back(d, i);
  }
  // Nearest first; collision-check in that order, so the first free one is the answer.
  std::sort(order_.begin(), order_.end());
  // The walk of this input right after near's own (in either tree the two run back to back).
  const collision::MotionKind before = context_->inputKind(near.input_level, near.input);
  // Each input's verdict is found once per node (verdicts_): the same answer as checking it
  // again, without the checks.
  NodeVerdicts& nv = verdicts_[&near];
  if (nv.inputs.size() != lv.inputs.size() || nv.reversed != reversed || nv.parent != near.parent ||
      nv.level != near.level || nv.input != near.input || nv.input_level != near.input_level ||
      nv.clearance != near.clearance || nv.state != near.state) {
    nv.state = near.state;
    nv.parent = near.parent;
    nv.level = near.level;
    nv.input = near.input;
    nv.input_level = near.input_level;
    nv.clearance = near.clearance;
    nv.reversed = reversed;
    nv.inputs.assign(lv.inputs.size(), InputVerdict{});
    nv.edge_free.fill(0);
  }
  auto verdictOf = [&](int i) -> InputVerdict {
    InputVerdict v;
    v.known = 1;
    const GlobalState& cand = candidates_[i];
    const collision::MotionKind kind =
        collision::combine(before, context_->inputKind(near.level, i));
    double clearance = 0.0;
    if (!checkStep(near, cand, lv.freeSpaceOnly(i), kind, &clearance)) return v;
    // Goal tree: this input is walked right BEFORE near's own, whose step may still lag behind
    // it, so near's edge is rechecked for the pair when the kinds differ.
    if (reversed && near.parent && kind != before) {
      // Found once per kind: the inputs of other kinds mostly share one pair kind (Any).
      std::int8_t& edge = nv.edge_free[static_cast<std::size_t>(kind)];
      if (edge == 0)
        edge = context_->bisectedMotionFree(near.state, near.parent->state, kind) ? 2 : 1;
      if (edge == 1) return v;
    }
    const int level = levelAt(cand, clearance);  // the level rule, at the new state
    int input = i, input_level = near.level;
    if (reversed) {
      // Walked forward, this input runs at cand: it must be an input of cand's level.
      input = inputAtLevel(near.level, i, level);
      if (input < 0) return v;
      const LevelCombo& at = set.combo(level);
      if (at.returning_input[input] && !set.towardNominal(cand, near.state, at, input)) return v;
      input_level = level;
    }
    v = {2, level, input, input_level, clearance};
    return v;
  };
  for (const auto& di : order_) {
    InputVerdict& v = nv.inputs[static_cast<std::size_t>(di.second)];
    if (v.known == 0) {
      v = verdictOf(di.second);
    } else {
      ++stats_.verdicts_reused;
      if (v.known == 2) ++stats_.previews_reused;  // the new node's level, found before
    }
    if (v.known != 2) continue;
    chosen_ = &v;
    out.state = candidates_[di.second];
    out.level = v.level;
    out.parent = &near;
    out.input = v.input;
    out.input_level = v.input_level;
    out.clearance = v.clearance;
    return true;
  }
  return false;  // Trapped
}

bool MultiLevelPlannerBase::nearEnough(const GlobalState& a, const GlobalState& b) const {
  return context_->space->metric().distance(a, b) <= near_enough_;
}

MultiLevelPlannerBase::ExtendResult MultiLevelPlannerBase::extendStateMultiDof(SearchTree& tree,
                                                                               const GlobalState& x,
                                                                               TreeNode** added) {
  const TreeNode* near = tree.nearestNeighbor(x);  // NEAREST_NEIGHBOR
  if (added) *added = nullptr;
  if (!near) return ExtendResult::Trapped;
  return extendFrom(tree, *near, x, added);
}

MultiLevelPlannerBase::ExtendResult MultiLevelPlannerBase::extendFrom(SearchTree& tree,
                                                                      const TreeNode& near,
                                                                      const GlobalState& x,
                                                                      TreeNode** added,
                                                                      double max_distance) {
  if (added) *added = nullptr;
  ++stats_.extensions;
  TreeNode node;
  node.goal_tree = tree.goalTree();
  // GET_INPUTS(x_near) and CONVERT_STATE happen inside GEN_STATE via near.level.
  if (!genState(near, x, tree.goalTree(), node, max_distance)) return ExtendResult::Trapped;
  // The same accepted input from the same node again (near is the nearest to many samples)
  // makes a copy of the child it made before: same state, level, parent and clearance, so
  // extending the copy would repeat the child's answers with their checks. The child stands for it.
  TreeNode* n = chosen_->child;
  if (n) {
    ++stats_.duplicates_skipped;
  } else {
    if (node.level != near.level) ++stats_.level_switches;
    n = chosen_->child = tree.add(std::move(node));
  }
  if (added) *added = n;
  return nearEnough(n->state, x) ? ExtendResult::Reached : ExtendResult::Advanced;
}

MultiLevelPlannerBase::ExtendResult MultiLevelPlannerBase::connect(
    SearchTree& tree, const GlobalState& x, const TreeNode** last,
    const ob::PlannerTerminationCondition& ptc, const std::function<bool(const TreeNode&)>& stop) {
  const Metric& m = context_->space->metric();
  const TreeNode* near = tree.nearestNeighbor(x);  // NEAREST_NEIGHBOR
  *last = near;
  if (!near) return ExtendResult::Trapped;
  if (nearEnough(near->state, x)) return ExtendResult::Reached;
  // Repeat EXTEND while Advanced; each step continues from the node just added (it is the
  // tree's nearest to x, as every step gets strictly closer) and must get closer, so the
  // discrete inputs cannot oscillate.
  for (int step = 0; step < max_connect_steps_ && !ptc; ++step) {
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

bool MultiLevelPlannerBase::stepFree(const GlobalState& a, const GlobalState& b,
                                     collision::MotionKind kind) {
  ++stats_.sweep_checks;
  return context_->stepFree(a, b, kind);
}

bool MultiLevelPlannerBase::occupiedNear(const collision::PlacedShapes& shapes, double inflation) {
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e300), hi = -lo, a, b;
  if (context_->checker->map().hasGrid()) {
    for (const auto& sh : shapes) {
      collision::shapeAabb(sh, &a, &b);
      lo = lo.cwiseMin(a);
      hi = hi.cwiseMax(b);
    }
  }
  return occupiedNear(shapes, lo, hi, inflation);
}

bool MultiLevelPlannerBase::occupiedNear(const collision::PlacedShapes& shapes,
                                         const Eigen::Vector3d& lo, const Eigen::Vector3d& hi,
                                         double inflation) {
  ++stats_.sweep_checks;
  const collision::MapSnapshot& map = context_->checker->map();
  if (map.hasGrid() && !shapes.empty()) {
    if (!map.mayBeOccupied(map.voxelRange(lo.array() - inflation, hi.array() + inflation)))
      return false;
  }
  return context_->checker->anyOccupiedNear(shapes, inflation);
}

bool MultiLevelPlannerBase::checkStep(const TreeNode& near, const GlobalState& x,
                                      bool free_space_only, collision::MotionKind kind,
                                      double* clearance) {
  // Every body point moves at most `sweep` on the way (PlanningContext::sweepBound), so the
  // swept volume, x included, lies within `sweep` of x's body. Asking for D as well (where near
  // was that open) costs little and, when nothing is that close, tells the level without a
  // preview.
  const GlobalState& from = near.state;
  context_->checker->worldShapes(context_->toBodyState(x), &shapes_, kind);
  // The shapes' AABBs once: their reach (the sweep) and their union (both proximity queries).
  Eigen::Vector3d lo, hi;
  const double sweep =
      PlanningContext::sweepBound(from, x, horizontalReach(shapes_, x[kDofX], x[kDofY], &lo, &hi));
  const double d = context_->checker->options().preview_distance;
  const double probe = near.clearance >= d ? std::max(sweep, d) : sweep;
  *clearance = 0.0;
  if (!occupiedNear(shapes_, lo, hi, probe)) {
    *clearance = probe;
    return true;
  }
  if (probe > sweep && !occupiedNear(shapes_, lo, hi, sweep)) {
    *clearance = sweep;
    return true;
  }
  // Near obstacles a long input is tried only from a node whose own step showed some room around
  // it: where even that was tight, long steps nearly always fail, after costly checks.
  if (free_space_only &&
      (!context_->config.free_space_inputs_near_obstacles || near.clearance <= 0.0))
    return false;
  if (!context_->isFree(x, 0.0, kind)) return false;
  return context_->bisectedMotionFree(from, x, kind, sweep);
}

double MultiLevelPlannerBase::poseDistance(const GlobalState& a, const GlobalState& b) const {
  const Metric& m = context_->space->metric();
  const double dx = a[kDofX] - b[kDofX], dy = a[kDofY] - b[kDofY];
  const double dq2 = 2.0 - 2.0 * std::fabs(std::cos(0.5 * (a[kDofTheta] - b[kDofTheta])));
  return std::sqrt(dx * dx + dy * dy + m.w_q * dq2);
}

MultiLevelPlannerBase::ProblemError MultiLevelPlannerBase::readProblem(GlobalState& start,
                                                                       GlobalState& goal,
                                                                       std::string& error) {
  if (!pdef_ || pdef_->getStartStateCount() == 0) {
    error = "no start state";
    return ProblemError::NoStart;
  }
  const auto* goal_state = dynamic_cast<const ob::GoalState*>(pdef_->getGoal().get());
  if (!goal_state || !goal_state->getState()) {
    error = "the goal must be an ompl::base::GoalState";
    return ProblemError::GoalNotAState;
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
  if (!check(start, "start")) return ProblemError::BadStart;
  if (!check(goal, "goal")) return ProblemError::BadGoal;
  return ProblemError::None;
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
  verdicts_.clear();  // of the nodes of earlier trees, whose addresses new nodes may take
  beginStats();
  rng_.setLocalSeed(seed_);
  switch (readProblem(start, goal, last_error_)) {
    case ProblemError::None:
      return true;
    case ProblemError::NoStart:
    case ProblemError::BadStart:
      status = ob::PlannerStatus::INVALID_START;
      break;
    case ProblemError::GoalNotAState:
      status = ob::PlannerStatus::UNRECOGNIZED_GOAL_TYPE;
      break;
    case ProblemError::BadGoal:
      status = ob::PlannerStatus::INVALID_GOAL;
      break;
  }
  endStats();
  return false;
}

TreeNode MultiLevelPlannerBase::rootAt(const GlobalState& x, bool goal_tree) {
  TreeNode root;
  root.state = x;
  root.goal_tree = goal_tree;
  context_->checker->worldShapes(context_->toBodyState(x), &shapes_);
  const double d = context_->checker->options().preview_distance;
  root.clearance = occupiedNear(shapes_, d) ? 0.0 : d;
  root.level = levelAt(x, root.clearance);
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

}  // namespace planning
}  // namespace humanoid_mldof
