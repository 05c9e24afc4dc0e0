// A running walk changed from a frame on (PatternGenerator::stopWalk, continueWalk): the frames
// before the change are kept, the preview controller continues from its state, the stop comes
// at the first double support after the request, a new walk takes over there without standing
// still, and the spliced motion is as continuous and as balanced as an unbroken one.
#include <cmath>
#include <cstdio>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "humanoid_mldof/model/robot_model.h"
#include "humanoid_mldof/walking/multibody_zmp.h"
#include "humanoid_mldof/walking/pattern_generator.h"
#include "humanoid_mldof/walking/walking_error.h"

#include "default_generator.h"

namespace hw = humanoid_mldof::walking;
using humanoid_mldof::model::RobotModel;
using humanoid_mldof::model::Side;
using hw::SolePose;
using hw::Support;
using hw::WalkCommand;
using hw::WalkCommands;

namespace {

using hw::test::generator;
using hw::test::kDeg;
using hw::test::robot;

const hw::WalkingConfig& config() { return generator().config(); }

int ticks(double t) { return static_cast<int>(std::lround(t / config().dt)); }

int touchdownTick(const hw::Footstep& f) { return ticks(f.t_touchdown); }

double yawOf(const Eigen::Isometry3d& t) { return std::atan2(t.linear()(1, 0), t.linear()(0, 0)); }

// start * commands (moves only), composed independently of the footstep planner.
SolePose compose(const SolePose& start, const WalkCommands& cmds) {
  Eigen::Isometry2d t = Eigen::Translation2d(start.x, start.y) * Eigen::Rotation2Dd(start.yaw);
  for (const WalkCommand& c : cmds)
    if (c.type == WalkCommand::Type::Move)
      t = t * (Eigen::Translation2d(c.dx, c.dy) * Eigen::Rotation2Dd(c.dtheta));
  return {t.translation().x(), t.translation().y(), Eigen::Rotation2Dd(t.linear()).angle()};
}

// The frames before `from` are the running walk's, bit for bit, and the preview controller's
// state at `from` is the running walk's.
void expectSamePrefix(const hw::WalkResult& ra, const hw::WalkResult& rb, int from) {
  EXPECT_EQ(ra.com.com[from], rb.com.com[from]);
  EXPECT_EQ(ra.com.com_vel[from], rb.com.com_vel[from]);
  EXPECT_EQ(ra.com.com_acc[from], rb.com.com_acc[from]);
  const hw::WalkMotion& a = ra.motion;
  const hw::WalkMotion& b = rb.motion;
  ASSERT_GE(a.size(), static_cast<std::size_t>(from));
  ASSERT_GE(b.size(), static_cast<std::size_t>(from));
  for (int k = 0; k < from; ++k) {
    ASSERT_EQ(a.jointPositions(k), b.jointPositions(k)) << "frame " << k;
    ASSERT_TRUE(a.frames[k].base.isApprox(b.frames[k].base, 0.0)) << "frame " << k;
  }
}

// The whole motion, the splice included: every 5 ms tick within the joint velocity limits and
// the joint limits, the base moving at walking speed, the preview-control CoM continuous up to
// its acceleration, the support foot still, the multibody ZMP inside the support polygon by
// >= 1 cm. (Not the ZMP's tracking of its reference: after a change the controller leaves the
// new reference for a while, by design, to bring the CoM onto it.)
void checkContinuousAndBalanced(const hw::WalkResult& r, const std::string& what) {
  SCOPED_TRACE(what);
  const RobotModel& m = *robot();
  const hw::WalkMotion& mo = r.motion;
  const std::size_t n = mo.size();
  ASSERT_EQ(n, static_cast<std::size_t>(r.plan.num_ticks) + 1);
  ASSERT_EQ(r.com.size(), n);
  EXPECT_EQ(mo.joint_limit_violations, 0) << mo.first_limit_violation;
  EXPECT_LE(mo.maxJointVelocityRatio(m), 1.0);
  EXPECT_LT(mo.max_com_residual, 1e-4);
  const auto& joints = m.joints();
  for (std::size_t k = 1; k < n; ++k) {
    const auto step = (mo.q.col(k) - mo.q.col(k - 1)).cwiseAbs();
    for (Eigen::Index j = 0; j < step.size(); ++j)
      ASSERT_LE(step[j], joints[j].velocity * mo.dt) << joints[j].name << " at frame " << k;
    const auto& a = mo.frames[k - 1];
    const auto& b = mo.frames[k];
    ASSERT_LT((b.base.translation() - a.base.translation()).norm(), 0.005) << k;
    ASSERT_LT(std::fabs(std::remainder(yawOf(b.base) - yawOf(a.base), 2 * M_PI)), 0.01) << k;
    // Position, velocity and acceleration of the CoM continuous: one tick of jerk apart (a
    // change of the previewed reference gives a jerk spike, up to ~1.6 m/s^2 in a tick here
    // with the single-support ZMP reference inside the soles (~1.1 at their centres); the
    // multibody ZMP below says whether the robot stays balanced through it).
    ASSERT_LT((r.com.com[k] - r.com.com[k - 1]).norm(), 0.004) << k;
    ASSERT_LT((r.com.com_vel[k] - r.com.com_vel[k - 1]).norm(), 0.02) << k;
    ASSERT_LT((r.com.com_acc[k] - r.com.com_acc[k - 1]).head<2>().norm(), 2.0) << k;
    const bool left = a.support != Support::Right && b.support != Support::Right;
    const bool right = a.support != Support::Left && b.support != Support::Left;
    if (left) {
      ASSERT_LT((b.l_sole.translation() - a.l_sole.translation()).norm(), 1e-12) << k;
    }
    if (right) {
      ASSERT_LT((b.r_sole.translation() - a.r_sole.translation()).norm(), 1e-12) << k;
    }
  }
  const auto zmp = hw::multibodyZmp(m, mo);
  double worst = 1e9;
  for (std::size_t k = 0; k < n; ++k) {
    const auto& f = mo.frames[k];
    worst =
        std::min(worst, hw::supportPolygon(f.support, f.l_sole, f.r_sole, m).signedMargin(zmp[k]));
  }
  EXPECT_GE(worst, 0.01);
}

// The feet stand side by side at `stance` (each at its nominal offset under the hip).
void expectSideBySide(const hw::WalkMotion& mo, const SolePose& stance) {
  const auto& f = mo.frames.back();
  for (Side s : {Side::Left, Side::Right}) {
    const SolePose want = stance.compose(hw::nominalFootOffset(*robot(), s));
    const SolePose& got = s == Side::Left ? f.left : f.right;
    EXPECT_NEAR(got.x, want.x, 1e-9);
    EXPECT_NEAR(got.y, want.y, 1e-9);
    EXPECT_NEAR(std::remainder(got.yaw - want.yaw, 2 * M_PI), 0.0, 1e-9);
  }
}

const double kWaist = 0.649;
const WalkCommands kForward = {WalkCommand::move(1.0, 0.0, 0.0)};
const WalkCommands kArc = {WalkCommand::move(0.6, 0.15, 25 * kDeg),
                           WalkCommand::move(0.0, -0.2, 0.0)};

}  // namespace

