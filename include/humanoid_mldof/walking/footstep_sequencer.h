// The footstep sequencer of planFootsteps: walking commands -> the ordered, untimed footsteps
// and waist changes (footsteps.h describes the gait: constant-curvature splits, the outer foot
// leading, segments ending square). planFootsteps times the sequence into phases.
#pragma once

#include <array>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "humanoid_mldof/model/leg_ik.h"
#include "humanoid_mldof/model/robot_model.h"
#include "humanoid_mldof/model/standing_balance.h"
#include "humanoid_mldof/walking/footsteps.h"
#include "humanoid_mldof/walking/walk_command.h"
#include "humanoid_mldof/walking/walking_config.h"

namespace humanoid_mldof {
namespace walking {

/// One swing of the sequence, not yet timed.
struct SequencedStep {
  model::Side swing = model::Side::Left;
  SolePose from, to;  // sole pose at lift-off and at touch-down (world)
  int command = -1;   // the Move command it belongs to
  bool squaring = false;
  int ramp = -1;  // index into FootstepSequence::ramps when the waist changes during the step
};

/// A waist-height change (walking stopped, feet side by side), or a waist ramp (the height
/// changes while the steps of a Move with dz are walked).
struct WaistChange {
  double from = 0.0, to = 0.0;  // [m]
  int command = -1;
};

/// A walking segment's step, or a stop: a waist change or a joint motion (either ends the
/// segment).
struct SequenceItem {
  bool is_step = true;
  bool is_joint_motion = false;  // a stop that moves upper-body joints (else a waist change)
  SequencedStep step;            // when is_step
  WaistChange waist;             // a waist change
  JointMotion joints;            // a joint motion
};

/// Why the commands cannot be sequenced.
struct SequenceFailure {
  enum class Reason {
    Input,        // a bad value in the start state, the configuration or a command
    StepLimits,   // no split of a move meets the step limits
    Reach,        // a step exceeds the leg's reach at the waist height
    JointLimits,  // no split of a move keeps the leg joints inside their limits
    WaistRamp,    // a move's steps take too little time for its waist change (dz)
  };
  Reason reason = Reason::Input;
  int command = -1;     // index into the commands; -1: the start state or the configuration
  std::string joint;    // the leg joint that leaves its limits (JointLimits), if one does
  std::string message;  // the whole reason (what planFootsteps' WalkingError says)
};

/// The sequence, or why there is none.
struct FootstepSequence {
  std::vector<SequenceItem> items;
  std::vector<WaistChange> ramps;  // the waist ramps (SequencedStep::ramp indexes them)
  SolePose final_base, final_left, final_right;
  double final_waist = 0.0;
  model::JointVector final_posture;        // the start posture with the joint motions applied
  std::optional<SequenceFailure> failure;  // set: the other fields are incomplete

  bool ok() const { return !failure; }
};

/// Splits every Move into the smallest number of sub-moves whose footsteps meet the step limits
/// and keep the leg joints inside their limits (LegIk, joint_limit_margin) at the waist height;
/// see planFootsteps for the checks. Holds only the robot's geometry and the configuration:
/// sequence() may be called any number of times.
class FootstepSequencer {
 public:
  FootstepSequencer(const model::RobotModel& model, const WalkingConfig& config);
  ~FootstepSequencer();

  /// The steps of the commands from a square stance at start_base (ground pose of base_link)
  /// with the waist at start_waist [m] and the upper body at start_posture (all joints; nullptr
  /// or empty: half-sitting).
  FootstepSequence sequence(const WalkCommands& commands, const SolePose& start_base,
                            double start_waist,
                            const model::JointVector* start_posture = nullptr) const;

  /// Whether the legs can take a step in place (lift a foot and set it down) from a square
  /// stance at `base` at this waist height; no split of a move can do better. Else false and
  /// *why names the joint.
  bool stepInPlaceOk(const SolePose& base, double waist, std::string* why) const;

  /// The nominal offset of a sole from base_link (nominalFootOffset).
  const SolePose& footOffset(model::Side side) const { return offset_[static_cast<int>(side)]; }

 private:
  struct Walk;
  using Failure = std::optional<SequenceFailure>;
  /// A configuration where a leg joint leaves its limits (or the leg cannot reach).
  struct LimitViolation {
    std::string joint;  // empty when out of reach
    std::string why;
  };

