// The walking tests' shared robot and pattern generator: the package's default model and the
// default walking configuration, built once per test binary.
#pragma once

#include <cmath>

#include "humanoid_mldof/model/robot_model.h"
#include "humanoid_mldof/walking/pattern_generator.h"

namespace humanoid_mldof {
namespace walking {
namespace test {

constexpr double kDeg = M_PI / 180.0;

inline model::RobotModelConstPtr robot() {
  static const model::RobotModelConstPtr m = model::RobotModel::loadDefault();
  return m;
}

inline const PatternGenerator& generator() {
  static const PatternGenerator g(robot(), WalkingConfig::defaults());
  return g;
}

}  // namespace test
}  // namespace walking
}  // namespace humanoid_mldof
