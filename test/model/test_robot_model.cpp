// The HRP-2-class model: joints, mass, height, frames, symmetry, and bad URDFs.
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <regex>

#include "humanoid_mldof/model/robot_model.h"

using namespace humanoid_mldof::model;

namespace {

std::string readDefaultUrdf() {
  std::ifstream in(RobotModel::defaultUrdfPath());
  return std::string(std::istreambuf_iterator<char>(in), {});
}

std::string expectModelError(const std::string& xml, const std::string& source) {
  try {
    RobotModel::loadString(xml, source);
  } catch (const ModelError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no ModelError for " << source;
  return {};
}

class RobotModelTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { model_ = RobotModel::loadDefault(); }
  static RobotModelConstPtr model_;
};
RobotModelConstPtr RobotModelTest::model_;

}  // namespace

TEST_F(RobotModelTest, HasThirtyActuatedJointsWithLimits) {
  ASSERT_EQ(model_->numJoints(), 30u);
  for (std::size_t i = 0; i < 30; ++i) {
    const auto& j = model_->joints()[i];
    EXPECT_EQ(j.name, RobotModel::requiredJoints()[i]);
    EXPECT_LT(j.lower, j.upper) << j.name;
    EXPECT_GT(j.velocity, 0.0) << j.name;
    EXPECT_GT(j.effort, 0.0) << j.name;
  }
  EXPECT_TRUE(model_->withinLimits(model_->halfSitting()));
}

TEST_F(RobotModelTest, TotalMassIsHrp2s) {
  EXPECT_NEAR(model_->totalMass(), 58.0, 0.5);
  for (const auto& l : model_->links()) {
    if (l.mass > 0) {
      EXPECT_GT(l.inertia.determinant(), 0.0) << l.name << ": inertia not positive";
    }
  }
}

TEST_F(RobotModelTest, HalfSittingHeightIs154cm) {
  EXPECT_NEAR(model_->height(model_->halfSitting()), 1.54, 0.02);
}

TEST_F(RobotModelTest, SolesAreOnTheGroundAtHalfSitting) {
  const auto q = model_->halfSitting();
  const auto p = model_->forwardKinematics(q);
  const double waist = model_->halfSittingWaistHeight();
  for (const char* sole : {"l_sole", "r_sole"}) {
    const Eigen::Isometry3d& s = p[model_->linkIndex(sole)];
    EXPECT_NEAR(s.translation().z() + waist, 0.0, 1e-9) << sole;
    // HRP-2's half-sitting (-26, 50, -24 deg) puts the ankle 9.5 mm ahead of the hip.
    EXPECT_NEAR(s.translation().x(), 0.0095, 1e-4) << sole << " is not under the hip";
    EXPECT_TRUE(s.linear().isApprox(Eigen::Matrix3d::Identity(), 1e-9)) << sole << " not flat";
  }
  // The collision geometry's lowest point is the sole plane: nothing below the ground.
  EXPECT_NEAR(p[model_->linkIndex("l_sole")].translation().y(), 0.095, 1e-9);
  EXPECT_NEAR(p[model_->linkIndex("r_sole")].translation().y(), -0.095, 1e-9);
  EXPECT_NEAR(waist, 0.6487, 1e-3);
  // CoM of HRP-2 at half-sitting is about 0.81 m high (reference facts).
  EXPECT_NEAR(model_->centerOfMass(q).z() + waist, 0.81, 0.06);
}

