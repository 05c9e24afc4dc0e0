// Commands -> footsteps and the support-phase timeline.
//
// A run of Move commands becomes one walking segment. Each command g = (dx, dy, dtheta) (robot
// frame at the start of the command) is split into n equal sub-moves delta with delta^n = g in
// SE(2) (constant-curvature arc); n is the smallest count whose steps respect the step limits
// and keep the leg joints inside their limits at the waist height (see planFootsteps).
// The base pose after the last sub-move is set to start * g exactly, so the walked motion equals
// the composition of the commands. Foot k of the segment lands at B_k * F(side), F = the foot's
// nominal offset under its hip. Feet alternate; when the next foot would be the INNER foot of a
// lateral or turning sub-move (its landing violates the inward limits), it first steps beside
// the support foot instead, so the outer foot always leads (no leg crossing). Where that takes
// more steps than an UNEVEN alternation (common/uneven_split.h), the feet alternate over
// sub-moves of two sizes along the same arc: the outer foot's a larger share of the move
// (landing up to nominal + max_lateral out), the inner foot's a smaller one (landing at least
// uneven_min_separation from the support), the outer foot first; a sidestep moves 0.10 m per
// two steps instead of 0.08 m. No sub-move of it moves the base farther than
// walkDurationLowerBound's stride (hypot(max_forward, stepLateralLimit)) or turns it more than
// max_turn, so that bound holds. A segment ends
// with the feet side by side. A WaistHeight command stops walking (both feet down), changes the
// height with a quintic profile (peak speed <= waist_change_speed) and walking continues. A Move
// with dz != 0 changes the height WHILE walking (a waist ramp): one quintic in time over the
// move's steps, from the start of its first step's double support (its ZMP transfer) to its last
// touchdown (the closing step of a segment that ends with the move comes after, at the new
// height), so it lasts at least steps x step_period; it must last max(min_waist_change_time,
// 1.875 |dz| / waist_change_speed), else the move is rejected (more steps are never added for
// it). Each of its steps is checked (reach, joint limits) at the heights where it starts and ends.
// A Joints command stops walking the same way and moves the named upper-body joints to their
// ABSOLUTE targets, all at once on one quintic profile (zero velocity and acceleration at both
// ends) whose duration keeps every joint's peak speed <= joint_speed_ratio times its URDF
// velocity limit; joints not named keep their positions, and the posture persists through the
// moves after it (the robot walks with its arms tucked until a later Joints command moves them).
#pragma once

#include <vector>

#include <Eigen/Core>

#include "humanoid_mldof/common/angles.h"
#include "humanoid_mldof/model/robot_model.h"
#include "humanoid_mldof/walking/walk_command.h"
#include "humanoid_mldof/walking/walking_config.h"
#include "humanoid_mldof/walking/walking_error.h"

namespace humanoid_mldof {
namespace walking {

/// A planar pose in the world (odom) frame; for a sole: the sole frame (l_sole/r_sole) on the
/// ground, for the base: base_link projected on the ground.
struct SolePose {
  double x = 0.0, y = 0.0, yaw = 0.0;

