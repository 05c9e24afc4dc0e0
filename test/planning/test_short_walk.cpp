// The short walk: the arc the planner checks is the arc the walker walks, and the
// post-processed plan is shorter, still checked, and lowers the waist only where it must.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstring>
#include <random>
#include <vector>

#include "humanoid_mldof/collision/map_snapshot.h"
#include "humanoid_mldof/collision/whole_body_checker.h"
#include "humanoid_mldof/common/share_directory.h"
#include "humanoid_mldof/planning/crouch_depth.h"
#include "humanoid_mldof/planning/goal_approach.h"
#include "humanoid_mldof/planning/plan.h"
#include "humanoid_mldof/planning/short_walk.h"
#include "humanoid_mldof/planning/state_space.h"
#include "humanoid_mldof/planning/turn_blend.h"
#include "humanoid_mldof/planning/waist_ramp.h"
#include "humanoid_mldof/planning/walk_memo.h"
#include "humanoid_mldof/walking/footsteps.h"
#include "humanoid_mldof/walking/motion_check.h"
#include "humanoid_mldof/walking/pattern_generator.h"
#include "humanoid_mldof/walking/walk_bound.h"
#include "humanoid_mldof/world/scenario.h"
#include "scene_request.h"

using namespace humanoid_mldof;
using humanoid_mldof::test::sceneContext;
using humanoid_mldof::test::sceneRequest;
using planning::GlobalState;

namespace {

planning::PlanningContextPtr contextFor(const world::Scenario& sc) {
  const auto robot = model::RobotModel::loadDefault();
  const auto map = collision::MapSnapshot::create(world::buildOctree(sc));
  return planning::makePlanningContext(
      robot, map, planning::loadPlannerConfig(planning::defaultPlannerConfigPath()), sc.bounds);
}

world::Scenario emptyScene() {
  world::Scenario sc;
  sc.name = "empty";
  sc.bounds = {-5.0, 5.0, -5.0, 5.0};
  sc.resolution = 0.05;
  sc.start = {0.0, 0.0, 0.0};
  sc.goal = {1.0, 0.0, 0.0};
  world::Box far;  // a map is never empty
  far.size = {0.1, 0.1, 0.1};
  far.center = {4.8, 4.8, 0.05};
  sc.obstacles.push_back(far);
  return sc;
}

// narrow_opening's wall: 2 m high at x = 1.55 with a 0.60 m opening (y in [-0.3, 0.3]); goal
// (3, 0, 0) beyond it.
world::Scenario narrowOpeningScene() {
  world::Scenario sc = emptyScene();
  sc.goal = {3.0, 0.0, 0.0};
  for (double y : {-1.4, 1.4}) {
    world::Box wall;
    wall.size = {0.1, 2.2, 2.0};
    wall.center = {1.55, y, 1.0};
    sc.obstacles.push_back(wall);
  }
  return sc;
}

// A post far from the chord of a turning move, on the arc the walker walks.
world::Scenario postOnArc(const GlobalState& a, const GlobalState& b) {
  world::Scenario sc = emptyScene();
  const GlobalState mid = planning::arcState(a, b, 0.5);
  world::Box post;
  post.size = {0.1, 0.1, 2.0};
  post.center = {mid[planning::kDofX], mid[planning::kDofY], 1.0};
  sc.obstacles.push_back(post);
  return sc;
}

// The figures of the walk `commands` make from the path state `start`.
walking::WalkFigures walkFrom(const walking::WalkCommands& commands,
                              const planning::PathState& start, const model::RobotModel& robot,
                              const walking::WalkingConfig& wc) {
  return walking::walkFigures(commands, {start.x, start.y, start.theta}, start.z, robot, wc);
}

}  // namespace

// The footstep sequencer splits a move into equal sub-moves delta with delta^n = g: every
// base pose it steps through lies on arcState(a, b, k / n).
TEST(Arc, WalkerBasePosesLieOnTheCheckedArc) {
  const auto robot = model::RobotModel::loadDefault();
  const walking::WalkingConfig wc = walking::WalkingConfig::defaults();
  const walking::SolePose off_l = walking::nominalFootOffset(*robot, model::Side::Left);
  const walking::SolePose off_r = walking::nominalFootOffset(*robot, model::Side::Right);
  for (const auto& m : {std::array<double, 3>{1.0, 0.3, M_PI / 2},
                        {0.8, -0.4, -1.2},
                        {0.6, 0.0, 0.7},
                        {0.0, 0.5, 0.4}}) {
    const walking::SolePose start{0.3, -0.2, 0.4};
    const walking::FootstepPlan fp =
        planFootsteps({walking::WalkCommand::move(m[0], m[1], m[2])}, start,
                      robot->halfSittingWaistHeight(), *robot, wc);
    const GlobalState a = {start.x, start.y, start.yaw, 0.6};
    const walking::SolePose end = start.compose({m[0], m[1], m[2]});
    const GlobalState b = {end.x, end.y, end.yaw, 0.6};
    int on_arc = 0;
    for (const walking::Footstep& f : fp.footsteps) {
      if (f.squaring) continue;
      const walking::SolePose base =
          f.to.compose((f.swing == model::Side::Left ? off_l : off_r).inverse());
      double best = 1e9;
      for (int k = 0; k <= 1000; ++k) {
        const GlobalState s = planning::arcState(a, b, k / 1000.0);
        best = std::min(best, std::hypot(s[0] - base.x, s[1] - base.y) +
                                  std::fabs(planning::wrapAngle(s[2] - base.yaw)));
      }
      EXPECT_LT(best, 2e-3) << "move " << m[0] << " " << m[1] << " " << m[2];
      ++on_arc;
    }
    EXPECT_GE(on_arc, 3);
    const GlobalState e = planning::arcState(a, b, 1.0);
    EXPECT_NEAR(e[0], b[0], 1e-9);
    EXPECT_NEAR(e[1], b[1], 1e-9);
    EXPECT_NEAR(planning::wrapAngle(e[2] - b[2]), 0.0, 1e-9);
  }
}

