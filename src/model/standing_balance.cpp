#include "humanoid_mldof/model/standing_balance.h"

#include <cmath>
#include <sstream>

namespace humanoid_mldof {
namespace model {

StandingBalance::StandingBalance(const RobotModel& model)
    : model_(model), half_sitting_(model.halfSitting()), leg_joint_(model.numJoints(), false) {
  for (Side s : {Side::Right, Side::Left}) {
    const int i = static_cast<int>(s);
    ik_[i] = std::make_unique<LegIk>(model, s);
    for (int j : model.legJoints(s)) leg_joint_[static_cast<std::size_t>(j)] = true;
    // standingPosture(): each sole flat, straight under its hip centre (test_walk_joints
    // compares with its forward kinematics).
    const Eigen::Vector3d& hip = model.legGeometry(s).hip;
    sole_[i] = Eigen::Isometry3d(Eigen::Translation3d(hip.x(), hip.y(), 0.0));
  }
  min_waist_ = model.minWaistHeight();  // (a bisection: not per query)
  max_waist_ = model.maxWaistHeight();
  // d(CoM xy)/d(base xy) by central differences at the half-sitting stance.
  const double z = model.halfSittingWaistHeight();
  JointVector q = half_sitting_;
  Eigen::Matrix2d jac;
  const double h = 1e-4;
  for (int a = 0; a < 2; ++a) {
    Eigen::Vector2d plus(0, 0), minus(0, 0);
    plus[a] = h;
    minus[a] = -h;
    jac.col(a) = (comAt(plus, z, &q) - comAt(minus, z, &q)) / (2 * h);
  }
  inv_jacobian_ = jac.inverse();
}

Eigen::Vector2d StandingBalance::comAt(const Eigen::Vector2d& d, double waist,
                                       JointVector* q) const {
  Eigen::Isometry3d base = Eigen::Isometry3d::Identity();
  base.translation() = Eigen::Vector3d(d.x(), d.y(), waist);
  for (Side s : {Side::Right, Side::Left}) {
    const int i = static_cast<int>(s);
    // Out of reach: the nearest (straight-knee) solution; the walker's own checks reject it.
    const LegIkResult res = ik_[i]->solveSole(base, sole_[i]);
    for (int j = 0; j < 6; ++j) (*q)[ik_[i]->jointIndices()[j]] = res.q[j];
  }
  return (base * model_.centerOfMass(*q)).head<2>();
}

Eigen::Vector2d StandingBalance::balance(double waist, JointVector* q) const {
  const Eigen::Vector2d target = 0.5 * (sole_[0].translation() + sole_[1].translation()).head<2>();
  Eigen::Vector2d d(0, 0);
  for (int it = 0; it < 30; ++it) {
    const Eigen::Vector2d e = target - comAt(d, waist, q);
    if (e.norm() < 1e-9) break;
    d += inv_jacobian_ * e;
  }
  return d - target;
}

void StandingBalance::checkArguments(double waist_height, const JointVector& q) const {
  if (q.size() != static_cast<Eigen::Index>(model_.numJoints()))
    throw ModelError("StandingBalance: joint vector has " + std::to_string(q.size()) +
                     " entries, the model " + std::to_string(model_.numJoints()));
  if (!(waist_height >= min_waist_ - 1e-12 && waist_height <= max_waist_ + 1e-12)) {
    std::ostringstream msg;
    msg << "StandingBalance: waist height " << waist_height << " m is outside the model's range ["
        << min_waist_ << ", " << max_waist_ << "] m";
    throw ModelError(msg.str());
  }
}

Eigen::Vector2d StandingBalance::baseOffset(double waist_height, const JointVector& q,
                                            JointVector* q_legs) const {
  checkArguments(waist_height, q);
  JointVector w = q;
  const Eigen::Vector2d o = balance(waist_height, &w);
  if (q_legs) *q_legs = w;
  return o;
}

StandingBalance::Result StandingBalance::at(double waist_height, const JointVector& q) const {
  checkArguments(waist_height, q);
  auto it = nominal_.find(waist_height);
  if (it == nominal_.end()) {
    if (nominal_.size() >= 4096) nominal_.clear();
    JointVector w = half_sitting_;
    it = nominal_.emplace(waist_height, balance(waist_height, &w)).first;
  }
  Result res;
  res.q = q;
  res.shift = balance(waist_height, &res.q) - it->second;
  // The legs for base_link at the shift over the standing soles.
  comAt(res.shift, waist_height, &res.q);
  return res;
}

}  // namespace model
}  // namespace humanoid_mldof