// The state continuation itself: continuing a trajectory with its own plan reproduces it.
TEST(ContinueCoM, ContinuingWithTheSamePlanIsTheSameTrajectory) {
  const hw::WalkResult r = generator().walk(kArc, SolePose{0.3, -0.2, 0.4}, kWaist);
  hw::PreviewGainCache cache(config());
  for (int from : {1, 400, 777, r.plan.num_ticks - 1}) {
    const hw::CoMTrajectory c = hw::continueCoM(r.plan, r.com, from, *robot(), config(), &cache);
    ASSERT_EQ(c.size(), r.com.size());
    for (std::size_t k = 0; k < c.size(); ++k) {
      ASSERT_EQ(c.com[k], r.com.com[k]) << from << " " << k;
      ASSERT_EQ(c.com_acc[k], r.com.com_acc[k]) << from << " " << k;
      ASSERT_EQ(c.zmp_cart[k], r.com.zmp_cart[k]) << from << " " << k;
    }
  }
  EXPECT_THROW(hw::continueCoM(r.plan, r.com, 0, *robot(), config(), &cache), hw::WalkingError);
  EXPECT_THROW(
      hw::continueCoM(r.plan, r.com, static_cast<int>(r.com.size()), *robot(), config(), &cache),
      hw::WalkingError);
}

