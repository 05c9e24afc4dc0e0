// The 200 Hz pattern generator checked against physics: multibody ZMP in the support polygon,
// cart-table ZMP tracking, joint limits and velocities, final pose, continuity, non-sliding
// support feet, step timing; swing trajectories, support polygons and the multibody ZMP formula.
#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "humanoid_mldof/collision/map_snapshot.h"
#include "humanoid_mldof/collision/whole_body_checker.h"
#include "humanoid_mldof/model/robot_model.h"
#include "humanoid_mldof/walking/motion_check.h"
#include "humanoid_mldof/walking/multibody_zmp.h"
#include "humanoid_mldof/walking/pattern_generator.h"
#include "humanoid_mldof/walking/swing_trajectory.h"
#include "humanoid_mldof/walking/walking_error.h"
#include "humanoid_mldof/world/scenario.h"

#include "default_generator.h"

namespace hw = humanoid_mldof::walking;
using humanoid_mldof::model::JointVector;
using humanoid_mldof::model::RobotModel;
using hw::SolePose;
using hw::Support;
using hw::WalkCommand;
using hw::WalkCommands;

namespace {

using hw::test::generator;
using hw::test::kDeg;
using hw::test::robot;

// start * commands, composed independently of the footstep planner (2-D rigid transforms).
Eigen::Vector3d composeCommands(const SolePose& start, const WalkCommands& cmds) {
  Eigen::Isometry2d t = Eigen::Translation2d(start.x, start.y) * Eigen::Rotation2Dd(start.yaw);
  for (const WalkCommand& c : cmds)
    if (c.type == WalkCommand::Type::Move)
      t = t * (Eigen::Translation2d(c.dx, c.dy) * Eigen::Rotation2Dd(c.dtheta));
  return {t.translation().x(), t.translation().y(), Eigen::Rotation2Dd(t.linear()).angle()};
}

double angleDiff(double a, double b) { return std::remainder(a - b, 2.0 * M_PI); }

double yawOf(const Eigen::Isometry3d& t) { return std::atan2(t.linear()(1, 0), t.linear()(0, 0)); }

// Every physical target of the walk (balance, limits, arrival) plus the continuity / contact /
// timing properties.
void checkWalk(const WalkCommands& cmds, const SolePose& start, double waist) {
  const RobotModel& m = *robot();
  const hw::WalkingConfig& cfg = generator().config();
  const hw::WalkResult r = generator().walk(cmds, start, waist);
  const hw::WalkMotion& mo = r.motion;
  const std::size_t n = mo.size();
  ASSERT_EQ(n, static_cast<std::size_t>(r.plan.num_ticks) + 1);
  ASSERT_GT(n, 10u);
  ASSERT_EQ(mo.q.rows(), 30);
  ASSERT_EQ(mo.joint_names.size(), 30u);
  EXPECT_EQ(mo.joint_names[0], "r_hip_yaw_joint");

  // Cart-table ZMP tracks its reference within 1 cm.
  EXPECT_LE(r.com.maxZmpTrackingError(), 0.01);
  // The whole-body CoM is the preview-control CoM (base fixed point).
  EXPECT_LT(mo.max_com_residual, 1e-4);

  // Multibody ZMP inside the support polygon with >= 1 cm margin at every tick.
  const auto zmp = hw::multibodyZmp(m, mo);
  ASSERT_EQ(zmp.size(), n);
  double min_margin = 1e9;
  for (std::size_t k = 0; k < n; ++k) {
    const auto& f = mo.frames[k];
    const double margin = hw::supportPolygon(f.support, f.l_sole, f.r_sole, m).signedMargin(zmp[k]);
    min_margin = std::min(min_margin, margin);
  }
  EXPECT_GE(min_margin, 0.01);

  // No joint-limit violation, velocities within the URDF limits.
  EXPECT_EQ(mo.joint_limit_violations, 0) << mo.first_limit_violation;
  EXPECT_LE(mo.maxJointVelocityRatio(m), 1.0);
  for (std::size_t k = 0; k < n; ++k) ASSERT_TRUE(m.withinLimits(mo.jointPositions(k))) << k;

  // Final pose (mid-sole, where the robot stands) within 2 cm and 2 deg of start * commands.
  const Eigen::Vector3d goal = composeCommands(start, cmds);
  const SolePose fin = hw::midPose(mo.frames.back().left, mo.frames.back().right);
  EXPECT_LE(std::hypot(fin.x - goal.x(), fin.y - goal.y()), 0.02);
  EXPECT_LE(std::fabs(angleDiff(fin.yaw, goal.z())), 2.0 * kDeg);

  // Base: the feet's mean yaw, the phase's waist height, level.
  for (std::size_t k = 0; k < n; ++k) {
    const auto& f = mo.frames[k];
    ASSERT_NEAR(angleDiff(yawOf(f.base), hw::midPose(f.left, f.right).yaw), 0.0, 1e-9) << k;
    ASSERT_NEAR(f.base.translation().z(), r.com.waist_height[k], 1e-12) << k;
    ASSERT_NEAR(f.base.linear()(2, 2), 1.0, 1e-12) << k;
  }

  // No per-tick jumps: CoM, base and soles move at most a few mm per 5 ms tick, and the CoM's
  // second difference (acceleration) stays bounded.
  for (std::size_t k = 1; k < n; ++k) {
    const auto& a = mo.frames[k - 1];
    const auto& b = mo.frames[k];
    ASSERT_LT((b.com - a.com).norm(), 0.004) << "CoM jump at tick " << k;
    ASSERT_LT((b.base.translation() - a.base.translation()).norm(), 0.005) << k;
    ASSERT_LT((b.l_sole.translation() - a.l_sole.translation()).norm(), 0.006) << k;
    ASSERT_LT((b.r_sole.translation() - a.r_sole.translation()).norm(), 0.006) << k;
    ASSERT_LT((mo.q.col(k) - mo.q.col(k - 1)).cwiseAbs().maxCoeff(), 0.03) << k;
    if (k + 1 < n) {
      const Eigen::Vector3d acc = (mo.frames[k + 1].com - 2.0 * b.com + a.com) / (mo.dt * mo.dt);
      ASSERT_LT(acc.norm(), 3.0) << "CoM acceleration at tick " << k;
    }
  }

  // The support foot does not slide: while a foot supports (in this tick and the previous one),
  // its sole pose is exactly constant and on the ground.
  for (std::size_t k = 1; k < n; ++k) {
    const auto& a = mo.frames[k - 1];
    const auto& b = mo.frames[k];
    const bool left = a.support != Support::Right && b.support != Support::Right;
    const bool right = a.support != Support::Left && b.support != Support::Left;
    if (left) {
      ASSERT_LT((b.l_sole.translation() - a.l_sole.translation()).norm(), 1e-12) << k;
      ASSERT_NEAR(b.l_sole.translation().z(), 0.0, 1e-12) << k;
    }
    if (right) {
      ASSERT_LT((b.r_sole.translation() - a.r_sole.translation()).norm(), 1e-12) << k;
      ASSERT_NEAR(b.r_sole.translation().z(), 0.0, 1e-12) << k;
    }
  }

  // Step times exactly as configured: each swing lasts the single-support time, the foot is in
  // the air strictly between lift-off and touch-down and on the ground otherwise, and it lifts
  // off and touches down with zero velocity.
  EXPECT_FALSE(r.plan.footsteps.empty());
  for (const hw::Footstep& s : r.plan.footsteps) {
    EXPECT_NEAR(s.t_touchdown - s.t_liftoff, cfg.singleSupportTime(), 1e-9);
    const bool left = s.swing == humanoid_mldof::model::Side::Left;
    const int k0 = static_cast<int>(std::lround(s.t_liftoff / mo.dt));
    const int k1 = static_cast<int>(std::lround(s.t_touchdown / mo.dt));
    EXPECT_NEAR(k0 * mo.dt, s.t_liftoff, 1e-9);
    for (int k = k0 - 2; k <= k1 + 2; ++k) {
      if (k < 0 || k >= static_cast<int>(n)) continue;
      const auto& f = mo.frames[k];
      const double z = (left ? f.l_sole : f.r_sole).translation().z();
      if (k > k0 && k < k1) {
        ASSERT_GT(z, 0.0) << "tick " << k;
        ASSERT_EQ(f.support, left ? Support::Right : Support::Left) << "tick " << k;
      } else {
        ASSERT_NEAR(z, 0.0, 1e-12) << "tick " << k;
      }
    }
    const auto& lift = mo.frames[k0 + 1];
    const auto& lift0 = mo.frames[k0];
    const auto& land = mo.frames[k1];
    const auto& land0 = mo.frames[k1 - 1];
    // Quintic start: one tick after lift-off the foot has moved by O(tau^3) only.
    const Eigen::Isometry3d& a0 = left ? lift0.l_sole : lift0.r_sole;
    const Eigen::Isometry3d& a1 = left ? lift.l_sole : lift.r_sole;
    const Eigen::Isometry3d& b0 = left ? land0.l_sole : land0.r_sole;
    const Eigen::Isometry3d& b1 = left ? land.l_sole : land.r_sole;
    EXPECT_LT((a1.translation() - a0.translation()).norm(), 1e-4);
    EXPECT_LT((b1.translation() - b0.translation()).norm(), 1e-4);
  }
}

const SolePose kOrigin{0.0, 0.0, 0.0};

}  // namespace

