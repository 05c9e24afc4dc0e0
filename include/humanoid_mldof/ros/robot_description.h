// The robot model a node uses: the URDF on the parameter server when it is set (as the launch
// files set it, so rviz, robot_state_publisher and the nodes agree), else the packaged file.
#pragma once

#include <string>

#include <ros/node_handle.h>

#include "humanoid_mldof/model/robot_model.h"

namespace humanoid_mldof {
namespace ros_conversions {

/// Reads `param` (default robot_description, resolved in `nh`); `source` says where it came from.
/// Throws model::ModelError for a URDF the model rejects.
model::RobotModelConstPtr loadRobotModel(const ros::NodeHandle& nh, std::string* source = nullptr,
                                         const std::string& param = "robot_description");

}  // namespace ros_conversions
}  // namespace humanoid_mldof
