#include "humanoid_mldof/planning/plan.h"

#include "humanoid_mldof/common/format.h"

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
#include "humanoid_mldof/planning/planner_factory.h"
#include "humanoid_mldof/planning/short_walk.h"
#include "humanoid_mldof/planning/state_space.h"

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
        if (v != 0.0) targets.emplace_back(joint_names[d - kNumBaseDofs], to.joints[d - kNumBaseDofs]);
        break;
    }
  }
  if (dz != 0.0) out.push_back(WalkCommand::waist(dz));
  if (!targets.empty()) out.push_back(WalkCommand::jointTargets(targets));
  if (dx != 0.0 || dy != 0.0 || dth != 0.0) out.push_back(WalkCommand::move(dx, dy, dth));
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
  for (const auto& g : config.joint_groups) names.insert(names.end(), g.second.begin(), g.second.end());
  return names;
}

WalkCommands relativeCommands(const PathState& a, const PathState& b,
                              const std::vector<std::string>& joint_names) {
  const common::PlanarPose d = common::relative({a.x, a.y, a.theta}, {b.x, b.y, b.theta});
  const bool moves = std::hypot(d.x, d.y) > 1e-9 || std::fabs(d.theta) > 1e-9;
  bool posture = std::fabs(b.z - a.z) > 1e-9;
  for (std::size_t k = 0; k < a.joints.size() && k < b.joints.size(); ++k)
    posture = posture || std::fabs(b.joints[k] - a.joints[k]) > 1e-9;
  if (moves && posture)
    throw PlanningError("relativeCommands: a move and a posture change at once");
  WalkCommands out;
  if (!moves) {
    if (std::fabs(b.z - a.z) > 1e-9) out.push_back(WalkCommand::waist(b.z - a.z));
    std::vector<std::pair<std::string, double>> targets;
    for (std::size_t k = 0; k < a.joints.size() && k < b.joints.size(); ++k)
      if (std::fabs(b.joints[k] - a.joints[k]) > 1e-9)
        targets.emplace_back(k < joint_names.size() ? joint_names[k] : "?", b.joints[k]);
    if (!targets.empty()) out.push_back(WalkCommand::jointTargets(targets));
  } else {
    out.push_back(WalkCommand::move(d.x, d.y, d.theta));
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
        for (const WalkCommand& c : relativeCommands(r.path[i - 1], r.path[i], joint_names))  // a bridge
          if (c.type != WalkCommand::Type::Move || c.dx != 0.0 || c.dy != 0.0 || c.dtheta != 0.0)
            steps[i].push_back(c);
      }
    }
    WalkCommands commands;
    if (ctx->config.shortcut) {
      const std::uint64_t before = ctx->checker->collisionChecks();
      r.tree_path = r.path;
      r.path = shortenWalk(*ctx, r.tree_path);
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
