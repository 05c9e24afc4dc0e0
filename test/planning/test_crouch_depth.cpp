// Crouch no deeper than needed (planning/crouch_depth.h): a lowered stretch of the short walk is
// raised to the shallowest height its motions are free at, and the executed walk stays free.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <memory>
#include <utility>
#include <vector>

#include "humanoid_mldof/collision/map_snapshot.h"
#include "humanoid_mldof/collision/whole_body_checker.h"
#include "humanoid_mldof/common/share_directory.h"
#include "humanoid_mldof/planning/crouch_depth.h"
#include "humanoid_mldof/planning/goal_approach.h"
#include "humanoid_mldof/planning/path_skeleton.h"
#include "humanoid_mldof/planning/plan.h"
#include "humanoid_mldof/planning/planner_config.h"
#include "humanoid_mldof/planning/short_walk.h"
#include "humanoid_mldof/planning/turn_blend.h"
#include "humanoid_mldof/planning/waist_ramp.h"
#include "humanoid_mldof/planning/walk_memo.h"
#include "humanoid_mldof/walking/motion_check.h"
#include "humanoid_mldof/walking/pattern_generator.h"
#include "humanoid_mldof/walking/walk_bound.h"
#include "humanoid_mldof/world/scenario.h"
#include "scene_request.h"

using namespace humanoid_mldof;
using humanoid_mldof::test::sceneContext;
using humanoid_mldof::test::sceneRequest;
using planning::PathState;

namespace {

// A beam across the way with its underside at 1.40 m (the paper's Obstacle 2: the head top is at
// 1.54 m at the nominal waist), centred at x = 1.5, and a block far away (a map is never empty).
world::Scenario beamScene() {
  world::Scenario sc;
  sc.name = "beam";
  sc.bounds = {-5.0, 5.0, -5.0, 5.0};
  sc.resolution = 0.02;
  sc.start = {0.0, 0.0, 0.0};
  sc.goal = {3.0, 0.0, 0.0};
  world::Box far;
  far.size = {0.1, 0.1, 0.1};
  far.center = {4.8, 4.8, 0.05};
  world::Box beam;
  beam.size = {0.2, 6.0, 0.2};
  beam.center = {1.5, 0.0, 1.5};
  sc.obstacles = {far, beam};
  return sc;
}

// beamScene with two beams 1.5 m apart over the way, the first's underside at 1.40 m (x = 1.2),
// the second's at 1.30 m (x = 2.7): the corridor_beams scene's first two.
world::Scenario twoBeamScene(double goal_x) {
  world::Scenario sc = beamScene();
  sc.goal = {goal_x, 0.0, 0.0};
  sc.obstacles[1].center = {1.2, 0.0, 1.5};
  world::Box low = sc.obstacles[1];
  low.center = {2.7, 0.0, 1.4};
  sc.obstacles.push_back(low);
  return sc;
}

// A walk along x lowered `drop` below nominal for one leg: from x = 0 to `down`, the waist down
// standing there, the leg to `up`, the waist up standing there (five states).
std::vector<PathState> loweredLeg(double nominal, double down, double up, double drop) {
  std::vector<PathState> walk(5);
  for (PathState& p : walk) p.z = nominal;
  walk[1].x = walk[2].x = down;
  walk[3].x = walk[4].x = up;
  walk[2].z = walk[3].z = nominal - drop;
  return walk;
}

// A tree's path straight along x in 0.05 m moves, lowered by `drop` in 0.05 m standing steps at
// x = 0.8 and back up at x = 2.2 (as the tree lowers its waist: Table I's z inputs).
std::vector<PathState> treePath(double nominal, double drop) {
  std::vector<PathState> path;
  PathState p;
  p.z = nominal;
  path.push_back(p);
  const int steps = static_cast<int>(std::lround(drop / 0.05));
  auto change = [&](double sign) {
    for (int k = 1; k <= steps; ++k) {
      p.z += sign * 0.05;
      path.push_back(p);
    }
    p.z = sign < 0.0 ? nominal - drop : nominal;
    path.back().z = p.z;
  };
  for (int i = 1; i <= 60; ++i) {
    if (i == 17) change(-1.0);
    if (i == 45) change(1.0);
    p.x = i * 0.05;
    path.push_back(p);
  }
  return path;
}

// The lowered heights of a walk (distinct, lowest first).
std::vector<double> loweredHeights(const std::vector<PathState>& w, double nominal) {
  std::vector<double> z;
  for (const PathState& p : w)
    if (p.z < nominal - 1e-9 && (z.empty() || std::fabs(z.back() - p.z) > 1e-9)) z.push_back(p.z);
  return z;
}

walking::WalkCommands commandsOf(const std::vector<PathState>& w) {
  walking::WalkCommands out;
  for (std::size_t i = 1; i < w.size(); ++i)
    for (const walking::WalkCommand& c : planning::relativeCommands(w[i - 1], w[i], {}))
      out.push_back(c);
  return planning::mergeCommands(out);
}

// The robot, the scene's map and the default planner's context on it.
struct World {
  explicit World(const world::Scenario& sc)
      : robot(model::RobotModel::loadDefault()),
        map(collision::MapSnapshot::create(world::buildOctree(sc))),
        ctx(planning::makePlanningContext(
            robot, map, planning::loadPlannerConfig(planning::defaultPlannerConfigPath()),
            sc.bounds)) {}
  model::RobotModelConstPtr robot;
  collision::MapSnapshotConstPtr map;
  planning::PlanningContextPtr ctx;
};

// Walks each path with its waist changes as ramps (as plan() does next) and returns the executed
// durations, each walk checked free frame by frame and within the joint limits.
std::vector<double> executedDurations(const planning::PlanningContext& ctx,
                                      const model::RobotModelConstPtr& robot,
                                      const collision::MapSnapshotConstPtr& map,
                                      const std::vector<const std::vector<PathState>*>& walks,
                                      double nominal) {
  const walking::WalkingConfig wc =
      walking::WalkingConfig::load(walking::WalkingConfig::defaultPath());
  walking::PatternGenerator generator(robot, wc);
  collision::WholeBodyChecker checker(robot, map);
  std::vector<double> duration;
  for (const std::vector<PathState>* w : walks) {
    const std::vector<PathState> ramped =
        planning::walkWaistChanges(ctx, *w, ctx.config.step_limits);
    const walking::WalkResult r = generator.walk(commandsOf(ramped), {0.0, 0.0, 0.0}, nominal);
    const auto hit = walking::checkMotion(checker, r.motion);
    EXPECT_FALSE(hit) << "walk " << duration.size() << ": " << hit->link << " at " << hit->time_s
                      << " s";
    EXPECT_EQ(r.motion.joint_limit_violations, 0);
    duration.push_back(r.motion.duration());
  }
  return duration;
}

}  // namespace

