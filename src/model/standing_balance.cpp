#include "humanoid_mldof/model/standing_balance.h"

#include <cmath>

namespace humanoid_mldof {
namespace model {

StandingBalance::StandingBalance(const RobotModel& model)
    : model_(model), half_sitting_(model.halfSitting()), leg_joint_(model.numJoints(), false) {
  for (Side s : {Side::Right, Side::Left}) {
    ik_[static_cast<int>(s)] = std::make_unique<LegIk>(model, s);
    for (int j : model.legJoints(s)) leg_joint_[static_cast<std::size_t>(j)] = true;
  }
  // d(CoM xy)/d(base xy) by central differences at the half-sitting stance.
  const double z = model.halfSittingWaistHeight();
  const LinkPoses p = model.forwardKinematics(model.standingPosture(z));
  Eigen::Isometry3d l = p[model.linkIndex("l_sole")], r = p[model.linkIndex("r_sole")];
  l.translation().z() += z;  // soles in a frame on the ground under base_link
  r.translation().z() += z;
  JointVector q = half_sitting_;
  Eigen::Matrix2d jac;
  const double h = 1e-4;
  for (int a = 0; a < 2; ++a) {
    Eigen::Vector2d plus(0, 0), minus(0, 0);
    plus[a] = h;
    minus[a] = -h;
    jac.col(a) = (comAt(plus, z, l, r, &q) - comAt(minus, z, l, r, &q)) / (2 * h);
  }
  inv_jacobian_ = jac.inverse();
}

Eigen::Vector2d StandingBalance::comAt(const Eigen::Vector2d& d, double waist,
                                       const Eigen::Isometry3d& l, const Eigen::Isometry3d& r,
                                       JointVector* q) const {
  Eigen::Isometry3d base = Eigen::Isometry3d::Identity();
  base.translation() = Eigen::Vector3d(d.x(), d.y(), waist);
  for (Side s : {Side::Right, Side::Left}) {
    const LegIk& ik = *ik_[static_cast<int>(s)];
    // Out of reach: the nearest (straight-knee) solution; the walker's own checks reject it.
    const LegIkResult res = ik.solveSole(base, s == Side::Left ? l : r);
    for (int j = 0; j < 6; ++j) (*q)[ik.jointIndices()[j]] = res.q[j];
  }
  return (base * model_.centerOfMass(*q)).head<2>();
}

Eigen::Vector2d StandingBalance::balance(double waist, const Eigen::Isometry3d& l,
                                         const Eigen::Isometry3d& r, JointVector* q) const {
  const Eigen::Vector2d target = 0.5 * (l.translation() + r.translation()).head<2>();
  Eigen::Vector2d d(0, 0);
  for (int it = 0; it < 30; ++it) {
    const Eigen::Vector2d e = target - comAt(d, waist, l, r, q);
    if (e.norm() < 1e-9) break;
    d += inv_jacobian_ * e;
  }
  comAt(d, waist, l, r, q);  // the legs of the final d
  return d - target;
}

Eigen::Vector2d StandingBalance::baseOffset(double waist_height, const JointVector& q,
                                            JointVector* q_legs) const {
  if (q.size() != static_cast<Eigen::Index>(model_.numJoints()))
    throw ModelError("StandingBalance: joint vector has " + std::to_string(q.size()) +
                     " entries, the model " + std::to_string(model_.numJoints()));
  const JointVector standing = model_.standingPosture(waist_height);  // throws out of range
  const LinkPoses p = model_.forwardKinematics(standing);
  Eigen::Isometry3d l = p[model_.linkIndex("l_sole")], r = p[model_.linkIndex("r_sole")];
  l.translation().z() += waist_height;
  r.translation().z() += waist_height;
  JointVector w = q;
  for (std::size_t j = 0; j < leg_joint_.size(); ++j)
    if (leg_joint_[j]) w[static_cast<Eigen::Index>(j)] = standing[static_cast<Eigen::Index>(j)];
  const Eigen::Vector2d o = balance(waist_height, l, r, &w);
  if (q_legs) *q_legs = w;
  return o;
}

StandingBalance::Result StandingBalance::at(double waist_height, const JointVector& q) const {
  Result res;
  res.shift = baseOffset(waist_height, q) - baseOffset(waist_height, half_sitting_);
  // The legs for base_link at the shift over the standing soles.
  const JointVector standing = model_.standingPosture(waist_height);
  const LinkPoses p = model_.forwardKinematics(standing);
  Eigen::Isometry3d l = p[model_.linkIndex("l_sole")], r = p[model_.linkIndex("r_sole")];
  l.translation().z() += waist_height;
  r.translation().z() += waist_height;
  res.q = q;
  comAt(res.shift, waist_height, l, r, &res.q);
  return res;
}

}  // namespace model
}  // namespace humanoid_mldof
