// The judge of the benchmark: a geometric path becomes walking commands (waist down before a
// move, up after it, arcs bounded), and a walk that runs into an obstacle is not walkable while
// the multi-level planner's plan is.
#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "humanoid_mldof/common/share_directory.h"
#include "humanoid_mldof/benchmark/bench.h"
#include "humanoid_mldof/benchmark/walk_judge.h"
#include "humanoid_mldof/planning/plan.h"
#include "humanoid_mldof/walking/walking_config.h"

using humanoid_mldof::benchmark::PeerConversion;
using humanoid_mldof::benchmark::peerPathToWalkCommands;
using humanoid_mldof::benchmark::WalkJudge;
using humanoid_mldof::benchmark::Xytz;
using humanoid_mldof::walking::WalkCommand;
using humanoid_mldof::walking::WalkCommands;
namespace planning = humanoid_mldof::planning;
namespace walking = humanoid_mldof::walking;

namespace {

const std::string kPaper =
    humanoid_mldof::common::shareDirectory() + "/config/scenarios/paper_table1.yaml";

// Applies the commands to a start pose (moves: SE(2) composition in the robot frame).
Xytz walkThrough(const WalkCommands& commands, Xytz p) {
  for (const auto& c : commands) {
    if (c.type == WalkCommand::Type::WaistHeight) {
      p[3] += c.dz;
      continue;
    }
    const double co = std::cos(p[2]), si = std::sin(p[2]);
    p[0] += co * c.dx - si * c.dy;
    p[1] += si * c.dx + co * c.dy;
    p[2] = std::remainder(p[2] + c.dtheta, 2 * M_PI);
  }
  return p;
}

}  // namespace

TEST(PeerConversion, WaistGoesDownBeforeTheMoveAndUpAfterIt) {
  const std::vector<Xytz> path = {{0, 0, 0, 0.6}, {1, 0, 0, 0.45}, {2, 0, 0, 0.6}};
  const WalkCommands c = peerPathToWalkCommands(path);
  ASSERT_EQ(c.size(), 3u);  // down, one merged 2 m move, up
  EXPECT_EQ(c[0].type, WalkCommand::Type::WaistHeight);
  EXPECT_NEAR(c[0].dz, -0.15, 1e-12);
  EXPECT_EQ(c[1].type, WalkCommand::Type::Move);
  EXPECT_NEAR(c[1].dx, 2.0, 1e-12);
  EXPECT_EQ(c[2].type, WalkCommand::Type::WaistHeight);
  EXPECT_NEAR(c[2].dz, 0.15, 1e-12);
}

TEST(PeerConversion, TurningMovesAreSplitSoTheirArcsStayNearTheSegment) {
  const std::vector<Xytz> path = {{0, 0, 0, 0.6}, {2, 1, 1.5, 0.6}, {2, 1, -1.0, 0.6}};
  PeerConversion opt;
  opt.max_sagitta_m = 0.01;
  const WalkCommands c = peerPathToWalkCommands(path, opt);
  // Segment 1: L = √5, θ = 1.5 → L·θ/8 = 0.42 m of bow → k = ceil(√42) = 7 pieces; segment 2:
  // a pure turn, one command.
  ASSERT_EQ(c.size(), 8u);
  for (std::size_t i = 0; i + 1 < c.size(); ++i) {
    const double len = std::hypot(c[i].dx, c[i].dy);
    EXPECT_LE(len * std::abs(c[i].dtheta) / 8.0, opt.max_sagitta_m + 1e-12) << i;
  }
  EXPECT_NEAR(c.back().dtheta, -2.5, 1e-12);
  const Xytz end = walkThrough(c, path.front());
  EXPECT_NEAR(end[0], 2.0, 1e-9);
  EXPECT_NEAR(end[1], 1.0, 1e-9);
  EXPECT_NEAR(end[2], -1.0, 1e-9);
  EXPECT_NEAR(end[3], 0.6, 1e-12);
  EXPECT_TRUE(peerPathToWalkCommands({path.front()}).empty());
}

TEST(WalkJudge, AWalkIntoAnObstacleFailsAndThePlannersPlanWalks) {
  const auto scene = humanoid_mldof::benchmark::loadBenchScene(kPaper);
  const auto& ctx = *scene.context;
  const WalkJudge judge(ctx.robot, ctx.map,
                        walking::WalkingConfig::load(walking::WalkingConfig::defaultPath()));
  const double z = ctx.nominal_waist_height;
  // Straight through obstacle 1 (x = 1 m, 0.6 m tall, |y| <= 0.5 m).
  const auto blocked =
      judge.judge(peerPathToWalkCommands({{0, 0, 0, z}, {2, 0, 0, z}}), {0, 0, 0, z}, {2, 0, 0, z});
  EXPECT_FALSE(blocked.walkable);
  EXPECT_NE(blocked.reason.find("collides"), std::string::npos) << blocked.reason;
  // Beside it (y = -1.2 m) the same walk is free.
  const auto free = judge.judge(peerPathToWalkCommands({{0, -1.2, 0, z}, {1.5, -1.2, 0, z}}),
                                {0, -1.2, 0, z}, {1.5, -1.2, 0, z});
  EXPECT_TRUE(free.walkable) << free.reason;
  EXPECT_GT(free.steps, 2u);
  EXPECT_GT(free.duration_s, 1.0);
  EXPECT_LT(free.end_error_m, 1e-6);

  planning::PlanRequest req;
  req.scenario = scene.scenario;
  req.map = ctx.map;
  req.robot = ctx.robot;
  req.config = ctx.config;
  req.seed = 3;
  req.time_limit_s = 5.0;
  const planning::PlanResult plan = planning::plan(req);
  ASSERT_TRUE(plan.solved) << plan.error;
  const auto& a = plan.path.front();
  const auto& b = plan.path.back();
  const auto walked =
      judge.judge(plan.commands, {a.x, a.y, a.theta, a.z}, {b.x, b.y, b.theta, b.z});
  EXPECT_TRUE(walked.walkable) << walked.reason;
  EXPECT_LT(walked.end_error_m, 1e-6);
}
