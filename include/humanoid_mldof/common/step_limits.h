// The walking generator's per-step limits: the footstep planner obeys them, and the collision
// step envelope covers the legs over every step within them. Both read them from the same
// walking.yaml (loadStepLimits), so an edited file changes the planner's leg envelope too.
#pragma once

#include <algorithm>
#include <cmath>
#include <set>
#include <string>

#include <yaml-cpp/yaml.h>

namespace humanoid_mldof {
namespace common {

class YamlReader;

/// Swing-foot landing relative to the support sole, mirrored per side so that positive lateral /
/// yaw values point away from the support foot. Defaults = config/walking.yaml. Lengths in
/// metres, angles in radians (the YAML gives them in degrees, keys ending in _deg).
struct StepLimits {
  double max_forward = 0.15;             // [m]
  double max_backward = 0.05;            // [m]
  double max_lateral = 0.08;             // extra lateral distance beyond the nominal stance [m]
  double max_turn = 0.2617993877991494;  // outward yaw per step [rad] (15 deg)
  double max_turn_inward = 0.2617993877991494;  // inward yaw (toe-in) per step [rad] (15 deg)
  double min_foot_separation = 0.16;            // lateral distance of the sole centres, minimum [m]
  // The inner foot of the uneven alternation (common/uneven_split.h) lands at least this far
  // from the support [m]: at min_foot_separation the multibody ZMP came within 1.34 cm of the
  // support polygon's edge (`walk`, sidesteps; >= 1.39 cm at 0.17 m, `sway`'s walks 1.40 cm).
  double uneven_min_separation = 0.17;
  double sole_clearance = 0.01;  // minimum gap between the two sole rectangles [m]
  double reach_margin = 0.02;    // hip-ankle distance <= thigh + shank - margin [m]
  // Every leg joint stays this far inside its URDF limits at the sampled configurations of each
  // step (planFootsteps); covers the difference between the planner's base estimate and the
  // executed CoM-matched base [rad] (YAML joint_limit_margin_deg).
  double joint_limit_margin = 0.03490658503988659;  // 2 deg
  double swing_height = 0.05;                       // swing-foot apex above the ground [m]
};

/// The shortest change of `d` (a waist height [m] or a joint angle [rad]) on the walker's
/// quintic profile, whose peak speed is 1.875 |d| / T, at peak_speed and lasting at least
/// min_time [s]: the one rule of the walker (walking::waistChangeTime, jointMotionDuration) and
/// of the planner's estimates of it.
inline double quinticChangeTime(double d, double peak_speed, double min_time) {
  return std::max(min_time, 1.875 * std::fabs(d) / peak_speed);
}

/// The walker's timing that the planner prices waist changes with (walking.yaml's step_period,
/// waist_change_speed, min_waist_change_time; the walker's defaults for absent keys).
struct WalkTiming {
  double step_period = 0.8;            // [s]
  double waist_change_speed = 0.1;     // quintic peak speed [m/s]
  double min_waist_change_time = 0.5;  // [s]
};

/// The package's config/walking.yaml.
std::string defaultWalkingConfigPath();

/// The walking.yaml keys of StepLimits (max_forward, ..., max_turn_deg, ..., swing_height).
const std::set<std::string>& stepLimitKeys();
/// Reads the StepLimits keys of the walking.yaml mapping `root` into *limits. Every key is
/// optional (absent keys keep *limits' values); other keys are ignored (the walking loader checks
/// them). Throws ConfigError.
void readStepLimits(const YamlReader& reader, const YAML::Node& root, StepLimits* limits);
/// Throws ConfigError "<source>: <field> <reason>" for a value out of range (negative, NaN,
/// turns of 90 deg or more, ...).
void checkStepLimits(const StepLimits& limits, const std::string& source);
/// The step limits of a walking.yaml (see readStepLimits), checked. Throws ConfigError naming the
/// file and key.
StepLimits loadStepLimits(const std::string& walking_yaml = defaultWalkingConfigPath());
/// The timing keys of a walking.yaml (each > 0 when given). Throws ConfigError naming the file
/// and key.
WalkTiming loadWalkTiming(const std::string& walking_yaml = defaultWalkingConfigPath());

}  // namespace common
}  // namespace humanoid_mldof