// A 1 m move turning 90 degrees leaves its chord by ~0.2 m: a post on the arc blocks the walk
// although the chord is free, and a post on the chord does not block the arc.
TEST(Arc, CheckFollowsTheArcNotTheChord) {
  const double z = 0.6;
  const GlobalState a = {0.0, 0.0, 0.0, z}, b = {1.0, 1.0, M_PI / 2, z};
  {
    const auto ctx = contextFor(postOnArc(a, b));
    GlobalState a2 = a, b2 = b;
    a2[3] = b2[3] = ctx->nominal_waist_height;
    EXPECT_FALSE(ctx->arcMotionFree(a2, b2));
  }
  {
    world::Scenario sc = emptyScene();
    world::Box post;
    post.size = {0.1, 0.1, 2.0};
    post.center = {0.5, 1.5, 1.0};  // on the chord, 0.88 m inside the arc
    sc.obstacles.push_back(post);
    const auto ctx = contextFor(sc);
    GlobalState a2 = {-1.0, 0.0, 0.0, ctx->nominal_waist_height};
    GlobalState b2 = {2.0, 3.0, M_PI / 2, ctx->nominal_waist_height};
    EXPECT_FALSE(ctx->motionFree(a2, b2));  // the chord passes through the post
    // ... while the arc of that move bulges around it.
    const GlobalState m = planning::arcState(a2, b2, 0.5);
    EXPECT_GT(std::hypot(m[0] - 0.5, m[1] - 1.5), 0.8);
    EXPECT_TRUE(ctx->arcMotionFree(a2, b2));
  }
  {
    const auto ctx = contextFor(emptyScene());
    const GlobalState f0 = {0.0, 0.0, 0.0, ctx->nominal_waist_height};
    const GlobalState f1 = {2.0, -1.0, -2.0, ctx->nominal_waist_height};
    EXPECT_TRUE(ctx->arcMotionFree(f0, f1));
  }
}

// A move that flows from a turn: Any (the feet and the base yaw still lag the turn) only over
// its first sub-moves, its own kind beyond. A low block beside the feet that the wider Any check
// refuses (its steps include sidesteps) and the forward check accepts blocks the move near its
// start, not near its end.
TEST(ShortWalk, TransitionCheckedAsAnyOnlyOverItsFirstSubMoves) {
  const double len = 1.5;  // 10 sub-moves at the 0.15 m stride: the transition is the first 0.3 m
  // The 1.5 m forward move from the origin, in an empty scene but for a low block at (along,
  // lateral).
  struct Leg {
    planning::PlanningContextPtr ctx;
    GlobalState a, b;
  };
  auto leg = [&](double along, double lateral) {
    world::Scenario sc = emptyScene();
    world::Box post;
    post.size = {0.1, 0.1, 0.1};
    post.center = {along, lateral, 0.05};
    sc.obstacles.push_back(post);
    Leg l{contextFor(sc), {}, {}};
    l.a = {0.0, 0.0, 0.0, l.ctx->nominal_waist_height};
    l.b = l.a;
    l.b[planning::kDofX] = len;
    return l;
  };
  double lateral = -1.0;
  for (double d = 0.15; d <= 0.60 && lateral < 0.0; d += 0.01) {
    const Leg l = leg(0.8 * len, d);
    if (l.ctx->arcMotionFree(l.a, l.b, collision::MotionKind::Forward) &&
        !l.ctx->arcMotionFree(l.a, l.b, collision::MotionKind::Any))
      lateral = d;
  }
  ASSERT_GT(lateral, 0.0) << "no offset that Any refuses and Forward accepts";
  const Leg late = leg(0.8 * len, lateral);  // the block beside the move's end
  EXPECT_TRUE(planning::walkLegFree(*late.ctx, collision::MotionKind::Turn, late.a, late.b));
  EXPECT_TRUE(planning::walkLegFree(*late.ctx, collision::MotionKind::Forward, late.a, late.b));
  const Leg early = leg(0.1 * len, lateral);  // ... beside its start, inside the transition
  EXPECT_FALSE(planning::walkLegFree(*early.ctx, collision::MotionKind::Turn, early.a, early.b));
  EXPECT_TRUE(planning::walkLegFree(*early.ctx, collision::MotionKind::Forward, early.a, early.b));
  // From standing: no transition.
  EXPECT_TRUE(planning::walkLegFree(*early.ctx, collision::MotionKind::Waist, early.a, early.b));
}

// The paper's scene: far fewer commands than the tree's inputs, each checked as walked, the
// waist lowered only for moves that are not free at the nominal height.
TEST(ShortWalk, PaperScenePostProcessed) {
  planning::PlanRequest req;
  req.scenario =
      world::loadScenario(common::shareDirectory() + "/config/scenarios/paper_table1.yaml");
  req.config = planning::loadPlannerConfig(planning::defaultPlannerConfigPath());
  ASSERT_TRUE(req.config.shortcut) << "post-processing is on by default";
  req.config.waist_change_while_walking = false;  // shortenWalk's own walk (ramps: below)
  const auto robot = model::RobotModel::loadDefault();
  req.robot = robot;
  req.map = collision::MapSnapshot::create(world::buildOctree(req.scenario));
  const auto ctx = planning::makePlanningContext(robot, req.map, req.config, req.scenario.bounds);
  const walking::WalkingConfig wc =
      walking::WalkingConfig::load(walking::WalkingConfig::defaultPath());
  for (std::uint32_t seed : {1u, 2u, 3u, 4u}) {
    req.seed = seed;
    const planning::PlanResult r = planning::plan(req);
    ASSERT_TRUE(r.solved) << r.error;
    ASSERT_FALSE(r.tree_path.empty());
    EXPECT_LT(r.path.size(), r.tree_path.size());
    bool lowered = false, needed = false;
    // Each move is walked right after the move before it in one walking segment (a waist change
    // stops the walk): checked with the kind that covers both over the transition.
    collision::MotionKind last = collision::MotionKind::Waist;
    // The move before, across waist changes: raised to the nominal waist, a lowered move would
    // flow from it without the stop.
    collision::MotionKind previous_move = collision::MotionKind::Waist;
    for (std::size_t i = 1; i < r.path.size(); ++i) {
      const GlobalState a = planning::toGlobalState(r.path[i - 1]);
      const GlobalState b = planning::toGlobalState(r.path[i]);
      if (std::fabs(a[3] - b[3]) > 1e-9) {  // standing waist change
        EXPECT_LT(std::hypot(a[0] - b[0], a[1] - b[1]), 1e-9);
        EXPECT_TRUE(ctx->motionFree(a, b, collision::MotionKind::Waist));  // walking stopped
        last = collision::MotionKind::Waist;
        if (b[3] > a[3]) {  // back up: the lowered stretch had a move it needed to be low for
          EXPECT_TRUE(needed) << "seed " << seed << ": lowered where it need not, before " << i;
          needed = false;
        }
        continue;
      }
      EXPECT_TRUE(planning::walkLegFree(*ctx, last, a, b)) << "seed " << seed << " edge " << i;
      if (a[3] < ctx->nominal_waist_height - 1e-9) {
        lowered = true;
        GlobalState an = a, bn = b;
        an[3] = bn[3] = ctx->nominal_waist_height;
        needed = needed || !planning::walkLegFree(*ctx, previous_move, an, bn);
      }
      last = previous_move = planning::PlanningContext::moveKind(a, b);
    }
    EXPECT_TRUE(lowered) << "Obstacle 2 spans the width: the walk must pass under it";
    const walking::WalkFigures f = walkFrom(r.commands, r.path[0], *robot, wc);
    EXPECT_GE(f.duration_s, f.lower_bound_s);
    // Never a longer walk than the tree's own inputs (the same tree: same seed).
    planning::PlanRequest raw_req = req;
    raw_req.config.shortcut = false;
    const planning::PlanResult raw = planning::plan(raw_req);
    ASSERT_TRUE(raw.solved) << raw.error;
    const walking::WalkFigures fr = walkFrom(raw.commands, r.path[0], *robot, wc);
    EXPECT_LE(f.duration_s, fr.duration_s) << "seed " << seed;
    EXPECT_LT(r.commands.size(), raw.commands.size()) << "seed " << seed;
  }
}