// --- swing foot ---------------------------------------------------------------------------------

TEST(SwingFoot, ZeroVelocityAtLiftOffAndTouchDownPeakAtMid) {
  const SolePose a{0.0, 0.1, 0.0}, b{0.3, 0.15, 20 * kDeg};
  const double h = 0.05;
  const hw::SwingSample s0 = hw::swingFoot(a, b, 1.0, 1.6, h, 1.0);
  const hw::SwingSample s1 = hw::swingFoot(a, b, 1.0, 1.6, h, 1.6);
  const hw::SwingSample sm = hw::swingFoot(a, b, 1.0, 1.6, h, 1.3);
  EXPECT_LT(s0.velocity.norm(), 1e-12);
  EXPECT_LT(s1.velocity.norm(), 1e-12);
  EXPECT_NEAR(s0.yaw_rate, 0.0, 1e-12);
  EXPECT_NEAR(s1.yaw_rate, 0.0, 1e-12);
  EXPECT_LT((s0.pose.translation() - Eigen::Vector3d(0.0, 0.1, 0.0)).norm(), 1e-12);
  EXPECT_LT((s1.pose.translation() - Eigen::Vector3d(0.3, 0.15, 0.0)).norm(), 1e-12);
  EXPECT_NEAR(s1.yaw, 20 * kDeg, 1e-12);
  EXPECT_NEAR(sm.pose.translation().z(), h, 1e-12);
  EXPECT_NEAR(sm.pose.translation().x(), 0.15, 1e-12);
  // Clamped outside the swing.
  EXPECT_LT(
      (hw::swingFoot(a, b, 1.0, 1.6, h, 0.5).pose.translation() - s0.pose.translation()).norm(),
      1e-12);
  // Velocity is the derivative of the position (central difference).
  const double t = 1.17, e = 1e-6;
  const Eigen::Vector3d fd = (hw::swingFoot(a, b, 1.0, 1.6, h, t + e).pose.translation() -
                              hw::swingFoot(a, b, 1.0, 1.6, h, t - e).pose.translation()) /
                             (2 * e);
  EXPECT_LT((fd - hw::swingFoot(a, b, 1.0, 1.6, h, t).velocity).norm(), 1e-6);
  // Zero acceleration at the ends: the velocity one microsecond in is ~0.
  EXPECT_LT(hw::swingFoot(a, b, 1.0, 1.6, h, 1.0 + 1e-4).velocity.norm(), 1e-5);
}

