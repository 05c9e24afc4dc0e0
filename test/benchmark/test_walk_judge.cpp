// The judge of the benchmark: a geometric path becomes walking commands (waist down before a
// move, up after it, arcs bounded), post-processed like the multi-level planners' paths, and a
// walk that runs into an obstacle is not walkable while the multi-level planner's plan is.
#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "humanoid_mldof/benchmark/bench.h"
#include "humanoid_mldof/benchmark/walk_judge.h"
#include "humanoid_mldof/common/share_directory.h"
#include "humanoid_mldof/planning/plan.h"
#include "humanoid_mldof/walking/walking_config.h"

using humanoid_mldof::benchmark::PeerConversion;
using humanoid_mldof::benchmark::peerPathToPathStates;
using humanoid_mldof::benchmark::peerPathToWalkCommands;
using humanoid_mldof::benchmark::peerWalk;
using humanoid_mldof::benchmark::WalkJudge;
using humanoid_mldof::benchmark::Xytz;
using humanoid_mldof::walking::WalkCommand;
using humanoid_mldof::walking::WalkCommands;
namespace planning = humanoid_mldof::planning;
namespace walking = humanoid_mldof::walking;

namespace {

const std::string kPaper =
    humanoid_mldof::common::shareDirectory() + "/config/scenarios/paper_table1.yaml";

// The paper scene as the benchmark loads it, and a walk judge on its map.
struct PaperJudge {
  humanoid_mldof::benchmark::BenchScene scene = humanoid_mldof::benchmark::loadBenchScene(kPaper);
  const planning::PlanningContext& ctx = *scene.context;
  WalkJudge judge{ctx.robot, ctx.map,
                  walking::WalkingConfig::load(walking::WalkingConfig::defaultPath())};
};

// Applies the commands to a start pose (moves: SE(2) composition in the robot frame).
Xytz walkThrough(const WalkCommands& commands, Xytz p) {
  for (const auto& c : commands) {
    if (c.type == WalkCommand::Type::WaistHeight) {
      p[3] += c.dz;
      continue;
    }
    p[3] += c.dz;  // a move with dz: the waist changes while walking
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
  const PaperJudge paper;
  const auto& ctx = paper.ctx;
  const WalkJudge& judge = paper.judge;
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
  req.scenario = paper.scene.scenario;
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

TEST(PeerWalk, ThePathStatesChangePoseOrWaistNeverBothAndEndWhereThePathEnds) {
  const auto scene = humanoid_mldof::benchmark::loadBenchScene(kPaper);
  const auto& ctx = *scene.context;
  const std::vector<Xytz> path = {{0, -1.2, 0, 0.6}, {1, -1.0, 0.5, 0.45}, {2, -1.2, 0, 0.6}};
  const auto states = peerPathToPathStates(path, ctx);
  ASSERT_GE(states.size(), 5u);  // start, down, pieces of the move, pieces, up
  for (std::size_t i = 1; i < states.size(); ++i) {
    const auto& a = states[i - 1];
    const auto& b = states[i];
    const bool moves =
        std::hypot(b.x - a.x, b.y - a.y) > 1e-9 || std::abs(b.theta - a.theta) > 1e-9;
    const bool waist = std::abs(b.z - a.z) > 1e-9;
    EXPECT_NE(moves, waist) << i;  // one or the other
    if (moves) {
      EXPECT_NEAR(b.z, 0.45, 1e-12) << i;  // both segments walk at the lower height
    }
    EXPECT_EQ(b.joints.size(), ctx.nominalState(0, 0, 0).size() - planning::kNumBaseDofs);
  }
  EXPECT_NEAR(states[1].z, 0.45, 1e-12);  // down first, standing at the start
  EXPECT_NEAR(states[1].x, 0.0, 1e-12);
  EXPECT_NEAR(states.back().x, 2.0, 1e-12);
  EXPECT_NEAR(states.back().z, 0.6, 1e-12);
  EXPECT_NEAR(states[states.size() - 2].z, 0.45, 1e-12);  // up last, at the end
  EXPECT_TRUE(peerPathToPathStates({}, ctx).empty());
}

TEST(PeerWalk, ThePeersWalkIsShortenedLikeTheTreesAndWalksFree) {
  const PaperJudge paper;
  const auto& ctx = paper.ctx;
  const WalkJudge& judge = paper.judge;
  const double z = ctx.nominal_waist_height;
  // A peer's path beside obstacle 1 that crouches and zigzags for nothing.
  const std::vector<Xytz> path = {
      {0, -1.2, 0, z}, {0.5, -1.0, 0.4, 0.5}, {1.0, -1.3, -0.4, 0.5}, {1.5, -1.2, 0, z}};
  const WalkCommands raw = peerPathToWalkCommands(path);
  auto waists = [](const WalkCommands& c) {
    int n = 0;
    for (const auto& w : c) n += w.type == WalkCommand::Type::WaistHeight;
    return n;
  };
  ASSERT_EQ(waists(raw), 2);
  const auto w = peerWalk(ctx, path);
  ASSERT_GE(w.path.size(), 2u);
  // shortenWalk walks it at the nominal waist (free there) in fewer, longer moves.
  EXPECT_EQ(waists(w.commands), 0);
  EXPECT_LT(w.commands.size(), raw.size());
  for (const auto& p : w.path) EXPECT_NEAR(p.z, z, 1e-9);
  EXPECT_NEAR(w.path.back().x, 1.5, 1e-9);
  EXPECT_NEAR(w.path.back().y, -1.2, 1e-9);
  // Its commands are the ones between shortenWalk's states.
  const Xytz end = walkThrough(w.commands, path.front());
  EXPECT_NEAR(end[0], 1.5, 1e-9);
  EXPECT_NEAR(end[1], -1.2, 1e-9);
  EXPECT_NEAR(end[3], z, 1e-9);
  const auto raw_walk = judge.judge(raw, path.front(), path.back());
  const auto short_walk = judge.judge(w.commands, path.front(), path.back());
  EXPECT_TRUE(short_walk.walkable) << short_walk.reason;
  EXPECT_LT(short_walk.end_error_m, 1e-6);
  if (raw_walk.walkable) {
    EXPECT_LT(short_walk.duration_s, raw_walk.duration_s);
  }
}