TEST(MultibodyZmpFrom, EqualsTheWholeMotionsTail) {
  const hw::WalkResult r = generator().walk(kArc, SolePose{}, kWaist);
  const auto all = hw::multibodyZmp(*robot(), r.motion);
  for (std::size_t first : {std::size_t{0}, std::size_t{2}, std::size_t{500}, r.motion.size()}) {
    const auto tail = hw::multibodyZmpFrom(*robot(), r.motion, first);
    ASSERT_EQ(tail.size(), all.size() - first);
    for (std::size_t k = 0; k < tail.size(); ++k)
      ASSERT_LT((tail[k] - all[first + k]).norm(), 1e-12) << first << " " << k;
  }
  EXPECT_THROW(hw::multibodyZmpFrom(*robot(), r.motion, r.motion.size() + 1), hw::WalkingError);
}

// Stop requests at ticks all over a walk (straight, and a turning arc with a side step).
TEST(StopWalk, StopsAtTheFirstBalancedDoubleSupportAfterTheRequest) {
  const int step = ticks(config().step_period);
  for (const auto& [name, cmds] : {std::make_pair(std::string("forward"), kForward),
                                   std::make_pair(std::string("arc"), kArc)}) {
    const hw::WalkResult run = generator().walk(cmds, SolePose{0.2, 0.1, -0.3}, kWaist);
    const int last = run.plan.num_ticks;
    int stops = 0, most_steps = 0;
    for (int from = 1; from <= last; from += 53) {
      const std::string what = name + ", stop requested at frame " + std::to_string(from);
      SCOPED_TRACE(what);
      const hw::WalkSplice s = generator().stopWalk(run, from);
      EXPECT_EQ(s.from_tick, from);
      // The anchor is the end of the phase under way or of a later one.
      bool phase_end = false;
      for (const auto& ph : run.plan.phases)
        phase_end |= ph.tick_end == s.anchor_tick && ph.tick_end > from;
      EXPECT_TRUE(phase_end) << s.anchor_tick;
      bool moves_after = false;
      for (const auto& f : run.plan.footsteps) moves_after |= touchdownTick(f) > s.anchor_tick;
      if (!s.changed) {
        // Only when the walk ends there anyway.
        EXPECT_FALSE(moves_after);
        EXPECT_FALSE(s.closing_step);
        continue;
      }
      ++stops;
      EXPECT_GE(s.min_zmp_margin, 0.01);
      const hw::WalkResult& w = s.walk;
      expectSamePrefix(run, w, from);
      checkContinuousAndBalanced(w, what);
      // Footsteps landing after the request: the swing under way, at most one more, and a
      // closing step; both feet down and side by side within the preview horizon and two steps,
      // then standing still on both feet.
      int after = 0, last_touchdown = 0;
      for (const auto& f : w.plan.footsteps) {
        if (touchdownTick(f) > from) ++after;
        last_touchdown = std::max(last_touchdown, touchdownTick(f));
      }
      most_steps = std::max(most_steps, after);
      EXPECT_LE(after, 3);
      EXPECT_LE(last_touchdown, from + config().previewSamples() + 2 * step);
      for (std::size_t k = std::max(last_touchdown, s.anchor_tick); k < w.motion.size(); ++k)
        ASSERT_EQ(w.motion.frames[k].support, Support::Double) << k;
      expectSideBySide(w.motion, s.stance);
      EXPECT_EQ(w.plan.final_base.x, s.stance.x);
      EXPECT_LT(w.com.com_vel.back().head<2>().norm(), 0.01);  // at rest at the end
      EXPECT_LE(w.motion.duration(), run.motion.duration() + 1e-9);
      // The stance is on the walk: the robot stops between where it was and where it went.
      EXPECT_LE(std::hypot(s.stance.x - run.plan.final_base.x, s.stance.y - run.plan.final_base.y),
                std::hypot(run.plan.start_base.x - run.plan.final_base.x,
                           run.plan.start_base.y - run.plan.final_base.y) +
                    1e-9);
    }
    EXPECT_GT(stops, 10) << name;
    std::printf("[ stop     ] %s: at most %d footsteps land after a stop request\n", name.c_str(),
                most_steps);
  }
}

