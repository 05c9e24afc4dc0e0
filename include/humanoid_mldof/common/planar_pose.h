// A pose in the ground plane (x, y, yaw) and its composition: the robot's base in the map, a
// sole relative to another, a walking command's relative motion.
#pragma once

#include <cmath>

#include "humanoid_mldof/common/angles.h"

namespace humanoid_mldof {
namespace common {

struct PlanarPose {
  double x = 0, y = 0, theta = 0;  // m, m, rad
};

/// a ⊕ b: `b` given in a's frame, expressed in the frame `a` is given in. θ is wrapped.
inline PlanarPose compose(const PlanarPose& a, const PlanarPose& b) {
  const double c = std::cos(a.theta), s = std::sin(a.theta);
  return {a.x + c * b.x - s * b.y, a.y + s * b.x + c * b.y, wrapAngle(a.theta + b.theta)};
}

/// ⊖a: compose(a, inverse(a)) is the identity.
inline PlanarPose inverse(const PlanarPose& a) {
  const double c = std::cos(a.theta), s = std::sin(a.theta);
  return {-c * a.x - s * a.y, s * a.x - c * a.y, wrapAngle(-a.theta)};
}

/// ⊖a ⊕ b: `b` in a's frame (compose(a, relative(a, b)) == b up to rounding).
inline PlanarPose relative(const PlanarPose& a, const PlanarPose& b) {
  const double ex = b.x - a.x, ey = b.y - a.y;
  const double c = std::cos(a.theta), s = std::sin(a.theta);
  return {c * ex + s * ey, -s * ex + c * ey, wrapAngle(b.theta - a.theta)};
}

}  // namespace common
}  // namespace humanoid_mldof
