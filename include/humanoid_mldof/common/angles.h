// Angle units and wrapping shared by every module. Radians inside; degrees only in YAML files,
// converted with kDegToRad at load.
#pragma once

#include <cmath>

namespace humanoid_mldof {
namespace common {

constexpr double kDegToRad = M_PI / 180.0;
constexpr double kRadToDeg = 180.0 / M_PI;

/// Wraps an angle to (-π, π].
inline double wrapAngle(double a) {
  // Inside already: remainder would return it unchanged (it is exact), at a libm call's cost
  // (~4% of planning time).
  if (a > -M_PI && a <= M_PI) return a;
  a = std::remainder(a, 2.0 * M_PI);  // [-π, π]
  return a <= -M_PI ? a + 2.0 * M_PI : a;
}

}  // namespace common
}  // namespace humanoid_mldof