// The tree goes 0.25 m down under a beam that 0.15 m clears; shortenWalk keeps that depth,
// shallowestCrouch walks the stretch at the highest grid height that is free: strictly above the
// tree's depth, and one grid step higher is blocked. The executed walk (the walker's frames, the
// world model's checker) stays free, and is shorter than at the tree's depth (the stride shrinks
// deep down, the ramps are shorter).
TEST(CrouchDepth, LoweredStretchRaisedToTheShallowestFreeHeight) {
  const world::Scenario sc = beamScene();
  const World w(sc);
  const auto& robot = w.robot;
  const auto& map = w.map;
  const auto& ctx = w.ctx;
  const double nominal = ctx->nominal_waist_height;
  const double drop = 0.25;
  const auto& limits = ctx->config.step_limits;
  const std::vector<PathState> tree = treePath(nominal, drop);
  const std::vector<PathState> walk = planning::shortenWalk(*ctx, tree, limits);
  ASSERT_EQ(loweredHeights(walk, nominal).size(), 1u);
  ASSERT_NEAR(loweredHeights(walk, nominal).front(), nominal - drop, 1e-9)
      << "shortenWalk walks the stretch at the tree's depth";
  int raised = 0;
  const std::vector<PathState> shallow = planning::shallowestCrouch(*ctx, walk, limits, &raised);
  EXPECT_EQ(raised, 1);
  const std::vector<double> z = loweredHeights(shallow, nominal);
  ASSERT_EQ(z.size(), 1u);
  EXPECT_GT(z.front(), nominal - drop + 0.05) << "strictly shallower than the tree's depth";
  EXPECT_LT(z.front(), nominal - 0.1) << "the beam needs the head more than 0.1 m lower";
  ASSERT_TRUE(planning::crouchStretchFree(*ctx, shallow, 0, shallow.size() - 1, limits));
  // One grid step higher, some motion of the stretch is blocked.
  std::vector<PathState> higher = shallow;
  for (PathState& p : higher)
    if (p.z < nominal - 1e-9) p.z += planning::kCrouchGrid;
  EXPECT_FALSE(planning::crouchStretchFree(*ctx, higher, 0, higher.size() - 1, limits));
  // The same poses: only the height changed.
  ASSERT_EQ(shallow.size(), walk.size());
  for (std::size_t i = 0; i < walk.size(); ++i) {
    EXPECT_DOUBLE_EQ(shallow[i].x, walk[i].x);
    EXPECT_DOUBLE_EQ(shallow[i].theta, walk[i].theta);
  }

  // Executed, with the ramps walked (as plan() does next): free frame by frame, and faster.
  const std::vector<double> duration =
      executedDurations(*ctx, robot, map, {&walk, &shallow}, nominal);
  EXPECT_LT(duration[1], duration[0]) << "raised vs the tree's depth";
}

