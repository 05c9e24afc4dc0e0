// rostest: rviz with config/demo.rviz comes up (it subscribes to the displays' topics) and stays
// up for 10 s (a crashed subscriber drops its connection).
#include <gtest/gtest.h>

#include <ros/ros.h>
#include <visualization_msgs/MarkerArray.h>

TEST(Rviz, DemoConfigLoadsAndStaysUp) {
  ros::NodeHandle nh;
  ros::Publisher markers =
      nh.advertise<visualization_msgs::MarkerArray>("planner_node/markers", 1, true);
  ros::Publisher steps =
      nh.advertise<visualization_msgs::MarkerArray>("walking_node/footstep_markers", 1, true);
  bool up = false;
  for (int i = 0; i < 900 && !up; ++i) {  // software GL on a loaded machine: up to 90 s
    ros::Duration(0.1).sleep();
    up = markers.getNumSubscribers() > 0 && steps.getNumSubscribers() > 0;
  }
  ASSERT_TRUE(up) << "rviz did not subscribe to the demo.rviz marker topics";
  ros::Duration(10.0).sleep();
  EXPECT_GT(markers.getNumSubscribers(), 0u) << "rviz went away";
  EXPECT_GT(steps.getNumSubscribers(), 0u) << "rviz went away";
}

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "rviz_tester");
  ros::AsyncSpinner spinner(1);
  spinner.start();
  return RUN_ALL_TESTS();
}