TEST_F(RobotModelTest, LegsAreMirrorSymmetric) {
  const auto r = model_->legJoints(Side::Right), l = model_->legJoints(Side::Left);
  const auto& J = model_->joints();
  for (int k = 0; k < 6; ++k) {
    const bool mirrored = k == 0 || k == 1 || k == 5;  // yaw and roll flip sign
    if (mirrored) {
      EXPECT_DOUBLE_EQ(J[l[k]].lower, -J[r[k]].upper) << J[l[k]].name;
      EXPECT_DOUBLE_EQ(J[l[k]].upper, -J[r[k]].lower) << J[l[k]].name;
    } else {
      EXPECT_DOUBLE_EQ(J[l[k]].lower, J[r[k]].lower) << J[l[k]].name;
      EXPECT_DOUBLE_EQ(J[l[k]].upper, J[r[k]].upper) << J[l[k]].name;
    }
  }
  // Mirrored joint values give mirrored link poses (y -> -y).
  JointVector q = model_->halfSitting();
  q[r[0]] = -0.2, q[l[0]] = 0.2, q[r[1]] = -0.1, q[l[1]] = 0.1, q[r[2]] = q[l[2]] = -0.6;
  const auto p = model_->forwardKinematics(q);
  const std::string names[] = {"ankle", "sole", "thigh", "shank"};
  for (const auto& n : names) {
    const Eigen::Vector3d a = p[model_->linkIndex("l_" + n)].translation();
    const Eigen::Vector3d b = p[model_->linkIndex("r_" + n)].translation();
    EXPECT_NEAR(a.x(), b.x(), 1e-12) << n;
    EXPECT_NEAR(a.y(), -b.y(), 1e-12) << n;
    EXPECT_NEAR(a.z(), b.z(), 1e-12) << n;
  }
  const auto& gl = model_->legGeometry(Side::Left);
  EXPECT_NEAR(gl.thigh, 0.30, 1e-12);
  EXPECT_NEAR(gl.shank, 0.30, 1e-12);
  EXPECT_NEAR(gl.ankle_height, 0.105, 1e-12);
  EXPECT_NEAR(gl.sole_length, 0.217, 1e-12);
  EXPECT_NEAR(gl.sole_width, 0.138, 1e-12);
}

TEST_F(RobotModelTest, StandingPostureReachesTheRequestedWaistHeight) {
  EXPECT_LE(model_->minWaistHeight(), 0.33);  // Table I's range must be reachable
  EXPECT_GE(model_->maxWaistHeight(), 0.67);
  for (double z : {model_->minWaistHeight(), 0.33, 0.5, 0.6487, 0.67, model_->maxWaistHeight()}) {
    const JointVector q = model_->standingPosture(z);
    EXPECT_TRUE(model_->withinLimits(q, 1e-9)) << "z = " << z;
    const auto p = model_->forwardKinematics(q);
    for (const char* sole : {"l_sole", "r_sole"}) {
      const Eigen::Isometry3d& s = p[model_->linkIndex(sole)];
      EXPECT_NEAR(s.translation().z(), -z, 1e-9) << sole << " z = " << z;
      EXPECT_NEAR(s.translation().x(), 0.0, 1e-9) << sole << " z = " << z;
      EXPECT_TRUE(s.linear().isApprox(Eigen::Matrix3d::Identity(), 1e-9)) << sole;
    }
  }
  // Lowering the waist lowers the head one for one: the paper's beam needs this.
  EXPECT_NEAR(
      model_->height(model_->standingPosture(0.5)) - model_->height(model_->standingPosture(0.6)),
      -0.1, 1e-9);
  EXPECT_THROW(model_->standingPosture(0.1), ModelError);
  EXPECT_THROW(model_->standingPosture(0.9), ModelError);
  EXPECT_THROW(model_->standingPosture(std::nan("")), ModelError);
}

TEST_F(RobotModelTest, ForwardKinematicsRejectsWrongSize) {
  EXPECT_THROW(model_->forwardKinematics(JointVector::Zero(29)), ModelError);
}