// A stop requested during a waist ramp: the ramp completes (the waist is never cut mid-profile),
// then the walk stops at the ramp's final height, balanced and continuous.
TEST(StopWalk, ARampUnderWayCompletesBeforeTheStop) {
  const double z0 = robot()->halfSittingWaistHeight();
  const hw::WalkResult run =
      generator().walk({WalkCommand::move(0.3, 0, 0), WalkCommand::move(0.85, 0, 0, -0.2),
                        WalkCommand::move(0.6, 0, 0)},
                       SolePose{}, z0);
  int ramp_begin = -1, ramp_end = -1;
  for (const auto& ph : run.plan.phases)
    if (ph.ramp.active()) {
      if (ramp_begin < 0) ramp_begin = ph.tick_begin;
      ramp_end = ph.tick_end;
    }
  ASSERT_GT(ramp_begin, 0);
  int stops = 0;
  for (int from = ramp_begin + 1; from < ramp_end; from += 97) {
    const std::string what = "stop requested at frame " + std::to_string(from);
    SCOPED_TRACE(what);
    const hw::WalkSplice s = generator().stopWalk(run, from);
    ASSERT_TRUE(s.changed);
    ++stops;
    EXPECT_GE(s.anchor_tick, ramp_end);
    EXPECT_NEAR(s.waist, z0 - 0.2, 1e-12);
    EXPECT_NEAR(s.walk.motion.frames.back().base.translation().z(), z0 - 0.2, 1e-12);
    expectSamePrefix(run, s.walk, from);
    checkContinuousAndBalanced(s.walk, what);
  }
  EXPECT_GT(stops, 5);
}

// A new walk while walking: stop at the next double support, then continue from that stance
// with the new commands, the planner's answer arriving a little later (or much later).
TEST(ContinueWalk, ANewWalkTakesOverAtTheNextDoubleSupport) {
  const WalkCommands next = {WalkCommand::move(0.3, -0.25, -40 * kDeg)};
  const hw::WalkResult run = generator().walk(kForward, SolePose{}, kWaist);
  const double alone = generator().walk(next, SolePose{}, kWaist).motion.duration();
  for (int from : {400, 610, 700, 845, 1000}) {
    for (double latency : {0.05, 0.6, 1.5}) {
      const std::string what =
          "request at frame " + std::to_string(from) + ", plan after " + std::to_string(latency);
      SCOPED_TRACE(what);
      const hw::WalkSplice stop = generator().stopWalk(run, from);
      ASSERT_TRUE(stop.changed);
      const int from2 = from + ticks(latency);
      if (from2 > stop.walk.plan.num_ticks) continue;  // standing by then: a fresh walk
      const hw::WalkSplice c = generator().continueWalk(stop.walk, from2, next);
      ASSERT_TRUE(c.changed);
      EXPECT_GE(c.min_zmp_margin, 0.01);
      const hw::WalkResult& w = c.walk;
      expectSamePrefix(run, w, from);
      expectSamePrefix(stop.walk, w, from2);
      checkContinuousAndBalanced(w, what);
      // It ends where the new commands lead from the stop's stance.
      const SolePose goal = compose(stop.stance, next);
      EXPECT_NEAR(w.plan.final_base.x, goal.x, 1e-9);
      EXPECT_NEAR(w.plan.final_base.y, goal.y, 1e-9);
      expectSideBySide(w.motion, w.plan.final_base);
      // The new walk begins once the stop's last footstep has landed (not before the request),
      // its first swing one ZMP transfer after that.
      int settled = 0;
      for (const auto& f : stop.walk.plan.footsteps) settled = std::max(settled, touchdownTick(f));
      EXPECT_GE(c.anchor_tick, std::max(settled, from2));
      EXPECT_LE(c.anchor_tick, std::max(settled, from2 + ticks(config().initial_standing_time)));
      int first_new = -1;
      for (const auto& f : w.plan.footsteps)
        if (ticks(f.t_liftoff) >= c.anchor_tick) {
          first_new = ticks(f.t_liftoff);
          break;
        }
      EXPECT_EQ(first_new, c.anchor_tick + ticks(config().start_stop_transfer_time));
      // Sooner than stopping, then walking from standing.
      EXPECT_LT(w.motion.duration(), stop.walk.motion.duration() + alone);
    }
  }
}

