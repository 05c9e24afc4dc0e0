// The path skeleton (planning/path_skeleton.h): OMPL's PathSimplifier on the tree's path, its
// segments free under the motion test it was simplified with, the same skeleton for the same
// seed, its segments walked facing their way where that is free (free as walked; no crab
// there) and the simplifier's sidestep kept where it is not, and plan() with path_skeleton on:
// the same plan per seed, executed walks free.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

#include <ompl/base/MotionValidator.h>

#include "humanoid_mldof/collision/map_snapshot.h"
#include "humanoid_mldof/collision/whole_body_checker.h"
#include "humanoid_mldof/planning/path_skeleton.h"
#include "humanoid_mldof/planning/plan.h"
#include "humanoid_mldof/planning/short_walk.h"
#include "humanoid_mldof/walking/motion_check.h"
#include "humanoid_mldof/walking/pattern_generator.h"
#include "humanoid_mldof/world/scenario.h"

using namespace humanoid_mldof;
using planning::PathState;
using planning::Xytz;

namespace {

struct Scene {
  world::Scenario scenario;
  model::RobotModelConstPtr robot = model::RobotModel::loadDefault();
  std::shared_ptr<const collision::MapSnapshot> map;
  planning::PlannerConfig config =
      planning::loadPlannerConfig(planning::defaultPlannerConfigPath());
  planning::PlanningContextPtr context;
  explicit Scene(const std::string& name)
      : scenario(world::loadScenario("config/scenarios/" + name + ".yaml")) {
    map = collision::MapSnapshot::create(world::buildOctree(scenario), {scenario.floor_band});
    context = planning::makePlanningContext(robot, map, config, scenario.bounds);
  }
  planning::PlanRequest request(std::uint32_t seed, bool skeleton) const {
    return request(seed, skeleton ? planning::PlannerConfig::PathSkeleton::Only
                                  : planning::PlannerConfig::PathSkeleton::Off);
  }
  planning::PlanRequest request(std::uint32_t seed,
                                planning::PlannerConfig::PathSkeleton mode) const {
    planning::PlanRequest req;
    req.scenario = scenario;
    req.map = map;
    req.robot = robot;
    req.config = config;
    req.config.path_skeleton = mode;
    req.planner = "multilevel-connect";
    req.seed = seed;
    req.time_limit_s = 5.0;
    return req;
  }
};

std::vector<Xytz> xytz(const std::vector<PathState>& path) {
  std::vector<Xytz> out;
  for (const PathState& p : path) out.push_back({p.x, p.y, p.theta, p.z});
  return out;
}

ompl::base::SpaceInformationPtr skeletonSpace(const Scene& s) {
  const auto steps = planning::fullLevelSteps(s.config);
  auto si = std::make_shared<ompl::base::SpaceInformation>(planning::makeSe2xZSpace(
      s.scenario.bounds.x_min, s.scenario.bounds.x_max, s.scenario.bounds.y_min,
      s.scenario.bounds.y_max, s.config.waist_min, s.config.waist_max, steps[0], steps[1]));
  const planning::PlanningContext* ctx = s.context.get();
  si->setStateValidityChecker([ctx](const ompl::base::State* st) {
    return planning::baseStateFree(*ctx, planning::toXytz(st));
  });
  si->setup();  // the default motion validator: only simplifiedPath's output is checked below
  return si;
}

world::Scenario openFloor() {
  world::Scenario sc;
  sc.name = "open";
  sc.bounds = {-5.0, 5.0, -5.0, 5.0};
  sc.resolution = 0.05;
  world::Box far;  // a map is never empty
  far.size = {0.1, 0.1, 0.1};
  far.center = {4.8, 4.8, 0.05};
  sc.obstacles.push_back(far);
  return sc;
}

planning::PlanningContextPtr contextFor(const world::Scenario& sc) {
  return planning::makePlanningContext(
      model::RobotModel::loadDefault(), collision::MapSnapshot::create(world::buildOctree(sc)),
      planning::loadPlannerConfig(planning::defaultPlannerConfigPath()), sc.bounds);
}

// The move a→b in a's frame (forward, sideways, turn).
std::array<double, 3> relativeMove(const PathState& a, const PathState& b) {
  const double c = std::cos(a.theta), s = std::sin(a.theta);
  const double ex = b.x - a.x, ey = b.y - a.y;
  return {c * ex + s * ey, -s * ex + c * ey, planning::wrapAngle(b.theta - a.theta)};
}

// Every leg of `walk` free as the walker walks it, from the kind of the move into it.
void expectLegsFreeAsWalked(const planning::PlanningContext& ctx,
                            const std::vector<PathState>& walk) {
  for (std::size_t i = 1; i < walk.size(); ++i) {
    if (planning::samePose(walk[i - 1], walk[i])) continue;
    EXPECT_TRUE(planning::walkLegFree(ctx, planning::kindInto(walk, i - 1),
                                      planning::toGlobalState(walk[i - 1]),
                                      planning::toGlobalState(walk[i]), ctx.config.step_limits))
        << "leg " << i;
  }
}

}  // namespace

