#include "humanoid_mldof/walking/phase_timeline.h"

#include <cmath>

namespace humanoid_mldof {
namespace walking {

int PhaseTimeline::ticksOf(double t, double dt) { return static_cast<int>(std::lround(t / dt)); }

void PhaseTimeline::start(const SolePose& left, const SolePose& right, double waist,
                          const Eigen::Vector2d& zmp) {
  tick_ = 0;
  left_ = left;
  right_ = right;
  waist_ = waist;
  zmp_ = zmp;
}

void PhaseTimeline::resumeAtEndOfLastPhase() {
  const Phase& last = plan_->phases.back();
  tick_ = last.tick_end;
  left_ = last.left_end;
  right_ = last.right_end;
  waist_ = last.waist_end;
  zmp_ = last.zmp_end;
}

void PhaseTimeline::add(int ticks, Support support, const SolePose& l1, const SolePose& r1,
                        double w1, const Eigen::Vector2d& zmp1, int footstep, int command) {
  if (ticks <= 0) return;
  Phase ph;
  ph.tick_begin = tick_;
  ph.tick_end = tick_ + ticks;
  ph.t_begin = ph.tick_begin * plan_->dt;
  ph.t_end = ph.tick_end * plan_->dt;
  ph.support = support;
  ph.left_begin = left_;
  ph.right_begin = right_;
  ph.left_end = l1;
  ph.right_end = r1;
  ph.waist_begin = waist_;
  ph.waist_end = w1;
  ph.zmp_begin = zmp_;
  ph.zmp_end = zmp1;
  ph.footstep = footstep;
  ph.command = command;
  plan_->phases.push_back(ph);
  tick_ += ticks;
  left_ = l1;
  right_ = r1;
  waist_ = w1;
  zmp_ = zmp1;
}

void PhaseTimeline::stand(int ticks, int command) {
  add(ticks, Support::Double, left_, right_, waist_, midZmp(), -1, command);
}

}  // namespace walking
}  // namespace humanoid_mldof