  Failure checkStance() const;
  Failure checkStart(const SolePose& start_base, double start_waist) const;
  /// Validates one command at the waist height before it.
  Failure checkCommand(const Walk& walk, int i, double waist) const;
  Failure checkJoints(const Walk& walk, int i) const;
  bool landingOk(const SolePose& support, const SolePose& to, model::Side swing) const;
  std::array<model::Side, 2> preferredOrder(const SolePose& delta, model::Side alternate) const;
  double reachNeeded(const SolePose& left, const SolePose& right, double waist) const;
  double reachLimit() const;
  /// CoM of the standing posture at this waist in base_link (x, y), the upper body in force.
  Eigen::Vector2d comOffset(double waist) const;
  Eigen::Vector2d upperShift(const model::JointVector& posture) const;
  SolePose stanceBase(const SolePose& l, const SolePose& r, double waist) const;
  std::optional<LimitViolation> legsOutsideLimits(const SolePose& base, double yaw, double waist,
                                                  const Eigen::Isometry3d& l_sole,
                                                  const Eigen::Isometry3d& r_sole) const;
  std::optional<LimitViolation> stepOutsideLimits(model::Side swing, const SolePose& from,
                                                  const SolePose& to, const SolePose& support,
                                                  double waist, bool first, bool squaring) const;
  std::optional<LimitViolation> stepInPlaceOutsideLimits(const SolePose& base, double waist) const;

  // Sequencing, on the walk's state.
  Failure addStep(Walk& walk, model::Side swing, const SolePose& to, int command, bool squaring,
                  double waist) const;
  /// The waist heights where the next step of the ramp under way starts and lands.
  void rampHeights(const Walk& walk, double* h0, double* h1) const;
  Failure squareUp(Walk& walk, int command, double waist) const;
  /// How a Move is divided: n equal sub-moves delta (the feet alternate where both may take
  /// it, else the leading foot steps and the other closes up), or the uneven alternation
  /// (common/uneven_split.h), which replaces the equal split equal_n where it takes fewer steps.
  struct Split {
    int n = 1;
    SolePose delta;  // the equal sub-move (rootOf)
    bool uneven = false;
    model::Side outer = model::Side::Left;  // the leading foot of the uneven alternation
    double outer_share = 0.0, inner_share = 0.0;
    double outer_max = 0.0, inner_max = 0.0;  // shares the feet's landings accept
    int equal_n = 1, equal_steps = 2;         // the equal split it replaces, and its steps
  };
  Failure walkMove(Walk& walk, int i, const Split& split, double waist) const;
  /// The split of Move i that meets the step limits in the fewest steps: the smallest equal
  /// one, or a larger one whose sub-move both feet may take (the feet alternate instead of the
  /// inner one closing up), or the uneven alternation when it takes still fewer steps.
  Failure stepLimitSplit(const Walk& walk, int i, Split* split) const;
  /// Walks Move i with the first split (from `split` on: uneven ones with more sub-moves while
  /// they take fewer steps than the equal split, then equal ones with more sub-moves) that keeps
  /// the legs inside their limits, the stop after it included.
  Failure walkWithinJointLimits(Walk& walk, int i, Split split, double waist) const;

  const model::RobotModel& model_;
  const WalkingConfig& cfg_;
  std::array<SolePose, 2> offset_;  // by model::Side
  double sole_length_ = 0, sole_width_ = 0, nominal_separation_ = 0;
  SolePose mid_offset_inverse_;
  std::array<std::unique_ptr<model::LegIk>, 2> ik_;  // by model::Side
  double t_ds_ = 0.0, t_ss_ = 0.0;
  mutable std::map<double, Eigen::Vector2d> com_offset_;  // comOffset's cache, by waist height
  // minus the base_link shift (base_link x, y) of the upper-body posture in force; set
  // by sequence() while it runs (so a sequencer is not shared between threads), else zero.
  mutable Eigen::Vector2d upper_shift_{0, 0};
  model::JointVector half_sitting_;
  std::vector<bool> leg_joint_;  // by joint index
  std::unique_ptr<model::StandingBalance> balance_;
};

}  // namespace walking
}  // namespace humanoid_mldof