// A stretch already as shallow as it can be is kept as it is.
TEST(CrouchDepth, ShallowestStretchKept) {
  const world::Scenario sc = beamScene();
  const World w(sc);
  const auto& ctx = w.ctx;
  const auto& limits = ctx->config.step_limits;
  const double nominal = ctx->nominal_waist_height;
  const std::vector<PathState> walk = planning::shortenWalk(*ctx, treePath(nominal, 0.25), limits);
  const std::vector<PathState> once = planning::shallowestCrouch(*ctx, walk, limits);
  int raised = -1;
  const std::vector<PathState> twice = planning::shallowestCrouch(*ctx, once, limits, &raised);
  EXPECT_EQ(raised, 0);
  ASSERT_EQ(twice.size(), once.size());
  for (std::size_t i = 0; i < once.size(); ++i) EXPECT_DOUBLE_EQ(twice[i].z, once[i].z);
}

// Turns in place blended (planning/turn_blend.h). Its estimate of a blended arc is the walker's
// count while the arc crabs no more than kMaxCrab sideways; beyond, the walker's leg joint
// limits take more steps than estimatedSteps counts (why blendTurns stays within it).
TEST(TurnBlend, EstimateIsTheWalkersWithinTheCrabLimit) {
  const auto robot = model::RobotModel::loadDefault();
  const auto limits = planning::loadPlannerConfig(planning::defaultPlannerConfigPath()).step_limits;
  const double slack = planning::stanceSlack(*robot, limits);
  const walking::WalkingConfig wc =
      walking::WalkingConfig::load(walking::WalkingConfig::defaultPath());
  const double z = robot->halfSittingWaistHeight();
  auto compare = [&](double dx, double dy, double turn, int* estimated, int* walked) {
    PathState a, b;
    b.x = dx;
    b.y = dy;
    b.theta = turn;
    *estimated = static_cast<int>(std::lround(planning::estimatedSteps(
        planning::toGlobalState(a), planning::toGlobalState(b), limits, slack)));
    *walked = walking::walkFigures({walking::WalkCommand::move(dx, dy, turn)}, {0.0, 0.0, 0.0}, z,
                                   *robot, wc)
                  .steps;
    return planning::arcCrab(a, b);
  };
  int e = 0, w = 0;
  for (double turn : {0.3, 0.67, 1.0, 1.52})
    for (double sign : {-1.0, 1.0})
      for (double d : {0.05, 0.1, 0.2, 0.3, 0.5}) {
        // Straight ahead: d sin(|turn| / 2) of crab.
        if (d * std::sin(0.5 * turn) > planning::kMaxCrab) continue;
        EXPECT_LE(compare(d, 0.0, sign * turn, &e, &w), planning::kMaxCrab);
        EXPECT_EQ(e, w) << "turn " << sign * turn << " over " << d << " m ahead";
      }
  EXPECT_GT(compare(0.2, 0.0, -1.52, &e, &w), planning::kMaxCrab);
  EXPECT_GT(w, e) << "beyond the limit the walker takes more steps than estimated";
}

