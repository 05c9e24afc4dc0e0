// The path skeleton (planning/path_skeleton.h): OMPL's PathSimplifier on the tree's path, its
// segments free under the motion test it was simplified with, the same skeleton for the same
// seed, and plan() with path_skeleton on: the same plan per seed, executed walks free.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include <ompl/base/MotionValidator.h>

#include "humanoid_mldof/collision/map_snapshot.h"
#include "humanoid_mldof/collision/whole_body_checker.h"
#include "humanoid_mldof/planning/path_skeleton.h"
#include "humanoid_mldof/planning/plan.h"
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
    planning::PlanRequest req;
    req.scenario = scenario;
    req.map = map;
    req.robot = robot;
    req.config = config;
    req.config.path_skeleton = skeleton;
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
      ASSERT_EQ(on.commands.size(), again.commands.size());
      for (std::size_t i = 0; i < on.commands.size(); ++i) {
        EXPECT_EQ(on.commands[i].dx, again.commands[i].dx);
        EXPECT_EQ(on.commands[i].dy, again.commands[i].dy);
        EXPECT_EQ(on.commands[i].dtheta, again.commands[i].dtheta);
        EXPECT_EQ(on.commands[i].dz, again.commands[i].dz);
      }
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