// Waist changes walked (waist_change_while_walking, on by default): on the paper's scene and
// the low beam the waist goes down and up while walking (Moves with dz), each ramp's leg free
// at every height it spans (rampLegFree), and the walk is shorter than with the stops.
TEST(WaistRamp, BeamScenesWalkTheirWaistChanges) {
  const auto robot = model::RobotModel::loadDefault();
  const walking::WalkingConfig wc =
      walking::WalkingConfig::load(walking::WalkingConfig::defaultPath());
  for (const char* name : {"paper_table1", "low_beam"}) {
    planning::PlanRequest req;
    req.scenario = world::loadScenario(common::shareDirectory() + "/config/scenarios/" +
                                       std::string(name) + ".yaml");
    req.config = planning::loadPlannerConfig(planning::defaultPlannerConfigPath());
    ASSERT_TRUE(req.config.waist_change_while_walking) << "on by default";
    req.robot = robot;
    req.map = collision::MapSnapshot::create(world::buildOctree(req.scenario));
    req.planner = "multilevel-connect";
    req.time_limit_s = 5.0;
    const auto ctx = planning::makePlanningContext(robot, req.map, req.config, req.scenario.bounds);
    int ramps = 0, standing = 0;
    double ramp_walk = 0.0, stop_walk = 0.0;  // [s] over the seeds
    for (std::uint32_t seed : {1u, 2u, 3u}) {
      SCOPED_TRACE(std::string(name) + " seed " + std::to_string(seed));
      req.seed = seed;
      const planning::PlanResult r = planning::plan(req);
      ASSERT_TRUE(r.solved) << r.error;
      for (const auto& c : r.commands) {
        ramps += c.type == walking::WalkCommand::Type::Move && c.dz != 0.0;
        standing += c.type == walking::WalkCommand::Type::WaistHeight;
      }
      collision::MotionKind last = collision::MotionKind::Waist;
      for (std::size_t i = 1; i < r.path.size(); ++i) {
        const GlobalState a = planning::toGlobalState(r.path[i - 1]);
        const GlobalState b = planning::toGlobalState(r.path[i]);
        const bool moves = std::hypot(a[0] - b[0], a[1] - b[1]) > 1e-9 ||
                           std::fabs(planning::wrapAngle(a[2] - b[2])) > 1e-9;
        if (!moves) {
          last = collision::MotionKind::Waist;
          continue;
        }
        EXPECT_TRUE(planning::rampLegFree(*ctx, last, a, b, std::min(a[3], b[3]),
                                          std::max(a[3], b[3]), req.config.step_limits))
            << "edge " << i;
        last = planning::PlanningContext::moveKind(a, b);
      }
      const walking::WalkFigures f = walkFrom(r.commands, r.path[0], *robot, wc);
      EXPECT_GE(f.duration_s + 1e-9, f.lower_bound_s);
      planning::PlanRequest stop_req = req;
      stop_req.config.waist_change_while_walking = false;
      const planning::PlanResult stop = planning::plan(stop_req);
      ASSERT_TRUE(stop.solved) << stop.error;
      const walking::WalkFigures fs = walkFrom(stop.commands, r.path[0], *robot, wc);
      EXPECT_LE(f.duration_s, fs.duration_s);
      ramp_walk += f.duration_s;
      stop_walk += fs.duration_s;
    }
    EXPECT_LT(ramp_walk + 5.0, stop_walk) << name;
    EXPECT_GE(ramps, 3) << name;  // down and up on most seeds
    EXPECT_LT(standing, ramps) << name;
  }
}

// shortenWalk's lazy programme probes a chain's legs before it checks them in full
// (arcProbesFree): a leg whose probes fail is blocked, and one whose probes passed is checked
// in full without them (probed) with the same answer; on random arcs in the cluttered room,
// both answers and probe failures coming up.
TEST(Arc, ProbesFailOnlyBlockedArcsAndProbedChecksAnswerTheSame) {
  const world::Scenario sc =
      world::loadScenario(common::shareDirectory() + "/config/scenarios/cluttered_room.yaml");
  const auto ctx = contextFor(sc);
  const double z = ctx->nominal_waist_height;
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> px(sc.bounds.x_min, sc.bounds.x_max),
      py(sc.bounds.y_min, sc.bounds.y_max), heading(-M_PI, M_PI), len(0.05, 1.5), turn(-1.0, 1.0);
  const collision::MotionKind kinds[] = {collision::MotionKind::Forward,
                                         collision::MotionKind::Turn, collision::MotionKind::Any};
  int free = 0, blocked = 0, probe_failed = 0;
  for (int i = 0; i < 300; ++i) {
    const GlobalState a = {px(rng), py(rng), heading(rng), z};
    const double l = len(rng);
    const GlobalState b = {a[0] + l * std::cos(a[2]), a[1] + l * std::sin(a[2]),
                           planning::wrapAngle(a[2] + turn(rng)), z};
    const collision::MotionKind kind = kinds[i % 3];
    const bool full = ctx->arcMotionFree(a, b, kind);
    if (!ctx->arcProbesFree(a, b, kind)) {
      EXPECT_FALSE(full) << "arc " << i;
      ++probe_failed;
    } else {
      EXPECT_EQ(ctx->arcMotionFree(a, b, kind, 0.0, true), full) << "arc " << i;
    }
    (full ? free : blocked) += 1;
  }
  EXPECT_GE(free, 20);
  EXPECT_GE(blocked - probe_failed, 10) << "blocked arcs whose probes pass";
  EXPECT_GE(probe_failed, 20);
}

