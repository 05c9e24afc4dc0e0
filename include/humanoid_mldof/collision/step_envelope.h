// The step envelope: fixed primitives that contain the legs over a whole walking step.
//
// Definition. Frame B of a planning state is the base_link pose projected onto the sole plane:
// origin on the ground under base_link, x forward, z up, yawed like base_link (the walking
// generator keeps base_link level, yawed by the feet's mean yaw). For waist height z and a kind
// of motion (motion_kind.h), the envelope of each leg is ONE box, axis-aligned in B: the
// axis-aligned bounding box, in B, of every collision shape of that leg's links (hip yaw link
// down to the sole) over every leg posture whose sole lies in the kind's step set, grown by
// `margin` on every side. With the kind's sway (sway_margins.h: lateral l, fore-aft f) and
// half stance h (the hip's lateral offset), the step sets are (y for the left leg, mirrored for
// the right one; lift ∈ [0, swing_height] unless said otherwise):
//   any:      x ∈ [-(max(max_forward, max_backward)/2 + f), max_forward/2 + f],
//             y ∈ h + [-l, max_lateral + l], yaw ∈ ±max_turn, and the whole (x, y) rotated
//             about B's origin by ψ ∈ ±max_turn/2 (every step the walker could take);
//   forward:  x ∈ ±(max_forward/2 + f),  y ∈ h ± l,                  yaw 0;
//   backward: x ∈ ±(max_backward/2 + f), y ∈ h ± l,                  yaw 0;
//   sideways: x ∈ ±f,                    y ∈ h + [-l, max_lateral + l], yaw 0;
//   turn:     x ∈ ±f,                    y ∈ h ± l, yaw ∈ ±max_turn, rotated by ψ ∈ ±max_turn/2;
//   waist:    x ∈ ±f,                    y ∈ h ± l, yaw 0, lift 0 (the feet stand).
// The sole box's bottom is clipped to z = +1e-6 so the floor (which the maps do not contain)
// is never touched. The boxes are computed once per robot, limits and waist height grid
// (closed-form leg IK at the corners and mid-points of the step set; an unreachable sample is
// replaced by the farthest reachable pose towards it from the foot under the hip), and for a z
// between two grid heights the union of both boxes is used. test_step_envelope checks that leg
// postures sampled anywhere in the step set, and the frames of generated walks of each kind
// seen from the nearest point of their planned path, stay inside.
#pragma once

#include <array>
#include <memory>
#include <vector>

#include <Eigen/Core>

#include "humanoid_mldof/collision/motion_kind.h"
#include "humanoid_mldof/collision/sway_margins.h"
#include "humanoid_mldof/common/step_limits.h"
#include "humanoid_mldof/model/robot_model.h"

namespace humanoid_mldof {
namespace collision {

/// What the envelope covers: the walking generator's step limits (loaded from walking.yaml with
/// common::loadStepLimits; the envelope uses max_forward, max_backward, max_lateral, max_turn and
/// swing_height) plus the envelope's own allowances.
struct EnvelopeLimits : common::StepLimits {
  // How far base_link strays from the planned path while walking, per kind of motion (the
  // upper body follows the CoM over each support foot). The defaults are 0.10 m in every
  // direction for every kind; the planner uses config/sway.yaml (measured per kind).
  SwayMargins sway;
  double margin = 0.01;  // [m] grown on every side of each box
  double z_step = 0.01;  // [m] waist-height grid of the precomputation

  EnvelopeLimits() = default;
  explicit EnvelopeLimits(const common::StepLimits& step) : common::StepLimits(step) {}
};

/// An axis-aligned box in frame B.
struct EnvelopeBox {
  Eigen::Vector3d min{0, 0, 0};
  Eigen::Vector3d max{0, 0, 0};
  bool contains(const Eigen::Vector3d& p, double tol = 0.0) const {
    return (p.array() >= min.array() - tol).all() && (p.array() <= max.array() + tol).all();
  }
};

class StepEnvelope {
 public:
  /// Precomputes the boxes on the waist grid [robot.minWaistHeight(), robot.maxWaistHeight()].
  /// Throws CollisionError for non-finite or negative limits.
  StepEnvelope(model::RobotModelConstPtr robot, const EnvelopeLimits& limits);
  /// Shared per (robot, limits) in the process: the precomputation takes ~0.1 s.
  static std::shared_ptr<const StepEnvelope> get(model::RobotModelConstPtr robot,
                                                 const EnvelopeLimits& limits);

  /// The two boxes (index model::Side) at waist height z for a kind of motion. Throws
  /// CollisionError outside the waist range.
  std::array<EnvelopeBox, 2> boxes(double waist_height, MotionKind kind = MotionKind::Any) const;
  const EnvelopeLimits& limits() const { return limits_; }
  /// True for links from a hip yaw link down to a sole (the links the envelope replaces).
  const std::vector<bool>& legLinks() const { return leg_link_; }
  double minWaist() const { return z0_; }
  double maxWaist() const { return z0_ + dz_ * (grid_[0].size() - 1); }

  /// Leg posture (the standing posture with this leg's 6 joints solved) for a sole pose in B
  /// (x, y, yaw, lift; sole level) at waist z, by closed-form leg IK verified with the model's
  /// FK. Returns false if the pose is out of reach or beyond the joint limits.
  bool legPosture(model::Side side, double waist_height, double x, double y, double yaw,
                  double lift, model::JointVector* q) const;

 private:
  model::RobotModelConstPtr robot_;
  EnvelopeLimits limits_;
  std::vector<bool> leg_link_;
  double z0_ = 0.0, dz_ = 0.0;
  std::array<std::vector<std::array<EnvelopeBox, 2>>, kNumMotionKinds> grid_;  // by kind
  bool solveLeg(model::Side side, const model::JointVector& standing, double waist_height, double x,
                double y, double yaw, double lift, model::JointVector* q,
                model::LinkPoses* poses) const;
  struct Ik;
  std::shared_ptr<Ik> ik_;
};

}  // namespace collision
}  // namespace humanoid_mldof
