#include "humanoid_mldof/benchmark/walk_judge.h"

#include <algorithm>
#include <cmath>
#include <exception>
#include <sstream>

#include "humanoid_mldof/planning/crouch_depth.h"
#include "humanoid_mldof/planning/goal_approach.h"
#include "humanoid_mldof/planning/path_skeleton.h"
#include "humanoid_mldof/planning/plan.h"
#include "humanoid_mldof/planning/state_space.h"
#include "humanoid_mldof/planning/walk_memo.h"
#include "humanoid_mldof/planning/turn_blend.h"
#include "humanoid_mldof/planning/waist_ramp.h"
#include "humanoid_mldof/walking/motion_check.h"

namespace humanoid_mldof {
namespace benchmark {

namespace {

double wrapPi(double a) {
  a = std::remainder(a, 2.0 * M_PI);
  return a <= -M_PI ? a + 2.0 * M_PI : a;
}

// The relative move from pose a to pose b in a's frame.
walking::WalkCommand relativeMove(double ax, double ay, double ath, double bx, double by,
                                  double bth) {
  const double c = std::cos(ath), s = std::sin(ath);
  const double ex = bx - ax, ey = by - ay;
  return walking::WalkCommand::move(c * ex + s * ey, -s * ex + c * ey, wrapPi(bth - ath));
}

}  // namespace

walking::WalkCommands peerPathToWalkCommands(const std::vector<Xytz>& path,
                                             const PeerConversion& opt) {
  walking::WalkCommands out;
  for (std::size_t i = 1; i < path.size(); ++i) {
    const Xytz& a = path[i - 1];
    const Xytz& b = path[i];
    const double dz = b[3] - a[3];
    if (dz < -opt.epsilon) out.push_back(walking::WalkCommand::waist(dz));
    const double length = std::hypot(b[0] - a[0], b[1] - a[1]);
    const double turn = wrapPi(b[2] - a[2]);
    if (length > opt.epsilon || std::abs(turn) > opt.epsilon) {
      // Sagitta of a piece of length L/k turning θ/k: (L/k)(θ/k)/8.
      const double bow = length * std::abs(turn) / 8.0;
      const int k = std::max(1, static_cast<int>(std::ceil(std::sqrt(bow / opt.max_sagitta_m))));
      for (int j = 0; j < k; ++j) {
        const double t0 = static_cast<double>(j) / k, t1 = static_cast<double>(j + 1) / k;
        out.push_back(relativeMove(a[0] + t0 * (b[0] - a[0]), a[1] + t0 * (b[1] - a[1]),
                                   a[2] + t0 * turn, a[0] + t1 * (b[0] - a[0]),
                                   a[1] + t1 * (b[1] - a[1]), a[2] + t1 * turn));
      }
    }
    if (dz > opt.epsilon) out.push_back(walking::WalkCommand::waist(dz));
  }
  return planning::mergeCommands(out);
}

std::vector<planning::PathState> peerPathToPathStates(const std::vector<Xytz>& path,
                                                      const planning::PlanningContext& context,
                                                      const PeerConversion& opt) {
  return planning::segmentsToPathStates(path, context, opt);
}

PeerWalk peerWalk(const planning::PlanningContext& context, const std::vector<Xytz>& path,
                  const planning::ShortWalkLimits& limits, const PeerConversion& options) {
  PeerWalk w;
  const std::vector<planning::PathState> states = peerPathToPathStates(path, context, options);
  if (states.size() < 2) {
    w.path = states;
    return w;
  }
  const planning::WalkMemoScope memo(context);  // as plan()'s: for this walk only
  w.path = planning::shortenWalk(context, states, limits);
  w.path = planning::shallowestCrouch(context, w.path, limits);
  w.path = planning::approachGoal(context, w.path, limits);
  w.path = planning::blendTurns(context, w.path, limits);
  // The same post-processing as ours to the end: waist changes walked where they fit.
  if (context.config.waist_change_while_walking)
    w.path = planning::walkCrouchedWaistChanges(context, w.path, limits);
  const std::vector<std::string> names = planning::plannedJointNames(context.config);
  walking::WalkCommands commands;
  for (std::size_t i = 1; i < w.path.size(); ++i)
    for (const walking::WalkCommand& c :
         planning::relativeCommands(w.path[i - 1], w.path[i], names))
      if (c.type != walking::WalkCommand::Type::Move || c.dx != 0.0 || c.dy != 0.0 ||
          c.dtheta != 0.0)
        commands.push_back(c);
  w.commands = planning::mergeCommands(commands);
  return w;
}

WalkJudge::WalkJudge(model::RobotModelConstPtr robot, collision::MapSnapshotConstPtr map,
                     const walking::WalkingConfig& config)
    : generator_(std::make_unique<walking::PatternGenerator>(robot, config)),
      checker_(std::make_unique<collision::WholeBodyChecker>(robot, std::move(map))) {}

WalkJudge::~WalkJudge() = default;

WalkVerdict WalkJudge::judge(const walking::WalkCommands& commands, const Xytz& start,
                             const Xytz& expected_end) const {
  WalkVerdict v;
  try {
    const walking::WalkResult walk =
        generator_->walk(commands, {start[0], start[1], start[2]}, start[3]);
    v.steps = walk.plan.footsteps.size();
    v.duration_s = walk.motion.duration();
    v.end_error_m = std::hypot(walk.plan.final_base.x - expected_end[0],
                               walk.plan.final_base.y - expected_end[1]);
    if (const auto hit = walking::checkMotion(*checker_, walk.motion)) {
      std::ostringstream os;
      os << hit->link << " collides at t = " << hit->time_s << " s";
      v.reason = os.str();
      return v;
    }
    if (walk.motion.joint_limit_violations > 0) {
      v.reason = "joint limit: " + walk.motion.first_limit_violation;
      return v;
    }
    v.walkable = true;
  } catch (const std::exception& e) {
    v.reason = std::string("not walkable: ") + e.what();
  }
  return v;
}

}  // namespace benchmark
}  // namespace humanoid_mldof
