// Closed-form leg IK checked against the URDF's forward kinematics (KDL, via RobotModel).
#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "humanoid_mldof/model/robot_model.h"
#include "humanoid_mldof/model/leg_ik.h"

using humanoid_mldof::model::JointVector;
using humanoid_mldof::model::RobotModel;
using humanoid_mldof::model::Side;
using humanoid_mldof::model::LegIk;
using humanoid_mldof::model::LegIkResult;

namespace {

const RobotModel& robot() {
  static const auto m = RobotModel::loadDefault();
  return *m;
}

const char* soleName(Side s) { return s == Side::Left ? "l_sole" : "r_sole"; }

Eigen::Isometry3d randomPose(std::mt19937& rng, double pos, double ang) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.translation() = Eigen::Vector3d(u(rng), u(rng), u(rng)) * pos;
  t.linear() = (Eigen::AngleAxisd(ang * u(rng), Eigen::Vector3d::UnitZ()) *
                Eigen::AngleAxisd(ang * u(rng), Eigen::Vector3d::UnitY()) *
                Eigen::AngleAxisd(ang * u(rng), Eigen::Vector3d::UnitX()))
                   .matrix();
  return t;
}

// Random reachable sole poses: random leg angles inside the limits (knee kept off the straight
// singularity), the sole pose from KDL FK, the base placed anywhere in odom.
void checkRoundTrip(Side side, unsigned seed) {
  const RobotModel& m = robot();
  const LegIk ik(m, side);
  const auto joints = m.legJoints(side);
  const int sole = m.linkIndex(soleName(side));
  ASSERT_GE(sole, 0);
  std::mt19937 rng(seed);
  double worst_pos = 0.0, worst_rot = 0.0;
  int solved = 0;
  for (int trial = 0; trial < 2000; ++trial) {
    JointVector q = m.halfSitting();
    for (int i = 0; i < 6; ++i) {
      const auto& j = m.joints()[joints[i]];
      double lo = j.lower, hi = j.upper;
      if (i == 3) lo = std::max(lo, 0.05);  // knee: away from the straight-leg singularity
      q[joints[i]] = std::uniform_real_distribution<double>(lo, hi)(rng);
    }
    const Eigen::Isometry3d base = randomPose(rng, 2.0, M_PI);
    const Eigen::Isometry3d sole_odom = base * m.forwardKinematics(q)[sole];

    const LegIkResult r = ik.solveSole(base, sole_odom);
    ASSERT_TRUE(r.ok) << "trial " << trial << ": " << r.reason;
    ++solved;
    JointVector q2 = m.halfSitting();
    for (int i = 0; i < 6; ++i) q2[joints[i]] = r.q[i];
    const Eigen::Isometry3d back = base * m.forwardKinematics(q2)[sole];
    worst_pos = std::max(worst_pos, (back.translation() - sole_odom.translation()).norm());
    worst_rot = std::max(worst_rot,
                         Eigen::AngleAxisd(back.linear() * sole_odom.linear().transpose()).angle());
  }
  EXPECT_EQ(solved, 2000);
  EXPECT_LT(worst_pos, 1e-6);
  EXPECT_LT(worst_rot, 1e-6);
}

}  // namespace

TEST(LegIk, FkOfIkEqualsPoseLeft) { checkRoundTrip(Side::Left, 1); }
TEST(LegIk, FkOfIkEqualsPoseRight) { checkRoundTrip(Side::Right, 2); }

TEST(LegIk, HalfSittingAnglesRecovered) {
  const RobotModel& m = robot();
  const JointVector q = m.halfSitting();
  const auto poses = m.forwardKinematics(q);
  for (Side side : {Side::Left, Side::Right}) {
    const LegIk ik(m, side);
    const LegIkResult r =
        ik.solveSole(Eigen::Isometry3d::Identity(), poses[m.linkIndex(soleName(side))]);
    ASSERT_TRUE(r.ok) << r.reason;
    for (int i = 0; i < 6; ++i) EXPECT_NEAR(r.q[i], q[m.legJoints(side)[i]], 1e-9) << i;
  }
}

TEST(LegIk, AnkleAndSoleAgree) {
  const RobotModel& m = robot();
  const auto poses = m.forwardKinematics(m.halfSitting());
  const LegIk ik(m, Side::Left);
  const LegIkResult a = ik.solveSole(Eigen::Isometry3d::Identity(), poses[m.linkIndex("l_sole")]);
  const LegIkResult b = ik.solveAnkle(Eigen::Isometry3d::Identity(), poses[m.linkIndex("l_ankle")]);
  ASSERT_TRUE(a.ok && b.ok);
  for (int i = 0; i < 6; ++i) EXPECT_NEAR(a.q[i], b.q[i], 1e-12);
}

TEST(LegIk, TooFarIsReportedNotClipped) {
  const RobotModel& m = robot();
  const LegIk ik(m, Side::Right);
  const auto& g = m.legGeometry(Side::Right);
  // Sole straight under the hip, 5 cm beyond the fully stretched leg.
  Eigen::Isometry3d sole = Eigen::Isometry3d::Identity();
  sole.translation() = g.hip - Eigen::Vector3d(0, 0, g.thigh + g.shank + g.ankle_height + 0.05);
  const LegIkResult r = ik.solveSole(Eigen::Isometry3d::Identity(), sole);
  EXPECT_FALSE(r.ok);
  EXPECT_EQ(r.status, LegIkResult::Status::OutOfReach);
  EXPECT_NE(r.reason.find("right leg"), std::string::npos) << r.reason;
  EXPECT_NE(r.reason.find("distance"), std::string::npos) << r.reason;
  // Too close: thigh = shank, so the ankle 1 cm under the hip is geometrically reachable but
  // needs a knee beyond its limit; that is reported too, naming the knee.
  sole.translation() = g.hip - Eigen::Vector3d(0, 0, g.ankle_height + 0.01);
  const LegIkResult c = ik.solveSole(Eigen::Isometry3d::Identity(), sole);
  EXPECT_FALSE(c.ok);
  EXPECT_EQ(c.status, LegIkResult::Status::BeyondLimits) << c.reason;
  EXPECT_NE(c.reason.find("r_knee_joint"), std::string::npos) << c.reason;
}

TEST(LegIk, BeyondLimitsIsReportedWithTheJoint) {
  const RobotModel& m = robot();
  const LegIk ik(m, Side::Left);
  const auto poses = m.forwardKinematics(m.halfSitting());
  // Foot turned 1.2 rad inward under the hip: reachable, but the hip yaw limit is 0.785.
  Eigen::Isometry3d sole = poses[m.linkIndex("l_sole")];
  sole.linear() = Eigen::AngleAxisd(1.2, Eigen::Vector3d::UnitZ()).matrix();
  const LegIkResult r = ik.solveSole(Eigen::Isometry3d::Identity(), sole);
  EXPECT_FALSE(r.ok);
  EXPECT_EQ(r.status, LegIkResult::Status::BeyondLimits);
  EXPECT_NE(r.reason.find("l_hip_yaw_joint"), std::string::npos) << r.reason;
  // The angle is reported as computed, not clipped to the limit: FK still reaches the pose.
  EXPECT_NEAR(r.q[0], 1.2, 1e-9);
  JointVector q = m.halfSitting();
  for (int i = 0; i < 6; ++i) q[m.legJoints(Side::Left)[i]] = r.q[i];
  const Eigen::Isometry3d back = m.forwardKinematics(q)[m.linkIndex("l_sole")];
  EXPECT_LT((back.translation() - sole.translation()).norm(), 1e-9);
}
