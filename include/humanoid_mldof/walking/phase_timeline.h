// The phases of a FootstepPlan appended one after the other: planFootsteps lays out a walk's
// timeline with it and the walk splice (PatternGenerator::stopWalk / continueWalk) goes on from a
// cut one with it, so both write phases the same way.
#pragma once

#include <Eigen/Core>

#include "humanoid_mldof/walking/footsteps.h"

namespace humanoid_mldof {
namespace walking {

class PhaseTimeline {
 public:
  /// Appends to plan->phases (plan->dt gives the times); starts at tick 0 with the soles,
  /// waist and ZMP reference of start().
  explicit PhaseTimeline(FootstepPlan* plan) : plan_(plan) {}

  static int ticksOf(double t, double dt);

  /// Where the timeline starts (tick 0).
  void start(const SolePose& left, const SolePose& right, double waist, const Eigen::Vector2d& zmp);
  /// Goes on where plan's last phase ends (its tick, soles, waist and ZMP reference).
  void resumeAtEndOfLastPhase();

  /// A phase of `ticks` ticks (none if ticks <= 0): the soles from the current ones to l1, r1,
  /// the waist to w1, the ZMP reference linearly from the current one to zmp1.
  void add(int ticks, Support support, const SolePose& l1, const SolePose& r1, double w1,
           const Eigen::Vector2d& zmp1, int footstep, int command);
  /// Standing still for `ticks` ticks at the current waist, the ZMP reference moving to midZmp().
  void stand(int ticks, int command = -1);
  /// Midway between the sole centres.
  Eigen::Vector2d midZmp() const { return 0.5 * (left_.position() + right_.position()); }

  int tick() const { return tick_; }
  const SolePose& left() const { return left_; }
  const SolePose& right() const { return right_; }
  const SolePose& foot(model::Side s) const { return s == model::Side::Left ? left_ : right_; }
  double waist() const { return waist_; }
  const Eigen::Vector2d& zmp() const { return zmp_; }

 private:
  FootstepPlan* plan_;
  int tick_ = 0;
  SolePose left_, right_;
  double waist_ = 0.0;
  Eigen::Vector2d zmp_{0, 0};
};

}  // namespace walking
}  // namespace humanoid_mldof