// A translation, a turn in place of -0.67 rad and a translation on: the turn is walked with the
// start of the translation after it (or the end of the one before), fewer steps, same ends,
// every leg free as walked.
TEST(TurnBlend, TurnInPlaceBlendedIntoTheNextMove) {
  world::Scenario sc = beamScene();
  sc.obstacles.resize(1);  // the far block only
  const World w(sc);
  const auto& robot = w.robot;
  const auto& ctx = w.ctx;
  const auto& limits = ctx->config.step_limits;
  std::vector<PathState> path(4);
  for (PathState& p : path) p.z = ctx->nominal_waist_height;
  path[1].x = path[2].x = 1.0;
  path[2].theta = path[3].theta = -0.67;
  path[3].x = 1.0 + std::cos(-0.67);
  path[3].y = std::sin(-0.67);
  int blended = 0;
  const std::vector<PathState> out = planning::blendTurns(*ctx, path, limits, &blended);
  EXPECT_EQ(blended, 1);
  ASSERT_EQ(out.size(), path.size());
  EXPECT_DOUBLE_EQ(out.back().x, path.back().x);
  EXPECT_DOUBLE_EQ(out.back().theta, path.back().theta);
  collision::MotionKind last = collision::MotionKind::Waist;
  for (std::size_t i = 1; i < out.size(); ++i) {
    const auto a = planning::toGlobalState(out[i - 1]), b = planning::toGlobalState(out[i]);
    EXPECT_TRUE(planning::walkLegFree(*ctx, last, a, b, limits)) << "leg " << i;
    EXPECT_FALSE(std::hypot(a[0] - b[0], a[1] - b[1]) < 1e-9) << "no turn in place left";
    last = planning::PlanningContext::moveKind(a, b);
  }
  const walking::WalkingConfig wc =
      walking::WalkingConfig::load(walking::WalkingConfig::defaultPath());
  const double z = ctx->nominal_waist_height;
  const int before = walking::walkFigures(commandsOf(path), {0.0, 0.0, 0.0}, z, *robot, wc).steps;
  const int after = walking::walkFigures(commandsOf(out), {0.0, 0.0, 0.0}, z, *robot, wc).steps;
  EXPECT_LT(after, before);
}

// Two beams 1.5 m apart, the first with its underside at 1.40 m, the second at 1.30 m (the
// corridor_beams scene's first two): one lowered leg under both is walked at each beam's own
// depth (two heights, the shallower first), every motion free as walked, the executed walk free
// frame by frame and shorter than at the deeper beam's depth all through.
TEST(CrouchDepth, LongStretchWalkedAtEachObstaclesDepth) {
  const World w(twoBeamScene(4.0));
  const auto& robot = w.robot;
  const auto& map = w.map;
  const auto& ctx = w.ctx;
  const auto& limits = ctx->config.step_limits;
  const double nominal = ctx->nominal_waist_height;
  // Down at x = 0.6, one leg to x = 3.4 at the second beam's depth, up.
  std::vector<PathState> walk = loweredLeg(nominal, 0.6, 3.4, 0.25);
  walk.push_back(walk.back());
  walk.back().x = 4.0;
  ASSERT_TRUE(planning::crouchStretchFree(*ctx, walk, 0, walk.size() - 1, limits));
  std::vector<PathState> higher = walk;
  higher[2].z = higher[3].z = nominal - 0.15;
  ASSERT_FALSE(planning::crouchStretchFree(*ctx, higher, 0, higher.size() - 1, limits))
      << "the second beam needs more than the first";
  int profiled = 0;
  const std::vector<PathState> p = planning::profiledCrouch(*ctx, walk, limits, &profiled);
  EXPECT_EQ(profiled, 1);
  const std::vector<double> z = loweredHeights(p, nominal);
  ASSERT_EQ(z.size(), 2u);
  EXPECT_GT(z[0], z[1]) << "the first beam passed shallower";
  EXPECT_NEAR(z[1], nominal - 0.25, 0.015);
  EXPECT_TRUE(planning::crouchStretchFree(*ctx, p, 0, p.size() - 1, limits));
  const std::vector<double> duration = executedDurations(*ctx, robot, map, {&walk, &p}, nominal);
  EXPECT_LT(duration[1], duration[0]) << "profiled vs uniform";
  // walkCrouchedWaistChanges keeps the profile (no more standing changes than uniform).
  const std::vector<PathState> chosen = planning::walkCrouchedWaistChanges(*ctx, walk, limits);
  EXPECT_GT(loweredHeights(chosen, nominal).size(), 1u);
}