TEST(SwingFoot, YawTakesTheShortWayAndBadArgumentsThrow) {
  const SolePose a{0, 0, 170 * kDeg}, b{0, 0, -170 * kDeg};
  const hw::SwingSample m = hw::swingFoot(a, b, 0.0, 1.0, 0.05, 0.5);
  EXPECT_NEAR(std::fabs(angleDiff(m.yaw, M_PI)), 0.0, 1e-9);
  EXPECT_THROW(hw::swingFoot(a, b, 1.0, 1.0, 0.05, 0.5), hw::WalkingError);
  EXPECT_THROW(hw::swingFoot(a, b, 0.0, 1.0, -0.01, 0.5), hw::WalkingError);
}

// --- support polygon ----------------------------------------------------------------------------

TEST(SupportPolygon, HullAndSignedMargin) {
  const auto hull = hw::convexHull({{0, 0}, {1, 0}, {1, 1}, {0, 1}, {0.5, 0.5}, {0.2, 0.9}});
  ASSERT_EQ(hull.size(), 4u);
  const hw::SupportPolygon p{hull};
  EXPECT_NEAR(p.signedMargin({0.5, 0.5}), 0.5, 1e-12);
  EXPECT_NEAR(p.signedMargin({0.9, 0.5}), 0.1, 1e-12);
  EXPECT_NEAR(p.signedMargin({1.3, 0.5}), -0.3, 1e-12);
  EXPECT_NEAR(p.signedMargin({2.0, 2.0}), -std::sqrt(2.0), 1e-12);
  EXPECT_THROW(hw::convexHull({{0, 0}, {1, 1}, {2, 2}}), hw::WalkingError);
}

TEST(SupportPolygon, SingleAndDoubleSupport) {
  const RobotModel& m = *robot();
  const auto& g = m.legGeometry(humanoid_mldof::model::Side::Left);
  const Eigen::Isometry3d l = hw::solePoseOnGround({0.0, 0.1, 0.0});
  const Eigen::Isometry3d r = hw::solePoseOnGround({0.0, -0.1, 0.0});
  const auto single = hw::supportPolygon(Support::Left, l, r, m);
  EXPECT_NEAR(single.signedMargin({0.0, 0.1}), 0.5 * g.sole_width, 1e-12);
  EXPECT_LT(single.signedMargin({0.0, 0.0}), 0.0);
  const auto both = hw::supportPolygon(Support::Double, l, r, m);
  EXPECT_NEAR(both.signedMargin({0.0, 0.0}), 0.5 * g.sole_length, 1e-12);
  EXPECT_NEAR(hw::supportPolygon(Support::Right, l, r, m).signedMargin({0.0, -0.1}),
              0.5 * g.sole_width, 1e-12);
}

// --- multibody ZMP ------------------------------------------------------------------------------

TEST(MultibodyZmp, StandingStillIsTheCoMProjection) {
  const RobotModel& m = *robot();
  const auto poses = m.forwardKinematics(m.halfSitting());
  std::vector<humanoid_mldof::model::LinkPoses> motion(5, poses);
  const auto zmp = hw::multibodyZmp(m, motion, 0.005);
  const Eigen::Vector3d c = m.centerOfMass(poses);
  for (const auto& p : zmp) EXPECT_LT((p - c.head<2>()).norm(), 1e-12);
}

