#include "humanoid_mldof/model/leg_ik.h"

#include <cmath>
#include <cstdio>

namespace humanoid_mldof {
namespace model {
namespace {

Eigen::Matrix3d rotX(double a) { return Eigen::AngleAxisd(a, Eigen::Vector3d::UnitX()).matrix(); }
Eigen::Matrix3d rotY(double a) { return Eigen::AngleAxisd(a, Eigen::Vector3d::UnitY()).matrix(); }

}  // namespace

LegIk::LegIk(const RobotModel& model, Side side)
    : side_(side), geometry_(model.legGeometry(side)), joints_(model.legJoints(side)) {
  for (int i = 0; i < 6; ++i) {
    const JointInfo& j = model.joints().at(joints_[i]);
    lower_[i] = j.lower;
    upper_[i] = j.upper;
    names_[i] = j.name;
  }
}

LegIkResult LegIk::solveSole(const Eigen::Isometry3d& base, const Eigen::Isometry3d& sole) const {
  Eigen::Isometry3d ankle = sole;
  ankle.translation() += sole.linear() * Eigen::Vector3d(0, 0, geometry_.ankle_height);
  return solveAnkle(base, ankle);
}

LegIkResult LegIk::solveAnkle(const Eigen::Isometry3d& base, const Eigen::Isometry3d& ankle) const {
  LegIkResult res;
  const double a = geometry_.thigh;
  const double b = geometry_.shank;
  const Eigen::Matrix3d& r_base = base.linear();
  const Eigen::Matrix3d& r_foot = ankle.linear();
  // The hip centre seen from the ankle, in the foot frame.
  const Eigen::Vector3d hip = base * geometry_.hip;
  const Eigen::Vector3d r = r_foot.transpose() * (hip - ankle.translation());
  const double c = r.norm();

  const double c_knee = (c * c - a * a - b * b) / (2.0 * a * b);
  double knee;
  if (c_knee >= 1.0 || c_knee <= -1.0) {
    knee = c_knee >= 1.0 ? 0.0 : M_PI;
    res.status = LegIkResult::Status::OutOfReach;
    res.ok = false;
    char buf[160];
    std::snprintf(buf, sizeof(buf),
                  "%s leg: hip-ankle distance %.4f m outside the reachable [%.4f, %.4f] m",
                  side_ == Side::Left ? "left" : "right", c, std::fabs(a - b), a + b);
    res.reason = buf;
  } else {
    knee = std::acos(c_knee);
  }
  // Angle at the ankle between the shank and the ankle-hip line (law of sines).
  const double ankle_sub =
      c > 0.0 ? std::asin(std::min(1.0, (a / c) * std::sin(M_PI - knee))) : 0.0;
  double ankle_roll = std::atan2(r.y(), r.z());
  if (ankle_roll > M_PI / 2) {
    ankle_roll -= M_PI;
  } else if (ankle_roll < -M_PI / 2) {
    ankle_roll += M_PI;
  }
  const double sign_z = r.z() >= 0.0 ? 1.0 : -1.0;
  const double ankle_pitch =
      -std::atan2(r.x(), sign_z * std::sqrt(r.y() * r.y() + r.z() * r.z())) - ankle_sub;

  // What the hip must do: Rz(yaw) Rx(roll) Ry(pitch) = R.
  const Eigen::Matrix3d rot =
      r_base.transpose() * r_foot * rotX(-ankle_roll) * rotY(-ankle_pitch - knee);
  const double hip_yaw = std::atan2(-rot(0, 1), rot(1, 1));
  const double cz = std::cos(hip_yaw), sz = std::sin(hip_yaw);
  const double hip_roll = std::atan2(rot(2, 1), -rot(0, 1) * sz + rot(1, 1) * cz);
  const double hip_pitch = std::atan2(-rot(2, 0), rot(2, 2));

  res.q = {hip_yaw, hip_roll, hip_pitch, knee, ankle_pitch, ankle_roll};
  if (!res.ok) return res;
  for (int i = 0; i < 6; ++i) {
    if (res.q[i] < lower_[i] || res.q[i] > upper_[i]) {
      res.status = LegIkResult::Status::BeyondLimits;
      res.ok = false;
      char buf[160];
      std::snprintf(buf, sizeof(buf), "%s = %.4f rad outside its limits [%.4f, %.4f]",
                    names_[i].c_str(), res.q[i], lower_[i], upper_[i]);
      res.reason = buf;
      break;
    }
  }
  return res;
}

}  // namespace model
}  // namespace humanoid_mldof
