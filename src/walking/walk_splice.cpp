// PatternGenerator::stopWalk and continueWalk: a running walk changed from a frame on
// (pattern_generator.h, WalkSplice).
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "humanoid_mldof/walking/multibody_zmp.h"
#include "humanoid_mldof/walking/pattern_generator.h"
#include "humanoid_mldof/walking/phase_timeline.h"
#include "humanoid_mldof/walking/walking_error.h"

namespace humanoid_mldof {
namespace walking {
namespace {

using model::Side;

int ticksOf(double t, double dt) { return PhaseTimeline::ticksOf(t, dt); }

int touchdownTick(const Footstep& f, double dt) { return ticksOf(f.t_touchdown, dt); }

bool samePose(const SolePose& a, const SolePose& b) {
  return std::hypot(a.x - b.x, a.y - b.y) < 1e-9 && std::fabs(wrapAngle(a.yaw - b.yaw)) < 1e-9;
}

// The running plan up to tick `anchor`, then phases appended like planFootsteps' timeline.
class SplicedPlan {
 public:
  // Keeps `old`'s phases before `anchor` (a double-support phase under way there is cut at
  // it), the footsteps that have landed by then and the joint motions of the kept phases (the
  // upper body at the anchor is old's posture there).
  SplicedPlan(const FootstepPlan& old, int anchor) {
    plan_.dt = old.dt;
    plan_.start_base = old.start_base;
    plan_.start_left = old.start_left;
    plan_.start_right = old.start_right;
    plan_.start_waist = old.start_waist;
    plan_.start_posture = old.start_posture;
    for (const Phase& ph : old.phases) {
      if (ph.tick_begin >= anchor) break;
      Phase p = ph;
      if (p.tick_end > anchor) {
        if (p.support != Support::Double || p.waistChange() || p.jointMotion())
          throw WalkingError(
              "walk splice: cannot cut a swing, a waist change or a joint motion (a bug)");
        p.zmp_end = old.zmpReferenceAtTick(anchor);
        p.tick_end = anchor;
        p.t_end = anchor * old.dt;
      }
      if (p.jointMotion()) {
        plan_.joint_motions.push_back(
            old.joint_motions.at(static_cast<std::size_t>(p.joint_motion)));
        p.joint_motion = static_cast<int>(plan_.joint_motions.size()) - 1;
      }
      plan_.phases.push_back(p);
    }
    for (const Footstep& f : old.footsteps)
      if (touchdownTick(f, old.dt) <= anchor) plan_.footsteps.push_back(f);
    tl_.resumeAtEndOfLastPhase();
    // An anchor after the running walk's end: standing until then.
    transfer(anchor - tl_.tick(), tl_.zmp());
  }

  // A swing of `swing` to `to`, the other foot supporting, for `ticks` ticks.
  void step(Side swing, const SolePose& to, int ticks) {
    Footstep f;
    f.swing = swing;
    f.from = tl_.foot(swing);
    f.to = to;
    f.t_liftoff = tl_.tick() * plan_.dt;
    f.t_touchdown = (tl_.tick() + ticks) * plan_.dt;
    f.squaring = true;  // it steps beside the support foot
    plan_.footsteps.push_back(f);
    const int idx = static_cast<int>(plan_.footsteps.size()) - 1;
    if (swing == Side::Left)
      tl_.add(ticks, Support::Right, to, tl_.right(), tl_.waist(), tl_.zmp(), idx, -1);
    else
      tl_.add(ticks, Support::Left, tl_.left(), to, tl_.waist(), tl_.zmp(), idx, -1);
  }

