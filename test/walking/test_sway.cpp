// The sway measurement (walking/sway.h) and the margins of config/sway.yaml: the deviation of a
// pose from a planned path is what it should be, and the walker, re-measured per kind of motion
// and per waist height, strays no farther than the margins the collision model uses.
#include <cmath>

#include <gtest/gtest.h>

#include "humanoid_mldof/collision/collision_error.h"
#include "humanoid_mldof/collision/sway_margins.h"
#include "humanoid_mldof/model/robot_model.h"
#include "humanoid_mldof/walking/pattern_generator.h"
#include "humanoid_mldof/walking/sway.h"
#include "humanoid_mldof/walking/walking_config.h"

namespace hc = humanoid_mldof::collision;
namespace hm = humanoid_mldof::model;
namespace hw = humanoid_mldof::walking;

TEST(Sway, DeviationFromAStraightPath) {
  const hw::SolePose start{1.0, 2.0, M_PI / 2};  // heading +y in the world
  const auto path = hw::plannedPath({hw::WalkCommand::move(0.5, 0.0, 0.0)}, start);
  ASSERT_GT(path.size(), 100u);
  EXPECT_NEAR(path.back().y, 2.5, 1e-9);
  // 3 cm to the robot's right of the middle of the path: lateral, not fore-aft.
  hw::SwayDeviation d = hw::deviationFromPath(path, {1.03, 2.25, M_PI / 2});
  EXPECT_NEAR(d.lateral, 0.03, 1e-9);
  EXPECT_NEAR(d.fore_aft, 0.0, 2e-3);
  // 4 cm beyond the end: fore-aft; turned by 0.1 rad: yaw.
  d = hw::deviationFromPath(path, {1.0, 2.54, M_PI / 2 + 0.1});
  EXPECT_NEAR(d.fore_aft, 0.04, 1e-9);
  EXPECT_NEAR(d.lateral, 0.0, 1e-9);
  EXPECT_NEAR(d.yaw, 0.1, 1e-9);
}

TEST(Sway, ArcsOfTurningMoves) {
  // A quarter circle of radius 1: (dx, dy) = (1, 1) turning 90°; its midpoint lies on the circle.
  const auto path = hw::plannedPath({hw::WalkCommand::move(1.0, 1.0, M_PI / 2)}, {0, 0, 0});
  EXPECT_NEAR(path.back().x, 1.0, 1e-9);
  EXPECT_NEAR(path.back().y, 1.0, 1e-9);
  EXPECT_NEAR(path.back().yaw, M_PI / 2, 1e-9);
  const hw::SolePose& mid = path[path.size() / 2];
  EXPECT_NEAR(std::hypot(mid.x, mid.y - 1.0), 1.0, 1e-6);
}

TEST(Sway, TheWalkerStaysWithinTheConfiguredMargins) {
  const hc::SwayMargins margins = hc::loadSwayMargins();
  const auto robot = hm::RobotModel::loadDefault();
  const hw::PatternGenerator gen(robot, hw::WalkingConfig::load(hw::WalkingConfig::defaultPath()));
  int measured = 0;
  for (const auto& kw : hw::swayMeasurementWalks()) {
    const hc::Sway& m = margins[kw.first];
    const hc::Sway& any = margins[hc::MotionKind::Any];
    for (double z : hw::swayMeasurementHeights(robot->halfSittingWaistHeight())) {
      const hw::SwayDeviation d = hw::measureKind(gen, kw.second, z);
      const std::string where = hc::toString(kw.first) + " at waist " + std::to_string(z);
      EXPECT_LE(d.lateral, m.lateral) << where;
      EXPECT_LE(d.fore_aft, m.fore_aft) << where;
      EXPECT_LE(d.yaw, m.yaw) << where;
      EXPECT_LE(d.lateral, any.lateral) << where;
      EXPECT_LE(d.fore_aft, any.fore_aft) << where;
      // The walks sway at all: the measurement is not vacuous.
      if (kw.first != hc::MotionKind::Waist) {
        EXPECT_GT(d.lateral + d.fore_aft, 0.005) << where;
      }
      ++measured;
    }
  }
  EXPECT_EQ(measured, 36);
}