// Half-sitting is mirror-symmetric, shapes included: every l_ link is the y -> -y image of its
// r_ link (a point (a, b, c) of the left link frame sits where the image of (a, -b, c) of the
// right one does). It failed for the grippers when both turned about the same axis: the left
// finger stood 4.6 cm further out than the right one.
TEST_F(RobotModelTest, HalfSittingIsMirrorSymmetric) {
  const auto p = model_->forwardKinematics(model_->halfSitting());
  const auto& links = model_->links();
  int pairs = 0;
  for (std::size_t i = 0; i < links.size(); ++i) {
    const std::string& n = links[i].name;
    if (n.rfind("l_", 0) != 0) continue;
    const int r = model_->linkIndex("r_" + n.substr(2));
    ASSERT_GE(r, 0) << n;
    ++pairs;
    for (const Eigen::Vector3d& pt : {Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(0.03, 0.02, -0.11),
                                      Eigen::Vector3d(0.1, 0.1, 0.1)}) {
      const Eigen::Vector3d a = p[i] * pt;
      const Eigen::Vector3d b = p[r] * Eigen::Vector3d(pt.x(), -pt.y(), pt.z());
      EXPECT_NEAR(a.x(), b.x(), 1e-9) << n;
      EXPECT_NEAR(a.y(), -b.y(), 1e-9) << n;
      EXPECT_NEAR(a.z(), b.z(), 1e-9) << n;
    }
  }
  EXPECT_GE(pairs, 14);  // 7 per leg + 7 per arm at least
}

TEST(RobotModelBadInput, MissingFileNamesTheFile) {
  try {
    RobotModel::loadFile("/nonexistent/robot.urdf");
    FAIL() << "no error";
  } catch (const ModelError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/robot.urdf"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("cannot open"), std::string::npos);
  }
}

TEST(RobotModelBadInput, MalformedXml) {
  const std::string msg = expectModelError("<robot name='x'><link name=", "broken.urdf");
  EXPECT_NE(msg.find("broken.urdf"), std::string::npos);
  EXPECT_NE(msg.find("not a valid URDF"), std::string::npos);
}

TEST(RobotModelBadInput, MissingJoint) {
  // Turn the left knee into a fixed joint: it is then missing as an actuated joint.
  std::string xml = readDefaultUrdf();
  xml = std::regex_replace(xml, std::regex("<joint name=\"l_knee_joint\" type=\"revolute\">"),
                           "<joint name=\"l_knee_joint\" type=\"fixed\">");
  const std::string msg = expectModelError(xml, "no_knee.urdf");
  EXPECT_NE(msg.find("no_knee.urdf"), std::string::npos);
  EXPECT_NE(msg.find("l_knee_joint"), std::string::npos);
}

TEST(RobotModelBadInput, ExtraActuatedJoint) {
  std::string xml = readDefaultUrdf();
  xml = std::regex_replace(xml, std::regex("<joint name=\"gaze_fixed\" type=\"fixed\">"),
                           "<joint name=\"gaze_fixed\" type=\"continuous\"><axis xyz=\"0 0 1\"/>");
  const std::string msg = expectModelError(xml, "extra.urdf");
  EXPECT_NE(msg.find("unexpected actuated joint 'gaze_fixed'"), std::string::npos) << msg;
}

TEST(RobotModelBadInput, MissingRep120Frame) {
  std::string xml = readDefaultUrdf();
  xml = std::regex_replace(xml, std::regex("\"gaze\""), "\"eyes\"");
  const std::string msg = expectModelError(xml, "nogaze.urdf");
  EXPECT_NE(msg.find("missing link 'gaze'"), std::string::npos) << msg;
}

TEST(RobotModelBadInput, MeshGeometryRejected) {
  std::string xml = readDefaultUrdf();
  xml = std::regex_replace(xml, std::regex("<cylinder radius=\"0.065\" length=\"0.26\"/>"),
                           "<mesh filename=\"thigh.stl\"/>");
  const std::string msg = expectModelError(xml, "mesh.urdf");
  EXPECT_NE(msg.find("only box, cylinder and sphere"), std::string::npos) << msg;
}

TEST(RobotModelBadInput, JointWithoutUsableLimits) {
  std::string xml = readDefaultUrdf();
  xml = std::regex_replace(xml, std::regex("lower=\"-0.035\" upper=\"2.618\""),
                           "lower=\"2.618\" upper=\"-0.035\"");
  const std::string msg = expectModelError(xml, "limits.urdf");
  EXPECT_NE(msg.find("knee_joint' needs limits"), std::string::npos) << msg;
}