// A walk appended to a running one (its start is where that one stops) follows it without the
// stop: its footsteps begin after the running walk's last one.
TEST(ContinueWalk, AppendedWalkFollowsWithoutStopping) {
  const SolePose start{1.0, -0.5, 0.2};
  const hw::WalkResult run = generator().walk(kArc, start, kWaist);
  const WalkCommands next = {WalkCommand::move(0.4, 0.0, 0.0), WalkCommand::waist(-0.1),
                             WalkCommand::move(0.2, 0.0, 0.0)};
  const hw::WalkSplice c = generator().continueWalk(run, 300, next);
  ASSERT_TRUE(c.changed);
  expectSamePrefix(run, c.walk, 300);
  checkContinuousAndBalanced(c.walk, "appended");
  EXPECT_EQ(c.walk.plan.footsteps.size(),
            run.plan.footsteps.size() +
                generator().walk(next, run.plan.final_base, kWaist).plan.footsteps.size());
  const SolePose goal = compose(start, kArc);
  const SolePose end = compose(goal, next);
  EXPECT_NEAR(c.walk.plan.final_base.x, end.x, 1e-9);
  EXPECT_NEAR(c.walk.plan.final_base.y, end.y, 1e-9);
  EXPECT_NEAR(c.walk.motion.frames.back().base.translation().z(), kWaist - 0.1, 1e-9);
  EXPECT_LT(c.walk.motion.duration(),
            run.motion.duration() +
                generator().walk(next, run.plan.final_base, kWaist).motion.duration() -
                config().final_standing_time);
}

namespace {

// Upper-body joint targets: arms straight down at the sides, and raised part way forward.
const std::vector<std::pair<std::string, double>> kTucked = {{"l_shoulder_roll_joint", 0.0},
                                                             {"r_shoulder_roll_joint", 0.0}};
const std::vector<std::pair<std::string, double>> kReach = {{"l_shoulder_pitch_joint", -0.6},
                                                            {"r_shoulder_pitch_joint", -0.6}};

bool isLeg(int j) {
  for (Side s : {Side::Left, Side::Right})
    for (int k : robot()->legJoints(s))
      if (k == j) return true;
  return false;
}

// The upper body of frames [from, to) is `posture` (the legs are the IK's).
void expectUpperBody(const hw::WalkMotion& mo, const humanoid_mldof::model::JointVector& posture,
                     std::size_t from, std::size_t to, const std::string& what) {
  ASSERT_EQ(static_cast<std::size_t>(posture.size()), robot()->numJoints()) << what;
  for (std::size_t k = from; k < to && k < mo.size(); ++k)
    for (int j = 0; j < static_cast<int>(robot()->numJoints()); ++j)
      if (!isLeg(j)) {
        ASSERT_NEAR(mo.q(j, static_cast<Eigen::Index>(k)), posture[j], 1e-12)
            << what << ": " << robot()->joints()[static_cast<std::size_t>(j)].name << " at frame "
            << k;
      }
}

}  // namespace