TEST(PathSkeleton, FullLevelStepsAreTableI) {
  const Scene s("paper_table1");
  const auto steps = planning::fullLevelSteps(s.config);
  EXPECT_NEAR(steps[0], 0.05, 1e-12);
  EXPECT_NEAR(steps[1], 10.0 * M_PI / 180.0, 1e-12);
}

// A segment turning while it moves is cut into pieces whose arcs stay within the sagitta; a
// waist change stands at the segment's lower end.
TEST(PathSkeleton, SegmentsToPathStatesCutsArcsAndStandsForWaistChanges) {
  const Scene s("paper_table1");
  const double z0 = s.context->nominal_waist_height;
  const std::vector<Xytz> path = {
      {0, 0, 0, z0}, {2.0, 0, M_PI / 2, z0 - 0.1}, {3.0, 0, M_PI / 2, z0}};
  const std::vector<PathState> out = planning::segmentsToPathStates(path, *s.context);
  // Lowering first, at the first pose.
  ASSERT_GE(out.size(), 3u);
  EXPECT_EQ(out[1].x, 0.0);
  EXPECT_NEAR(out[1].z, z0 - 0.1, 1e-12);
  // 2 m turning 90°: sagitta 2 * 1.57 / 8 = 0.39 m, so k = ceil(sqrt(39.3)) = 7 pieces.
  std::size_t pieces = 0;
  for (std::size_t i = 1; i < out.size(); ++i) {
    const bool moves = std::hypot(out[i].x - out[i - 1].x, out[i].y - out[i - 1].y) > 1e-9 ||
                       std::fabs(out[i].theta - out[i - 1].theta) > 1e-9;
    const bool posture = std::fabs(out[i].z - out[i - 1].z) > 1e-9;
    EXPECT_FALSE(moves && posture) << "state " << i;
    if (moves && out[i].x <= 2.0 + 1e-9) ++pieces;
  }
  EXPECT_EQ(pieces, 7u);
  // Raised after the second segment's move, at its end.
  EXPECT_NEAR(out.back().x, 3.0, 1e-12);
  EXPECT_NEAR(out.back().z, z0, 1e-12);
  EXPECT_NEAR(out[out.size() - 2].z, z0 - 0.1, 1e-12);
}