// rampLegFree checks the heights below the top together (arcMotionFreeOverHeights): where they
// have room one check covers several of them, and the answer is each height's arcMotionFree
// (with half the gap of clearance), on legs near and under the low beam, turning or not, both
// answers coming up.
TEST(WaistRamp, HeightsCheckedTogetherAnswerAsEachHeight) {
  const world::Scenario sc =
      world::loadScenario(common::shareDirectory() + "/config/scenarios/low_beam.yaml");
  const auto ctx = contextFor(sc);
  const double nominal = ctx->nominal_waist_height;
  const double lowest = ctx->robot->minWaistHeight();
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> x0(0.2, 1.9), len(0.05, 0.7), side(-0.3, 0.3),
      turn(-0.6, 0.6), frac(0.0, 1.0);
  int free = 0, blocked = 0;
  std::uint64_t checks_each = 0, checks_together = 0;
  const collision::MotionKind kinds[] = {collision::MotionKind::Forward,
                                         collision::MotionKind::Turn, collision::MotionKind::Any};
  for (int i = 0; i < 150; ++i) {
    const double x = x0(rng), th = turn(rng);
    GlobalState a = {x, side(rng), 0.5 * th, nominal}, b = a;
    const double l = len(rng);
    b[0] += l * std::cos(a[2]);
    b[1] += l * std::sin(a[2]);
    b[2] = th;
    const double z_lo = lowest + (nominal - lowest) * 0.5 * frac(rng);
    const double f = frac(rng);
    const double z_hi = z_lo + (nominal - z_lo) * f * f;
    const double step = ctx->config.check_step_m;
    const int n = std::max(1, static_cast<int>(std::ceil((z_hi - z_lo) / step - 1e-9)));
    const double gap = (z_hi - z_lo) / n;
    const collision::MotionKind kind = kinds[i % 3];
    const std::uint64_t c0 = ctx->checker->collisionChecks();
    bool each = true;
    for (int k = 0; k < n && each; ++k) {
      GlobalState ak = a, bk = b;
      ak[3] = bk[3] = z_lo + k * gap;
      each = ctx->arcMotionFree(ak, bk, kind, 0.5 * gap);
    }
    const std::uint64_t c1 = ctx->checker->collisionChecks();
    EXPECT_EQ(ctx->arcMotionFreeOverHeights(a, b, kind, z_lo, gap, n), each)
        << "leg " << i << " x " << x << " z " << z_lo << ".." << z_hi;
    if (each) {
      ++free;
      checks_each += c1 - c0;
      checks_together += ctx->checker->collisionChecks() - c1;
    } else {
      ++blocked;
    }
  }
  EXPECT_GE(free, 20);
  EXPECT_GE(blocked, 20);
  EXPECT_LT(2 * checks_together, checks_each) << "free ramps: fewer checks";
}

// The bound is a bound: a straight walk at the walker's longest stride is not faster, and no
// slower than 1.5 times it.
TEST(WalkBound, StraightWalkAtMaxStride) {
  const auto robot = model::RobotModel::loadDefault();
  const walking::WalkingConfig wc = walking::WalkingConfig::defaults();
  for (double d : {0.15, 0.6, 1.5, 3.0}) {
    const walking::WalkFigures f =
        walking::walkFigures({walking::WalkCommand::move(d, 0.0, 0.0)}, {0, 0, 0},
                             robot->halfSittingWaistHeight(), *robot, wc);
    EXPECT_GE(f.duration_s + 1e-9, f.lower_bound_s) << d;
    EXPECT_LE(f.duration_s, 1.5 * f.lower_bound_s) << d;
  }
  const walking::WalkFigures w = walking::walkFigures(
      {walking::WalkCommand::waist(-0.15), walking::WalkCommand::move(1.0, 0, 0),
       walking::WalkCommand::waist(0.15)},
      {0, 0, 0}, robot->halfSittingWaistHeight(), *robot, wc);
  EXPECT_GE(w.duration_s + 1e-9, w.lower_bound_s);
  // The walker can change the waist while walking: over a 1 m walk the two ramps fit in its
  // steps; over 0.3 m they need more steps than the distance.
  EXPECT_GE(w.lower_bound_s, walking::walkDurationLowerBound({0, 0, 0}, {1, 0, 0}, 0.0, wc));
  EXPECT_GT(walking::walkDurationLowerBound({0, 0, 0}, {0.3, 0, 0}, 0.15, wc),
            walking::walkDurationLowerBound({0, 0, 0}, {0.3, 0, 0}, 0.0, wc));
}

// The footstep estimate the short walk chooses its legs by is what the walker takes: straight,
// diagonal within and beyond the stance's slack, sideways, turns in place and circular arcs
// exactly; two arcs that turn little as they crab not below it (arcs that turn more as they
// crab can be counted short: short_walk.h).
TEST(ShortWalk, FootstepEstimateMatchesTheSequencer) {
  const auto robot = model::RobotModel::loadDefault();
  const walking::WalkingConfig wc = walking::WalkingConfig::defaults();
  const planning::ShortWalkLimits limits;  // config/walking.yaml's, as WalkingConfig's defaults
  const double slack = planning::stanceSlack(*robot, limits);
  EXPECT_NEAR(slack, 0.03, 1e-6);  // 2 x 0.095 m nominal, 0.16 m minimum separation
  // A circular arc of length s turning th (tangent to the start heading).
  auto arc = [](double s, double th_deg) {
    const double th = th_deg * M_PI / 180.0, r = s / th;
    return std::array<double, 3>{r * std::sin(th), r * (1.0 - std::cos(th)), th};
  };
  struct Move {
    std::array<double, 3> m;
    bool exact;
  };
  const std::vector<Move> moves = {{{1.5, 0.0, 0.0}, true},
                                   {{0.9, 0.1, 0.0}, true},
                                   {{0.9, 0.18, 0.0}, true},
                                   {{0.9, 0.19, 0.0}, true},
                                   {{0.9, -0.3, 0.0}, true},
                                   {{0.0, 0.3, 0.0}, true},
                                   // sidesteps and diagonal lateral moves (the uneven
                                   // alternation, footsteps.h), one held to the bound's stride
                                   {{0.0, 0.95, 0.0}, true},
                                   {{0.0, -0.5, 0.0}, true},
                                   {{0.3, 0.2, 0.0}, true},
                                   {{0.2, -0.3, 0.0}, true},
                                   {{-0.1, 0.4, 0.0}, true},
                                   {{1.29, 0.516, 0.0}, true},
                                   {{0.3, 0.3, 0.5}, true},
                                   {{-0.3, 0.0, 0.0}, true},
                                   {{0.0, 0.0, M_PI / 2}, true},
                                   {{0.0, 0.0, -M_PI / 4}, true},
                                   {arc(0.9, 90.0), true},
                                   {arc(1.5, 60.0), true},
                                   {arc(0.45, -45.0), true},
                                   {{0.9, 0.0, 20 * M_PI / 180}, true},
                                   {{0.9, 0.0, M_PI / 4}, false},
                                   {{1.5, 0.0, M_PI / 6}, false}};
  for (const Move& mv : moves) {
    const auto& [dx, dy, dth] = mv.m;
    const int steps = walking::walkFigures({walking::WalkCommand::move(dx, dy, dth)}, {0, 0, 0},
                                           robot->halfSittingWaistHeight(), *robot, wc)
                          .steps;
    const double est = planning::estimatedSteps({0, 0, 0, 0.6}, {dx, dy, dth, 0.6}, limits, slack);
    if (mv.exact)
      EXPECT_EQ(est, steps) << dx << " " << dy << " " << dth;
    else
      EXPECT_GE(est, steps) << dx << " " << dy << " " << dth;
  }
}

