// Parameters of the walking pattern generator (config/walking.yaml documents each one).
#pragma once

#include <string>

namespace humanoid_mldof {
namespace walking {

/// All lengths in metres, times in seconds, angles in radians (the YAML gives angles in degrees,
/// keys ending in _deg, converted at load).
struct WalkingConfig {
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

  // --- step limits (swing-foot landing relative to the support sole, mirrored per side so
  //     that positive lateral / yaw values point away from the support foot) -----------------
  double max_forward = 0.15;             // [m]
  double max_backward = 0.05;            // [m]
  double max_lateral = 0.08;             // extra lateral distance beyond the nominal stance [m]
  double max_turn = 0.2617993877991494;  // outward yaw per step [rad] (15 deg)
  double max_turn_inward = 0.0;          // inward yaw (toe-in) per step [rad]: 0 = never
  double min_foot_separation = 0.16;     // lateral distance of the sole centres, minimum [m]
  double sole_clearance = 0.01;          // minimum gap between the two sole rectangles [m]
  double reach_margin = 0.02;            // hip-ankle distance <= thigh + shank - margin [m]
  // Every leg joint stays this far inside its URDF limits at the sampled configurations of each
  // step (planFootsteps); covers the difference between the planner's base estimate and the
  // executed CoM-matched base [rad] (YAML joint_limit_margin_deg).
  double joint_limit_margin = 0.03490658503988659;  // 2 deg

  // --- swing foot, waist -----------------------------------------------------------------
  double swing_height = 0.05;          // swing-foot apex above the ground [m]
  double waist_change_speed = 0.1;     // peak speed of a waist-height change [m/s]
  double min_waist_change_time = 0.5;  // shortest waist-height change [s]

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
  /// Loads a YAML file; missing keys keep their defaults, unknown keys and bad values throw
  /// WalkingError naming the file and the key.
  static WalkingConfig load(const std::string& yaml_path);
  /// Same, from YAML text; `source` names it in error messages.
  static WalkingConfig loadString(const std::string& yaml_text, const std::string& source);
  /// The package's config/walking.yaml.
  static std::string defaultPath();
};

}  // namespace walking
}  // namespace humanoid_mldof
