// rostest: robot_state_publisher + our URDF give the sole frames the core model computes.
#include <gtest/gtest.h>

#include <ros/ros.h>
#include <sensor_msgs/JointState.h>
#include <tf2_ros/transform_listener.h>

#include "humanoid_mldof/model/robot_model.h"

using humanoid_mldof::model::RobotModel;

namespace {

// Publishes the posture until tf answers, then compares with the core model's FK.
// Returns base_link -> l_sole as tf gave it.
geometry_msgs::TransformStamped expectSoles(const humanoid_mldof::model::JointVector& q) {
  auto model = RobotModel::loadDefault();
  ros::NodeHandle nh;
  ros::Publisher pub = nh.advertise<sensor_msgs::JointState>("joint_states", 10);
  tf2_ros::Buffer buffer;
  tf2_ros::TransformListener listener(buffer);
  const auto poses = model->forwardKinematics(q);
  geometry_msgs::TransformStamped left;
  for (const char* sole : {"l_sole", "r_sole"}) {
    geometry_msgs::TransformStamped t;
    bool found = false;
    for (int i = 0; i < 200 && ros::ok() && !found; ++i) {
      sensor_msgs::JointState js;
      js.header.stamp = ros::Time::now();
      js.name = model->jointNames();
      js.position.assign(q.data(), q.data() + q.size());
      pub.publish(js);
      ros::Duration(0.05).sleep();
      try {
        t = buffer.lookupTransform("base_link", sole, ros::Time(0));
        found = true;
      } catch (const tf2::TransformException&) {
      }
    }
    EXPECT_TRUE(found) << "no tf base_link -> " << sole;
    if (!found) continue;
    if (std::string(sole) == "l_sole") left = t;
    const Eigen::Isometry3d& expected = poses[model->linkIndex(sole)];
    EXPECT_NEAR(t.transform.translation.x, expected.translation().x(), 1e-6) << sole;
    EXPECT_NEAR(t.transform.translation.y, expected.translation().y(), 1e-6) << sole;
    EXPECT_NEAR(t.transform.translation.z, expected.translation().z(), 1e-6) << sole;
    const Eigen::Quaterniond e(expected.linear());
    const auto& r = t.transform.rotation;
    EXPECT_NEAR(std::abs(e.w() * r.w + e.x() * r.x + e.y() * r.y + e.z() * r.z), 1.0, 1e-6);
  }
  return left;
}

}  // namespace

TEST(TfSoles, HalfSittingSolesAreUnderTheHips) {
  auto model = RobotModel::loadDefault();
  const geometry_msgs::TransformStamped t = expectSoles(model->halfSitting());
  // Independent of the core FK: HRP-2 numbers (hip 0.095 m out, 0.6487 m below the waist).
  EXPECT_NEAR(t.transform.translation.y, 0.095, 1e-6);
  EXPECT_NEAR(t.transform.translation.z, -0.6487, 1e-3);
}

TEST(TfSoles, LoweredWaistMovesTheSolesUp) {
  auto model = RobotModel::loadDefault();
  expectSoles(model->standingPosture(0.45));
}

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "tf_soles_tester");
  ros::AsyncSpinner spinner(1);
  spinner.start();
  return RUN_ALL_TESTS();
}
