#include "humanoid_mldof/walking/swing_trajectory.h"

#include <cmath>
#include <string>

#include "humanoid_mldof/walking/walking_error.h"

namespace humanoid_mldof {
namespace walking {

Eigen::Isometry3d solePoseOnGround(const SolePose& p) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.translation() = Eigen::Vector3d(p.x, p.y, 0.0);
  t.linear() = Eigen::AngleAxisd(p.yaw, Eigen::Vector3d::UnitZ()).matrix();
  return t;
}

SwingSample swingFoot(const SolePose& from, const SolePose& to, double t_begin, double t_end,
                      double swing_height, double t) {
  if (!(t_end > t_begin))
    throw WalkingError("swingFoot: swing duration must be positive, got [" +
                       std::to_string(t_begin) + ", " + std::to_string(t_end) + "]");
  if (!(swing_height >= 0.0))
    throw WalkingError("swingFoot: swing_height must be >= 0, got " + std::to_string(swing_height));
  const double dur = t_end - t_begin;
  double tau = (t - t_begin) / dur;
  tau = tau < 0.0 ? 0.0 : (tau > 1.0 ? 1.0 : tau);
  const double tau2 = tau * tau, tau3 = tau2 * tau;
  // Quintic time scaling and its derivative with respect to tau.
  const double s = tau3 * (10.0 - 15.0 * tau + 6.0 * tau2);
  const double ds = 30.0 * tau2 * (1.0 - tau) * (1.0 - tau);
  // Bump 64 tau^3 (1-tau)^3, peak 1 at tau = 1/2.
  const double u = 1.0 - tau;
  const double h = 64.0 * tau3 * u * u * u;
  const double dh = 64.0 * 3.0 * tau2 * u * u * (u - tau);

  const double dyaw = wrapAngle(to.yaw - from.yaw);
  SwingSample out;
  out.yaw = from.yaw + s * dyaw;
  out.yaw_rate = ds / dur * dyaw;
  out.pose.translation() =
      Eigen::Vector3d(from.x + s * (to.x - from.x), from.y + s * (to.y - from.y), swing_height * h);
  out.pose.linear() = Eigen::AngleAxisd(out.yaw, Eigen::Vector3d::UnitZ()).matrix();
  out.velocity = Eigen::Vector3d(ds / dur * (to.x - from.x), ds / dur * (to.y - from.y),
                                 swing_height * dh / dur);
  return out;
}

}  // namespace walking
}  // namespace humanoid_mldof