namespace {

// A beam across the way with its underside at 1.40 m (the paper's Obstacle 2: the head passes
// under it only with the waist lowered), centred at x.
world::Box beamAt(double x) {
  world::Box beam;
  beam.size = {0.1, 6.0, 0.2};
  beam.center = {x, 0.0, 1.5};
  return beam;
}

// A tree path straight along x in 0.05 m moves at the nominal waist, lowered by `drop` (a
// standing change) over [x0, x1) and [x2, x3).
std::vector<planning::PathState> twoDips(double nominal, double drop, double x0, double x1,
                                         double x2, double x3, double length) {
  std::vector<planning::PathState> path;
  planning::PathState p;
  p.z = nominal;
  path.push_back(p);
  for (int i = 1; i * 0.05 <= length + 1e-9; ++i) {
    const double x = path.back().x;
    const double z = (x >= x0 - 1e-9 && x < x1 - 1e-9) || (x >= x2 - 1e-9 && x < x3 - 1e-9)
                         ? nominal - drop
                         : nominal;
    if (std::fabs(z - path.back().z) > 1e-9) {
      p = path.back();
      p.z = z;
      path.push_back(p);
    }
    p = path.back();
    p.x = i * 0.05;
    path.push_back(p);
  }
  if (std::fabs(path.back().z - nominal) > 1e-9) {
    p = path.back();
    p.z = nominal;
    path.push_back(p);
  }
  return path;
}

// The standing waist changes of a short walk, each leg checked as walked (with the leg before).
int waistChanges(const planning::PlanningContext& ctx, const std::vector<planning::PathState>& w) {
  int changes = 0;
  collision::MotionKind last = collision::MotionKind::Waist;
  for (std::size_t i = 1; i < w.size(); ++i) {
    const GlobalState a = planning::toGlobalState(w[i - 1]);
    const GlobalState b = planning::toGlobalState(w[i]);
    if (std::fabs(a[3] - b[3]) > 1e-9) {
      EXPECT_LT(std::hypot(a[0] - b[0], a[1] - b[1]), 1e-9) << "the waist changes standing";
      EXPECT_TRUE(ctx.motionFree(a, b, collision::MotionKind::Waist));
      ++changes;
      last = collision::MotionKind::Waist;
      continue;
    }
    EXPECT_TRUE(planning::walkLegFree(ctx, last, a, b)) << "leg " << i;
    last = planning::PlanningContext::moveKind(a, b);
  }
  return changes;
}

}  // namespace

// Two beams 1.6 m apart, each passed lowered, with a long nominal stretch between them (longer
// than the gaps fillShortGaps fills): the walk stays low across it, one change down and one up
// instead of two of each, because the moves between are free lowered and a stop costs more
// than nothing. With a block beside the way that the lowered hands would hit (and the nominal
// ones clear), the stretch between is walked upright again: two dips.
TEST(ShortWalk, LoweredStretchesJoinedWhereFreeLow) {
  const double drop = 0.2;
  world::Scenario sc = emptyScene();
  sc.goal = {3.6, 0.0, 0.0};
  sc.obstacles.push_back(beamAt(1.0));
  sc.obstacles.push_back(beamAt(2.6));
  const auto ctx = contextFor(sc);
  const double nominal = ctx->nominal_waist_height;
  const auto path = twoDips(nominal, drop, 0.5, 1.5, 2.1, 3.1, 3.6);
  const auto walk = planning::shortenWalk(*ctx, path, ctx->config.step_limits);
  ASSERT_GE(walk.size(), 2u);
  EXPECT_NEAR(walk.back().x, 3.6, 1e-9);
  EXPECT_EQ(waistChanges(*ctx, walk), 2) << "one lowered stretch under both beams";

  // A box on the floor beside x = 1.8, as high as blocks the lowered hands but not the nominal
  // ones (found by a scan, so the case cannot be vacuous).
  const GlobalState a = {1.6, 0.0, 0.0, nominal}, b = {2.0, 0.0, 0.0, nominal};
  GlobalState al = a, bl = b;
  al[3] = bl[3] = nominal - drop;
  auto boxAt = [](double d, double h) {
    world::Box box;
    box.size = {0.2, 0.1, h};
    box.center = {1.8, d, 0.5 * h};
    return box;
  };
  double lateral = -1.0, height = -1.0;
  for (double d = 0.36; d <= 0.47 && lateral < 0.0; d += 0.02)
    for (double h = 0.4; h <= 1.0 && lateral < 0.0; h += 0.05) {
      world::Scenario s2 = sc;
      s2.obstacles.push_back(boxAt(d, h));
      const auto c2 = contextFor(s2);
      const bool nom = c2->arcMotionFree(a, b, collision::MotionKind::Forward);
      const bool low = c2->arcMotionFree(al, bl, collision::MotionKind::Forward);
      if (!nom) break;
      if (!low) {
        lateral = d;
        height = h;
      }
    }
  ASSERT_GT(lateral, 0.0) << "no block that the lowered body hits and the nominal one clears";
  world::Scenario blocked = sc;
  blocked.obstacles.push_back(boxAt(lateral, height));
  const auto ctx2 = contextFor(blocked);
  const auto walk2 = planning::shortenWalk(*ctx2, path, ctx2->config.step_limits);
  ASSERT_GE(walk2.size(), 2u);
  EXPECT_NEAR(walk2.back().x, 3.6, 1e-9);
  EXPECT_EQ(waistChanges(*ctx2, walk2), 4) << "two dips: the stretch between is not free low";
}