TEST(MultibodyZmp, RigidBodyAcceleratingIsTheCartTableFormula) {
  // The whole body translating with constant acceleration a: p = c - (c_z / g) a exactly
  // (central differences are exact for quadratics; no rotation, no angular momentum).
  const RobotModel& m = *robot();
  const auto poses = m.forwardKinematics(m.halfSitting());
  const double dt = 0.005;
  const Eigen::Vector3d acc(0.8, -0.5, 0.0);
  std::vector<humanoid_mldof::model::LinkPoses> motion;
  for (int k = 0; k < 20; ++k) {
    const double t = k * dt;
    Eigen::Isometry3d base = Eigen::Isometry3d::Identity();
    base.translation() = Eigen::Vector3d(0, 0, 0.649) + 0.5 * acc * t * t;
    auto p = poses;
    for (auto& x : p) x = base * x;
    motion.push_back(p);
  }
  const auto zmp = hw::multibodyZmp(m, motion, dt);
  for (int k = 1; k + 1 < 20; ++k) {
    const Eigen::Vector3d c = m.centerOfMass(motion[k]);
    const Eigen::Vector2d expect = c.head<2>() - c.z() / hw::kGravity * acc.head<2>();
    EXPECT_LT((zmp[k] - expect).norm(), 1e-9) << k;
  }
  // A pitching body: the links' own angular momentum (inertias) moves the ZMP, so the H' term
  // must make a difference.
  std::vector<humanoid_mldof::model::LinkPoses> spin;
  for (int k = 0; k < 20; ++k) {
    const double th = 0.5 * 4.0 * std::pow(k * dt, 2);  // angular acceleration 4 rad/s^2
    Eigen::Isometry3d base = Eigen::Isometry3d::Identity();
    base.translation() = Eigen::Vector3d(0, 0, 0.649);
    base.linear() = Eigen::AngleAxisd(th, Eigen::Vector3d::UnitY()).matrix();
    auto p = poses;
    for (auto& x : p) x = base * x;
    spin.push_back(p);
  }
  const auto with = hw::multibodyZmp(m, spin, dt, true);
  const auto without = hw::multibodyZmp(m, spin, dt, false);
  EXPECT_GT(std::fabs(with[10].x() - without[10].x()), 1e-4);
}

// --- the walks ----------------------------------------------------------------------------------

TEST(PatternGenerator, StraightWalk) {
  checkWalk({WalkCommand::move(1.0, 0.0, 0.0)}, kOrigin, robot()->halfSittingWaistHeight());
}

TEST(PatternGenerator, SideStep) {
  checkWalk({WalkCommand::move(0.0, 0.3, 0.0), WalkCommand::move(0.0, -0.2, 0.0)},
            SolePose{0.5, -1.0, 30 * kDeg}, robot()->halfSittingWaistHeight());
}

TEST(PatternGenerator, TurnInPlace) {
  checkWalk({WalkCommand::move(0.0, 0.0, 90 * kDeg), WalkCommand::move(0.0, 0.0, -45 * kDeg)},
            kOrigin, robot()->halfSittingWaistHeight());
}

TEST(PatternGenerator, LoweredWaistWalk) {
  checkWalk({WalkCommand::move(0.6, 0.1, 10 * kDeg)}, kOrigin, 0.45);
}

// The planner's largest inputs (its merged runs of the 0.05 m / 10 deg Table I inputs, and a
// shortcut's mixed move) at low waists: every tick within the joint limits (checkWalk checks
// each tick's joints and the physical targets).
const WalkCommands kLargestPlannerInputs = {
    WalkCommand::move(1.0, 0.0, 0.0),        WalkCommand::move(0.0, 0.5, 0.0),
    WalkCommand::move(0.0, -0.5, 0.0),       WalkCommand::move(0.0, 0.0, 90 * kDeg),
    WalkCommand::move(0.0, 0.0, -90 * kDeg), WalkCommand::move(0.6, 0.3, 20 * kDeg)};

TEST(PatternGenerator, WaistPoint4WalkWithinJointLimits) {
  checkWalk(kLargestPlannerInputs, kOrigin, 0.40);
}

TEST(PatternGenerator, LowestWalkingWaistWithinJointLimits) {
  const double h = hw::lowestWalkingWaistHeight(*robot(), generator().config());
  ASSERT_LE(h, 0.40);
  // 2 mm above it (at the boundary itself only very short strides pass the margin).
  checkWalk(kLargestPlannerInputs, kOrigin, h + 0.002);
}

TEST(PatternGenerator, StopChangeHeightContinue) {
  checkWalk({WalkCommand::move(0.4, 0.0, 0.0), WalkCommand::waist(-0.15),
             WalkCommand::move(0.4, 0.0, 0.0), WalkCommand::waist(0.1),
             WalkCommand::move(0.2, 0.1, -20 * kDeg)},
            kOrigin, robot()->halfSittingWaistHeight());
}

TEST(PatternGenerator, WaistChangeHappensStandingOnBothFeet) {
  const double z0 = robot()->halfSittingWaistHeight();
  const hw::WalkResult r = generator().walk(
      {WalkCommand::move(0.3, 0.0, 0.0), WalkCommand::waist(-0.2), WalkCommand::move(0.3, 0, 0)},
      kOrigin, z0);
  bool lowered = false;
  for (std::size_t k = 1; k < r.motion.size(); ++k) {
    const auto& f = r.motion.frames[k];
    const double dz = r.com.waist_height[k] - r.com.waist_height[k - 1];
    if (dz != 0.0) {
      EXPECT_EQ(f.support, Support::Double) << k;
      EXPECT_LT(std::fabs(dz), 0.005) << k;  // smooth, no jump
    }
    lowered = lowered || std::fabs(f.base.translation().z() - (z0 - 0.2)) < 1e-9;
  }
  EXPECT_TRUE(lowered);
  EXPECT_NEAR(r.motion.frames.back().base.translation().z(), z0 - 0.2, 1e-9);
}

