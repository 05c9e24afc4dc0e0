<?xml version="1.0"?>
<package format="3">
  <name>humanoid_mldof</name>
  <version>0.1.0</version>
  <description>
    Whole-body walking motion planning for a humanoid by multi-level DOF exploitation
    (Yoshida 2005): a multi-level RRT on an OctoMap, and a ZMP preview-control walking
    pattern generator streaming joint states at 200 Hz.
  </description>
  <maintainer email="dev@humanoid-mldof.invalid">humanoid_mldof developers</maintainer>
  <license>BSD-3-Clause</license>

  <buildtool_depend>catkin</buildtool_depend>

  <build_depend>message_generation</build_depend>
  <exec_depend>message_runtime</exec_depend>

  <depend>roscpp</depend>
  <depend>std_msgs</depend>
  <depend>geometry_msgs</depend>
  <depend>sensor_msgs</depend>
  <depend>visualization_msgs</depend>
  <depend>tf2_ros</depend>
  <depend>kdl_parser</depend>
  <depend>actionlib</depend>
  <depend>actionlib_msgs</depend>
  <depend>topic_tools</depend>
  <depend>orocos_kdl</depend>
  <depend>liburdfdom-dev</depend>
  <depend>eigen</depend>
  <depend>fcl</depend>
  <depend>ompl</depend>
  <depend>octomap</depend>
  <depend>yaml-cpp</depend>
  <depend>nlohmann-json-dev</depend>
  <depend>libcairo2-dev</depend>

  <exec_depend>robot_state_publisher</exec_depend>
  <exec_depend>rviz</exec_depend>
  <exec_depend>liburdfdom-tools</exec_depend>

  <test_depend>rostest</test_depend>
  <test_depend>gtest</test_depend>
</package>