// The skeleton of the tree's path: from its start to its end, every segment free under the
// motion test it was simplified with (baseMotionFree), far fewer states, and the same for the
// same seed.
TEST(PathSkeleton, SegmentsAreFreeAndDeterministic) {
  const Scene s("cluttered_room");
  const planning::PlanResult r = planning::plan(s.request(1, false));
  ASSERT_TRUE(r.solved) << r.error;
  ASSERT_GT(r.tree_path.size(), 10u);
  ompl::base::SpaceInformationPtr si = skeletonSpace(s);
  // skeletonSpace's default validator differs from pathSkeleton's: simplify with the real one.
  struct Validator : ompl::base::MotionValidator {
    Validator(ompl::base::SpaceInformation* si, const planning::PlanningContext* c)
        : ompl::base::MotionValidator(si), ctx(c) {}
    bool checkMotion(const ompl::base::State* a, const ompl::base::State* b) const override {
      return planning::baseMotionFree(*ctx, planning::toXytz(a), planning::toXytz(b));
    }
    bool checkMotion(const ompl::base::State*, const ompl::base::State*,
                     std::pair<ompl::base::State*, double>&) const override {
      return false;  // not used by the simplifier
    }
    const planning::PlanningContext* ctx;
  };
  si->setMotionValidator(std::make_shared<Validator>(si.get(), s.context.get()));
  const std::vector<Xytz> tree = xytz(r.tree_path);
  const std::vector<Xytz> a = planning::simplifiedPath(si, tree, 7);
  const std::vector<Xytz> b = planning::simplifiedPath(si, tree, 7);
  ASSERT_GE(a.size(), 2u);
  EXPECT_EQ(a, b);
  EXPECT_EQ(a.front(), tree.front());
  EXPECT_EQ(a.back(), tree.back());
  EXPECT_LT(a.size(), tree.size() / 2);
  for (std::size_t i = 1; i < a.size(); ++i)
    EXPECT_TRUE(planning::baseMotionFree(*s.context, a[i - 1], a[i])) << "segment " << i;
  // pathSkeleton: the same per seed, ends kept.
  const auto k1 = planning::pathSkeleton(*s.context, s.scenario.bounds, r.tree_path, 3);
  const auto k2 = planning::pathSkeleton(*s.context, s.scenario.bounds, r.tree_path, 3);
  ASSERT_EQ(k1.size(), k2.size());
  for (std::size_t i = 0; i < k1.size(); ++i) {
    EXPECT_EQ(k1[i].x, k2[i].x);
    EXPECT_EQ(k1[i].y, k2[i].y);
    EXPECT_EQ(k1[i].theta, k2[i].theta);
    EXPECT_EQ(k1[i].z, k2[i].z);
  }
  EXPECT_EQ(k1.front().x, r.tree_path.front().x);
  EXPECT_EQ(k1.back().x, r.tree_path.back().x);
  EXPECT_EQ(k1.back().y, r.tree_path.back().y);
}

bool sameCommands(const planning::PlanResult& a, const planning::PlanResult& b) {
  if (a.commands.size() != b.commands.size()) return false;
  for (std::size_t i = 0; i < a.commands.size(); ++i)
    if (a.commands[i].dx != b.commands[i].dx || a.commands[i].dy != b.commands[i].dy ||
        a.commands[i].dtheta != b.commands[i].dtheta || a.commands[i].dz != b.commands[i].dz)
      return false;
  return true;
}

// plan() with path_skeleton: the same plan for the same seed, the executed walk free and within
// the joint limits, and the skeleton's walk taken on some seeds (else this tests nothing).
TEST(PathSkeleton, PlanWithSkeletonIsDeterministicAndWalksFree) {
  const walking::WalkingConfig wc =
      walking::WalkingConfig::load(walking::WalkingConfig::defaultPath());
  int differs = 0;
  for (const char* name : {"cluttered_room", "narrow_gap", "paper_table1", "corridor_beams"}) {
    const Scene s(name);
    const walking::PatternGenerator generator(s.robot, wc);
    collision::WholeBodyChecker checker(s.robot, s.map);
    for (std::uint32_t seed : {1u, 2u, 3u, 4u}) {
      SCOPED_TRACE(std::string(name) + " seed " + std::to_string(seed));
      const planning::PlanResult on = planning::plan(s.request(seed, true));
      const planning::PlanResult again = planning::plan(s.request(seed, true));
      const planning::PlanResult off = planning::plan(s.request(seed, false));
      ASSERT_TRUE(on.solved) << on.error;
      ASSERT_TRUE(off.solved) << off.error;
      EXPECT_TRUE(sameCommands(on, again));
      bool same = on.commands.size() == off.commands.size();
      for (std::size_t i = 0; same && i < on.commands.size(); ++i)
        same = on.commands[i].dx == off.commands[i].dx && on.commands[i].dy == off.commands[i].dy &&
               on.commands[i].dtheta == off.commands[i].dtheta;
      differs += same ? 0 : 1;
      const auto& start = on.path.front();
      const walking::WalkResult walk =
          generator.walk(on.commands, {start.x, start.y, start.theta}, start.z);
      const auto hit = walking::checkMotion(checker, walk.motion);
      EXPECT_FALSE(hit.has_value()) << hit->link << " collides at t = " << hit->time_s << " s";
      EXPECT_EQ(walk.motion.joint_limit_violations, 0) << walk.motion.first_limit_violation;
      EXPECT_NEAR(walk.plan.final_base.x, on.path.back().x, 1e-6);
      EXPECT_NEAR(walk.plan.final_base.y, on.path.back().y, 1e-6);
    }
  }
  EXPECT_GT(differs, 0);
}