TEST(PatternGenerator, UpperBodyHoldsHalfSittingOrTheOverride) {
  const RobotModel& m = *robot();
  const hw::WalkResult r =
      generator().walk({WalkCommand::move(0.3, 0, 0)}, kOrigin, m.halfSittingWaistHeight());
  const JointVector hs = m.halfSitting();
  for (std::size_t k = 0; k < r.motion.size(); ++k)
    for (int j = 12; j < 30; ++j) ASSERT_EQ(r.motion.q(j, k), hs[j]) << j;

  hw::PatternGeneratorOptions opt;
  const int chest = m.jointIndex("chest_pitch_joint");
  opt.joint_overrides = {{chest, 0.3}};
  const hw::PatternGenerator g(robot(), hw::WalkingConfig::defaults(), opt);
  const hw::WalkResult r2 = g.walk({WalkCommand::move(0.3, 0, 0)}, kOrigin, 0.6);
  for (std::size_t k = 0; k < r2.motion.size(); ++k) ASSERT_EQ(r2.motion.q(chest, k), 0.3);
  // The CoM still follows the preview-control CoM with the chest bent.
  EXPECT_LT(r2.motion.max_com_residual, 1e-4);

  opt.joint_overrides = {{m.jointIndex("l_knee_joint"), 0.3}};
  try {
    hw::PatternGenerator bad(robot(), hw::WalkingConfig::defaults(), opt);
    FAIL() << "leg override accepted";
  } catch (const hw::WalkingError& e) {
    EXPECT_NE(std::string(e.what()).find("l_knee_joint"), std::string::npos) << e.what();
  }
  opt.joint_overrides = {{chest, 5.0}};
  EXPECT_THROW(hw::PatternGenerator(robot(), hw::WalkingConfig::defaults(), opt), hw::WalkingError);
}

TEST(PatternGenerator, SameInputSameMotion) {
  const WalkCommands c = {WalkCommand::move(0.5, 0.1, 0.2)};
  const auto a = generator().walk(c, kOrigin, 0.6);
  const auto b = generator().walk(c, kOrigin, 0.6);
  EXPECT_EQ(a.motion.q, b.motion.q);
}

// --- bad input ----------------------------------------------------------------------------------

TEST(PatternGeneratorBadInput, EmptyListIsAStandingNoOp) {
  const double z = robot()->halfSittingWaistHeight();
  const hw::WalkResult r = generator().walk({}, SolePose{1.0, 2.0, 0.5}, z);
  EXPECT_TRUE(r.plan.footsteps.empty());
  ASSERT_EQ(r.motion.size(), 1u);
  const auto& f = r.motion.frames[0];
  const SolePose mid = hw::midPose(f.left, f.right);
  EXPECT_NEAR(mid.x, 1.0, 1e-12);
  EXPECT_NEAR(mid.y, 2.0, 1e-12);
  EXPECT_NEAR(mid.yaw, 0.5, 1e-12);
  EXPECT_NEAR(f.base.translation().z(), z, 1e-12);
  EXPECT_EQ(r.motion.joint_limit_violations, 0);
}

namespace {
void expectRejected(const WalkCommands& c, double waist, int index, const std::string& words) {
  try {
    generator().walk(c, kOrigin, waist);
    FAIL() << "accepted: " << words;
  } catch (const hw::WalkingError& e) {
    const std::string msg = e.what();
    EXPECT_EQ(e.commandIndex(), index) << msg;
    EXPECT_NE(msg.find("command " + std::to_string(index)), std::string::npos) << msg;
    EXPECT_NE(msg.find(words), std::string::npos) << msg;
  }
}
}  // namespace

// --- waist ramps: the height changes while walking -------------------------------------------

// The multibody ZMP margin of a 0.2 m ramp over the move's steps, forward and sideways,
// lowering and raising (`walk` on these commands prints the same): >= 1.4 cm, as walking at a
// constant height (1.45-1.75 cm).
TEST(PatternGenerator, WaistRampWalksKeepTheZmpInside) {
  const double z0 = robot()->halfSittingWaistHeight();
  for (double dz : {-0.2, 0.2}) {
    const double start = dz < 0 ? z0 : z0 - 0.2;
    checkWalk({WalkCommand::move(0.855, 0, 0, dz)}, kOrigin, start);  // 6 steps
    checkWalk({WalkCommand::move(0.0, 0.2, 0, dz)}, kOrigin, start);  // sideways
    checkWalk({WalkCommand::move(0.3, 0, 0), WalkCommand::move(0.8, 0.1, 0.2, dz),
               WalkCommand::move(0.2, 0, -0.3)},
              kOrigin, start);
  }
}

