// Where the walker puts base_link for an upper-body posture. The pattern generator moves
// base_link so that the whole-body CoM follows the preview-control CoM; standing, that CoM is
// over the midpoint of the soles, so a chest bent forward (CoM forward) shifts base_link back,
// 8 cm at 30 deg of chest pitch. The planner's state-to-body placement and the footstep
// sequencer both take that shift from here, so the body is checked where the walker puts it.
#pragma once

#include <array>
#include <map>
#include <memory>
#include <vector>

#include <Eigen/Geometry>

#include "humanoid_mldof/model/leg_ik.h"
#include "humanoid_mldof/model/robot_model.h"

namespace humanoid_mldof {
namespace model {

class StandingBalance {
 public:
  /// Keeps what it needs of the model (the model must outlive it). Not thread-safe (a cache):
  /// one per thread, like the collision checker that holds one.
  explicit StandingBalance(const RobotModel& model);

  struct Result {
    /// base_link's horizontal shift [m] in its own frame (x forward, y left) from where it
    /// stands at half-sitting at the same waist height.
    Eigen::Vector2d shift{0, 0};
    /// q with the legs by IK for base_link shifted so, the soles where standingPosture() puts
    /// them (a sole out of reach: the IK's nearest solution).
    JointVector q;
  };
  /// The robot standing still at `waist_height` with the non-leg joints of q (q's leg joints
  /// are ignored): both soles flat where standingPosture(waist_height) puts them, base_link
  /// moved horizontally until the whole-body CoM is over the soles' midpoint, as the pattern
  /// generator's CoM matching does (test_walk_joints compares it with the walker's frames).
  /// Throws ModelError for a waist height outside the model's range or a q of the wrong size.
  Result at(double waist_height, const JointVector& q) const;
  /// base_link's horizontal offset [m, base_link frame] from the soles' midpoint, standing
  /// balanced at `waist_height` with the non-leg joints of q (the legs written into *q_legs when
  /// given). Half-sitting: about 1-2.5 cm behind (the CoM is ahead of base_link).
  Eigen::Vector2d baseOffset(double waist_height, const JointVector& q,
                             JointVector* q_legs = nullptr) const;

 private:
  // Legs by IK for base_link at (d, waist) over the standing soles; the CoM's xy (q's legs
  // written).
  Eigen::Vector2d comAt(const Eigen::Vector2d& d, double waist, JointVector* q) const;
  // base_link's offset from the soles' midpoint with the CoM over it (q's legs written).
  Eigen::Vector2d balance(double waist, JointVector* q) const;
  void checkArguments(double waist_height, const JointVector& q) const;

  const RobotModel& model_;
  std::array<std::unique_ptr<LegIk>, 2> ik_;  // indexed by Side
  std::array<Eigen::Isometry3d, 2> sole_;     // standing soles on the ground, base_link at origin
  JointVector half_sitting_;
  std::vector<bool> leg_joint_;
  double min_waist_ = 0.0, max_waist_ = 0.0;
  // Inverse of d(CoM xy)/d(base xy), soles fixed, at half-sitting (the pattern generator's).
  Eigen::Matrix2d inv_jacobian_ = Eigen::Matrix2d::Identity();
  // Half-sitting's offset per waist height (an owner per thread, like the checker).
  mutable std::map<double, Eigen::Vector2d> nominal_;
};

}  // namespace model
}  // namespace humanoid_mldof