// path_skeleton: both post-processes the tree's path and the skeleton and keeps one of the two
// walks: per seed its commands are the tree pipeline's or the skeleton's, and each is taken on
// some seed (else both would be one of them).
TEST(PathSkeleton, BothKeepsTheTreesOrTheSkeletonsWalk) {
  using Mode = planning::PlannerConfig::PathSkeleton;
  int tree = 0, skeleton = 0;
  for (const char* name : {"cluttered_room", "paper_table1"}) {
    const Scene s(name);
    for (std::uint32_t seed : {1u, 2u, 3u, 4u, 5u, 6u}) {
      SCOPED_TRACE(std::string(name) + " seed " + std::to_string(seed));
      const planning::PlanResult both = planning::plan(s.request(seed, Mode::Both));
      const planning::PlanResult off = planning::plan(s.request(seed, Mode::Off));
      const planning::PlanResult only = planning::plan(s.request(seed, Mode::Only));
      ASSERT_TRUE(both.solved) << both.error;
      const bool is_off = sameCommands(both, off), is_only = sameCommands(both, only);
      EXPECT_TRUE(is_off || is_only);
      if (!sameCommands(off, only)) tree += is_off ? 1 : 0, skeleton += is_only ? 1 : 0;
    }
  }
  EXPECT_GT(tree, 0);
  EXPECT_GT(skeleton, 0);
}

// On an open floor every segment of a skeleton is walked facing its way: turns in place and
// straight forward walks only (no crab, though the simplifier's headings turn along every
// segment), each free as walked, the waist lowered standing before a lower segment and raised
// after it, the ends kept.
TEST(PathSkeleton, FacedPathStatesTurnAndWalkStraightWhereFree) {
  const auto ctx = contextFor(openFloor());
  const double z = ctx->nominal_waist_height;
  const std::vector<Xytz> path = {{0.0, 0.0, 0.0, z},
                                  {1.0, 0.5, 0.7, z - 0.1},
                                  {2.0, -0.3, -0.9, z - 0.1},
                                  {3.0, 0.0, M_PI / 2, z}};
  std::vector<bool> faced;
  const std::vector<PathState> walk =
      planning::facedPathStates(path, *ctx, ctx->config.step_limits, nullptr, &faced);
  EXPECT_EQ(faced, std::vector<bool>(3, true));
  ASSERT_GE(walk.size(), 2u);
  EXPECT_EQ(walk.front().x, 0.0);
  EXPECT_EQ(walk.front().theta, 0.0);
  EXPECT_NEAR(walk.back().x, 3.0, 1e-12);
  EXPECT_NEAR(walk.back().theta, M_PI / 2, 1e-12);
  EXPECT_NEAR(walk.back().z, z, 1e-12);
  int forward = 0, turns = 0, changes = 0;
  for (std::size_t i = 1; i < walk.size(); ++i) {
    const auto d = relativeMove(walk[i - 1], walk[i]);
    const bool posture = std::abs(walk[i].z - walk[i - 1].z) > 1e-12;
    const bool moves = std::hypot(d[0], d[1]) > 1e-12;
    const bool turn = std::abs(d[2]) > 1e-12;
    EXPECT_FALSE(posture && (moves || turn)) << "state " << i;
    EXPECT_FALSE(moves && turn) << "a crab at state " << i;
    if (moves) {
      EXPECT_NEAR(d[1], 0.0, 1e-9) << "sideways at state " << i;
      EXPECT_GT(d[0], 0.0) << "backwards at state " << i;
    }
    forward += moves;
    turns += turn;
    changes += posture;
  }
  EXPECT_EQ(forward, 3);
  EXPECT_EQ(changes, 2);
  EXPECT_GE(turns, 3);
  expectLegsFreeAsWalked(*ctx, walk);
}