TEST(Sway, MarginsFileErrors) {
  EXPECT_THROW(hc::parseSwayMargins("safety_margin: 0.01\n", "t"), hc::CollisionError);
  const std::string kinds =
      "any: {lateral: 0.1, fore_aft: 0.1, yaw_deg: 1}\n"
      "forward: {lateral: 0.05, fore_aft: 0.02, yaw_deg: 0}\n"
      "backward: {lateral: 0.05, fore_aft: 0.02, yaw_deg: 0}\n"
      "sideways: {lateral: 0.05, fore_aft: 0.02, yaw_deg: 0}\n"
      "turn: {lateral: 0.05, fore_aft: 0.02, yaw_deg: 0}\n"
      "waist: {lateral: 0.05, fore_aft: 0.02, yaw_deg: 0}\n";
  const hc::SwayMargins m = hc::parseSwayMargins("safety_margin: 0.01\n" + kinds, "t");
  EXPECT_NEAR(m[hc::MotionKind::Forward].lateral, 0.06, 1e-12);
  EXPECT_NEAR(m[hc::MotionKind::Forward].fore_aft, 0.03, 1e-12);
  try {
    hc::parseSwayMargins("safety_margin: 0.01\nsideway: {lateral: 0}\n" + kinds, "t.yaml");
    FAIL() << "no error";
  } catch (const hc::CollisionError& e) {
    EXPECT_NE(std::string(e.what()).find("t.yaml: sideway"), std::string::npos) << e.what();
  }
  // Any must cover every kind.
  std::string bad = kinds;
  bad.replace(bad.find("forward: {lateral: 0.05"), 23, "forward: {lateral: 0.50");
  EXPECT_THROW(hc::parseSwayMargins("safety_margin: 0.01\n" + bad, "t"), hc::CollisionError);
}

// The short walk checks a move that flows from one of another kind as Any only over its first
// collision::kTransitionSubMoves sub-moves and as its own kind beyond: every frame of walks that
// change kind is within the margins of a path point checked with some kind, at every waist
// height, and the parts checked with the moves' own kinds do hold frames.
TEST(Sway, TransitionsStayWithinTheMarginsOfTheKindsChecked) {
  const hc::SwayMargins margins = hc::loadSwayMargins();
  const auto robot = hm::RobotModel::loadDefault();
  const hw::PatternGenerator gen(robot, hw::WalkingConfig::load(hw::WalkingConfig::defaultPath()));
  const auto walks = hw::swayTransitionWalks();
  for (double z : hw::swayMeasurementHeights(robot->halfSittingWaistHeight())) {
    const hw::KindSway k = hw::measureTransitions(gen, walks, z, margins);
    const std::string where = "waist " + std::to_string(z);
    EXPECT_EQ(k.uncovered, 0) << where << ": worst lateral " << k.worst_uncovered.lateral
                              << " fore-aft " << k.worst_uncovered.fore_aft << " yaw "
                              << k.worst_uncovered.yaw;
    for (hc::MotionKind kind : {hc::MotionKind::Forward, hc::MotionKind::Backward,
                                hc::MotionKind::Sideways, hc::MotionKind::Turn}) {
      const hw::SwayDeviation& d = k[kind];
      EXPECT_GT(d.lateral + d.fore_aft, 0.005) << where << " " << hc::toString(kind);
      EXPECT_LE(d.yaw, margins[kind].yaw) << where;
    }
  }
  // Not vacuous: with Any's margins no wider than a sidestep's, the turns' lag is outside.
  hc::SwayMargins tight = margins;
  tight.kind[static_cast<int>(hc::MotionKind::Any)] = margins[hc::MotionKind::Sideways];
  int uncovered = 0;
  for (double z : hw::swayMeasurementHeights(robot->halfSittingWaistHeight()))
    uncovered += hw::measureTransitions(gen, walks, z, tight).uncovered;
  EXPECT_GT(uncovered, 0);
}