// Arms tucked before walking: a stop and a continuation keep the tucked arms (the joint motion
// up to the anchor is kept, a continued walk starts with the posture there) and stay as
// continuous and balanced as an unbroken walk; a continued walk's own Joints command moves the
// arms from the tucked posture; a cancel during the standing joint motion lets it finish and
// stops there.
TEST(SpliceUpperBody, TuckedArmsSurviveStopAndContinue) {
  const hw::WalkResult run = generator().walk(
      {WalkCommand::jointTargets(kTucked), WalkCommand::move(0.8, 0.0, 0.0)}, SolePose{}, kWaist);
  ASSERT_EQ(run.plan.joint_motions.size(), 1u);
  const auto& tucked = run.plan.final_posture;
  for (const auto& [name, value] : kTucked) ASSERT_EQ(tucked[robot()->jointIndex(name)], value);
  int motion_begin = 0, motion_end = 0;
  for (const auto& ph : run.plan.phases)
    if (ph.jointMotion()) motion_begin = ph.tick_begin, motion_end = ph.tick_end;
  ASSERT_GT(motion_end, 0);
  const int last = run.plan.num_ticks;
  int stops = 0, continued = 0;
  for (int from = motion_end + 1; from < last - 300; from += 97) {
    const std::string what = "stop requested at frame " + std::to_string(from);
    SCOPED_TRACE(what);
    const hw::WalkSplice stop = generator().stopWalk(run, from);
    if (!stop.changed) continue;
    ++stops;
    EXPECT_EQ(stop.posture, tucked);
    EXPECT_EQ(stop.walk.plan.final_posture, tucked);
    EXPECT_EQ(stop.walk.plan.joint_motions.size(), 1u);
    expectSamePrefix(run, stop.walk, from);
    checkContinuousAndBalanced(stop.walk, what);
    expectUpperBody(stop.walk.motion, tucked, static_cast<std::size_t>(motion_end),
                    stop.walk.motion.size(), what);
    // A new walk taking over: it starts and ends tucked.
    const int from2 = from + ticks(0.3);
    if (from2 > stop.walk.plan.num_ticks) continue;
    const hw::WalkSplice c =
        generator().continueWalk(stop.walk, from2, {WalkCommand::move(0.3, 0.1, 0.2)});
    ASSERT_TRUE(c.changed);
    ++continued;
    EXPECT_EQ(c.posture, tucked);
    EXPECT_EQ(c.walk.plan.start_posture, run.plan.start_posture);
    EXPECT_EQ(c.walk.plan.final_posture, tucked);
    expectSamePrefix(stop.walk, c.walk, from2);
    checkContinuousAndBalanced(c.walk, what + ", continued");
    expectUpperBody(c.walk.motion, tucked, static_cast<std::size_t>(motion_end),
                    c.walk.motion.size(), what + ", continued");
  }
  EXPECT_GT(stops, 3);
  EXPECT_GT(continued, 3);

  // A continuation with its own Joints command: the arms move from tucked to the reach, the
  // rest of the upper body stays tucked.
  {
    const hw::WalkSplice c = generator().continueWalk(
        run, motion_end + 50, {WalkCommand::jointTargets(kReach), WalkCommand::move(0.2, 0, 0)});
    ASSERT_TRUE(c.changed);
    ASSERT_EQ(c.walk.plan.joint_motions.size(), 2u);
    const auto& jm = c.walk.plan.joint_motions[1];
    for (std::size_t k = 0; k < jm.joints.size(); ++k)
      EXPECT_EQ(jm.from[k], tucked[jm.joints[k]]) << jm.joints[k];
    humanoid_mldof::model::JointVector want = tucked;
    for (const auto& [name, value] : kReach) want[robot()->jointIndex(name)] = value;
    EXPECT_EQ(c.walk.plan.final_posture, want);
    expectSamePrefix(run, c.walk, motion_end + 50);
    checkContinuousAndBalanced(c.walk, "continued with a joint motion");
    expectUpperBody(c.walk.motion, want, c.walk.motion.size() - 1, c.walk.motion.size(),
                    "continued with a joint motion, at the end");
    // The new motion is its own phase, after the running walk's footsteps, ZMP reference still.
    for (const auto& ph : c.walk.plan.phases)
      if (ph.joint_motion == 1) {
        EXPECT_GE(ph.tick_begin, c.anchor_tick);
        EXPECT_EQ(ph.zmp_begin, ph.zmp_end);
        EXPECT_EQ(ph.support, Support::Double);
      }
  }

  // Cancel during the standing joint motion: it finishes, the robot stops with the arms tucked
  // and does not step.
  for (int from : {motion_begin + 5, (motion_begin + motion_end) / 2, motion_end - 5}) {
    const std::string what = "stop during the joint motion at frame " + std::to_string(from);
    SCOPED_TRACE(what);
    const hw::WalkSplice s = generator().stopWalk(run, from);
    ASSERT_TRUE(s.changed);
    EXPECT_EQ(s.anchor_tick, motion_end);
    EXPECT_FALSE(s.closing_step);
    EXPECT_EQ(s.posture, tucked);
    EXPECT_EQ(s.walk.plan.final_posture, tucked);
    EXPECT_TRUE(s.walk.plan.footsteps.empty());
    EXPECT_NEAR(s.walk.plan.final_base.x, run.plan.start_base.x, 1e-9);
    expectSamePrefix(run, s.walk, from);
    checkContinuousAndBalanced(s.walk, what);
    expectUpperBody(s.walk.motion, tucked, static_cast<std::size_t>(motion_end),
                    s.walk.motion.size(), what);
  }
  // Cancel before it begins (standing still first): the robot stops with the posture at the
  // anchor (the motion is dropped when the anchor comes before it).
  {
    ASSERT_GT(motion_begin, 20);
    const hw::WalkSplice s = generator().stopWalk(run, 10);
    ASSERT_TRUE(s.changed);
    const auto at_anchor = run.plan.postureAtTick(s.anchor_tick);
    EXPECT_EQ(s.posture, at_anchor);
    EXPECT_EQ(s.walk.plan.final_posture, at_anchor);
    EXPECT_EQ(s.walk.plan.joint_motions.size(), s.anchor_tick <= motion_begin ? 0u : 1u);
    checkContinuousAndBalanced(s.walk, "stop before the joint motion");
    expectUpperBody(s.walk.motion, at_anchor, static_cast<std::size_t>(s.anchor_tick),
                    s.walk.motion.size(), "stop before the joint motion");
  }
}