// A wall with an opening narrower than the robot is wide (narrow_opening's), and a walk that
// turns at the start and sidesteps all 3 m: the tree's poses give the programme nothing to turn
// at, so its first pass keeps the sidestep; cut into pieces, the sidestep gives it the poses to
// walk forward to, so only the opening and its approaches are crossed sideways.
TEST(ShortWalk, LongSidestepWalkedForwardWhereFree) {
  const world::Scenario sc = narrowOpeningScene();
  const auto ctx = contextFor(sc);
  const double z = ctx->nominal_waist_height;
  // Facing forward the opening is blocked, so the crossing must be sideways (not vacuous).
  ASSERT_FALSE(
      ctx->arcMotionFree({1.0, 0.0, 0.0, z}, {2.1, 0.0, 0.0, z}, collision::MotionKind::Forward));
  // The tree's way: 0.1 m forward and back (which the first pass drops, so it finds a shorter
  // walk), the turn, the sidestep, the turn back.
  std::vector<planning::PathState> path(6);
  for (auto& p : path) p.z = z;
  path[1].x = 0.1;
  path[3].theta = path[4].theta = -M_PI / 2;
  path[4].x = path[5].x = 3.0;
  const auto walk = planning::shortenWalk(*ctx, path, ctx->config.step_limits);
  ASSERT_GE(walk.size(), 2u);
  EXPECT_NEAR(walk.back().x, 3.0, 1e-9);
  EXPECT_NEAR(walk.back().y, 0.0, 1e-9);
  EXPECT_NEAR(std::fabs(planning::wrapAngle(walk.back().theta)), 0.0, 1e-9);
  EXPECT_EQ(waistChanges(*ctx, walk), 0);  // every leg walkLegFree as walked
  double sideways = 0.0, forward = 0.0;
  for (std::size_t i = 1; i < walk.size(); ++i) {
    const double ex = walk[i].x - walk[i - 1].x, ey = walk[i].y - walk[i - 1].y;
    const double c = std::cos(walk[i - 1].theta), s = std::sin(walk[i - 1].theta);
    sideways += std::fabs(-s * ex + c * ey);
    forward += std::fabs(c * ex + s * ey);
  }
  // Found: forward 2.0 m, sideways 1.0 m (the turns keep clear of the wall); 3 m sideways before
  // the pieces, 1.5 m when the second pass tried only every other piece as an end.
  EXPECT_LE(sideways, 1.0 + 1e-6) << "the sidestep is cut short";
  EXPECT_GE(forward, 2.0 - 1e-6) << "the rest is walked forward";
}

// narrow_opening's wall, and a tree path that walks up to it, lowers its waist 5 cm standing for
// the turn to face sideways, stands up, sidesteps through the opening, turns back and walks on
// (as the tree does there). The turn is free from standing at the nominal waist but not flowing
// from the forward walk (the envelope of a change of kind reaches farther): the dip is only the
// stop. The walk makes no such stops: it turns where it can go on without one, so it has no
// waist change at all, and executed, it is free frame by frame and faster than the tree's walk
// with the turn stood at nominal between two stops.
TEST(ShortWalk, DipThatOnlyStopsTheWalkRaised) {
  const world::Scenario sc = narrowOpeningScene();
  const auto ctx = contextFor(sc);
  const auto& limits = ctx->config.step_limits;
  const double z = ctx->nominal_waist_height;
  const double x_turn = 1.2, x_back = 2.0;
  // Not vacuous: at x_turn the turn is free standing and blocked flowing from the forward walk.
  const GlobalState t0 = {x_turn, 0.0, 0.0, z}, t1 = {x_turn, 0.0, M_PI / 2, z};
  ASSERT_TRUE(planning::walkLegFree(*ctx, collision::MotionKind::Waist, t0, t1, limits));
  ASSERT_FALSE(planning::walkLegFree(*ctx, collision::MotionKind::Forward, t0, t1, limits));
  std::vector<planning::PathState> path;
  planning::PathState p;
  p.z = z;
  path.push_back(p);
  auto go = [&](double dx, double dtheta, int n) {
    for (int i = 0; i < n; ++i) {
      p.x += dx;
      p.theta = planning::wrapAngle(p.theta + dtheta);
      path.push_back(p);
    }
  };
  auto waist = [&](double dz) {
    p.z += dz;
    path.push_back(p);
  };
  const double deg10 = 10.0 * M_PI / 180.0;
  go(0.05, 0.0, static_cast<int>(std::lround(x_turn / 0.05)));
  waist(-0.05);
  go(0.0, deg10, 9);
  waist(0.05);
  go(0.05, 0.0, static_cast<int>(std::lround((x_back - x_turn) / 0.05)));  // sideways
  go(0.0, -deg10, 9);
  go(0.05, 0.0, static_cast<int>(std::lround((3.0 - x_back) / 0.05)));
  p.theta = 0.0;
  path.back().theta = 0.0;
  const auto walk = planning::shortenWalk(*ctx, path, limits);
  ASSERT_GE(walk.size(), 2u);
  EXPECT_NEAR(walk.back().x, 3.0, 1e-9);
  EXPECT_NEAR(walk.back().y, 0.0, 1e-9);
  EXPECT_EQ(waistChanges(*ctx, walk), 0) << "no stops";  // every leg walkLegFree as walked

  const auto robot = model::RobotModel::loadDefault();
  const walking::WalkingConfig wc =
      walking::WalkingConfig::load(walking::WalkingConfig::defaultPath());
  walking::WalkCommands commands;
  for (std::size_t i = 1; i < walk.size(); ++i)
    for (const walking::WalkCommand& c : planning::relativeCommands(walk[i - 1], walk[i], {}))
      commands.push_back(c);
  commands = planning::mergeCommands(commands);
  walking::PatternGenerator generator(robot, wc);
  collision::WholeBodyChecker checker(robot, ctx->map);
  const walking::WalkResult r = generator.walk(commands, {0.0, 0.0, 0.0}, z);
  const auto hit = walking::checkMotion(checker, r.motion);
  EXPECT_FALSE(hit) << hit->link << " at " << hit->time_s << " s";
  EXPECT_EQ(r.motion.joint_limit_violations, 0);
  // The tree's walk, its dip stood at the nominal waist between two stops (1 cm down and up:
  // the walker stops for any waist change).
  const walking::WalkCommands stopped = {walking::WalkCommand::move(x_turn, 0.0, 0.0),
                                         walking::WalkCommand::waist(-0.01),
                                         walking::WalkCommand::move(0.0, 0.0, M_PI / 2),
                                         walking::WalkCommand::waist(0.01),
                                         walking::WalkCommand::move(0.0, -(x_back - x_turn), 0.0),
                                         walking::WalkCommand::move(0.0, 0.0, -M_PI / 2),
                                         walking::WalkCommand::move(3.0 - x_back, 0.0, 0.0)};
  const walking::WalkResult s = generator.walk(stopped, {0.0, 0.0, 0.0}, z);
  EXPECT_LT(r.motion.duration(), s.motion.duration());
}

