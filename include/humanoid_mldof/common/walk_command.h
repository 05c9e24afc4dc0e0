// The planner's output and the pattern generator's input: the paper's (x, y, θ) relative moves
// of the omni-directional walking mode, plus waist-height changes and upper-body joint motions.
#pragma once

#include <string>
#include <utility>
#include <vector>

namespace humanoid_mldof {
namespace common {

struct WalkCommand {
  enum class Type { Move, WaistHeight, Joints };
  Type type = Type::Move;
  // Move: RELATIVE motion in the robot frame at the start of this command (x forward, y left).
  double dx = 0.0;      // [m]
  double dy = 0.0;      // [m]
  double dtheta = 0.0;  // [rad], counter-clockwise
  // WaistHeight: the robot stops walking and changes its waist height by dz [m].
  // Move: the waist height changes by dz [m] WHILE the robot walks the move (a ramp over the
  // move's steps, walking/footsteps.h); 0: the height stays.
  double dz = 0.0;
  // Joints: the robot stops walking and moves these upper-body joints (URDF names) to ABSOLUTE
  // positions [rad]; joints not named keep their positions.
  std::vector<std::pair<std::string, double>> joints;

  static WalkCommand move(double dx, double dy, double dtheta, double dz = 0.0) {
    return {Type::Move, dx, dy, dtheta, dz, {}};
  }
  static WalkCommand waist(double dz) { return {Type::WaistHeight, 0.0, 0.0, 0.0, dz, {}}; }
  static WalkCommand jointTargets(std::vector<std::pair<std::string, double>> targets) {
    return {Type::Joints, 0.0, 0.0, 0.0, 0.0, std::move(targets)};
  }
};

using WalkCommands = std::vector<WalkCommand>;

}  // namespace common
}  // namespace humanoid_mldof