namespace {

// Straight on 2 m along x, then a quarter turn in place to the goal's heading (-90°): the walk
// shortenWalk most often ends with, the tree having no pose from which one arc ends there.
std::vector<PathState> turnAtTheGoal(double nominal) {
  std::vector<PathState> path(3);
  for (PathState& p : path) p.z = nominal;
  path[1].x = path[2].x = 2.0;
  path[2].theta = -0.5 * M_PI;
  return path;
}

// Every motion of `walk` free as the walker makes it: each leg by walkLegFree with the kind of
// the motion before it, each standing posture change by bisectedMotionFree.
bool legsFree(const planning::PlanningContext& ctx, const std::vector<PathState>& walk) {
  for (std::size_t i = 1; i < walk.size(); ++i) {
    const auto a = planning::toGlobalState(walk[i - 1]), b = planning::toGlobalState(walk[i]);
    if (planning::samePose(walk[i - 1], walk[i])
            ? !ctx.bisectedMotionFree(a, b, collision::MotionKind::Waist)
            : !planning::walkLegFree(ctx, planning::kindInto(walk, i - 1), a, b,
                                     ctx.config.step_limits))
      return false;
  }
  return true;
}

// The walker's footsteps for the commands of `walk` from the origin at waist height z.
int walkerSteps(const std::vector<PathState>& walk, double z, const model::RobotModel& robot) {
  static const walking::WalkingConfig wc =
      walking::WalkingConfig::load(walking::WalkingConfig::defaultPath());
  return walking::walkFigures(commandsOf(walk), {0.0, 0.0, 0.0}, z, robot, wc).steps;
}

}  // namespace

// On open floor the walk ends with one arc to the goal's heading instead of the turn in place:
// the goal kept exactly, every leg free as walked, the executed walk free frame by frame, and
// the walker takes fewer steps.
TEST(GoalApproach, ArcToTheGoalsHeadingWhereFree) {
  world::Scenario sc = beamScene();
  sc.obstacles.resize(1);  // the far block only
  const World w(sc);
  const auto& ctx = w.ctx;
  const auto& limits = ctx->config.step_limits;
  const double nominal = ctx->nominal_waist_height;
  const std::vector<PathState> path = turnAtTheGoal(nominal);
  int approached = 0;
  const std::vector<PathState> out = planning::approachGoal(*ctx, path, limits, &approached);
  EXPECT_EQ(approached, 1);
  ASSERT_GE(out.size(), 3u);
  EXPECT_DOUBLE_EQ(out.back().x, path.back().x);
  EXPECT_DOUBLE_EQ(out.back().y, path.back().y);
  EXPECT_DOUBLE_EQ(out.back().theta, path.back().theta);
  const PathState& before = out[out.size() - 2];
  EXPECT_GT(std::hypot(before.x - 2.0, before.y), 0.1) << "the last leg carries the walk on";
  EXPECT_GT(std::fabs(planning::wrapAngle(before.theta - out.back().theta)), 0.5)
      << "and turns most of the way";
  EXPECT_TRUE(legsFree(*ctx, out));
  EXPECT_LT(walkerSteps(out, nominal, *w.robot), walkerSteps(path, nominal, *w.robot));
  executedDurations(*ctx, w.robot, w.map, {&out}, nominal);
}