// narrow_opening again, and a walk that sidesteps through the opening at -105 deg and then
// walks on to the goal in one arc that turns 105 deg while it crabs 1 m sideways (narrow_opening
// seed 6's: turning in place where the sidestep ends is not free flowing from it, that close to
// the wall): the walker takes 26 steps for that arc, 15 for a turn in place and a forward walk.
// The second pass cuts such a slow arc (one that crabs far) into pieces along it, as it cuts a
// sidestep: the walk sidesteps a little farther along it, turns there and walks forward. Every
// leg checked as walked, and executed the walk is free frame by frame and faster.
TEST(ShortWalk, CrabbingArcCutIntoPieces) {
  const world::Scenario sc = narrowOpeningScene();
  const auto ctx = contextFor(sc);
  const auto& limits = ctx->config.step_limits;
  const double z = ctx->nominal_waist_height;
  const double side = -105.0 * M_PI / 180.0, length = 1.0833;
  // The tree's way: 0.1 m forward and back (which the first pass drops, so it finds a shorter
  // walk), a circular arc to where the sidestep begins, the turn, the sidestep to (1.95, 0),
  // the arc to the goal.
  std::vector<planning::PathState> path(7);
  for (auto& p : path) p.z = z;
  path[1].x = 0.1;
  path[3].x = path[4].x = 1.95 + length * std::sin(side);
  path[3].y = path[4].y = -length * std::cos(side);
  path[3].theta = 2.0 * std::atan2(path[3].y, path[3].x);
  path[4].theta = path[5].theta = side;
  path[5].x = 1.95;
  path[6].x = 3.0;
  // Not vacuous: the turn in place where the sidestep ends is blocked flowing from it.
  const GlobalState s0 = {1.95, 0.0, side, z}, s1 = {1.95, 0.0, 0.0, z};
  ASSERT_FALSE(planning::walkLegFree(*ctx, collision::MotionKind::Sideways, s0, s1, limits));
  ASSERT_GE(std::fabs(planning::arcCrab(path[5], path[6])), 0.2);
  const auto walk = planning::shortenWalk(*ctx, path, limits);
  ASSERT_GE(walk.size(), 2u);
  EXPECT_NEAR(walk.back().x, 3.0, 1e-9);
  EXPECT_EQ(waistChanges(*ctx, walk), 0);          // every leg walkLegFree as walked
  for (std::size_t i = 1; i < walk.size(); ++i) {  // no arc that turns and crabs far
    if (std::fabs(planning::wrapAngle(walk[i].theta - walk[i - 1].theta)) > 1e-9) {
      EXPECT_LT(std::fabs(planning::arcCrab(walk[i - 1], walk[i])), 0.2) << "leg " << i;
    }
  }

  const auto robot = model::RobotModel::loadDefault();
  const walking::WalkingConfig wc =
      walking::WalkingConfig::load(walking::WalkingConfig::defaultPath());
  walking::PatternGenerator generator(robot, wc);
  collision::WholeBodyChecker checker(robot, ctx->map);
  auto executed = [&](const std::vector<planning::PathState>& w) {
    walking::WalkCommands commands;
    for (std::size_t i = 1; i < w.size(); ++i)
      for (const walking::WalkCommand& c : planning::relativeCommands(w[i - 1], w[i], {}))
        commands.push_back(c);
    const walking::WalkResult r = generator.walk(planning::mergeCommands(commands), {0, 0, 0}, z);
    const auto hit = walking::checkMotion(checker, r.motion);
    EXPECT_FALSE(hit) << hit->link << " at " << hit->time_s << " s";
    EXPECT_EQ(r.motion.joint_limit_violations, 0);
    return r.motion.duration();
  };
  // Found: 55.2 s, 61.6 s with the arc (narrow_opening seed 6's walk before).
  EXPECT_LT(executed(walk), executed({path[0], path[3], path[4], path[5], path[6]}));
}

namespace {

// plan()'s post-processing of a tree path (short_walk.h ... waist_ramp.h), in its order.
std::vector<planning::PathState> postProcessed(const planning::PlanningContext& ctx,
                                               const std::vector<planning::PathState>& tree) {
  const planning::ShortWalkLimits& l = ctx.config.step_limits;
  std::vector<planning::PathState> w =
      planning::shortenWalk(ctx, planning::mergeCollinearMoves(tree, 0.6), l);
  w = planning::shallowestCrouch(ctx, w, l);
  w = planning::approachGoal(ctx, w, l);
  w = planning::blendTurns(ctx, w, l);
  return planning::walkCrouchedWaistChanges(ctx, w, l);
}

bool sameBits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

// The same state bit for bit (pose, waist, joints, level).
bool sameStateBits(const planning::PathState& a, const planning::PathState& b) {
  return sameBits(a.x, b.x) && sameBits(a.y, b.y) && sameBits(a.theta, b.theta) &&
         sameBits(a.z, b.z) && a.joints == b.joints && a.level == b.level;
}

// The plan request of config/scenarios/<scene>.yaml with the default planner config.
}  // namespace

// The per-plan memo (walk_memo.h) answers as the checks it saves: the post-processing of the
// tree's paths of three scenes gives the same walks bit for bit with it as without, with fewer
// collision checks, and every answer it holds is the uncached call's.
TEST(WalkMemo, SameWalksAndAnswersAsWithout) {
  std::uint64_t checks_without = 0, checks_with = 0;
  for (const char* scene : {"paper_table1", "low_beam", "narrow_gap"}) {
    planning::PlanRequest req = sceneRequest(scene);
    const auto ctx = sceneContext(req);
    const planning::ShortWalkLimits& limits = ctx->config.step_limits;
    for (std::uint32_t seed : {1u, 2u}) {
      req.seed = seed;
      const planning::PlanResult r = planning::plan(req);
      ASSERT_TRUE(r.solved) << scene << " seed " << seed << ": " << r.error;
      std::uint64_t c0 = ctx->checker->collisionChecks();
      const std::vector<planning::PathState> without = postProcessed(*ctx, r.tree_path);
      std::uint64_t c1 = ctx->checker->collisionChecks();
      checks_without += c1 - c0;
      const planning::WalkMemoScope scope(*ctx);
      const std::vector<planning::PathState> with = postProcessed(*ctx, r.tree_path);
      checks_with += ctx->checker->collisionChecks() - c1;
      ASSERT_EQ(with.size(), without.size()) << scene << " seed " << seed;
      for (std::size_t i = 0; i < with.size(); ++i) {
        EXPECT_TRUE(sameStateBits(with[i], without[i]))
            << scene << " seed " << seed << " state " << i;
      }
      // Every answer held, asked again of the uncached calls.
      const std::shared_ptr<planning::WalkMemo> memo = ctx->walk_memo;
      ASSERT_TRUE(memo);
      EXPECT_FALSE(memo->legs.empty());
      ctx->walk_memo.reset();
      auto states = [](const std::vector<double>& v, std::size_t head) {
        const std::size_t n = (v.size() - head) / 2;
        return std::make_pair(GlobalState(v.begin() + head, v.begin() + head + n),
                              GlobalState(v.begin() + head + n, v.end()));
      };
      for (const auto& [key, free] : memo->legs) {
        const auto [a, b] = states(key.v, 2);
        EXPECT_EQ(planning::walkLegFree(*ctx, static_cast<collision::MotionKind>(key.v[0]), a, b,
                                        limits, key.v[1]),
                  free);
      }
      for (const auto& [key, free] : memo->probes) {
        const auto [a, b] = states(key.v, 1);
        EXPECT_EQ(planning::walkLegProbesFree(*ctx, static_cast<collision::MotionKind>(key.v[0]), a,
                                              b, limits),
                  free);
      }
      for (const auto& [key, free] : memo->ramps) {
        const auto [a, b] = states(key.v, 3);
        EXPECT_EQ(planning::rampLegFree(*ctx, static_cast<collision::MotionKind>(key.v[0]), a, b,
                                        key.v[1], key.v[2], limits),
                  free);
      }
      EXPECT_FALSE(memo->arcs.empty());
      for (const auto& [key, free] : memo->arcs) {
        const auto [a, b] = states(key.v, 2);
        EXPECT_EQ(ctx->arcMotionFree(a, b, static_cast<collision::MotionKind>(key.v[0]), key.v[1]),
                  free);
      }
      for (const auto& [key, free] : memo->arc_probes) {
        const auto [a, b] = states(key.v, 1);
        EXPECT_EQ(ctx->arcProbesFree(a, b, static_cast<collision::MotionKind>(key.v[0])), free);
      }
      ctx->walk_memo = memo;  // the scope closes it
    }
  }
  EXPECT_LT(checks_with, checks_without);
}