  // The phases of `fresh` (a plan from the current stance and posture) after its initial
  // standing, the first one's ZMP transfer starting from the current reference. A fresh walk
  // that begins with a joint motion or a waist change (ZMP reference constant there) gets a
  // transfer of `transfer_ticks` to its reference first.
  void append(const FootstepPlan& fresh, int transfer_ticks) {
    const Phase& first = fresh.phases[1];
    if ((first.jointMotion() || first.standingWaistChange()) &&
        (tl_.zmp() - first.zmp_begin).norm() > 1e-12)
      transfer(transfer_ticks, first.zmp_begin);
    const int shift = tl_.tick() - fresh.phases[1].tick_begin;
    const int step_offset = static_cast<int>(plan_.footsteps.size());
    const int motion_offset = static_cast<int>(plan_.joint_motions.size());
    plan_.joint_motions.insert(plan_.joint_motions.end(), fresh.joint_motions.begin(),
                               fresh.joint_motions.end());
    for (Footstep f : fresh.footsteps) {
      f.t_liftoff += shift * plan_.dt;
      f.t_touchdown += shift * plan_.dt;
      plan_.footsteps.push_back(f);
    }
    for (std::size_t i = 1; i < fresh.phases.size(); ++i) {
      Phase ph = fresh.phases[i];
      ph.tick_begin += shift;
      ph.tick_end += shift;
      ph.t_begin = ph.tick_begin * plan_.dt;
      ph.t_end = ph.tick_end * plan_.dt;
      if (ph.footstep >= 0) ph.footstep += step_offset;
      if (ph.joint_motion >= 0) ph.joint_motion += motion_offset;
      if (i == 1) ph.zmp_begin = tl_.zmp();
      plan_.phases.push_back(ph);
    }
    tl_.resumeAtEndOfLastPhase();
  }

  FootstepPlan finish(const SolePose& final_base) {
    plan_.num_ticks = tl_.tick();
    plan_.duration = tl_.tick() * plan_.dt;
    plan_.final_base = final_base;
    plan_.final_left = tl_.left();
    plan_.final_right = tl_.right();
    plan_.final_waist = tl_.waist();
    // Every kept joint motion has reached its targets (like planFootsteps' final posture).
    plan_.final_posture = plan_.start_posture;
    for (const JointMotion& jm : plan_.joint_motions)
      for (std::size_t k = 0; k < jm.joints.size(); ++k)
        plan_.final_posture[jm.joints[k]] = jm.to[k];
    return std::move(plan_);
  }

  // Double support, the ZMP reference moving to zmp1.
  void transfer(int ticks, const Eigen::Vector2d& zmp1) {
    tl_.add(ticks, Support::Double, tl_.left(), tl_.right(), tl_.waist(), zmp1, -1, -1);
  }
  void stand(int ticks) { tl_.stand(ticks); }

  const SolePose& foot(Side s) const { return tl_.foot(s); }
  Eigen::Vector2d midZmp() const { return tl_.midZmp(); }
  const Eigen::Vector2d& zmp() const { return tl_.zmp(); }
  double waist() const { return tl_.waist(); }
  int tick() const { return tl_.tick(); }