TEST(PatternGenerator, WaistRampCoMHeightIsContinuousAndTheMarginHolds) {
  const double z0 = robot()->halfSittingWaistHeight();
  const hw::WalkResult r =
      generator().walk({WalkCommand::move(0.3, 0, 0), WalkCommand::move(1.14, 0, 0, -0.2),
                        WalkCommand::move(0.75, 0, 0, 0.2)},
                       kOrigin, z0);
  const hw::WalkMotion& mo = r.motion;
  double low = 1.0;
  for (std::size_t k = 1; k < mo.size(); ++k) {
    // The CoM height moves by < 1 mm per tick (0.1 m/s peak) and without jumps in velocity.
    ASSERT_LT(std::fabs(r.com.com[k].z() - r.com.com[k - 1].z()), 0.001) << k;
    ASSERT_LT(std::fabs(r.com.com_vel[k].z() - r.com.com_vel[k - 1].z()), 0.005) << k;
    low = std::min(low, mo.frames[k].base.translation().z());
    // The waist moves while a foot swings (no stop for it).
  }
  EXPECT_NEAR(low, z0 - 0.2, 1e-9);
  EXPECT_NEAR(mo.frames.back().base.translation().z(), z0, 1e-9);
  bool swinging_while_moving = false;
  for (std::size_t k = 1; k < mo.size(); ++k)
    swinging_while_moving |= mo.frames[k].support != Support::Double &&
                             r.com.waist_height[k] != r.com.waist_height[k - 1];
  EXPECT_TRUE(swinging_while_moving);
  EXPECT_GE(hw::minZmpSupportMargin(*robot(), mo), 0.014);
  EXPECT_EQ(mo.joint_limit_violations, 0) << mo.first_limit_violation;
}

TEST(PatternGeneratorBadInput, NanInfWaistRangeAndReach) {
  const double z = robot()->halfSittingWaistHeight();
  expectRejected({WalkCommand::move(0.2, 0, 0), WalkCommand::move(NAN, 0, 0)}, z, 1, "finite");
  expectRejected({WalkCommand::move(0.2, 0, INFINITY)}, z, 0, "finite");
  expectRejected({WalkCommand::waist(-0.1), WalkCommand::waist(-1.0)}, z, 1, "outside");
  expectRejected({WalkCommand::move(0.1, 0, 0), WalkCommand::waist(+0.5)}, z, 1, "outside");
  // At the highest waist the legs are almost straight: a forward step exceeds their reach.
  expectRejected({WalkCommand::move(0.3, 0, 0)}, robot()->maxWaistHeight(), 0, "reach");
  // At the model's lowest (standing) waist no step stays within the joint limits.
  expectRejected({WalkCommand::move(0.1, 0, 0)}, robot()->minWaistHeight(), 0, "_joint = ");
}

// --- the executed motion against a map ----------------------------------------------------------

namespace {
humanoid_mldof::collision::MapSnapshotConstPtr mapWith(const humanoid_mldof::world::Box& box) {
  humanoid_mldof::world::Scenario s;
  s.name = "test";
  s.bounds = {-3, 3, -3, 3};
  s.resolution = 0.02;
  s.goal = {2, 0, 0};
  s.obstacles = {box};
  return humanoid_mldof::collision::MapSnapshot::create(humanoid_mldof::world::buildOctree(s));
}
}  // namespace

TEST(MotionCheck, BeamHitsTheHeadAtHalfSittingNotWithTheWaistLowered) {
  // A beam across the path, underside at 1.40 m: the head top is at ~1.54 m at half-sitting and
  // ~1.34 m at a 0.45 m waist.
  humanoid_mldof::world::Box beam;
  beam.size = {0.2, 3.0, 0.2};
  beam.center = {1.0, 0.0, 1.5};
  humanoid_mldof::collision::WholeBodyChecker checker(robot(), mapWith(beam));
  const WalkCommands cmds = {WalkCommand::move(1.6, 0.0, 0.0)};

  const hw::WalkResult high = generator().walk(cmds, kOrigin, robot()->halfSittingWaistHeight());
  const auto hit = hw::checkMotion(checker, high.motion);
  ASSERT_TRUE(hit.has_value());
  EXPECT_EQ(hit->link, "head");
  ASSERT_GT(hit->frame, 0u);
  EXPECT_DOUBLE_EQ(hit->time_s, high.motion.frames[hit->frame].t);
  // It is the FIRST colliding frame: the one before is free, and the head is near the beam.
  const auto& before = high.motion.frames[hit->frame - 1];
  EXPECT_TRUE(
      checker.firstCollidingLink(before.base, high.motion.jointPositions(hit->frame - 1)).empty());
  EXPECT_GT(high.motion.frames[hit->frame].base.translation().x(), 0.6);
  EXPECT_LT(high.motion.frames[hit->frame].base.translation().x(), 1.0);

  const hw::WalkResult low = generator().walk(cmds, kOrigin, 0.45);
  EXPECT_FALSE(hw::checkMotion(checker, low.motion).has_value());
}

TEST(MotionCheck, AKneeHighBlockHitsALeg) {
  humanoid_mldof::world::Box block;
  block.size = {0.2, 3.0, 0.3};
  block.center = {0.8, 0.0, 0.15};
  humanoid_mldof::collision::WholeBodyChecker checker(robot(), mapWith(block));
  const hw::WalkResult r = generator().walk({WalkCommand::move(1.2, 0.0, 0.0)}, kOrigin,
                                            robot()->halfSittingWaistHeight());
  const auto hit = hw::checkMotion(checker, r.motion);
  ASSERT_TRUE(hit.has_value());
  const std::string& l = hit->link;
  EXPECT_TRUE(l.rfind("l_", 0) == 0 || l.rfind("r_", 0) == 0) << l;  // a leg (or foot) link
  // Walking away from the block is free.
  const hw::WalkResult away = generator().walk({WalkCommand::move(-0.3, 0.0, 0.0)}, kOrigin,
                                               robot()->halfSittingWaistHeight());
  EXPECT_FALSE(hw::checkMotion(checker, away.motion).has_value());
}

