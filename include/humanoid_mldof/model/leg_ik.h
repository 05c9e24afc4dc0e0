// Closed-form inverse kinematics of a 6-DOF leg (Kajita et al., "Introduction to Humanoid
// Robotics", IK of the leg): knee from the law of cosines, then ankle pitch and roll, then hip
// yaw, roll and pitch from the remaining rotation matrix.
//
// It relies on the leg structure the model's URDF has (and RobotModel::legGeometry() reads off):
// hip yaw (z), roll (x) and pitch (y) axes intersect at the hip centre, the thigh and shank are
// straight along -z at zero angles, ankle pitch (y) and roll (x) intersect at the ankle centre,
// the sole is ankle_height straight below the ankle centre with the ankle's orientation.
#pragma once

#include <array>
#include <string>

#include <Eigen/Geometry>

#include "humanoid_mldof/model/robot_model.h"

namespace humanoid_mldof {
namespace model {

struct LegIkResult {
  enum class Status {
    Ok,          // q is exact and within the URDF limits
    OutOfReach,  // hip-ankle distance longer than thigh + shank (or shorter than |thigh - shank|);
                 // q holds the nearest (straight/folded knee) solution, NOT a valid one
    BeyondLimits,  // q reaches the pose exactly but at least one joint is outside its limits
  };
  Status status = Status::Ok;
  bool ok = true;      // status == Ok
  std::string reason;  // empty when ok; otherwise names the joint/limit or the distance
  /// hip yaw, hip roll, hip pitch, knee, ankle pitch, ankle roll [rad], never clipped to limits.
  std::array<double, 6> q{};
};

class LegIk {
 public:
  /// Reads the leg's geometry and joint limits from the model (kept by value; the model may go).
  LegIk(const RobotModel& model, Side side);

  /// base_link pose and sole pose, both in the same frame (e.g. odom).
  LegIkResult solveSole(const Eigen::Isometry3d& base, const Eigen::Isometry3d& sole) const;
  /// Same with the ankle centre pose (ankle pitch/roll axes' intersection) instead of the sole.
  LegIkResult solveAnkle(const Eigen::Isometry3d& base, const Eigen::Isometry3d& ankle) const;

  Side side() const { return side_; }
  const LegGeometry& geometry() const { return geometry_; }
  /// Joint indices (RobotModel::jointNames() order) the six angles belong to.
  const std::array<int, 6>& jointIndices() const { return joints_; }
  /// URDF limits [rad] and names of the six joints, in the order of LegIkResult::q.
  const std::array<double, 6>& lowerLimits() const { return lower_; }
  const std::array<double, 6>& upperLimits() const { return upper_; }
  const std::array<std::string, 6>& jointNames() const { return names_; }

 private:
  Side side_;
  LegGeometry geometry_;
  std::array<int, 6> joints_{};
  std::array<double, 6> lower_{}, upper_{};
  std::array<std::string, 6> names_;
};

}  // namespace model
}  // namespace humanoid_mldof