// In a corridor 1.0 m wide that ends 0.5 m past the goal, every arc to the goal's heading
// leaves the corridor: the walk is kept as it is (and the approach of open floor is blocked).
TEST(GoalApproach, BlockedApproachNotUsed) {
  world::Scenario open = beamScene();
  open.obstacles.resize(1);
  const World free_world(open);
  const double nominal = free_world.ctx->nominal_waist_height;
  const std::vector<PathState> path = turnAtTheGoal(nominal);
  const auto& limits = free_world.ctx->config.step_limits;
  const std::vector<PathState> open_walk = planning::approachGoal(*free_world.ctx, path, limits);

  world::Scenario sc = open;
  world::Box left, right, end;
  left.size = right.size = {3.0, 1.0, 1.8};
  left.center = {1.0, 1.0, 0.9};
  right.center = {1.0, -1.0, 0.9};
  end.size = {0.5, 2.8, 1.8};
  end.center = {2.75, 0.0, 0.9};
  sc.obstacles.insert(sc.obstacles.end(), {left, right, end});
  const World w(sc);
  ASSERT_TRUE(legsFree(*w.ctx, path)) << "the corridor leaves room for the turn in place";
  EXPECT_FALSE(legsFree(*w.ctx, open_walk));
  int approached = -1;
  const std::vector<PathState> out = planning::approachGoal(*w.ctx, path, limits, &approached);
  EXPECT_EQ(approached, 0);
  ASSERT_EQ(out.size(), path.size());
  for (std::size_t i = 0; i < path.size(); ++i) {
    EXPECT_DOUBLE_EQ(out[i].x, path[i].x);
    EXPECT_DOUBLE_EQ(out[i].y, path[i].y);
    EXPECT_DOUBLE_EQ(out[i].theta, path[i].theta);
  }
}

// Under a beam and up again, then a quarter turn in place at the goal: the walk ends with one
// arc instead (the lowered stretch may now go on to the arc's entry and change the waist there),
// every motion free as walked (legs and standing changes), the executed walk free frame by
// frame, fewer steps.
TEST(GoalApproach, ArcAfterALoweredStretch) {
  const World w(beamScene());  // the beam over x in [1.4, 1.6]
  const auto& ctx = w.ctx;
  const auto& limits = ctx->config.step_limits;
  const double nominal = ctx->nominal_waist_height;
  std::vector<PathState> path(7);
  for (PathState& p : path) p.z = nominal;
  path[1].x = path[2].x = 0.8;
  path[2].z = path[3].z = nominal - 0.2;
  path[3].x = path[4].x = 2.2;
  path[5].x = path[6].x = 3.0;
  path[6].theta = -0.5 * M_PI;
  ASSERT_TRUE(legsFree(*ctx, path));
  int approached = 0;
  const std::vector<PathState> out = planning::approachGoal(*ctx, path, limits, &approached);
  EXPECT_EQ(approached, 1);
  EXPECT_DOUBLE_EQ(out.back().x, 3.0);
  EXPECT_DOUBLE_EQ(out.back().theta, -0.5 * M_PI);
  const PathState& before = out[out.size() - 2];
  EXPECT_GT(std::hypot(before.x - 3.0, before.y), 0.1) << "the last leg carries the walk on";
  EXPECT_TRUE(legsFree(*ctx, out));
  EXPECT_LT(walkerSteps(out, nominal, *w.robot), walkerSteps(path, nominal, *w.robot));
  executedDurations(*ctx, w.robot, w.map, {&out}, nominal);
}

namespace {

bool sameWalk(const std::vector<PathState>& a, const std::vector<PathState>& b) {
  auto same = [](double x, double y) { return std::memcmp(&x, &y, sizeof x) == 0; };
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (!same(a[i].x, b[i].x) || !same(a[i].y, b[i].y) || !same(a[i].theta, b[i].theta) ||
        !same(a[i].z, b[i].z) || a[i].joints != b[i].joints || a[i].level != b[i].level)
      return false;
  return true;
}

}  // namespace