TEST(SpliceBadInput, ClearErrorsAndNoOps) {
  const hw::WalkResult run = generator().walk(kForward, SolePose{}, kWaist);
  const int last = run.plan.num_ticks;
  for (int from : {0, -3, last + 1}) {
    try {
      generator().stopWalk(run, from);
      FAIL() << "stop at frame " << from << " accepted";
    } catch (const hw::WalkingError& e) {
      EXPECT_NE(std::string(e.what()).find("not inside the running walk"), std::string::npos)
          << e.what();
    }
    EXPECT_THROW(generator().continueWalk(run, from, kArc), hw::WalkingError);
  }
  // A bad command is rejected like walk() rejects it, naming it.
  try {
    generator().continueWalk(run, 100, {WalkCommand::move(std::nan(""), 0, 0)});
    FAIL() << "NaN accepted";
  } catch (const hw::WalkingError& e) {
    EXPECT_NE(std::string(e.what()).find("command 0"), std::string::npos) << e.what();
  }
  // Nothing to change: no motion appended, or a stop requested in the final standing.
  EXPECT_FALSE(generator().continueWalk(run, 100, {}).changed);
  EXPECT_FALSE(generator().continueWalk(run, 100, {WalkCommand::move(0, 0, 0)}).changed);
  const hw::WalkSplice s = generator().stopWalk(run, last - 10);
  EXPECT_FALSE(s.changed);
  EXPECT_EQ(s.stance.x, run.plan.final_base.x);
}
