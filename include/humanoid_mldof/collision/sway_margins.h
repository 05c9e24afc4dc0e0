// How far the upper body may stray from the planned path per kind of motion: the walker's sway
// measured with the pattern generator (tool `sway`, walking/sway.h), plus a safety margin, read
// from config/sway.yaml. The collision model grows the upper body by these margins in the robot
// frame (lateral, fore-aft, yaw) and widens the step sets of the legs by them.
#pragma once

#include <array>
#include <string>

#include "humanoid_mldof/collision/motion_kind.h"

namespace humanoid_mldof {
namespace collision {

struct Sway {
  double lateral = 0.10;   // [m] sideways in the robot frame
  double fore_aft = 0.10;  // [m] along the heading
  double yaw = 0.0;        // [rad]
};

/// Per MotionKind (index = the enum value). The defaults are isotropic 0.10 m for every kind
/// (the model before the per-kind measurement); config/sway.yaml holds the measured values.
struct SwayMargins {
  std::array<Sway, kNumMotionKinds> kind;
  const Sway& operator[](MotionKind k) const { return kind[static_cast<int>(k)]; }
  Sway& operator[](MotionKind k) { return kind[static_cast<int>(k)]; }
  bool operator==(const SwayMargins& o) const;
};

/// The package's config/sway.yaml.
std::string defaultSwayConfigPath();
/// Reads a sway YAML: `safety_margin` [m] and one entry per kind (any, forward, backward,
/// sideways, turn, waist) {lateral, fore_aft, yaw_deg} — the measured maxima; each margin is
/// the measurement plus safety_margin (yaw: plus safety_margin / 0.3 m of reach, in radians).
/// Every kind is required. Throws CollisionError naming the file and key.
SwayMargins loadSwayMargins(const std::string& path = defaultSwayConfigPath());
SwayMargins parseSwayMargins(const std::string& yaml_text, const std::string& source);

}  // namespace collision
}  // namespace humanoid_mldof