// approachGoal prices a candidate tail only when a lower bound of its estimate could still put
// it among the ones it checks, and takes its arcs to the goal from the plan's memo where the
// other pipeline's call left them: on the walks plan() hands it (tree and skeleton, four scenes,
// three seeds) it gives the same walk bit for bit as with every tail priced first, no memo.
TEST(GoalApproach, LazyPricingGivesTheSameWalk) {
  int approached_total = 0, walks = 0;
  for (const char* scene : {"paper_table1", "low_beam", "cluttered_room", "narrow_gap"}) {
    planning::PlanRequest req = sceneRequest(scene);
    const auto ctx = sceneContext(req);
    const planning::ShortWalkLimits& limits = ctx->config.step_limits;
    for (std::uint32_t seed : {1u, 2u, 3u}) {
      req.seed = seed;
      const planning::PlanResult r = planning::plan(req);
      ASSERT_TRUE(r.solved) << scene << " seed " << seed << ": " << r.error;
      const std::vector<PathState> skeleton = planning::pathSkeleton(
          *ctx, req.scenario.bounds, planning::mergeCollinearMoves(r.tree_path, 1e9), seed, limits);
      for (const std::vector<PathState>* in : {&r.tree_path, &skeleton}) {
        const std::vector<PathState> w = planning::shallowestCrouch(
            *ctx, planning::shortenWalk(*ctx, planning::mergeCollinearMoves(*in, 0.6), limits),
            limits);
        int lazy_approached = 0, eager_approached = 0;
        const std::vector<PathState> lazy =
            planning::approachGoal(*ctx, w, limits, &lazy_approached, true);
        const std::vector<PathState> eager =
            planning::approachGoal(*ctx, w, limits, &eager_approached, false);
        EXPECT_TRUE(sameWalk(lazy, eager)) << scene << " seed " << seed;
        EXPECT_EQ(lazy_approached, eager_approached) << scene << " seed " << seed;
        {
          // With the plan's memo, twice (the second call's arcs to the goal, estimates and legs
          // from it): the same walk again.
          const planning::WalkMemoScope scope(*ctx);
          EXPECT_TRUE(sameWalk(planning::approachGoal(*ctx, w, limits), eager));
          EXPECT_TRUE(sameWalk(planning::approachGoal(*ctx, w, limits), eager));
          EXPECT_EQ(ctx->walk_memo->goal_arcs.size(), 1u);
        }
        approached_total += eager_approached;
        ++walks;
      }
    }
  }
  // Several of them end with a new tail (7 of the 24): the candidates' order was exercised.
  EXPECT_EQ(walks, 24);
  EXPECT_GE(approached_total, 5);
}

namespace {

// One plan() of a shipped scene (seed) inside a memo scope of its own, so that the memo's answers
// stay readable after it: the context and the memo (null when the plan failed).
std::pair<std::shared_ptr<planning::PlanningContext>, std::shared_ptr<planning::WalkMemo>>
plannedMemo(const char* scene, std::uint32_t seed) {
  planning::PlanRequest req = sceneRequest(scene);
  const auto ctx = sceneContext(req);
  req.context = ctx;
  req.seed = seed;
  const planning::WalkMemoScope scope(*ctx);
  if (!planning::plan(req).solved) return {ctx, nullptr};
  return {ctx, ctx->walk_memo};
}

}  // namespace

// rampLegFree answers a ramp from the memo under another previous kind whose leg checks the same
// parts (forEachWalkLegPart's during and after kinds), and walkLegFree's parts are memoised for
// any previous kind alike: every leg and ramp the memo holds after three scenes' plans is free
// after each such kind exactly as after its own, asked of the uncached calls.
TEST(WaistRamp, LegsAfterKindsWithTheSamePartsAnswerTheSame) {
  using collision::MotionKind;
  int shared = 0;
  for (const char* scene : {"paper_table1", "low_beam", "narrow_gap"}) {
    const auto [ctx, memo] = plannedMemo(scene, 1);
    ASSERT_TRUE(memo) << scene;
    const planning::ShortWalkLimits& limits = ctx->config.step_limits;
    auto states = [](const std::vector<double>& v, std::size_t head) {
      const std::size_t n = (v.size() - head) / 2;
      return std::make_pair(planning::GlobalState(v.begin() + head, v.begin() + head + n),
                            planning::GlobalState(v.begin() + head + n, v.end()));
    };
    auto sameParts = [](MotionKind p, MotionKind q, MotionKind kind) {
      return collision::combine(p, kind) == collision::combine(q, kind) &&
             collision::kindAfterTransition(p, kind) == collision::kindAfterTransition(q, kind);
    };
    int checked = 0;
    for (const auto& [key, free] : memo->legs) {
      if (checked >= 150) break;  // enough of them, in the map's order
      const auto [a, b] = states(key.v, 2);
      const MotionKind own = static_cast<MotionKind>(key.v[0]);
      const MotionKind kind = planning::PlanningContext::moveKind(a, b);
      for (MotionKind k : collision::kAllMotionKinds) {
        if (k == own || !sameParts(k, own, kind)) continue;
        EXPECT_EQ(planning::walkLegFree(*ctx, k, a, b, limits, key.v[1]), free) << scene;
        ++shared;
        ++checked;
      }
    }
    for (const auto& [key, free] : memo->ramps) {
      const auto [a, b] = states(key.v, 3);
      const MotionKind own = static_cast<MotionKind>(key.v[0]);
      const MotionKind kind = planning::PlanningContext::moveKind(a, b);
      for (MotionKind k : collision::kAllMotionKinds) {
        if (k == own || !sameParts(k, own, kind)) continue;
        EXPECT_EQ(planning::rampLegFree(*ctx, k, a, b, key.v[1], key.v[2], limits), free) << scene;
        ++shared;
      }
    }
  }
  EXPECT_GT(shared, 100);
}