// --- upper-body joint motions (Joints commands)
// ---------------------------------------------------

namespace {

using Targets = std::vector<std::pair<std::string, double>>;
// Arms straight down at the sides (the hands' span shrinks from 0.70 m to the shoulders' width).
const Targets kTucked = {{"l_shoulder_roll_joint", 0.0}, {"r_shoulder_roll_joint", 0.0}};
// Arms raised forward, chest bent: the upper body's CoM moves forward by centimetres.
const Targets kArmsForward = {
    {"l_shoulder_pitch_joint", -1.4}, {"r_shoulder_pitch_joint", -1.4}, {"chest_pitch_joint", 0.4}};
const Targets kNominal = {{"l_shoulder_roll_joint", 10 * kDeg},
                          {"r_shoulder_roll_joint", -10 * kDeg},
                          {"l_shoulder_pitch_joint", 15 * kDeg},
                          {"r_shoulder_pitch_joint", 15 * kDeg},
                          {"chest_pitch_joint", 0.0}};

bool isLeg(int j) { return j < 12; }  // requiredJoints(): the legs come first

}  // namespace

TEST(PatternGeneratorJoints, JointsReachTheTargetsWithinTheVelocityLimitsEveryTick) {
  const RobotModel& m = *robot();
  const hw::WalkingConfig& cfg = generator().config();
  const JointVector hs = m.halfSitting();
  const WalkCommands cmds = {WalkCommand::move(0.3, 0, 0), WalkCommand::jointTargets(kArmsForward),
                             WalkCommand::move(0.3, 0, 0)};
  const hw::WalkResult r = generator().walk(cmds, kOrigin, m.halfSittingWaistHeight());
  const hw::WalkMotion& mo = r.motion;
  ASSERT_EQ(r.plan.joint_motions.size(), 1u);
  const hw::Phase* motion = nullptr;
  for (const hw::Phase& ph : r.plan.phases)
    if (ph.jointMotion()) motion = &ph;
  ASSERT_NE(motion, nullptr);
  const int b = motion->tick_begin, e = motion->tick_end;
  for (const auto& [name, target] : kArmsForward) {
    const int j = m.jointIndex(name);
    const double limit = m.joints()[j].velocity;
    for (int k = 0; k < static_cast<int>(mo.size()); ++k) {
      const double q = mo.q(j, k);
      if (k <= b) {  // before: half-sitting
        ASSERT_EQ(q, hs[j]) << name << " tick " << k;
      }
      if (k >= e) {  // after: held, walking too
        ASSERT_EQ(q, target) << name << " tick " << k;
      }
      if (k > 0) {  // per 5 ms tick within joint_speed_ratio of the URDF limit
        ASSERT_LE(std::fabs(q - mo.q(j, k - 1)), cfg.joint_speed_ratio * limit * mo.dt + 1e-12)
            << name << " tick " << k;
      }
    }
    // It moves, and starts and ends at rest (quintic): the first and last tick move O(s^3).
    EXPECT_GT(std::fabs(mo.q(j, (b + e) / 2) - hs[j]), 0.1) << name;
    EXPECT_LT(std::fabs(mo.qdot(j, b)), 0.01 * limit) << name;
    EXPECT_LT(std::fabs(mo.qdot(j, e)), 0.01 * limit) << name;
    // The plan's posture query is what the generator streams.
    EXPECT_EQ(r.plan.postureAtTick((b + e) / 2)[j], mo.q(j, (b + e) / 2)) << name;
  }
  EXPECT_LE(mo.maxJointVelocityRatio(m), 1.0);
  EXPECT_EQ(mo.joint_limit_violations, 0) << mo.first_limit_violation;
  // The feet stand still while the joints move; the CoM stays on the preview-control CoM.
  for (int k = b; k <= e; ++k) {
    ASSERT_EQ(mo.frames[k].support, Support::Double) << k;
    ASSERT_EQ(mo.frames[k].l_sole.translation(), mo.frames[b].l_sole.translation()) << k;
  }
  EXPECT_LT(mo.max_com_residual, 1e-4);
}

TEST(PatternGeneratorJoints, ContinuousAcrossMoveWaistAndJointsBoundaries) {
  // checkWalk: multibody ZMP >= 1 cm inside the support polygon at every tick, no jumps of CoM,
  // base, soles or joints per tick, joint limits and velocities, final pose, CoM tracking.
  checkWalk({WalkCommand::move(0.3, 0, 0), WalkCommand::waist(-0.1),
             WalkCommand::jointTargets(kArmsForward), WalkCommand::move(0.3, 0.1, 0.2),
             WalkCommand::jointTargets(kTucked), WalkCommand::move(0.3, 0, 0),
             WalkCommand::jointTargets(kNominal), WalkCommand::waist(0.1),
             WalkCommand::move(0.2, 0, -0.2), WalkCommand::jointTargets(kTucked)},
            kOrigin, robot()->halfSittingWaistHeight());
}

