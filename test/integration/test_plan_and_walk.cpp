// The whole chain, as the paper runs it: plan (multi-level RRT) -> commands -> walking pattern
// generator -> the executed motion, frame by frame, checked against the map. A plan that is
// collision-free only at its states but not when walked is a defect (the paper's future work).
#include <gtest/gtest.h>

#include <filesystem>

#include "humanoid_mldof/collision/whole_body_checker.h"
#include "humanoid_mldof/planning/plan.h"
#include "humanoid_mldof/walking/motion_check.h"
#include "humanoid_mldof/walking/pattern_generator.h"
#include "humanoid_mldof/world/scenario.h"

using namespace humanoid_mldof;

namespace {

struct Case {
  std::string scenario, planner;
  std::uint32_t seed;
};

// Readable parameter in failure messages.
void PrintTo(const Case& c, std::ostream* os) {
  *os << c.scenario << " " << c.planner << " seed " << c.seed;
}

std::string caseName(const ::testing::TestParamInfo<Case>& info) {
  std::string n = info.param.scenario + "_" + info.param.planner + "_" +
                  std::to_string(info.param.seed);
  for (char& c : n)
    if (c == '-') c = '_';
  return n;
}

std::vector<Case> cases() {
  std::vector<Case> out;
  for (const char* s :
       {"paper_table1", "narrow_gap", "low_beam", "corridor_beams", "cluttered_room", "doorway",
        "narrow_opening", "furnished_doorway"})
    for (const char* p : {"multilevel-connect", "full-connect"})
      for (std::uint32_t seed : {1u, 2u, 3u}) out.push_back({s, p, seed});
  return out;
}

class PlanAndWalk : public ::testing::TestWithParam<Case> {};

TEST_P(PlanAndWalk, ExecutedMotionIsCollisionFreeAndWithinLimits) {
  const Case& c = GetParam();
  const auto robot = model::RobotModel::loadDefault();
  planning::PlanRequest req;
  req.scenario = world::loadScenario("config/scenarios/" + c.scenario + ".yaml");
  const auto map = collision::MapSnapshot::create(world::buildOctree(req.scenario));
  req.map = map;
  req.robot = robot;
  req.config = planning::loadPlannerConfig(planning::defaultPlannerConfigPath());
  req.planner = c.planner;
  req.seed = c.seed;
  req.time_limit_s = 5.0;
  const planning::PlanResult plan = planning::plan(req);
  ASSERT_TRUE(plan.solved) << plan.error;
  ASSERT_FALSE(plan.path.empty());

  const walking::PatternGenerator generator(robot, walking::WalkingConfig::load(
                                                       walking::WalkingConfig::defaultPath()));
  const auto& start = plan.path.front();
  const walking::WalkResult walk =
      generator.walk(plan.commands, {start.x, start.y, start.theta}, start.z);
  const walking::WalkMotion& motion = walk.motion;
  ASSERT_GT(motion.size(), 1u);

  collision::WholeBodyChecker checker(robot, map);
  const auto hit = walking::checkMotion(checker, motion);
  EXPECT_FALSE(hit.has_value()) << hit->link << " collides at t = " << hit->time_s << " s";
  EXPECT_EQ(motion.joint_limit_violations, 0) << motion.first_limit_violation;
  EXPECT_LE(motion.maxJointVelocityRatio(*robot), 1.0);

  // The walk ends where the plan ends.
  const auto& goal = plan.path.back();
  EXPECT_NEAR(walk.plan.final_base.x, goal.x, 1e-6);
  EXPECT_NEAR(walk.plan.final_base.y, goal.y, 1e-6);
  EXPECT_NEAR(walk.plan.final_waist, goal.z, 1e-6);
}

// The planner must not plan waist heights the walking generator cannot walk at.
TEST(PlanAndWalkRanges, PlannerWaistRangeIsWalkable) {
  const auto robot = model::RobotModel::loadDefault();
  const auto config = planning::loadPlannerConfig(planning::defaultPlannerConfigPath());
  const auto walking_config = walking::WalkingConfig::load(walking::WalkingConfig::defaultPath());
  EXPECT_GE(config.waist_min, walking::lowestWalkingWaistHeight(*robot, walking_config));
  EXPECT_LE(config.waist_max, robot->maxWaistHeight());
}

INSTANTIATE_TEST_SUITE_P(Scenarios, PlanAndWalk, ::testing::ValuesIn(cases()), caseName);

}  // namespace
