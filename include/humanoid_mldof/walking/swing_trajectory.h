// Swing-foot trajectory of one single-support phase: the sole moves from its lift-off pose to its
// touch-down pose (both on the ground, odom frame) in x, y and yaw along a quintic time scaling
// s(tau) = 10 tau^3 - 15 tau^4 + 6 tau^5, and rises in z along the bump
// h(tau) = swing_height * 64 tau^3 (1 - tau)^3 (peak swing_height at mid-swing). Both have zero
// velocity and zero acceleration at lift-off and touch-down, so the foot leaves and meets the
// floor without impact and the joint velocities are continuous.
#pragma once

#include <Eigen/Geometry>

#include "humanoid_mldof/walking/footsteps.h"

namespace humanoid_mldof {
namespace walking {

struct SwingSample {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();  // sole pose in odom
  Eigen::Vector3d velocity{0, 0, 0};                       // sole linear velocity [m/s]
  double yaw = 0.0;                                        // [rad]
  double yaw_rate = 0.0;                                   // [rad/s]
};

/// Sole pose of a swing from `from` to `to` at time t in [t_begin, t_end] (clamped outside).
/// The yaw change takes the short way round (wrapped to (-pi, pi]). Throws WalkingError when
/// t_end <= t_begin or swing_height < 0.
SwingSample swingFoot(const SolePose& from, const SolePose& to, double t_begin, double t_end,
                      double swing_height, double t);

/// The sole pose of a foot resting on the ground.
Eigen::Isometry3d solePoseOnGround(const SolePose& p);

}  // namespace walking
}  // namespace humanoid_mldof
