// rostest: planner_node and walking_node through their ROS interfaces.
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>

#include <ros/ros.h>
#include <sensor_msgs/JointState.h>
#include <tf2_ros/transform_listener.h>
#include <visualization_msgs/MarkerArray.h>

#include "humanoid_mldof/Octomap.h"
#include "humanoid_mldof/PlanToGoal.h"
#include "humanoid_mldof/WalkPlan.h"
#include "humanoid_mldof/WalkToAction.h"
#include "humanoid_mldof/common/share_directory.h"
#include "humanoid_mldof/world/octomap_io.h"
#include "humanoid_mldof/world/scenario.h"

using namespace humanoid_mldof;

namespace {

humanoid_mldof::Octomap toMsg(const world::OctomapMessage& m) {
  humanoid_mldof::Octomap msg;
  msg.header.frame_id = "odom";
  msg.binary = m.binary;
  msg.id = m.id;
  msg.resolution = m.resolution;
  msg.data = m.data;
  return msg;
}

class Pipeline : public ::testing::Test {
 protected:
  void SetUp() override {
    client_ = nh_.serviceClient<PlanToGoal>("planner_node/plan_to_goal");
    ASSERT_TRUE(client_.waitForExistence(ros::Duration(30.0)));
    map_pub_ = nh_.advertise<humanoid_mldof::Octomap>("octomap_binary", 1, true);
  }

  void publishPaperMap() {
    const auto scenario = world::loadScenario(humanoid_mldof::common::shareDirectory() +
                                              "/config/scenarios/paper_table1.yaml");
    map_pub_.publish(toMsg(world::encodeOctomap(*world::buildOctree(scenario), true)));
  }

  PlanToGoal::Response call(double x, double y, double theta) {
    PlanToGoal srv;
    srv.request.goal.x = x, srv.request.goal.y = y, srv.request.goal.theta = theta;
    srv.request.seed = 3;
    srv.request.time_limit = 5.0;
    srv.request.execute = true;
    EXPECT_TRUE(client_.call(srv));
    return srv.response;
  }

  ros::NodeHandle nh_;
  ros::ServiceClient client_;
  ros::Publisher map_pub_;
};

TEST_F(Pipeline, BadInputIsAnsweredNotFatal) {
  // Before any map: a clear error.
  PlanToGoal::Response r = call(3.5, 1.0, -M_PI / 2);
  EXPECT_FALSE(r.solved);
  EXPECT_NE(r.error.find("no map"), std::string::npos) << r.error;
  EXPECT_EQ(r.error_code, WalkToResult::NO_MAP);
  // A map with a wrong tree id is ignored (the node logs why) and the node keeps serving.
  world::OctomapMessage bad;
  bad.id = "ColorOcTree";
  bad.resolution = 0.05;
  bad.data = {1, 2, 3};
  map_pub_.publish(toMsg(bad));
  ros::Duration(0.5).sleep();
  r = call(3.5, 1.0, -M_PI / 2);
  EXPECT_FALSE(r.solved);
  EXPECT_NE(r.error.find("no map"), std::string::npos) << r.error;
  // A real map, then a NaN goal and a goal outside the bounds: errors naming the reason.
  publishPaperMap();
  ros::Duration(1.0).sleep();
  r = call(std::nan(""), 1.0, 0.0);
  EXPECT_FALSE(r.solved);
  EXPECT_FALSE(r.error.empty());
  EXPECT_EQ(r.error_code, WalkToResult::INVALID_GOAL);
  r = call(9.0, 0.0, 0.0);
  EXPECT_FALSE(r.solved);
  EXPECT_FALSE(r.error.empty());
  EXPECT_EQ(r.error_code, WalkToResult::INVALID_GOAL);
}

TEST_F(Pipeline, GoalCallPlansPublishesAndWalks) {
  std::atomic<int> plans{0}, markers{0}, joint_states{0};
  std::atomic<std::size_t> joints{0};
  auto plan_sub =
      nh_.subscribe<WalkPlan>("walk_plan", 1, [&](const WalkPlan::ConstPtr&) { ++plans; });
  auto marker_sub = nh_.subscribe<visualization_msgs::MarkerArray>(
      "planner_node/markers", 1, [&](const visualization_msgs::MarkerArray::ConstPtr& m) {
        for (const auto& marker : m->markers)
          if (marker.ns.rfind("tree/", 0) == 0) ++markers;
      });
  publishPaperMap();
  ros::Duration(1.0).sleep();
  const PlanToGoal::Response r = call(3.5, 1.0, -M_PI / 2);
  ASSERT_TRUE(r.solved) << r.error;
  EXPECT_TRUE(r.error.empty());
  EXPECT_GT(r.plan.commands.size(), 0u);
  EXPECT_GT(r.nodes, 0);
  EXPECT_GT(r.collision_checks, 0);
  bool lowered = false;  // the paper's beam at 1.4 m: the waist must go down somewhere
  for (const auto& c : r.plan.commands)  // standing, or while walking (a MOVE with dz)
    lowered |= (c.type == WalkCommand::WAIST_HEIGHT || c.type == WalkCommand::MOVE) && c.dz < 0;
  EXPECT_TRUE(lowered);
  for (int i = 0; i < 50 && (plans == 0 || markers == 0); ++i) ros::Duration(0.1).sleep();
  EXPECT_GT(plans.load(), 0);
  EXPECT_GT(markers.load(), 0);

  // The walking node streams the walk: 30 joints, at 200 Hz, and moves base_link in odom.
  auto js_sub = nh_.subscribe<sensor_msgs::JointState>(
      "joint_states", 100, [&](const sensor_msgs::JointState::ConstPtr& m) {
        ++joint_states;
        joints = m->name.size();
      });
  ros::Duration(0.5).sleep();
  joint_states = 0;
  const ros::WallTime t0 = ros::WallTime::now();
  ros::WallDuration(2.0).sleep();
  const double rate = joint_states / (ros::WallTime::now() - t0).toSec();
  EXPECT_EQ(joints.load(), 30u);
  EXPECT_GT(rate, 150.0);  // 200 Hz nominal; slack for a loaded CI machine
  EXPECT_LT(rate, 230.0);
  tf2_ros::Buffer buffer;
  tf2_ros::TransformListener listener(buffer);
  ASSERT_TRUE(buffer.canTransform("odom", "base_link", ros::Time(0), ros::Duration(5.0)));
  const auto a = buffer.lookupTransform("odom", "base_link", ros::Time(0));
  ros::Duration(1.0).sleep();
  const auto b = buffer.lookupTransform("odom", "base_link", ros::Time(0));
  EXPECT_GT(std::hypot(b.transform.translation.x - a.transform.translation.x,
                       b.transform.translation.y - a.transform.translation.y),
            0.0)
      << "base_link does not move while walking";
}

}  // namespace

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "pipeline_tester");
  ros::AsyncSpinner spinner(2);
  spinner.start();
  return RUN_ALL_TESTS();
}