// One table of footstep estimates per plan: shortenWalk prices its moves in the memo's
// (WalkMemo::steps), where approachGoal, the turn blends and the waist ramps find them; every
// estimate it holds is estimatedSteps' for its slack and poses.
TEST(WalkMemo, ShortenWalkPricesInTheSharedTable) {
  for (const char* scene : {"paper_table1", "low_beam"}) {
    planning::PlanRequest req = sceneRequest(scene);
    const auto ctx = sceneContext(req);
    const planning::ShortWalkLimits& limits = ctx->config.step_limits;
    req.seed = 1;
    const planning::PlanResult r = planning::plan(req);
    ASSERT_TRUE(r.solved) << scene << ": " << r.error;
    const planning::WalkMemoScope scope(*ctx);
    const std::vector<planning::PathState> walk = planning::shortenWalk(*ctx, r.tree_path, limits);
    const planning::WalkMemo* memo = planning::walkMemo(*ctx, limits);
    ASSERT_TRUE(memo);
    const double slack = planning::stanceSlack(*ctx->robot, limits);
    std::size_t held = 0;
    memo->steps.forEach([&](const planning::StepsTable::Key& k, double steps) {
      EXPECT_EQ(k[0], slack) << scene;
      EXPECT_EQ(planning::estimatedSteps({k[1], k[2], k[3]}, {k[4], k[5], k[6]}, limits, k[0]),
                steps)
          << scene;
      ++held;
    });
    EXPECT_GT(held, 100u) << scene;
    // The walk's own moves are among them: priced again, from the table.
    for (std::size_t i = 1; i < walk.size(); ++i) {
      const GlobalState a = planning::toGlobalState(walk[i - 1]),
                        b = planning::toGlobalState(walk[i]);
      if (planning::samePose(walk[i - 1], walk[i])) continue;
      planning::estimatedStepsShared(*ctx, a, b, limits, slack);
    }
    EXPECT_EQ(memo->steps.size(), held) << scene;
  }
}

// shortenWalk's exact shortcuts (shortWalkShortcuts: estimatedSteps' bounds of a split, the
// search's re-validation against the legs blocked since) only skip work whose answer they prove:
// the footstep estimates of moves of every kind, and the walks of several scenes' tree paths,
// are the same bit for bit without them.
TEST(ShortWalk, ShortcutsChangeNoEstimateAndNoWalk) {
  bool& shortcuts = planning::shortWalkShortcuts();
  ASSERT_TRUE(shortcuts);  // the default
  const planning::ShortWalkLimits limits;
  std::mt19937 rng(13);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  int compared = 0;
  for (int i = 0; i < 20000; ++i) {
    const GlobalState a = {2.0 * u(rng), 2.0 * u(rng), M_PI * u(rng), 0.7};
    GlobalState b = a;
    const double reach = i % 2 ? 0.4 : 2.0;  // within a few strides, and far
    switch (i % 5) {
      case 0:  // any move
        b = {a[0] + reach * u(rng), a[1] + reach * u(rng), M_PI * u(rng), 0.7};
        break;
      case 1:  // a translation (forward, backward, sideways, diagonal)
        b[0] += reach * u(rng);
        b[1] += reach * u(rng);
        break;
      case 2:  // a turn in place
        b[2] = planning::wrapAngle(a[2] + M_PI * u(rng));
        break;
      default: {  // a circular arc (tangent to a's heading), or one that crabs off it
        const double len = reach * std::fabs(u(rng)), turn = 1.5 * u(rng);
        b = planning::arcState(a,
                               {a[0] + len * std::cos(a[2]), a[1] + len * std::sin(a[2]),
                                planning::wrapAngle(a[2] + turn), 0.7},
                               1.0);
        if (i % 5 == 4) b[1] += 0.1 * u(rng);
      }
    }
    shortcuts = false;
    const double without = planning::estimatedSteps(a, b, limits, 0.03);
    shortcuts = true;
    const double with = planning::estimatedSteps(a, b, limits, 0.03);
    EXPECT_EQ(with, without) << i;
    ++compared;
  }
  EXPECT_EQ(compared, 20000);
  int walks = 0;
  for (const char* scene : {"paper_table1", "cluttered_room", "low_beam", "narrow_opening"}) {
    planning::PlanRequest req = sceneRequest(scene);
    const auto ctx = sceneContext(req);
    const planning::ShortWalkLimits& l = ctx->config.step_limits;
    for (std::uint32_t seed : {1u, 2u}) {
      req.seed = seed;
      const planning::PlanResult r = planning::plan(req);
      ASSERT_TRUE(r.solved) << scene << " seed " << seed << ": " << r.error;
      for (const auto& path : {r.tree_path, planning::mergeCollinearMoves(r.tree_path, 0.6)}) {
        shortcuts = false;
        const std::vector<planning::PathState> without = planning::shortenWalk(*ctx, path, l);
        shortcuts = true;
        const std::vector<planning::PathState> with = planning::shortenWalk(*ctx, path, l);
        ASSERT_EQ(with.size(), without.size()) << scene << " seed " << seed;
        for (std::size_t i = 0; i < with.size(); ++i)
          EXPECT_TRUE(sameStateBits(with[i], without[i]))
              << scene << " seed " << seed << " state " << i;
        walks += with.size() < path.size();  // shortened
      }
    }
  }
  EXPECT_GE(walks, 12);  // most of the 16 walks are shorter than their paths
}