// Where the faced walk is blocked (an opening narrower than the robot's width) the simplifier's
// pose is kept: the segment sidesteps through at its heading.
TEST(PathSkeleton, FacedPathStatesKeepTheSidestepWhereFacingIsBlocked) {
  world::Scenario sc = openFloor();
  for (double y : {-1.4, 1.4}) {  // narrow_opening's wall: a 0.60 m opening at x = 1.55
    world::Box wall;
    wall.size = {0.1, 2.2, 2.0};
    wall.center = {1.55, y, 1.0};
    sc.obstacles.push_back(wall);
  }
  const auto ctx = contextFor(sc);
  const double z = ctx->nominal_waist_height;
  const planning::GlobalState a = ctx->nominalState(0.6, 0.0, 0.0),
                              b = ctx->nominalState(2.5, 0.0, 0.0);
  ASSERT_FALSE(planning::walkLegFree(*ctx, collision::MotionKind::Turn, a, b,
                                     ctx->config.step_limits));  // not vacuous
  EXPECT_FALSE(planning::facedMotionFree(*ctx, {0.6, 0.0, 0.0, z}, {2.5, 0.0, 0.0, z},
                                         ctx->config.step_limits));
  std::vector<bool> faced;
  const std::vector<PathState> walk =
      planning::facedPathStates({{0.6, 0.0, -M_PI / 2, z}, {2.5, 0.0, -M_PI / 2, z}}, *ctx,
                                ctx->config.step_limits, nullptr, &faced);
  EXPECT_EQ(faced, std::vector<bool>{false});
  ASSERT_EQ(walk.size(), 2u);
  EXPECT_EQ(walk[1].theta, -M_PI / 2);
  EXPECT_NEAR(walk[1].x, 2.5, 1e-12);
}

// The skeleton of a tree's path: the faced segments' legs free as walked, some segments faced
// (else this tests nothing), the same per seed.
TEST(PathSkeleton, FacedSkeletonLegsAreFreeAsWalked) {
  const Scene s("cluttered_room");
  int faced_segments = 0;
  for (std::uint32_t seed : {1u, 2u, 3u}) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    const planning::PlanResult r = planning::plan(s.request(seed, false));
    ASSERT_TRUE(r.solved) << r.error;
    std::vector<bool> faced, again;
    const auto k1 = planning::pathSkeleton(*s.context, s.scenario.bounds, r.tree_path, seed,
                                           s.config.step_limits, &faced);
    const auto k2 = planning::pathSkeleton(*s.context, s.scenario.bounds, r.tree_path, seed,
                                           s.config.step_limits, &again);
    EXPECT_EQ(faced, again);
    ASSERT_EQ(k1.size(), k2.size());
    for (std::size_t i = 0; i < k1.size(); ++i) {
      EXPECT_EQ(k1[i].x, k2[i].x);
      EXPECT_EQ(k1[i].theta, k2[i].theta);
      EXPECT_EQ(k1[i].z, k2[i].z);
    }
    EXPECT_GT(std::count(faced.begin(), faced.end(), true), 0);
    // The faced walk of the tree path's simplified runs (no detours): each faced segment a
    // turn in place at its start to its direction and a straight forward leg, both free as
    // walked from the kind of the move into them.
    ompl::base::SpaceInformationPtr si = skeletonSpace(s);
    const planning::PlanningContext* ctx = s.context.get();
    const auto limits = s.config.step_limits;
    si->setMotionValidator(std::make_shared<planning::XytzMotionValidator>(
        si.get(),
        [ctx, limits](const Xytz& a, const Xytz& b) {
          return planning::facedMotionFree(*ctx, a, b, limits);
        },
        s.config.check_step_m, s.config.check_step_rad));
    std::vector<Xytz> tree;
    for (const Xytz& v : xytz(r.tree_path)) {
      if (v[3] != r.tree_path.front().z) break;  // the first run at the start's waist height
      if (tree.empty() || tree.back() != v) tree.push_back(v);
    }
    ASSERT_GE(tree.size(), 3u);
    const std::vector<Xytz> simple = planning::simplifiedPath(si, tree, seed);
    const std::vector<PathState> walk =
        planning::facedPathStates(simple, *ctx, limits, nullptr, &faced);
    ASSERT_EQ(faced.size(), simple.size() - 1);
    for (std::size_t k = 0; k + 1 < simple.size(); ++k) {
      if (!faced[k]) continue;
      const Xytz& a = simple[k];
      const Xytz& b = simple[k + 1];
      const double phi = planning::wrapAngle(std::atan2(b[1] - a[1], b[0] - a[0]));
      std::size_t j = 1;
      // (collinear segments: the heading of the one before, equal within rounding)
      const auto at = [&](const PathState& p, const Xytz& v) {
        return p.x == v[0] && p.y == v[1] && std::abs(planning::wrapAngle(p.theta - phi)) < 1e-9;
      };
      while (j < walk.size() && !(at(walk[j], b) && at(walk[j - 1], a))) ++j;
      ASSERT_LT(j, walk.size()) << "segment " << k << "'s straight leg";
      ++faced_segments;
      EXPECT_TRUE(planning::walkLegFree(*ctx, planning::kindInto(walk, j - 1),
                                        planning::toGlobalState(walk[j - 1]),
                                        planning::toGlobalState(walk[j]), limits))
          << "segment " << k << "'s straight leg";
      if (j >= 2 && !planning::samePose(walk[j - 2], walk[j - 1]) && walk[j - 2].x == a[0] &&
          walk[j - 2].y == a[1]) {
        EXPECT_TRUE(planning::walkLegFree(*ctx, planning::kindInto(walk, j - 2),
                                          planning::toGlobalState(walk[j - 2]),
                                          planning::toGlobalState(walk[j - 1]), limits))
            << "segment " << k << "'s turn";
      }
    }
  }
  EXPECT_GT(faced_segments, 0);
}

