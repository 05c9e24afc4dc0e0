// What the planner, the collision checker and the walking generator agree a robot state is.
#pragma once

#include <utility>
#include <vector>

namespace humanoid_mldof {
namespace model {

/// The robot's global state x^G as the paper's planner sees it: the base on the ground plane,
/// the waist height, and the joints of any planned joint group. All other joints hold the
/// nominal (half-sitting) posture; the legs take RobotModel::standingPosture(waist_height).
struct BodyState {
  double x = 0.0;             // base_link position in the world (odom/map) frame [m]
  double y = 0.0;             // [m]
  double theta = 0.0;         // base_link yaw [rad]
  double waist_height = 0.0;  // base_link height above the sole plane [m]
  /// (joint index in RobotModel::jointNames() order, position [rad]) for planned joint groups.
  std::vector<std::pair<int, double>> joint_overrides;
};

}  // namespace model
}  // namespace humanoid_mldof