  /// this * rel: `rel` expressed in this pose's frame.
  SolePose compose(const SolePose& rel) const;
  /// The pose of `other` in this pose's frame (this^-1 * other).
  SolePose relative(const SolePose& other) const;
  SolePose inverse() const;
  Eigen::Vector2d position() const { return {x, y}; }
};

/// Yaw wrapped to (-pi, pi] (the common one).
using common::wrapAngle;
/// Midpoint of two poses, mean yaw (shortest way).
SolePose midPose(const SolePose& a, const SolePose& b);

enum class Support { Double, Left, Right };  // Left: the left foot supports, the right swings
char supportLetter(Support s);               // 'D', 'L', 'R'

/// One swing of one foot. Timing: every step is a double-support ZMP transfer then a single
/// support of singleSupportTime(); consecutive touch-downs of a walking segment are step_period
/// apart. The first step of a segment starts with a start_stop_transfer_time transfer instead.
struct Footstep {
  model::Side swing = model::Side::Left;      // the foot that moves
  SolePose from, to;                          // sole pose at lift-off and at touch-down (world)
  double t_liftoff = 0.0, t_touchdown = 0.0;  // [s]
  int command = -1;                           // index of the Move command it belongs to
  bool squaring = false;  // true: steps beside the support foot (inner foot catching up)
};

/// The share of a waist ramp (a Move with dz, walked without stopping) one phase covers: the
/// ramp's quintic from `from` to `to` over `duration` [s], of which the phase runs the profile's
/// parameter s from s_begin to s_end. Inactive (duration 0) outside a ramp.
struct WaistRampPart {
  double from = 0.0, to = 0.0, duration = 0.0, s_begin = 0.0, s_end = 0.0;
  bool active() const { return duration > 0.0; }
};

/// One interval of the timeline. Phases are contiguous, the first starts at t = 0, and every
/// boundary is a whole number of ticks (tick = config dt).
struct Phase {
  int tick_begin = 0, tick_end = 0;   // [tick_begin, tick_end)
  double t_begin = 0.0, t_end = 0.0;  // = tick * dt [s]
  Support support = Support::Double;
  // Sole poses at the phase's start and end: only the swing foot moves, and only in single
  // support; in double support begin == end.
  SolePose left_begin, left_end, right_begin, right_end;
  // Waist (base_link) height above the soles [m]; differs only in a waist-change phase (double
  // support, walking stopped, one quintic over the phase) or in a phase of a waist ramp (`ramp`:
  // its share of the ramp's quintic).
  double waist_begin = 0.0, waist_end = 0.0;
  WaistRampPart ramp;
  // ZMP reference [m, world]: linear from zmp_begin to zmp_end over the phase (constant in
  // single support at singleSupportZmp(), near the support sole's centre; a transfer in double
  // support).
  Eigen::Vector2d zmp_begin{0, 0}, zmp_end{0, 0};
  int footstep = -1;  // index into FootstepPlan::footsteps for single support, else -1
  int command = -1;   // command that produced this phase, -1 for standing/transfer phases
  // Index into FootstepPlan::joint_motions for a joint-motion phase (double support, walking
  // stopped, ZMP reference constant), else -1.
  int joint_motion = -1;

  double duration() const { return t_end - t_begin; }
  /// The waist height changes in this phase (standing, or in a ramp while walking).
  bool waistChange() const { return waist_begin != waist_end; }
  /// A waist change with the walk stopped (a WaistHeight command).
  bool standingWaistChange() const { return waistChange() && !ramp.active(); }
  bool jointMotion() const { return joint_motion >= 0; }
};

/// The upper-body joint motion of one Joints command: each joint moves from `from` to `to`
/// along quinticProfile() over its phase (only the joints whose position changes are listed).
struct JointMotion {
  std::vector<int> joints;       // indices into RobotModel::jointNames()
  std::vector<double> from, to;  // [rad]
  int command = -1;              // the Joints command
};

/// The quintic joint-motion duration that keeps every joint's peak speed (1.875 |to - from| / T)
/// <= config.joint_speed_ratio times its URDF velocity limit, at least
/// config.min_joint_motion_time, rounded up to whole ticks [s].
double jointMotionDuration(const JointMotion& motion, const model::RobotModel& model,
                           const WalkingConfig& config);

/// Quintic 0 -> 1 profile with zero velocity and acceleration at both ends; s in [0, 1].
/// Returns value, first and second derivative with respect to s.
struct Quintic {
  double p, dp, ddp;
};
Quintic quinticProfile(double s);

/// The shortest waist-height change by dz on the quintic (peak speed 1.875 |dz| / T <=
/// waist_change_speed, at least min_waist_change_time) [s], standing or while walking.
double waistChangeTime(double dz, const WalkingConfig& config);

struct FootstepPlan {
  double dt = 0.005;
  std::vector<Footstep> footsteps;
  std::vector<Phase> phases;  // never empty: an empty command list gives one zero-length phase
  double duration = 0.0;      // [s] = phases.back().t_end
  int num_ticks = 0;          // duration / dt; the trajectory has num_ticks + 1 samples
  SolePose start_base, final_base;   // final_base = start_base * commands, exactly
  SolePose start_left, start_right;  // feet side by side under the hips
  SolePose final_left, final_right;
  double start_waist = 0.0, final_waist = 0.0;
  // Joint motions (Phase::joint_motion indexes them) and the whole posture (all joints,
  // RobotModel::jointNames() order) at the start and at the end: only the upper-body entries are
  // meaningful (the pattern generator solves the legs). Filled by planFootsteps.
  std::vector<JointMotion> joint_motions;
  model::JointVector start_posture, final_posture;