// Where shortenWalk gives the skeleton's and the tree's path the same walk (low_beam seeds 5 and
// 6), `both` finishes it once: the plan is the one either pipeline alone makes.
TEST(PathSkeleton, BothFinishesASharedWalkAsEitherPipeline) {
  using Mode = planning::PlannerConfig::PathSkeleton;
  const Scene s("low_beam");
  for (std::uint32_t seed : {5u, 6u}) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    const planning::PlanResult both = planning::plan(s.request(seed, Mode::Both));
    const planning::PlanResult off = planning::plan(s.request(seed, Mode::Off));
    const planning::PlanResult only = planning::plan(s.request(seed, Mode::Only));
    ASSERT_TRUE(both.solved) << both.error;
    EXPECT_TRUE(sameCommands(off, only)) << "the two pipelines' walks differ";
    EXPECT_TRUE(sameCommands(both, off));
  }
}

// cluttered_room seed 17: the tree sidesteps through the gap between the table and the cabinet
// (x in [0.6, 1.5]) slightly off its middle, where the faced walk is blocked; the skeleton kept
// that sidestep (main: a 0.93 m sidestep, 75 steps, 64 s). Nudged, its segment faces its way
// through: the plan walks through without a sidestep, in less time, free; the nudged skeleton's new
// segments are faced-free, its faced legs free as walked, the same per seed.
TEST(PathSkeleton, NudgedSkeletonFacesItsWayThroughTheGap) {
  const Scene s("cluttered_room");
  const auto limits = s.config.step_limits;
  const planning::PlanResult r =
      planning::plan(s.request(17, planning::PlannerConfig::PathSkeleton::Both));
  ASSERT_TRUE(r.solved) << r.error;
  for (const walking::WalkCommand& c : r.commands)
    EXPECT_FALSE(std::abs(c.dy) >= 0.2 && std::abs(c.dy) > std::abs(c.dx))
        << "a sidestep: dx " << c.dx << " dy " << c.dy;
  // Walked: free frame by frame, shorter than main's 64 s.
  const walking::WalkingConfig wc =
      walking::WalkingConfig::load(walking::WalkingConfig::defaultPath());
  const walking::PatternGenerator generator(s.robot, wc);
  collision::WholeBodyChecker checker(s.robot, s.map);
  const auto& start = r.path.front();
  const walking::WalkResult walk =
      generator.walk(r.commands, {start.x, start.y, start.theta}, start.z);
  const auto hit = walking::checkMotion(checker, walk.motion);
  EXPECT_FALSE(hit.has_value()) << hit->link << " collides at t = " << hit->time_s << " s";
  EXPECT_LT(walk.plan.duration, 55.0);
  const std::vector<PathState> tree = planning::mergeCollinearMoves(r.tree_path, 1e9);  // as plan()
  std::vector<Xytz> simple, again;
  const auto plain =
      planning::pathSkeleton(*s.context, s.scenario.bounds, tree, 17, limits, nullptr, &simple);
  ASSERT_GE(simple.size(), 2u);
  const std::vector<Xytz> moved = planning::nudgedFacedSegments(*s.context, simple, limits);
  planning::pathSkeleton(*s.context, s.scenario.bounds, tree, 17, limits, nullptr, &again);
  EXPECT_EQ(planning::nudgedFacedSegments(*s.context, again, limits), moved);  // same seed
  ASSERT_NE(moved, simple);
  const std::vector<PathState> nudged = planning::skeletonStates(*s.context, tree, moved, limits);
  // A straight forward leg of the nudged skeleton through the gap (y from below the cabinet's
  // end to above the table's start, x between them), free as walked; the plain one has none.
  const auto through = [](const std::vector<PathState>& k) {
    for (std::size_t i = 1; i < k.size(); ++i) {
      const auto d = relativeMove(k[i - 1], k[i]);
      if (k[i - 1].y < -0.8 && k[i].y > -0.2 && std::min(k[i - 1].x, k[i].x) > 0.6 &&
          std::max(k[i - 1].x, k[i].x) < 1.5 && d[0] > 0.5 && std::abs(d[1]) < 1e-9 &&
          std::abs(d[2]) < 1e-9)
        return i;
    }
    return std::size_t{0};
  };
  EXPECT_EQ(through(plain), 0u);
  const std::size_t i = through(nudged);
  ASSERT_GT(i, 0u);
  EXPECT_TRUE(planning::walkLegFree(*s.context, planning::kindInto(nudged, i - 1),
                                    planning::toGlobalState(nudged[i - 1]),
                                    planning::toGlobalState(nudged[i]), limits));
}

