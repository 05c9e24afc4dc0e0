#include "humanoid_mldof/walking/footsteps.h"

#include <algorithm>
#include <array>
#include <cmath>

#include "humanoid_mldof/walking/footstep_sequencer.h"
#include "humanoid_mldof/walking/phase_timeline.h"

namespace humanoid_mldof {
namespace walking {

using model::Side;

// ---------------------------------------------------------------------------------------------
// SE(2) helpers

SolePose SolePose::compose(const SolePose& r) const {
  const double c = std::cos(yaw), s = std::sin(yaw);
  return {x + c * r.x - s * r.y, y + s * r.x + c * r.y, wrapAngle(yaw + r.yaw)};
}

SolePose SolePose::inverse() const {
  const double c = std::cos(yaw), s = std::sin(yaw);
  return {-c * x - s * y, s * x - c * y, wrapAngle(-yaw)};
}

SolePose SolePose::relative(const SolePose& other) const { return inverse().compose(other); }

SolePose midPose(const SolePose& a, const SolePose& b) {
  return {0.5 * (a.x + b.x), 0.5 * (a.y + b.y), wrapAngle(a.yaw + 0.5 * wrapAngle(b.yaw - a.yaw))};
}

char supportLetter(Support s) {
  switch (s) {
    case Support::Left:
      return 'L';
    case Support::Right:
      return 'R';
    default:
      return 'D';
  }
}

Quintic quinticProfile(double s) {
  s = std::clamp(s, 0.0, 1.0);
  const double s2 = s * s, s3 = s2 * s;
  return {s3 * (10.0 - 15.0 * s + 6.0 * s2), 30.0 * s2 * (1.0 - 2.0 * s + s2),
          60.0 * s * (1.0 - 3.0 * s + 2.0 * s2)};
}

double waistChangeTime(double dz, const WalkingConfig& config) {
  return common::quinticChangeTime(dz, config.waist_change_speed, config.min_waist_change_time);
}

SolePose nominalFootOffset(const model::RobotModel& model, Side side) {
  const Eigen::Vector3d& hip = model.legGeometry(side).hip;
  return {hip.x(), hip.y(), 0.0};
}

Eigen::Vector2d singleSupportZmp(const SolePose& support, Side support_side,
                                 const model::RobotModel& model, const WalkingConfig& config) {
  const double half_width = 0.5 * model.legGeometry(support_side).sole_width;
  if (config.zmp_inward_offset >= half_width)
    throw WalkingError(
        "walking config: zmp_inward_offset " + std::to_string(config.zmp_inward_offset) +
        " m must be below half the sole width (" + std::to_string(half_width) + " m)");
  // The other foot is on the sole's +y side for the right sole, on its -y side for the left.
  const double y =
      support_side == Side::Right ? config.zmp_inward_offset : -config.zmp_inward_offset;
  return support.compose({0.0, y, 0.0}).position();
}

SolePose landingRelativeToSupport(const SolePose& support, const SolePose& swing, Side swing_side) {
  SolePose rel = support.relative(swing);
  if (swing_side == Side::Right) {
    rel.y = -rel.y;
    rel.yaw = -rel.yaw;
  }
  return rel;
}

bool solesClear(const SolePose& a, const SolePose& b, double length, double width,
                double clearance) {
  // Separating-axis test on the two rectangles: clear if along one of the four edge normals the
  // projections are at least `clearance` apart (a lower bound on the true distance).
  const std::array<const SolePose*, 2> p = {&a, &b};
  auto project = [&](const SolePose& r, const Eigen::Vector2d& axis, double* lo, double* hi) {
    const Eigen::Vector2d ex(std::cos(r.yaw), std::sin(r.yaw)), ey(-ex.y(), ex.x());
    const double c = axis.dot(r.position());
    const double h = 0.5 * length * std::abs(axis.dot(ex)) + 0.5 * width * std::abs(axis.dot(ey));
    *lo = c - h;
    *hi = c + h;
  };
  for (const SolePose* r : p) {
    const Eigen::Vector2d ex(std::cos(r->yaw), std::sin(r->yaw)), ey(-ex.y(), ex.x());
    for (const Eigen::Vector2d& axis : {ex, ey}) {
      double alo, ahi, blo, bhi;
      project(a, axis, &alo, &ahi);
      project(b, axis, &blo, &bhi);
      if (blo - ahi >= clearance || alo - bhi >= clearance) return true;
    }
  }
  return false;
}

// ---------------------------------------------------------------------------------------------
// FootstepPlan queries

int FootstepPlan::phaseIndexAtTick(int tick) const {
  if (tick >= num_ticks) return static_cast<int>(phases.size()) - 1;
  if (tick <= 0) return 0;
  // Phases are sorted and contiguous: binary search on tick_end.
  auto it = std::upper_bound(phases.begin(), phases.end(), tick,
                             [](int t, const Phase& ph) { return t < ph.tick_end; });
  return static_cast<int>(it - phases.begin());
}

double FootstepPlan::waistHeightAtTick(int tick, double* velocity, double* acceleration) const {
  const Phase& ph = phases[phaseIndexAtTick(tick)];
  double h = ph.waist_begin, v = 0.0, a = 0.0;
  if (ph.ramp.active()) {
    // This phase's share of the ramp's quintic.
    const WaistRampPart& r = ph.ramp;
    const double u =
        ph.tick_end > ph.tick_begin
            ? static_cast<double>(std::clamp(tick, ph.tick_begin, ph.tick_end) - ph.tick_begin) /
                  (ph.tick_end - ph.tick_begin)
            : 1.0;
    const Quintic q = quinticProfile(r.s_begin + u * (r.s_end - r.s_begin));
    const double dz = r.to - r.from;
    h = q.p == 1.0 ? r.to : r.from + dz * q.p;  // exactly the ramp's end height at its end
    v = dz * q.dp / r.duration;
    a = dz * q.ddp / (r.duration * r.duration);
  } else if (ph.waistChange()) {
    const double T = ph.duration();
    const double s =
        static_cast<double>(std::clamp(tick, ph.tick_begin, ph.tick_end) - ph.tick_begin) /
        (ph.tick_end - ph.tick_begin);
    const Quintic q = quinticProfile(s);
    const double dz = ph.waist_end - ph.waist_begin;
    h = ph.waist_begin + dz * q.p;
    v = dz * q.dp / T;
    a = dz * q.ddp / (T * T);
  }
  if (velocity) *velocity = v;
  if (acceleration) *acceleration = a;
  return h;
}

Eigen::Vector2d FootstepPlan::zmpReferenceAtTick(int tick) const {
  const Phase& ph = phases[phaseIndexAtTick(tick)];
  if (ph.tick_end == ph.tick_begin || tick >= ph.tick_end) return ph.zmp_end;
  const double s = static_cast<double>(std::max(tick, ph.tick_begin) - ph.tick_begin) /
                   (ph.tick_end - ph.tick_begin);
  return ph.zmp_begin + s * (ph.zmp_end - ph.zmp_begin);
}

Support FootstepPlan::supportAtTick(int tick) const {
  return phases[phaseIndexAtTick(tick)].support;
}

model::JointVector FootstepPlan::postureAtTick(int tick, model::JointVector* velocity) const {
  model::JointVector q = start_posture;
  if (velocity) velocity->setZero(q.size());
  for (const Phase& ph : phases) {
    if (ph.tick_begin > tick) break;
    if (!ph.jointMotion()) continue;
    const JointMotion& jm = joint_motions[static_cast<std::size_t>(ph.joint_motion)];
    const int len = ph.tick_end - ph.tick_begin;
    const double s =
        len > 0 ? static_cast<double>(std::min(tick, ph.tick_end) - ph.tick_begin) / len : 1.0;
    const Quintic p = quinticProfile(s);
    const bool inside = tick < ph.tick_end && len > 0;
    for (std::size_t k = 0; k < jm.joints.size(); ++k) {
      const double d = jm.to[k] - jm.from[k];
      q[jm.joints[k]] = jm.from[k] + d * p.p;
      if (velocity && inside) (*velocity)[jm.joints[k]] = d * p.dp / ph.duration();
    }
  }
  return q;
}

double jointMotionDuration(const JointMotion& motion, const model::RobotModel& model,
                           const WalkingConfig& config) {
  double T = config.min_joint_motion_time;
  for (std::size_t k = 0; k < motion.joints.size(); ++k) {
    const model::JointInfo& j = model.joints()[static_cast<std::size_t>(motion.joints[k])];
    // A joint without a velocity limit sets no duration.
    if (j.velocity > 0.0)
      T = std::max(T, common::quinticChangeTime(motion.to[k] - motion.from[k],
                                                config.joint_speed_ratio * j.velocity, 0.0));
  }
  return std::ceil(T / config.dt - 1e-9) * config.dt;
}

double lowestWalkingWaistHeight(const model::RobotModel& model, const WalkingConfig& config) {
  config.validate("walking config");
  const FootstepSequencer sequencer(model, config);
  const SolePose base;
  std::string why;
  double lo = model.minWaistHeight(), hi = model.halfSittingWaistHeight();
  if (sequencer.stepInPlaceOk(base, lo, &why)) return lo;
  if (!sequencer.stepInPlaceOk(base, hi, &why))
    throw WalkingError("the legs cannot step in place within their joint limits at the " +
                       std::string("half-sitting waist height: ") + why);
  // Lower waists bend the knees and ankles further: bisect the feasibility boundary.
  while (hi - lo > 1e-5) {
    const double mid = 0.5 * (lo + hi);
    (sequencer.stepInPlaceOk(base, mid, &why) ? hi : lo) = mid;
  }
  return hi;
}

FootstepPlan planFootsteps(const WalkCommands& commands, const SolePose& start_base,
                           double start_waist, const model::RobotModel& model,
                           const WalkingConfig& config, const model::JointVector* start_posture) {
  config.validate("walking config");
  const FootstepSequencer sequencer(model, config);
  const FootstepSequence sequence =
      sequencer.sequence(commands, start_base, start_waist, start_posture);
  if (sequence.failure) throw WalkingError(sequence.failure->message, sequence.failure->command);

  FootstepPlan plan;
  plan.dt = config.dt;
  plan.start_base = start_base;
  plan.final_base = sequence.final_base;
  plan.start_left = start_base.compose(sequencer.footOffset(Side::Left));
  plan.start_right = start_base.compose(sequencer.footOffset(Side::Right));
  plan.final_left = sequence.final_left;
  plan.final_right = sequence.final_right;
  plan.start_waist = start_waist;
  plan.final_waist = sequence.final_waist;
  plan.start_posture =
      start_posture && start_posture->size() > 0 ? *start_posture : model.halfSitting();
  plan.final_posture = sequence.final_posture;
  for (Side side : {Side::Left, Side::Right})  // the legs' entries: the standing posture's
    for (int j : model.legJoints(side)) plan.start_posture[j] = plan.final_posture[j];

  PhaseTimeline tl(&plan);
  tl.start(plan.start_left, plan.start_right, start_waist,
           0.5 * (plan.start_left.position() + plan.start_right.position()));
  const auto& items = sequence.items;
  if (items.empty()) {
    Phase ph;
    ph.left_begin = ph.left_end = plan.start_left;
    ph.right_begin = ph.right_end = plan.start_right;
    ph.waist_begin = ph.waist_end = start_waist;
    ph.zmp_begin = ph.zmp_end = tl.zmp();
    plan.phases.push_back(ph);
    return plan;
  }
  const double dt = config.dt;
  const auto ticks = [dt](double t) { return PhaseTimeline::ticksOf(t, dt); };
  const int t_ds = ticks(config.doubleSupportTime());
  const int t_ss = ticks(config.singleSupportTime());
  const int t_ss_transfer = ticks(config.start_stop_transfer_time);
  tl.stand(ticks(config.initial_standing_time));
  int ramp_index = -1, ramp_begin = 0, ramp_ticks = 1;  // the waist ramp under way
  WaistChange ramp;
  for (std::size_t k = 0; k < items.size(); ++k) {
    const SequenceItem& it = items[k];
    if (it.is_joint_motion) {
      // A stop like a waist change; at the start or right after another stop the robot already
      // stands still.
      const bool after_stop = k == 0 || !items[k - 1].is_step;
      if (!after_stop) tl.stand(ticks(config.stop_standing_time));
      plan.joint_motions.push_back(it.joints);
      const double T = jointMotionDuration(it.joints, model, config);
      tl.stand(ticks(T), it.joints.command);
      plan.phases.back().joint_motion = static_cast<int>(plan.joint_motions.size()) - 1;
      tl.stand(ticks(config.stop_standing_time));
      continue;
    }
    if (!it.is_step) {
      const double T = waistChangeTime(it.waist.to - it.waist.from, config);
      tl.stand(ticks(config.stop_standing_time));
      tl.add(static_cast<int>(std::ceil(T / dt - 1e-9)), Support::Double, tl.left(), tl.right(),
             it.waist.to, tl.midZmp(), -1, it.waist.command);
      tl.stand(ticks(config.stop_standing_time));
      continue;
    }
    const SequencedStep& s = it.step;
    const bool first = k == 0 || !items[k - 1].is_step;
    const bool last = k + 1 == items.size() || !items[k + 1].is_step;
    const Side support_side = s.swing == Side::Left ? Side::Right : Side::Left;
    const SolePose& support = tl.foot(support_side);
    const Eigen::Vector2d sup = singleSupportZmp(support, support_side, model, config);
    if (s.ramp >= 0 && s.ramp != ramp_index) {
      // A waist ramp starts: one quintic over its steps (the sequencer checked them at the
      // heights this timing gives).
      ramp_index = s.ramp;
      ramp = sequence.ramps[static_cast<std::size_t>(s.ramp)];
      int m = 0;
      for (std::size_t j = k; j < items.size() && items[j].is_step && items[j].step.ramp == s.ramp;
           ++j)
        ++m;
      ramp_begin = tl.tick();
      ramp_ticks = (first ? t_ss_transfer : t_ds) + (m - 1) * t_ds + m * t_ss;
    }
    const bool in_ramp = s.ramp >= 0;
    // The waist at the end of a phase of `ticks` from now, and the ramp's share of that phase.
    auto waistAfter = [&](int ticks) {
      if (!in_ramp) return tl.waist();
      const double u = static_cast<double>(tl.tick() + ticks - ramp_begin) / ramp_ticks;
      return u >= 1.0 ? ramp.to : ramp.from + (ramp.to - ramp.from) * quinticProfile(u).p;
    };
    auto markRamp = [&]() {
      if (!in_ramp) return;
      Phase& ph = plan.phases.back();
      ph.ramp.from = ramp.from;
      ph.ramp.to = ramp.to;
      ph.ramp.duration = ramp_ticks * dt;
      ph.ramp.s_begin = static_cast<double>(ph.tick_begin - ramp_begin) / ramp_ticks;
      ph.ramp.s_end = static_cast<double>(ph.tick_end - ramp_begin) / ramp_ticks;
    };
    const int lead = first ? t_ss_transfer : t_ds;
    tl.add(lead, Support::Double, tl.left(), tl.right(), waistAfter(lead), sup, -1, s.command);
    markRamp();
    Footstep fs;
    fs.swing = s.swing;
    fs.from = s.from;
    fs.to = s.to;
    fs.command = s.command;
    fs.squaring = s.squaring;
    fs.t_liftoff = tl.tick() * dt;
    fs.t_touchdown = (tl.tick() + t_ss) * dt;
    plan.footsteps.push_back(fs);
    const int idx = static_cast<int>(plan.footsteps.size()) - 1;
    const double w1 = waistAfter(t_ss);
    if (s.swing == Side::Left)
      tl.add(t_ss, Support::Right, s.to, tl.right(), w1, sup, idx, s.command);
    else
      tl.add(t_ss, Support::Left, tl.left(), s.to, w1, sup, idx, s.command);
    markRamp();
    if (last) tl.stand(t_ss_transfer, s.command);
  }
  tl.stand(ticks(config.final_standing_time));
  plan.num_ticks = tl.tick();
  plan.duration = plan.num_ticks * dt;
  return plan;
}

}  // namespace walking
}  // namespace humanoid_mldof
