// Parameters of the walking pattern generator (config/walking.yaml documents each one).
#pragma once

#include <string>

#include "humanoid_mldof/common/step_limits.h"

namespace humanoid_mldof {
namespace walking {

/// All lengths in metres, times in seconds, angles in radians (the YAML gives angles in degrees,
/// keys ending in _deg, converted at load).
struct WalkingConfig : common::StepLimits {
  // --- timing -------------------------------------------------------------------------------
  double dt = 0.005;                  // control period T [s]
  double preview_time = 1.6;          // preview horizon [s] (N = preview_time / dt samples)
  double step_period = 0.8;           // one step = double support + single support [s]
  double double_support_ratio = 0.2;  // share of step_period spent in double support
  // Standing still before the first ZMP transfer [s]; >= preview_time, so that the controller
  // starts at rest without a transient.
  double initial_standing_time = 1.6;
  double final_standing_time = 1.0;  // standing still after the last step (CoM settles) [s]
  double stop_standing_time = 0.8;   // standing still before/after a waist-height change [s]
  // The first and last ZMP transfer of a walking segment (mid-feet <-> first/last support sole)
  // take this long instead of the double-support time: a gentle start and stop.
  double start_stop_transfer_time = 0.8;

  // --- ZMP reference --------------------------------------------------------------------------
  // In single support the ZMP reference sits this far from the support sole's centre towards
  // the other foot (along the sole's y axis), instead of at the centre: the CoM swings less far
  // sideways, as on real humanoid walkers. Must stay below half the sole width [m].
  double zmp_inward_offset = 0.05;

  // --- step limits and swing_height: the common::StepLimits base (max_forward, max_backward,
  //     max_lateral, max_turn, max_turn_inward, min_foot_separation, sole_clearance, reach_margin,
  //     joint_limit_margin, swing_height), shared with the collision step envelope ------------

  // --- waist ------------------------------------------------------------------------------
  double waist_change_speed = 0.1;     // peak speed of a waist-height change [m/s]
  double min_waist_change_time = 0.5;  // shortest waist-height change [s]

  // --- upper-body joint motions (Joints commands) -------------------------------------------
  // Peak joint speed of a joint motion (quintic profile) as a share of each joint's URDF
  // velocity limit: the margin that keeps the 5 ms samples inside the limit.
  double joint_speed_ratio = 0.5;
  double min_joint_motion_time = 0.5;  // shortest joint motion [s]

  // --- preview control (Kajita 2003) --------------------------------------------------------
  double gravity = 9.80665;  // [m/s^2]
  double Qe = 1.0;           // weight on the ZMP error
  double Qx = 0.0;           // weight on the state increment
  double R = 1e-6;           // weight on the input (jerk) increment
  // Gains are computed for the CoM height rounded to this quantum and cached (see
  // preview_control.h): a waist change switches gains at most every quantum.
  double gain_height_quantum = 0.005;  // [m]

  /// Number of preview samples N = round(preview_time / dt).
  int previewSamples() const;
  double doubleSupportTime() const { return step_period * double_support_ratio; }
  double singleSupportTime() const { return step_period - doubleSupportTime(); }

  /// Throws WalkingError naming `source` and the field when a value is out of range (negative
  /// times, times not a multiple of dt, ratio outside (0,1), ...).
  void validate(const std::string& source = "WalkingConfig") const;

  /// The built-in defaults (identical to config/walking.yaml).
  static WalkingConfig defaults() { return WalkingConfig(); }
  /// Loads a YAML file (common/yaml_reader.h's policy): every key is optional, a missing key
  /// keeps its default (the values above, the same as config/walking.yaml); unknown or duplicate
  /// keys and bad values throw WalkingError naming the file and the key.
  static WalkingConfig load(const std::string& yaml_path);
  /// Same, from YAML text; `source` names it in error messages.
  static WalkingConfig loadString(const std::string& yaml_text, const std::string& source);
  /// The package's config/walking.yaml.
  static std::string defaultPath();
};

}  // namespace walking
}  // namespace humanoid_mldof