 private:
  FootstepPlan plan_;
  PhaseTimeline tl_{&plan_};
};

void checkFromTick(const WalkResult& running, int from, const char* what) {
  const int last = running.plan.num_ticks;
  if (from < 1 || from > last || running.motion.size() != static_cast<std::size_t>(last) + 1 ||
      running.com.size() != running.motion.size())
    throw WalkingError(std::string(what) + ": frame " + std::to_string(from) +
                       " is not inside the running walk (frames 1 .. " + std::to_string(last) +
                       ")");
}

}  // namespace

WalkResult PatternGenerator::spliced(const WalkResult& running, FootstepPlan plan, int from) const {
  WalkResult r;
  r.plan = std::move(plan);
  r.com = continueCoM(r.plan, running.com, from, *model_, config_, gains_.get());
  r.motion = generateFrom(r.plan, r.com, &running.motion, static_cast<std::size_t>(from));
  return r;
}

bool PatternGenerator::balanced(WalkSplice& s, double min_margin) const {
  // The splice's transient: the preview horizon after the anchor, and as long again.
  const std::size_t end =
      static_cast<std::size_t>(s.anchor_tick + 2 * config_.previewSamples() + 1);
  const std::size_t n = s.walk.motion.size();
  // A window ending inside the motion: its last frames' finite differences are one-sided.
  s.min_zmp_margin = minZmpSupportMargin(
      *model_, s.walk.motion, static_cast<std::size_t>(s.from_tick), end >= n ? n : end - 3);
  return s.min_zmp_margin >= min_margin;
}

WalkSplice PatternGenerator::stopAt(const WalkResult& running, int from_tick,
                                    std::size_t phase) const {
  const FootstepPlan& old = running.plan;
  const Phase& ph = old.phases[phase];
  WalkSplice out;
  out.from_tick = from_tick;
  out.anchor_tick = ph.tick_end;  // this phase completes
  // The foot that supports the closing step: the one landing at the anchor, or the support
  // foot of the swing that would begin there (the ZMP is on it already); standing, the feet
  // are side by side.
  Side support = Side::Left;
  bool transfer = true;  // the ZMP moves onto the support foot first
  if (ph.support != Support::Double) {
    support = ph.support == Support::Right ? Side::Left : Side::Right;  // the swing foot
  } else if (phase + 1 < old.phases.size() && old.phases[phase + 1].support != Support::Double) {
    support = old.phases[phase + 1].support == Support::Left ? Side::Left : Side::Right;
    transfer = false;
  }
  const Side closing = support == Side::Left ? Side::Right : Side::Left;
  const SolePose& l = ph.left_end;
  const SolePose& r = ph.right_end;
  const SolePose& s = support == Side::Left ? l : r;
  const SolePose& c = support == Side::Left ? r : l;
  out.stance = s.compose(nominalFootOffset(*model_, support).inverse());
  out.waist = ph.waist_end;
  const SolePose beside = out.stance.compose(nominalFootOffset(*model_, closing));
  out.closing_step = !samePose(c, beside);

  bool more = false;  // does the walk move after the anchor?
  for (const Footstep& f : old.footsteps) more |= touchdownTick(f, old.dt) > out.anchor_tick;
  for (std::size_t i = phase + 1; i < old.phases.size(); ++i)
    more |= old.phases[i].waistChange() || old.phases[i].jointMotion();
  if (!out.closing_step && !more) {
    out.stance = old.final_base;
    out.waist = old.final_waist;
    out.posture = old.final_posture;
    return out;  // it stops there anyway
  }
  SplicedPlan plan(old, out.anchor_tick);
  if (out.closing_step) {
    // Like planFootsteps' squaring step: the foot steps beside the support foot.
    if (transfer)
      plan.transfer(ticksOf(config_.doubleSupportTime(), config_.dt),
                    singleSupportZmp(s, support, *model_, config_));
    plan.step(closing, beside, ticksOf(config_.singleSupportTime(), config_.dt));
  }
  if ((plan.zmp() - plan.midZmp()).norm() > 1e-12)
    plan.transfer(ticksOf(config_.start_stop_transfer_time, config_.dt), plan.midZmp());
  plan.stand(ticksOf(config_.final_standing_time, config_.dt));
  out.walk = spliced(running, plan.finish(out.stance), from_tick);
  out.posture = out.walk.plan.final_posture;  // the joint motions up to the anchor done
  out.changed = true;
  return out;
}

WalkSplice PatternGenerator::stopWalk(const WalkResult& running, int from_tick,
                                      double min_zmp_margin) const {
  checkFromTick(running, from_tick, "stopWalk");
  const FootstepPlan& old = running.plan;
  // Candidates: the ends of the phases from the one under way on, within the preview horizon
  // and a step beyond it (later, the running walk's own future is all the controller sees).
  const int horizon =
      from_tick + config_.previewSamples() + ticksOf(config_.step_period, config_.dt);
  WalkSplice best;
  bool have = false;
  for (std::size_t p = static_cast<std::size_t>(old.phaseIndexAtTick(from_tick));
       p < old.phases.size(); ++p) {
    // A waist change completes (a ramp at its last touchdown): the next phase end is a
    // candidate.
    const Phase& ph = old.phases[p];
    if (ph.waistChange() && !(ph.ramp.active() && ph.ramp.s_end >= 1.0)) continue;
    WalkSplice s = stopAt(running, from_tick, p);
    if (!s.changed) return s;  // the walk stops here anyway, balanced as it was made
    if (balanced(s, min_zmp_margin)) return s;
    if (!have || s.min_zmp_margin > best.min_zmp_margin) {
      best = std::move(s);
      have = true;
    }
    if (old.phases[p].tick_end >= horizon) break;
  }
  return best;  // none balanced within the horizon: the best one (min_zmp_margin says how far)
}

WalkSplice PatternGenerator::continueWalk(const WalkResult& running, int from_tick,
                                          const WalkCommands& commands,
                                          double min_zmp_margin) const {
  checkFromTick(running, from_tick, "continueWalk");
  const FootstepPlan& old = running.plan;
  // The new walk starts with the posture the running one ends with (its joint motions all
  // complete before the anchor, below).
  const FootstepPlan fresh =
      planFootsteps(commands, old.final_base, old.final_waist, *model_, config_,
                    old.final_posture.size() > 0 ? &old.final_posture : nullptr);
  WalkSplice best;
  best.from_tick = from_tick;
  best.stance = old.final_base;
  best.waist = old.final_waist;
  best.posture = old.final_posture;
  if (fresh.empty()) {
    best.anchor_tick = old.num_ticks;
    return best;
  }
  if (fresh.phases.size() < 2 || fresh.phases[0].support != Support::Double ||
      fresh.phases[0].footstep >= 0 || fresh.phases[0].waistChange() ||
      fresh.phases[0].jointMotion())
    throw WalkingError("continueWalk: the new walk does not begin standing (a bug)");
  // The running walk has done its moves once its last footstep has landed and its last waist
  // change and joint motion are over: from then on it only centres the ZMP and stands. The new
  // walk begins there, or later by steps of a quarter step period while the controller has too
  // little preview of it to stay balanced (a walk from standing previews its start
  // initial_standing_time ahead).
  int settled = 0;
  for (const Footstep& f : old.footsteps) settled = std::max(settled, touchdownTick(f, old.dt));
  for (const Phase& ph : old.phases)
    if (ph.waistChange() || ph.jointMotion()) settled = std::max(settled, ph.tick_end);
  const int first = std::max(settled, from_tick);
  const int delay = std::max(1, ticksOf(0.25 * config_.step_period, config_.dt));
  const int latest = from_tick + ticksOf(config_.initial_standing_time, config_.dt);
  bool have = false;
  for (int anchor = first;; anchor += delay) {
    anchor = std::min(anchor, std::max(first, latest));
    WalkSplice s;
    s.from_tick = from_tick;
    s.stance = old.final_base;
    s.waist = old.final_waist;
    s.posture = old.final_posture;
    s.anchor_tick = anchor;
    SplicedPlan plan(old, anchor);
    if (!samePose(plan.foot(Side::Left), fresh.start_left) ||
        !samePose(plan.foot(Side::Right), fresh.start_right) ||
        std::fabs(plan.waist() - fresh.start_waist) > 1e-9)
      throw WalkingError(
          "continueWalk: the running walk does not end with the feet side by side at its final "
          "pose (a bug)");
    plan.append(fresh, ticksOf(config_.start_stop_transfer_time, config_.dt));
    s.walk = spliced(running, plan.finish(fresh.final_base), from_tick);
    s.changed = true;
    if (balanced(s, min_zmp_margin)) return s;
    if (!have || s.min_zmp_margin > best.min_zmp_margin) {
      best = std::move(s);
      have = true;
    }
    if (anchor >= latest) break;
  }
  return best;
}

}  // namespace walking
}  // namespace humanoid_mldof