  /// True when the commands produce no motion (empty list, or only zero moves/changes).
  bool empty() const { return num_ticks == 0; }
  /// Index of the phase containing tick i (the last phase for i >= num_ticks).
  int phaseIndexAtTick(int tick) const;
  /// Waist height at tick i (quintic during waist changes) and its time derivatives.
  double waistHeightAtTick(int tick, double* velocity = nullptr,
                           double* acceleration = nullptr) const;
  /// ZMP reference at tick i (the final value after the end).
  Eigen::Vector2d zmpReferenceAtTick(int tick) const;
  Support supportAtTick(int tick) const;
  /// The posture at tick i: start_posture with every joint motion up to tick i applied (on its
  /// quintic profile inside one); *velocity, if given, gets the joint velocities [rad/s].
  /// Only the upper-body entries change.
  model::JointVector postureAtTick(int tick, model::JointVector* velocity = nullptr) const;
};

/// Nominal offset of a sole from base_link on the ground (the hip's x, y): the stance of
/// RobotModel::standingPosture().
SolePose nominalFootOffset(const model::RobotModel& model, model::Side side);

/// The single-support ZMP reference on the `support_side` sole: config.zmp_inward_offset from its
/// centre towards the other foot, along the sole's y axis. Throws WalkingError when the offset
/// does not leave the point inside the sole (>= half the model's sole width).
Eigen::Vector2d singleSupportZmp(const SolePose& support, model::Side support_side,
                                 const model::RobotModel& model, const WalkingConfig& config);

/// Checks every command, then builds the plan. Throws WalkingError naming the command index and
/// the reason for: NaN/inf values, a waist height leaving [model.minWaistHeight(),
/// model.maxWaistHeight()], a Joints command naming no joint, an unknown joint, a leg joint, a
/// joint twice, or a target outside the joint's URDF limits (the message names the joint), a step
/// whose hip-ankle distance in double support exceeds thigh + shank - reach_margin at that waist
/// height, a move no split can walk within the leg joints' limits at that waist height (names the
/// joint); also for a bad start state or config.
///
/// Joint limits: a Move is split into the smallest n whose steps all meet the step limits AND
/// keep every leg joint joint_limit_margin inside its URDF limits (LegIk) at each step's
/// double-support stances and at samples of its swing (swingFoot(), lifted), with base_link
/// estimated from the stances (the standing posture's CoM offset, CoM midway between the soles
/// in double support, advancing uniformly in time). Low waists thus take more, shorter steps.
/// start_base: base_link on the ground (x, y, yaw) in odom; start_waist: its height [m];
/// start_posture: the upper body at the start (all joints, jointNames() order; the legs' entries
/// are ignored), nullptr or empty: half-sitting. The base estimate accounts for the upper body's
/// CoM shift of the posture in force.
FootstepPlan planFootsteps(const WalkCommands& commands, const SolePose& start_base,
                           double start_waist, const model::RobotModel& model,
                           const WalkingConfig& config,
                           const model::JointVector* start_posture = nullptr);

/// Lowest waist height [m] at which the legs can step in place within their limits (the joint
/// margin of planFootsteps): below it every Move is rejected. >= model.minWaistHeight().
double lowestWalkingWaistHeight(const model::RobotModel& model, const WalkingConfig& config);

/// Landing of the swing foot relative to the support sole, mirrored for a right swing foot so
/// that +y / +yaw point away from the support foot. Checked against the step limits.
SolePose landingRelativeToSupport(const SolePose& support, const SolePose& swing,
                                  model::Side swing_side);
/// True when the two sole rectangles (length x width, centred on the poses) are at least
/// `clearance` apart.
bool solesClear(const SolePose& a, const SolePose& b, double length, double width,
                double clearance);

}  // namespace walking
}  // namespace humanoid_mldof
