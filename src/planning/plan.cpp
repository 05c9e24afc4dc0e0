#include "humanoid_mldof/planning/plan.h"

#include "humanoid_mldof/common/format.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <sstream>

#include <octomap/OcTree.h>
#include <ompl/base/PlannerTerminationCondition.h>
#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/ScopedState.h>

#include "humanoid_mldof/collision/map_snapshot.h"
#include "humanoid_mldof/collision/whole_body_checker.h"
#include "humanoid_mldof/common/planar_pose.h"
#include "humanoid_mldof/planning/crouch_depth.h"
#include "humanoid_mldof/planning/goal_approach.h"
#include "humanoid_mldof/planning/path_skeleton.h"
#include "humanoid_mldof/planning/planner_factory.h"
#include "humanoid_mldof/planning/short_walk.h"
#include "humanoid_mldof/planning/state_space.h"
#include "humanoid_mldof/planning/turn_blend.h"
#include "humanoid_mldof/planning/waist_ramp.h"
#include "humanoid_mldof/planning/walk_memo.h"

namespace humanoid_mldof {
namespace planning {

namespace ob = ompl::base;
using common::WalkCommand;
using common::WalkCommands;

namespace {

std::string fmt(double v) { return common::formatNumber(v); }

bool finitePose(const world::Pose2D& p) {
  return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.theta);
}

PathState toPathState(const TreeNode& n, const LevelSet& levels) {
  PathState p;
  p.x = n.state[kDofX];
  p.y = n.state[kDofY];
  p.theta = n.state[kDofTheta];
  p.z = n.state[kDofZ];
  p.joints.assign(n.state.begin() + kNumBaseDofs, n.state.end());
  p.level = n.level;
  p.level_name = levels.level(n.level).name;
  return p;
}

// The commands of one input of a level (Table I inputs are a single move or a single waist
// step; a mixed input becomes the waist change, then the joint motion, then the move). `to`: the
// state the input leads to (a joint motion's targets are absolute).
void inputCommands(const PlannerConfig& c, const DofLevel& lv, int input, const PathState& to,
                   const std::vector<std::string>& joint_names, WalkCommands& out) {
  const std::vector<double>& u = lv.inputs[input];
  double dx = 0, dy = 0, dth = 0, dz = 0;
  std::vector<std::pair<std::string, double>> targets;
  for (std::size_t k = 0; k < u.size(); ++k) {
    const double v = u[k] * c.step_scale;
    const int d = lv.dof_indices[k];
    switch (d) {
      case kDofX:
        dx = v;
        break;
      case kDofY:
        dy = v;
        break;
      case kDofTheta:
        dth = v;
        break;
      case kDofZ:
        dz = v;
        break;
      default:
        if (v != 0.0)
          targets.emplace_back(joint_names[d - kNumBaseDofs], to.joints[d - kNumBaseDofs]);
        break;
    }
  }
  if (dz != 0.0) out.push_back(WalkCommand::waist(dz));
  if (!targets.empty()) out.push_back(WalkCommand::jointTargets(targets));
  if (dx != 0.0 || dy != 0.0 || dth != 0.0) out.push_back(WalkCommand::move(dx, dy, dth));
}

// A standing posture motion (waist height and joints straight from `from` to `to`, as the walker
// interpolates a Waist or Joints command) at `pose` is free: sub-steps no farther apart than the
// check step, each checked with a clearance of half the largest body displacement between two of
// them (the lever arm of PlanningContext::sweepBound), so the checks cover the swept volume.
struct Posture {
  double z = 0.0;
  model::JointVector q;  // all joints; only the `applied` ones go into the checked body
};

bool postureMotionFree(const PlanningContext& ctx, const world::Pose2D& pose,
                       const std::vector<int>& applied, const Posture& from, const Posture& to) {
  constexpr double kLeverArm = 1.0;  // [m] PlanningContext::sweepBound's
  double largest = std::fabs(to.z - from.z), sweep = largest;
  for (int j : applied) {
    const double d = std::fabs(to.q[j] - from.q[j]);
    largest = std::max(largest, d);
    sweep += d * kLeverArm;
  }
  const int n = std::max(1, static_cast<int>(std::ceil(largest / ctx.config.check_step_m)));
  const double clearance = 0.5 * sweep / n;
  for (int k = 0; k <= n; ++k) {
    const double t = static_cast<double>(k) / n;
    model::BodyState b;
    b.x = pose.x;
    b.y = pose.y;
    b.theta = pose.theta;
    b.waist_height = from.z + (to.z - from.z) * t;
    for (int j : applied) b.joint_overrides.emplace_back(j, from.q[j] + (to.q[j] - from.q[j]) * t);
    if (!ctx.checker->isFree(b, clearance, collision::MotionKind::Waist)) return false;
  }
  return true;
}

// The standing commands that bring the robot from the request's start posture back to nominal
// at the start pose (empty when it is nominal), collision-checked; `start` gets the start state
// (planned joints only). Throws PlanningError for bad input or a return that collides.
WalkCommands startReturn(const PlanningContext& ctx, const world::Pose2D& pose,
                         const StartPosture& sp, PathState* start) {
  const model::RobotModel& m = *ctx.robot;
  const double z0 = sp.waist_height;
  if (!std::isfinite(z0))
    throw PlanningError("start posture: waist height " + fmt(z0) + " is not finite");
  if (z0 < m.minWaistHeight() - 1e-9 || z0 > m.maxWaistHeight() + 1e-9)
    throw PlanningError("start posture: waist height " + fmt(z0) + " m is outside the robot's [" +
                        fmt(m.minWaistHeight()) + ", " + fmt(m.maxWaistHeight()) + "] m");
  std::vector<int> legs;
  for (model::Side side : {model::Side::Left, model::Side::Right})
    for (int j : m.legJoints(side)) legs.push_back(j);
  Posture nominal{ctx.nominal_waist_height, m.halfSitting()};
  Posture from{z0, nominal.q};
  std::vector<int> applied(ctx.joint_model_index.begin(), ctx.joint_model_index.end());
  std::vector<int> named;
  for (const auto& [name, value] : sp.joints) {
    const int j = m.jointIndex(name);
    if (j < 0) throw PlanningError("start posture: unknown joint '" + name + "'");
    if (std::find(legs.begin(), legs.end(), j) != legs.end())
      throw PlanningError("start posture: '" + name +
                          "' is a leg joint (the legs follow the waist height)");
    if (std::find(named.begin(), named.end(), j) != named.end())
      throw PlanningError("start posture: joint '" + name + "' given twice");
    named.push_back(j);
    const model::JointInfo& info = m.joints()[static_cast<std::size_t>(j)];
    if (!std::isfinite(value))
      throw PlanningError("start posture: " + name + " = " + fmt(value) + " is not finite");
    if (value < info.lower - 1e-9 || value > info.upper + 1e-9)
      throw PlanningError("start posture: " + name + " = " + fmt(value) +
                          " rad is outside its limits [" + fmt(info.lower) + ", " +
                          fmt(info.upper) + "]");
    from.q[j] = value;
    if (std::find(applied.begin(), applied.end(), j) == applied.end()) applied.push_back(j);
  }
  // Below these the walker's posture is the nominal one (float noise of walk_state).
  constexpr double kWaistTol = 1e-6, kJointTol = 1e-6;
  const bool waist = std::fabs(z0 - nominal.z) > kWaistTol;
  std::vector<std::pair<std::string, double>> targets;
  std::string what;  // the joints that go back, for the error
  for (int j : named)
    if (std::fabs(from.q[j] - nominal.q[j]) > kJointTol) {
      const std::string& name = m.joints()[static_cast<std::size_t>(j)].name;
      targets.emplace_back(name, nominal.q[j]);
      what += (what.empty() ? "" : ", ") + name + " (" + fmt(from.q[j]) + " -> " +
              fmt(nominal.q[j]) + " rad)";
    }
  if (!waist && targets.empty()) return {};
  start->x = pose.x;
  start->y = pose.y;
  start->theta = pose.theta;
  start->z = z0;
  start->joints.clear();
  for (int j : ctx.joint_model_index) start->joints.push_back(from.q[j]);
  start->level = 0;
  start->level_name = ctx.levels->level(0).name;
  if (waist)
    what = "the waist (" + fmt(z0) + " -> " + fmt(nominal.z) + " m)" +
           (what.empty() ? "" : " and " + what);
  if (!postureMotionFree(ctx, pose, applied, from, from))
    throw PlanningError("start posture: the robot's posture at the start collides with the map (" +
                        what + " cannot return to nominal there)");
  const WalkCommand w = WalkCommand::waist(nominal.z - z0);
  const WalkCommand q = WalkCommand::jointTargets(targets);
  if (!waist) {
    if (postureMotionFree(ctx, pose, applied, from, nominal)) return {q};
  } else if (targets.empty()) {
    if (postureMotionFree(ctx, pose, applied, from, nominal)) return {w};
  } else {
    Posture mid = from;  // waist first, then the joints
    mid.z = nominal.z;
    if (postureMotionFree(ctx, pose, applied, from, mid) &&
        postureMotionFree(ctx, pose, applied, mid, nominal))
      return {w, q};
    mid = nominal;  // joints first, then the waist
    mid.z = z0;
    if (postureMotionFree(ctx, pose, applied, from, mid) &&
        postureMotionFree(ctx, pose, applied, mid, nominal))
      return {q, w};
  }
  throw PlanningError("start posture: returning " + what +
                      " to nominal at the start collides with the map; plan from where the "
                      "robot can stand up, or bring the posture back first");
}

}  // namespace

WalkCommand relativeCommand(const PathState& a, const PathState& b) {
  const double dz = b.z - a.z;
  const common::PlanarPose d = common::relative({a.x, a.y, a.theta}, {b.x, b.y, b.theta});
  if (std::fabs(dz) > 1e-9) {
    if (std::hypot(d.x, d.y) > 1e-9 || std::fabs(d.theta) > 1e-9)
      throw PlanningError("relativeCommand: a move and a waist change at once");
    return WalkCommand::waist(dz);
  }
  return WalkCommand::move(d.x, d.y, d.theta);
}

std::vector<std::string> plannedJointNames(const PlannerConfig& config) {
  std::vector<std::string> names;
  for (const auto& g : config.joint_groups)
    names.insert(names.end(), g.second.begin(), g.second.end());
  return names;
}

WalkCommands relativeCommands(const PathState& a, const PathState& b,
                              const std::vector<std::string>& joint_names) {
  const common::PlanarPose d = common::relative({a.x, a.y, a.theta}, {b.x, b.y, b.theta});
  const bool moves = std::hypot(d.x, d.y) > 1e-9 || std::fabs(d.theta) > 1e-9;
  bool joints = false;
  for (std::size_t k = 0; k < a.joints.size() && k < b.joints.size(); ++k)
    joints = joints || std::fabs(b.joints[k] - a.joints[k]) > 1e-9;
  const bool posture = joints || std::fabs(b.z - a.z) > 1e-9;
  if (moves && joints) throw PlanningError("relativeCommands: a move and a joint motion at once");
  WalkCommands out;
  if (!moves) {
    if (std::fabs(b.z - a.z) > 1e-9) out.push_back(WalkCommand::waist(b.z - a.z));
    std::vector<std::pair<std::string, double>> targets;
    for (std::size_t k = 0; k < a.joints.size() && k < b.joints.size(); ++k)
      if (std::fabs(b.joints[k] - a.joints[k]) > 1e-9)
        targets.emplace_back(k < joint_names.size() ? joint_names[k] : "?", b.joints[k]);
    if (!targets.empty()) out.push_back(WalkCommand::jointTargets(targets));
  } else {
    // A waist change with the move: a ramp while walking (walkWaistChanges).
    out.push_back(WalkCommand::move(d.x, d.y, d.theta, posture ? b.z - a.z : 0.0));
  }
  return out;
}

WalkCommands mergeCommands(const WalkCommands& out) {
  // Runs of identical commands compose by summation when they are pure translations, pure
  // turns or waist changes; a translate-and-turn does not, so those stay separate.
  WalkCommands merged;
  std::size_t i = 0;
  while (i < out.size()) {
    WalkCommand run = out[i];
    const WalkCommand unit = out[i];
    // Joint commands are absolute targets: never merged (summing would drop the later one).
    const bool summable = unit.type != WalkCommand::Type::Joints &&
                          (unit.type == WalkCommand::Type::WaistHeight || unit.dtheta == 0.0 ||
                           (unit.dx == 0.0 && unit.dy == 0.0));
    std::size_t j = i + 1;
    while (summable && j < out.size() && out[j].type == unit.type && out[j].dx == unit.dx &&
           out[j].dy == unit.dy && out[j].dtheta == unit.dtheta && out[j].dz == unit.dz) {
      run.dx += unit.dx;
      run.dy += unit.dy;
      run.dtheta += unit.dtheta;
      run.dz += unit.dz;
      ++j;
    }
    merged.push_back(run);
    i = j;
  }
  return merged;
}

namespace {
bool samePath(const std::vector<PathState>& a, const std::vector<PathState>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (a[i].x != b[i].x || a[i].y != b[i].y || a[i].theta != b[i].theta || a[i].z != b[i].z ||
        a[i].joints != b[i].joints)
      return false;
  return true;
}

// Every state at the nominal joints (the skeleton's space has no joints).
bool nominalJoints(const PlanningContext& ctx, const std::vector<PathState>& path) {
  const GlobalState nominal = ctx.nominalState(0.0, 0.0, 0.0);
  const std::vector<double> joints(nominal.begin() + kNumBaseDofs, nominal.end());
  for (const PathState& p : path)
    if (p.joints != joints) return false;
  return true;
}

// A leg at one posture that ends 0.2 m or more sideways of where it starts, more than ahead: a
// sidestep (two steps per max_lateral, about four times slower than walking forward).
bool sidestepsFar(const std::vector<PathState>& walk) {
  constexpr double kFar = 0.2;  // [m], as shortenWalk's second pass (splitSidesteps)
  for (std::size_t i = 1; i < walk.size(); ++i) {
    const PathState& a = walk[i - 1];
    const PathState& b = walk[i];
    if (std::fabs(b.z - a.z) > 1e-9 || a.joints != b.joints) continue;
    const double c = std::cos(a.theta), s = std::sin(a.theta);
    const double ex = b.x - a.x, ey = b.y - a.y;
    const double ahead = c * ex + s * ey, side = -s * ex + c * ey;
    if (std::fabs(side) >= kFar && std::fabs(side) > std::fabs(ahead)) return true;
  }
  return false;
}

// shortenWalk's estimate of a walk (its chainCost): the footsteps of each move
// (estimatedSteps), a standing posture change as its stop and change time in step periods.
double walkEstimate(const PlanningContext& ctx, const std::vector<PathState>& walk) {
  const common::StepLimits& limits = ctx.config.step_limits;
  const double slack = stanceSlack(*ctx.robot, limits);
  double steps = 0.0;
  for (std::size_t i = 1; i < walk.size(); ++i) {
    const PathState& a = walk[i - 1];
    const PathState& b = walk[i];
    if (!samePose(a, b))
      steps += estimatedStepsShared(ctx, toGlobalState(a), toGlobalState(b), limits, slack);
    else
      steps += postureChangeSteps(b.z - a.z, ctx.config.waist_ramp_timing);
  }
  return steps;
}
}  // namespace

std::vector<PathState> mergeCollinearMoves(const std::vector<PathState>& path, double max_length) {
  std::vector<PathState> out;
  if (path.empty()) return out;
  out.push_back(path.front());
  constexpr double kTol = 1e-9;
  std::array<double, 3> run{};  // the last move (robot frame at its start), when it can extend
  bool in_run = false;
  for (std::size_t i = 1; i < path.size(); ++i) {
    const PathState& a = path[i - 1];
    const PathState& b = path[i];
    const double c = std::cos(a.theta), s = std::sin(a.theta);
    const double ex = b.x - a.x, ey = b.y - a.y;
    const std::array<double, 3> rel = {c * ex + s * ey, -s * ex + c * ey,
                                       wrapAngle(b.theta - a.theta)};
    const bool turn = std::fabs(rel[2]) > kTol;
    const bool moves = std::hypot(rel[0], rel[1]) > kTol;
    const bool pure = !(turn && moves);
    const bool same_posture = std::fabs(b.z - a.z) < kTol && b.joints == a.joints;
    const bool run_turn = std::fabs(run[2]) > kTol;
    // Same kind (turn or translation), same direction; a translation's heading is unchanged, so
    // parallel robot-frame moves are collinear.
    bool extends = in_run && pure && same_posture && turn == run_turn &&
                   (turn ? rel[2] * run[2] > 0.0
                         : std::fabs(rel[0] * run[1] - rel[1] * run[0]) < kTol &&
                               rel[0] * run[0] + rel[1] * run[1] > 0.0);
    if (extends && !turn && out.size() >= 2) {
      const PathState& from = out[out.size() - 2];
      extends = std::hypot(b.x - from.x, b.y - from.y) <= max_length + kTol;
    }
    if (extends)
      out.back() = b;
    else
      out.push_back(b);
    run = rel;
    in_run = pure && same_posture && (turn || moves);
  }
  return out;
}

PlanResult plan(const PlanRequest& req) {
  PlanResult r;
  r.planner = req.planner;
  r.seed = req.seed;
  try {
    const auto& names = plannerNames();
    if (std::find(names.begin(), names.end(), req.planner) == names.end())
      throw PlanningError("unknown planner '" + req.planner +
                          "' (multilevel-connect, multilevel-rrt, full-connect, full-rrt)");
    if (!std::isfinite(req.time_limit_s) || req.time_limit_s <= 0.0)
      throw PlanningError("time limit must be a positive number of seconds (got " +
                          fmt(req.time_limit_s) + ")");
    const world::Scenario& sc = req.scenario;
    if (!finitePose(sc.start)) throw PlanningError("start pose is not finite (NaN or infinity)");
    if (!finitePose(sc.goal)) throw PlanningError("goal pose is not finite (NaN or infinity)");
    if (!sc.bounds.contains(sc.start.x, sc.start.y))
      throw PlanningError("start (" + fmt(sc.start.x) + ", " + fmt(sc.start.y) +
                          ") is outside the bounds");
    if (!sc.bounds.contains(sc.goal.x, sc.goal.y))
      throw PlanningError("goal (" + fmt(sc.goal.x) + ", " + fmt(sc.goal.y) +
                          ") is outside the bounds");
    PlanningContextPtr ctx = req.context;
    if (!ctx) {
      for (std::size_t i = 0; i < req.config.levels.size(); ++i)
        if (req.config.levels[i].inputs.empty())
          throw PlanningError(req.config.source + ": levels[" + std::to_string(i) +
                              "].inputs: empty input set");
      model::RobotModelConstPtr robot = req.robot ? req.robot : model::RobotModel::loadDefault();
      std::shared_ptr<const collision::MapSnapshot> map = req.map;
      if (!map) map = collision::MapSnapshot::create(world::buildOctree(sc), {sc.floor_band});
      ctx = makePlanningContext(robot, map, req.config, sc.bounds);
    }
    PathState start_state;
    const WalkCommands start_return =
        req.start_posture ? startReturn(*ctx, sc.start, *req.start_posture, &start_state)
                          : WalkCommands();
    const GlobalState start = ctx->nominalState(sc.start.x, sc.start.y, sc.start.theta);
    const GlobalState goal = ctx->nominalState(sc.goal.x, sc.goal.y, sc.goal.theta);
    if (!ctx->isFree(start)) throw PlanningError("start state is in collision");
    if (!ctx->isFree(goal)) throw PlanningError("goal state is in collision");

    auto planner = makePlanner(req.planner, ctx, req.seed);
    auto pdef = std::make_shared<ob::ProblemDefinition>(ctx->si);
    ob::ScopedState<> s(ctx->si->getStateSpace()), g(ctx->si->getStateSpace());
    ctx->space->fromGlobal(start, s.get());
    ctx->space->fromGlobal(goal, g.get());
    pdef->setStartAndGoalStates(s, g, ctx->config.near_enough);
    planner->setProblemDefinition(pdef);
    planner->setup();
    ctx->checker->resetCounters();
    const auto t0 = std::chrono::steady_clock::now();
    bool cancelled = false;
    const ob::PlannerStatus status = planner->solve(ob::plannerOrTerminationCondition(
        ob::timedPlannerTerminationCondition(req.time_limit_s),
        ob::PlannerTerminationCondition([&] {
          if (!req.cancel) return false;
          const std::uint64_t n = (planner->startTree() ? planner->startTree()->size() : 0) +
                                  (planner->goalTree() ? planner->goalTree()->size() : 0);
          return cancelled = cancelled || req.cancel(n);
        })));
    r.cancelled = cancelled;
    r.time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const PlannerStats& st = planner->stats();
    r.collision_checks = st.collision_checks;
    r.preview_checks = st.preview_checks + st.sweep_checks;
    r.map_fallback_queries = ctx->checker->fallbackQueries();
    r.level_switches = st.level_switches;
    r.nodes = (planner->startTree() ? planner->startTree()->size() : 0) +
              (planner->goalTree() ? planner->goalTree()->size() : 0);
    if (req.keep_trees) r.planner_object = planner;
    if (r.cancelled) {
      r.error = "cancelled";
      return r;
    }
    if (status != ob::PlannerStatus::EXACT_SOLUTION) {
      r.error =
          planner->lastError().empty() ? std::string(status.asString()) : planner->lastError();
      return r;
    }
    const auto& nodes = planner->solutionNodes();
    const std::vector<std::string> joint_names = plannedJointNames(ctx->config);
    // Per path state: the commands that lead to it from the previous one.
    std::vector<WalkCommands> steps(nodes.size());
    for (std::size_t i = 0; i < nodes.size(); ++i) {
      r.path.push_back(toPathState(*nodes[i], *ctx->levels));
      if (i == 0) continue;
      const TreeNode* a = nodes[i - 1];
      const TreeNode* b = nodes[i];
      if (!b->goal_tree && b->parent == a && b->input >= 0) {  // start tree: a → b
        inputCommands(ctx->config, ctx->levels->level(b->input_level), b->input, r.path[i],
                      joint_names, steps[i]);
      } else if (a->goal_tree && a->parent == b && a->input >= 0) {  // goal tree, forward
        inputCommands(ctx->config, ctx->levels->level(a->input_level), a->input, r.path[i],
                      joint_names, steps[i]);
      } else {
        for (const WalkCommand& c :
             relativeCommands(r.path[i - 1], r.path[i], joint_names))  // a bridge
          if (c.type != WalkCommand::Type::Move || c.dx != 0.0 || c.dy != 0.0 || c.dtheta != 0.0)
            steps[i].push_back(c);
      }
    }
    WalkCommands commands = start_return;
    if (ctx->config.shortcut) {
      const WalkMemoScope memo(*ctx);  // the post-processing's answers, for this call only
      const std::uint64_t before = ctx->checker->collisionChecks();
      r.tree_path = r.path;
      // Then each lowered stretch no deeper than its obstacle needs, before its changes are
      // ramped.
      // Both pipelines may hand it the same walk (low_beam: 2 seeds in 10): finished once.
      std::vector<WalkMemo::PathResult> finished;
      const auto finish = [&](std::vector<PathState> walk) {
        if (const WalkMemo::PathResult* done = WalkMemo::find(finished, walk)) return done->out;
        std::vector<PathState> in = walk;
        walk = shallowestCrouch(*ctx, walk, ctx->config.step_limits);
        // The last legs as one arc to the goal's heading where that is free and shorter.
        walk = approachGoal(*ctx, walk, ctx->config.step_limits);
        walk = blendTurns(*ctx, walk, ctx->config.step_limits);
        if (ctx->config.waist_change_while_walking)
          walk = walkCrouchedWaistChanges(*ctx, walk, ctx->config.step_limits);
        finished.push_back({std::move(in), walk, 0});
        return walk;
      };
      // path_skeleton: the tree's path simplified first, as OMPL users simplify any path
      // (path_skeleton.h: a few long straight segments walked facing their way instead of the
      // tree's wiggles, so shortenWalk's poses lie where a short walk may go), and its walk
      // finished. Only a walk shortenWalk found: the skeleton it returns unchanged where it
      // finds none was not checked as walked. The tree's own path is post-processed where there
      // is no such walk, the path moves joints (the skeleton has none) or `both` asks for it.
      using PathSkeleton = PlannerConfig::PathSkeleton;
      std::vector<PathState> skeleton_walk;
      if (ctx->config.path_skeleton != PathSkeleton::Off && nominalJoints(*ctx, r.tree_path)) {
        const std::vector<PathState> tree = mergeCollinearMoves(r.tree_path, 1e9);
        std::vector<Xytz> simple;
        const std::vector<PathState> skeleton = pathSkeleton(
            *ctx, sc.bounds, tree, req.seed, ctx->config.step_limits, nullptr, &simple);
        std::vector<PathState> walk = shortenWalk(*ctx, skeleton, ctx->config.step_limits);
        bool found = !samePath(walk, skeleton);
        // Where the walk along the skeleton sidesteps far (or there is none): the skeleton with
        // its blocked faced segments nudged onto a faced passage beside them, its walk where
        // estimated cheaper. Not instead: the walk along the plain skeleton is often shorter
        // (shortenWalk's own pieces of a sidestep may find the passage too).
        if (!simple.empty() && (!found || sidestepsFar(walk))) {
          const std::vector<Xytz> moved =
              nudgedFacedSegments(*ctx, simple, ctx->config.step_limits);
          if (moved != simple) {
            const std::vector<PathState> nudged =
                skeletonStates(*ctx, tree, moved, ctx->config.step_limits);
            std::vector<PathState> other = shortenWalk(*ctx, nudged, ctx->config.step_limits);
            if (!samePath(other, nudged) &&
                (!found || walkEstimate(*ctx, other) < walkEstimate(*ctx, walk) - 1e-9)) {
              walk = std::move(other);
              found = true;
            }
          }
        }
        if (found) skeleton_walk = finish(walk);
      }
      if (!skeleton_walk.empty() && ctx->config.path_skeleton == PathSkeleton::Only) {
        r.path = std::move(skeleton_walk);
      } else {
        // Runs of equal inputs as single moves of at most the longest free-space input's length.
        constexpr double kMaxMergedMove = 0.6;  // [m]
        const std::vector<PathState> merged = mergeCollinearMoves(r.tree_path, kMaxMergedMove);
        r.path = shortenWalk(*ctx, merged, ctx->config.step_limits);
        // shortenWalk keeps the path it was given where it finds nothing shorter. A joined run
        // walks with the kind of its first move's transition over more of its length, so where
        // the joined moves cannot be followed, the tree's own moves (as the planner checked them)
        // are shortened instead, and kept as they are when that finds nothing shorter either.
        if (samePath(r.path, merged))
          r.path = shortenWalk(*ctx, r.tree_path, ctx->config.step_limits);
        r.path = finish(r.path);
        // `both`: the skeleton's walk where it is estimated cheaper (the estimate before the
        // ramps misses what they save, so after finish).
        if (!skeleton_walk.empty() &&
            walkEstimate(*ctx, skeleton_walk) < walkEstimate(*ctx, r.path) - 1e-9)
          r.path = std::move(skeleton_walk);
      }
      r.collision_checks += ctx->checker->collisionChecks() - before;
      for (std::size_t i = 1; i < r.path.size(); ++i) {
        for (const WalkCommand& c : relativeCommands(r.path[i - 1], r.path[i], joint_names))
          if (c.type != WalkCommand::Type::Move || c.dx != 0.0 || c.dy != 0.0 || c.dtheta != 0.0)
            commands.push_back(c);
      }
    } else {
      for (std::size_t i = 1; i < r.path.size(); ++i)
        commands.insert(commands.end(), steps[i].begin(), steps[i].end());
    }
    for (std::size_t i = 1; i < r.path.size(); ++i)
      r.path_length_m += std::hypot(r.path[i].x - r.path[i - 1].x, r.path[i].y - r.path[i - 1].y);
    if (!start_return.empty()) r.path.insert(r.path.begin(), start_state);
    r.commands = mergeCommands(commands);
    r.solved = true;
  } catch (const std::exception& e) {
    r.solved = false;
    r.error = e.what();
  }
  return r;
}

}  // namespace planning
}  // namespace humanoid_mldof