// nudgedFacedSegments moves only segments whose faced walk is blocked, onto lines whose faced
// walk is free: every segment of its result that is not one of the input's is faced-free, and
// an input whose segments are all faced-free comes back unchanged.
TEST(PathSkeleton, NudgedSegmentsAreFacedFree) {
  const Scene s("cluttered_room");
  const auto limits = s.config.step_limits;
  const double z = s.context->nominal_waist_height;
  // Through the gap just off the faced line (seed 17's simplified segment), then to the goal.
  const std::vector<Xytz> path = {{0.911, -0.909, 0.0, z},
                                  {1.046, -0.829, 0.0, z},
                                  {1.114, -0.051, 0.0, z},
                                  {2.2, 2.2, 0.0, z}};
  ASSERT_FALSE(planning::facedMotionFree(*s.context, path[1], path[2], limits));  // not vacuous
  const std::vector<Xytz> moved = planning::nudgedFacedSegments(*s.context, path, limits);
  EXPECT_NE(moved, path);
  EXPECT_EQ(moved.front(), path.front());
  EXPECT_EQ(moved.back(), path.back());
  const auto segment_of = [](const std::vector<Xytz>& p, const Xytz& a, const Xytz& b) {
    for (std::size_t i = 1; i < p.size(); ++i)
      if (p[i - 1] == a && p[i] == b) return true;
    return false;
  };
  int new_segments = 0;
  for (std::size_t i = 1; i < moved.size(); ++i) {
    if (segment_of(path, moved[i - 1], moved[i])) continue;
    ++new_segments;
    EXPECT_TRUE(planning::facedMotionFree(*s.context, moved[i - 1], moved[i], limits))
        << "segment " << i;
  }
  EXPECT_GT(new_segments, 0);
  // Open floor: nothing to nudge.
  const auto open = contextFor(openFloor());
  const std::vector<Xytz> free_path = {{0.0, 0.0, 0.0, z}, {1.0, 0.5, 0.0, z}, {2.0, -0.3, 0.0, z}};
  EXPECT_EQ(planning::nudgedFacedSegments(*open, free_path, limits), free_path);
}