// One beam over a long lowered leg: one run of pieces blocked at the top height, so
// profiledCrouch leaves the leg as it is (without bisecting its pieces' depths).
TEST(CrouchDepth, LongStretchUnderOneObstacleKept) {
  const World w(beamScene());  // the beam over x in [1.4, 1.6]
  const auto& ctx = w.ctx;
  const auto& limits = ctx->config.step_limits;
  const double nominal = ctx->nominal_waist_height;
  std::vector<PathState> walk = loweredLeg(nominal, 0.6, 3.0, 0.25);
  ASSERT_TRUE(planning::crouchStretchFree(*ctx, walk, 0, walk.size() - 1, limits));
  int profiled = -1;
  const std::vector<PathState> p = planning::profiledCrouch(*ctx, walk, limits, &profiled);
  EXPECT_EQ(profiled, 0);
  EXPECT_TRUE(sameWalk(p, walk));
}

// estimatedStepsShared holds each estimate by the poses' and the slack's bits: every one the
// memo holds after three scenes' plans is estimatedSteps' for them, at any waist height and
// joints (it reads the poses only).
TEST(WaistRamp, SharedStepEstimatesAreTheEstimates) {
  int held = 0;
  for (const char* scene : {"paper_table1", "low_beam", "narrow_gap"}) {
    const auto [ctx, memo] = plannedMemo(scene, 2);
    ASSERT_TRUE(memo) << scene;
    const planning::ShortWalkLimits& limits = ctx->config.step_limits;
    memo->steps.forEach([&](const planning::StepsTable::Key& key, double steps) {
      planning::GlobalState a = ctx->nominalState(key[1], key[2], key[3]);
      planning::GlobalState b = ctx->nominalState(key[4], key[5], key[6]);
      a[planning::kDofZ] -= 0.1;
      EXPECT_EQ(planning::estimatedSteps(a, b, limits, key[0]), steps) << scene;
      ++held;
    });
  }
  EXPECT_GT(held, 20);
}

// walkCrouchedWaistChanges keeps the profile's walk without walking the uniform depth's where
// the profile's stands for no change (none can stand for fewer): the walk comparing both gives.
TEST(CrouchDepth, ProfileWithoutStandingChangesKeptAsComparingBoth) {
  const World w(twoBeamScene(4.6));
  const auto& ctx = w.ctx;
  const auto& limits = ctx->config.step_limits;
  const double nominal = ctx->nominal_waist_height;
  std::vector<PathState> walk = loweredLeg(nominal, 0.6, 3.4, 0.25);
  walk[0].x = -0.6;  // long legs before and after: both changes walkable as ramps
  walk.push_back(walk.back());
  walk.back().x = 4.6;
  auto standing = [](const std::vector<PathState>& p) {
    int n = 0;
    for (std::size_t i = 1; i < p.size(); ++i)
      n += planning::samePose(p[i - 1], p[i]) && std::fabs(p[i].z - p[i - 1].z) > 1e-9;
    return n;
  };
  int profiled = 0;
  const std::vector<PathState> alt = planning::walkWaistChanges(
      *ctx, planning::profiledCrouch(*ctx, walk, limits, &profiled), limits);
  const std::vector<PathState> uniform = planning::walkWaistChanges(*ctx, walk, limits);
  ASSERT_EQ(profiled, 1);
  EXPECT_EQ(standing(alt), 0);
  const std::vector<PathState> chosen = planning::walkCrouchedWaistChanges(*ctx, walk, limits);
  EXPECT_TRUE(sameWalk(chosen, standing(alt) <= standing(uniform) ? alt : uniform));
}