TEST(PatternGeneratorJoints, WholeBodyCoMFollowsThePreviewCoMWithArmsForwardOrTucked) {
  const RobotModel& m = *robot();
  for (const Targets* t : {&kArmsForward, &kTucked}) {
    const hw::WalkResult r =
        generator().walk({WalkCommand::jointTargets(*t), WalkCommand::move(0.6, 0.1, 0.3)}, kOrigin,
                         m.halfSittingWaistHeight());
    const hw::WalkMotion& mo = r.motion;
    double worst = 0.0;
    for (std::size_t k = 0; k < mo.size(); ++k) {
      // Independently: the CoM of the streamed posture (every link by FK) at the streamed base.
      const Eigen::Vector3d c = mo.frames[k].base * m.centerOfMass(mo.jointPositions(k));
      worst = std::max(worst, (c - mo.frames[k].com_ref).head<2>().norm());
    }
    EXPECT_LT(worst, 1e-4);
    // Not vacuous: with the upper body taken at half-sitting, the same legs and base would put
    // the CoM centimetres off (arms forward); the base sits further back on the feet instead.
    const JointVector hs = m.halfSitting();
    const auto& first = mo.frames.front();
    const auto& last = mo.frames.back();
    JointVector q = mo.jointPositions(mo.size() - 1);
    for (int j = 12; j < 30; ++j) q[j] = hs[j];
    const double naive = (last.base * m.centerOfMass(q) - last.com_ref).head<2>().norm();
    auto baseOnFeet = [](const hw::WalkFrame& f) {
      const Eigen::Vector3d p = f.base.translation();
      return hw::midPose(f.left, f.right).relative({p.x(), p.y(), yawOf(f.base)});
    };
    const double back = baseOnFeet(last).x - baseOnFeet(first).x;
    if (t == &kArmsForward) {
      EXPECT_GT(naive, 0.01);
      EXPECT_LT(back, -0.01);
    } else {
      EXPECT_LT(std::fabs(back), 0.005);  // the arms come in sideways, symmetrically
    }
  }
}

TEST(PatternGeneratorJoints, ThePosturePersistsIntoTheNextWalk) {
  const RobotModel& m = *robot();
  const hw::WalkResult a =
      generator().walk({WalkCommand::jointTargets(kTucked), WalkCommand::move(0.2, 0, 0)}, kOrigin,
                       m.halfSittingWaistHeight());
  const hw::WalkResult b = generator().walk({WalkCommand::move(0.3, 0, 0)}, a.plan.final_base,
                                            a.plan.final_waist, a.plan.final_posture);
  const int l = m.jointIndex("l_shoulder_roll_joint");
  for (std::size_t k = 0; k < b.motion.size(); ++k) ASSERT_EQ(b.motion.q(l, k), 0.0) << k;
  // The second walk starts where the first stopped: the upper body exactly; the legs and the
  // base within what the first walk's CoM had not yet settled (its final standing time).
  const auto qa = a.motion.jointPositions(a.motion.size() - 1);
  const auto qb = b.motion.jointPositions(0);
  for (int j = 0; j < static_cast<int>(m.numJoints()); ++j)
    EXPECT_NEAR(qa[j], qb[j], isLeg(j) ? 3e-3 : 0.0) << m.joints()[j].name;
  EXPECT_LT(
      (a.motion.frames.back().base.translation() - b.motion.frames[0].base.translation()).norm(),
      2e-3);
}

TEST(PatternGeneratorJoints, BadJointsAreRejectedBeforeAnyMotion) {
  try {
    generator().walk({WalkCommand::move(0.2, 0, 0),
                      WalkCommand::jointTargets({{"r_shoulder_pitch_joint", -4.0}})},
                     kOrigin, robot()->halfSittingWaistHeight());
    FAIL() << "accepted";
  } catch (const hw::WalkingError& e) {
    EXPECT_EQ(e.commandIndex(), 1);
    EXPECT_NE(std::string(e.what()).find("'r_shoulder_pitch_joint'"), std::string::npos)
        << e.what();
  }
}

TEST(PatternGeneratorJoints, PreviewCoMHeightFollowsTheBentChest) {
  // A chest bent by 0.7 rad lowers the whole-body CoM by about 3 cm: the cart-table model's CoM
  // height follows it (the true CoM height of the streamed posture), before and after the bend.
  const RobotModel& m = *robot();
  const hw::WalkResult r = generator().walk(
      {WalkCommand::move(0.3, 0, 0), WalkCommand::jointTargets({{"chest_pitch_joint", 0.7}}),
       WalkCommand::move(0.3, 0, 0)},
      kOrigin, m.halfSittingWaistHeight());
  const hw::WalkMotion& mo = r.motion;
  double worst = 0.0;
  for (std::size_t k = 0; k < mo.size(); ++k)
    worst = std::max(worst, std::fabs(mo.frames[k].com.z() - mo.frames[k].com_ref.z()));
  // Within what the swing leg (4 mm when walking upright) and the legs leaning under the base
  // that moved back (2 mm) account for; without the posture's shift it would be 3.3 cm.
  EXPECT_LT(worst, 8e-3);
  const double drop = mo.frames.front().com_ref.z() - mo.frames.back().com_ref.z();
  EXPECT_GT(drop, 0.025);
  EXPECT_LT(mo.max_com_residual, 1e-4);
}
