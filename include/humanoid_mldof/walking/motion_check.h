// Whole-body collision check of what the robot will really do: the
// generated motion, frame by frame, at its exact posture (legs included, no step envelope),
// against the map, with the world model's checker. The paper names this "more precise
// collision checking" of the executed motion as future work.
#pragma once

#include <cstddef>
#include <optional>
#include <string>

#include "humanoid_mldof/collision/whole_body_checker.h"
#include "humanoid_mldof/walking/pattern_generator.h"

namespace humanoid_mldof {
namespace walking {

struct MotionCollision {
  std::size_t frame = 0;  // index into WalkMotion::frames
  double time_s = 0.0;    // [s] from the start of the motion
  std::string link;       // first colliding link (URDF name)
};

/// The first frame (in time order) whose posture collides, or nullopt when every frame is free.
/// Uses collision::WholeBodyChecker::firstCollidingLink(base_in_world, q) on every frame; the
/// motion's odom frame is taken as the map frame.
std::optional<MotionCollision> checkMotion(collision::WholeBodyChecker& checker,
                                           const WalkMotion& motion);

}  // namespace walking
}  // namespace humanoid_mldof
