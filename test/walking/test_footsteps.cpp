// Commands -> footsteps: exact sums, step limits, outer foot first, timing, waist changes, and
// every bad input rejected with a message naming the command.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "humanoid_mldof/walking/footstep_sequencer.h"
#include "humanoid_mldof/walking/footsteps.h"
#include "humanoid_mldof/walking/walk_bound.h"
#include "humanoid_mldof/walking/walking_config.h"

using namespace humanoid_mldof;
using namespace humanoid_mldof::walking;
using model::Side;

namespace {

class FootstepsTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { model_ = model::RobotModel::loadDefault(); }
  static model::RobotModelConstPtr model_;

  FootstepPlan plan(const WalkCommands& cmds, SolePose start = {}, double waist = -1) const {
    return planFootsteps(cmds, start, waist < 0 ? model_->halfSittingWaistHeight() : waist, *model_,
                         cfg_);
  }
  std::string error(const WalkCommands& cmds, int* index = nullptr, double waist = -1) const {
    try {
      plan(cmds, {}, waist);
    } catch (const WalkingError& e) {
      if (index) *index = e.commandIndex();
      return e.what();
    }
    ADD_FAILURE() << "no WalkingError";
    return {};
  }
  double separation() const {
    return model_->legGeometry(Side::Left).hip.y() - model_->legGeometry(Side::Right).hip.y();
  }

  // Every swing: step limits, no crossing, soles apart; every phase: contiguous, whole ticks.
  void checkInvariants(const FootstepPlan& p) const {
    const model::LegGeometry& g = model_->legGeometry(Side::Left);
    ASSERT_FALSE(p.phases.empty());
    EXPECT_EQ(p.phases.front().tick_begin, 0);
    for (std::size_t k = 0; k < p.phases.size(); ++k) {
      const Phase& ph = p.phases[k];
      EXPECT_GT(ph.tick_end, ph.tick_begin);
      if (k > 0) {
        const Phase& prev = p.phases[k - 1];
        EXPECT_EQ(ph.tick_begin, prev.tick_end);
        // Continuity of feet, waist and ZMP reference across phase boundaries.
        EXPECT_NEAR(ph.left_begin.x, prev.left_end.x, 1e-12);
        EXPECT_NEAR(ph.right_begin.y, prev.right_end.y, 1e-12);
        EXPECT_NEAR(ph.waist_begin, prev.waist_end, 1e-12);
        EXPECT_NEAR((ph.zmp_begin - prev.zmp_end).norm(), 0.0, 1e-12);
      }
      EXPECT_DOUBLE_EQ(ph.t_begin, ph.tick_begin * cfg_.dt);
      // The left sole stays left of the right sole, never closer than the minimum separation.
      for (const auto& lr : {std::make_pair(ph.left_begin, ph.right_begin),
                             std::make_pair(ph.left_end, ph.right_end)}) {
        const SolePose rel = landingRelativeToSupport(lr.second, lr.first, Side::Left);
        EXPECT_GE(rel.y, cfg_.min_foot_separation - 1e-9);
        EXPECT_TRUE(solesClear(lr.first, lr.second, g.sole_length, g.sole_width,
                               cfg_.sole_clearance - 1e-9));
      }
      if (ph.support == Support::Double) {
        EXPECT_DOUBLE_EQ(ph.left_begin.x, ph.left_end.x);
        EXPECT_DOUBLE_EQ(ph.right_begin.y, ph.right_end.y);
      } else {
        // Single support: ZMP reference on the support sole, that sole fixed.
        const bool left_support = ph.support == Support::Left;
        const SolePose& s0 = left_support ? ph.left_begin : ph.right_begin;
        const SolePose& s1 = left_support ? ph.left_end : ph.right_end;
        EXPECT_EQ(s0.x, s1.x);
        EXPECT_EQ(s0.yaw, s1.yaw);
        // zmp_inward_offset from the sole's centre along its y axis, towards the other foot.
        const double inward = left_support ? -cfg_.zmp_inward_offset : cfg_.zmp_inward_offset;
        const Eigen::Vector2d zmp =
            s0.position() + inward * Eigen::Vector2d(-std::sin(s0.yaw), std::cos(s0.yaw));
        EXPECT_NEAR((ph.zmp_begin - zmp).norm(), 0.0, 1e-12);
        EXPECT_NEAR((ph.zmp_end - zmp).norm(), 0.0, 1e-12);
        const SolePose& other = left_support ? ph.right_begin : ph.left_begin;
        if (cfg_.zmp_inward_offset > 0.0) {  // nearer the other foot than the sole's centre
          EXPECT_LT((zmp - other.position()).norm(), (s0.position() - other.position()).norm());
        }
        EXPECT_FALSE(ph.standingWaistChange());  // in a ramp the waist moves while walking
        ASSERT_GE(ph.footstep, 0);
      }
    }
    EXPECT_EQ(p.phases.back().tick_end, p.num_ticks);
    EXPECT_NEAR(p.duration, p.num_ticks * cfg_.dt, 1e-12);
    const int t_ss = std::lround(cfg_.singleSupportTime() / cfg_.dt);
    for (std::size_t k = 0; k < p.footsteps.size(); ++k) {
      const Footstep& f = p.footsteps[k];
      // Step times exactly as configured.
      EXPECT_NEAR(f.t_touchdown - f.t_liftoff, t_ss * cfg_.dt, 1e-12);
      if (k > 0 && p.footsteps[k - 1].t_touchdown + cfg_.step_period < f.t_touchdown - 1e-9) {
        // A new walking segment (after a stop): nothing to compare.
      } else if (k > 0) {
        EXPECT_NEAR(f.t_touchdown - p.footsteps[k - 1].t_touchdown, cfg_.step_period, 1e-12);
        EXPECT_NE(f.swing, p.footsteps[k - 1].swing);  // feet alternate within a segment
      }
      const Phase& ss = p.phases[p.phaseIndexAtTick(std::lround(f.t_liftoff / cfg_.dt))];
      const SolePose& support = f.swing == Side::Left ? ss.right_begin : ss.left_begin;
      const SolePose rel = landingRelativeToSupport(support, f.to, f.swing);
      EXPECT_LE(rel.x, cfg_.max_forward + 1e-9) << "step " << k;
      EXPECT_GE(rel.x, -cfg_.max_backward - 1e-9) << "step " << k;
      EXPECT_LE(rel.y, separation() + cfg_.max_lateral + 1e-9) << "step " << k;
      EXPECT_LE(rel.yaw, cfg_.max_turn + 1e-9) << "step " << k;
      EXPECT_GE(rel.yaw, -cfg_.max_turn_inward - 1e-9) << "step " << k;
    }
  }

  void expectPoseNear(const SolePose& a, const SolePose& b, double tol) const {
    EXPECT_NEAR(a.x, b.x, tol);
    EXPECT_NEAR(a.y, b.y, tol);
    EXPECT_NEAR(wrapAngle(a.yaw - b.yaw), 0.0, tol);
  }

  WalkingConfig cfg_ = WalkingConfig::defaults();
};
model::RobotModelConstPtr FootstepsTest::model_;

}  // namespace

TEST(SolePose, ComposeRelativeInverse) {
  const SolePose a{1.0, -2.0, 0.7}, b{0.3, 0.4, -2.9};
  const SolePose ab = a.compose(b);
  const SolePose back = a.relative(ab);
  EXPECT_NEAR(back.x, b.x, 1e-12);
  EXPECT_NEAR(back.y, b.y, 1e-12);
  EXPECT_NEAR(back.yaw, b.yaw, 1e-12);
  const SolePose id = a.compose(a.inverse());
  EXPECT_NEAR(std::hypot(id.x, id.y), 0.0, 1e-12);
  EXPECT_NEAR(wrapAngle(3 * M_PI), M_PI, 1e-12);
  const SolePose m = midPose({0, 0, 3.0}, {2, 0, -3.0});  // across +-pi: mean yaw is pi
  EXPECT_NEAR(std::abs(m.yaw), M_PI, 1e-12);
  EXPECT_NEAR(m.x, 1.0, 1e-12);
}

TEST(SolePose, SolesClearDetectsOverlap) {
  EXPECT_TRUE(solesClear({0, 0, 0}, {0, 0.19, 0}, 0.217, 0.138, 0.01));
  EXPECT_FALSE(solesClear({0, 0, 0}, {0, 0.14, 0}, 0.217, 0.138, 0.01));  // 2 mm gap < 1 cm
  EXPECT_FALSE(solesClear({0, 0, 0}, {0.05, 0.1, 0.3}, 0.217, 0.138, 0.0));
  EXPECT_TRUE(solesClear({0, 0, 0}, {0.3, 0, 0}, 0.217, 0.138, 0.05));
}

TEST_F(FootstepsTest, EmptyCommandListIsAClearNoOp) {
  for (const WalkCommands& cmds :
       {WalkCommands{}, WalkCommands{WalkCommand::move(0, 0, 0), WalkCommand::waist(0.0)}}) {
    const FootstepPlan p = plan(cmds, {1.0, 2.0, 0.5});
    EXPECT_TRUE(p.empty());
    EXPECT_EQ(p.num_ticks, 0);
    EXPECT_DOUBLE_EQ(p.duration, 0.0);
    EXPECT_TRUE(p.footsteps.empty());
    ASSERT_EQ(p.phases.size(), 1u);  // only the initial standing
    EXPECT_EQ(p.phases[0].support, Support::Double);
    expectPoseNear(p.final_base, {1.0, 2.0, 0.5}, 0.0);
    expectPoseNear(p.final_left, p.start_left, 0.0);
  }
}

TEST_F(FootstepsTest, StraightWalkSumsExactlyAndAlternates) {
  const FootstepPlan p = plan({WalkCommand::move(1.0, 0.0, 0.0)});
  checkInvariants(p);
  // ceil(1.0 / 0.15) = 7 strides plus the closing step beside the support foot.
  ASSERT_EQ(p.footsteps.size(), 8u);
  EXPECT_TRUE(p.footsteps.back().squaring);
  expectPoseNear(p.final_base, {1.0, 0.0, 0.0}, 1e-12);
  expectPoseNear(p.final_left, {1.0, separation() / 2, 0.0}, 1e-12);
  expectPoseNear(p.final_right, {1.0, -separation() / 2, 0.0}, 1e-12);
  for (const Footstep& f : p.footsteps) EXPECT_GE(f.to.x, f.from.x);  // never backwards
  // First ZMP transfer and the stop transfer take start_stop_transfer_time; the plan ends with
  // the configured standing time.
  EXPECT_NEAR(p.footsteps.front().t_liftoff,
              cfg_.initial_standing_time + cfg_.start_stop_transfer_time, 1e-12);
  EXPECT_NEAR(p.duration - p.footsteps.back().t_touchdown,
              cfg_.start_stop_transfer_time + cfg_.final_standing_time, 1e-12);
}

TEST_F(FootstepsTest, SingleSupportZmpLiesOnTheSoleTowardsTheOtherFoot) {
  WalkingConfig c = cfg_;
  c.zmp_inward_offset = 0.03;
  const SolePose right{1.0, -0.1, 0.5 * M_PI};  // facing +y: the other foot is at -x
  const Eigen::Vector2d z = singleSupportZmp(right, Side::Right, *model_, c);
  EXPECT_NEAR(z.x(), 1.0 - 0.03, 1e-12);
  EXPECT_NEAR(z.y(), -0.1, 1e-12);
  const Eigen::Vector2d l = singleSupportZmp({0.0, 0.1, 0.0}, Side::Left, *model_, c);
  EXPECT_NEAR(l.y(), 0.1 - 0.03, 1e-12);
  // Off the sole (half its width or more): an error naming the parameter.
  c.zmp_inward_offset = 0.5 * model_->legGeometry(Side::Left).sole_width;
  try {
    planFootsteps({WalkCommand::move(0.3, 0.0, 0.0)}, {}, model_->halfSittingWaistHeight(), *model_,
                  c);
    ADD_FAILURE() << "no WalkingError";
  } catch (const WalkingError& e) {
    EXPECT_NE(std::string(e.what()).find("zmp_inward_offset"), std::string::npos) << e.what();
  }
}

TEST_F(FootstepsTest, BackwardWalkUsesTheBackwardLimit) {
  const FootstepPlan p = plan({WalkCommand::move(-0.2, 0.0, 0.0)});
  checkInvariants(p);
  EXPECT_EQ(p.footsteps.size(), 5u);  // ceil(0.2 / 0.05) = 4 strides + closing step
  expectPoseNear(p.final_base, {-0.2, 0.0, 0.0}, 1e-12);
}

TEST_F(FootstepsTest, SideStepLeadsWithTheOuterFoot) {
  for (double dy : {0.3, -0.3}) {
    const FootstepPlan p = plan({WalkCommand::move(0.0, dy, 0.0)});
    checkInvariants(p);
    expectPoseNear(p.final_base, {0.0, dy, 0.0}, 1e-12);
    ASSERT_FALSE(p.footsteps.empty());
    const Side outer = dy > 0 ? Side::Left : Side::Right;
    // Outer foot first, the feet alternating: never a crossing step.
    for (std::size_t k = 0; k < p.footsteps.size(); ++k) {
      EXPECT_EQ(p.footsteps[k].swing,
                k % 2 == 0 ? outer : (outer == Side::Left ? Side::Right : Side::Left));
      const double moved = p.footsteps[k].to.y - p.footsteps[k].from.y;
      EXPECT_GT(moved * dy, 0.0);  // every foot moves in the commanded direction
    }
    // The uneven alternation: 3 x 0.08 + 3 x (0.19 - 0.17) >= 0.3 m in 6 steps and the closing
    // one, not 4 pairs (ceil(0.3 / 0.08)) closing up.
    EXPECT_EQ(p.footsteps.size(), 7u);
  }
}

// The base poses of a plan's steps: before the first and after each (a landing at B F(side)).
std::vector<SolePose> stepBases(const FootstepPlan& p, const model::RobotModel& m) {
  std::vector<SolePose> b{p.start_base};
  for (const Footstep& f : p.footsteps)
    b.push_back(f.to.compose(nominalFootOffset(m, f.swing).inverse()));
  return b;
}

TEST_F(FootstepsTest, SidestepAlternatesUnevenlyWithinTheLimits) {
  const double width =
      nominalFootOffset(*model_, Side::Left).y - nominalFootOffset(*model_, Side::Right).y;
  const double outer = cfg_.max_lateral, inner = width - cfg_.uneven_min_separation;
  ASSERT_GT(inner, 0.0);
  const double stride = std::hypot(cfg_.max_forward, stepLateralLimit(*model_, cfg_));
  for (double dy : {0.95, -0.95, 0.5}) {
    const FootstepPlan p = plan({WalkCommand::move(0.0, dy, 0.0)});
    checkInvariants(p);
    expectPoseNear(p.final_base, {0.0, dy, 0.0}, 1e-12);
    // The fewest sub-moves the limits allow, the outer foot's first and last.
    int n = 1;
    while (((n + 1) / 2) * outer + (n / 2) * inner < std::abs(dy) - 1e-9) ++n;
    ASSERT_EQ(p.footsteps.size(), static_cast<std::size_t>(n + 1)) << dy;
    if (dy == 0.95) {
      EXPECT_EQ(p.footsteps.size(), 20u);  // closing up: 24
    }
    const Side out = dy > 0 ? Side::Left : Side::Right;
    const std::vector<SolePose> bases = stepBases(p, *model_);
    for (std::size_t k = 0; k < p.footsteps.size(); ++k) {
      const Footstep& f = p.footsteps[k];
      const bool last = k + 1 == p.footsteps.size();
      EXPECT_EQ(f.squaring, last) << k;
      EXPECT_EQ(f.swing == out, k % 2 == 0) << k;
      const Phase& ss = p.phases[p.phaseIndexAtTick(std::lround(f.t_liftoff / cfg_.dt))];
      const SolePose& support = f.swing == Side::Left ? ss.right_begin : ss.left_begin;
      const SolePose r = landingRelativeToSupport(support, f.to, f.swing);
      EXPECT_LE(r.y, width + cfg_.max_lateral + 1e-9) << k;
      EXPECT_GE(
          r.y,
          (f.swing == out || last ? cfg_.min_foot_separation : cfg_.uneven_min_separation) - 1e-9)
          << k;
      EXPECT_NEAR(r.x, 0.0, 1e-9) << k;
      // The base moves sideways only, by at most the bound's stride.
      EXPECT_LE(std::hypot(bases[k + 1].x - bases[k].x, bases[k + 1].y - bases[k].y), stride + 1e-9)
          << k;
    }
    // The closing stance is square.
    expectPoseNear(p.footsteps.back().to,
                   p.final_base.compose(nominalFootOffset(*model_, p.footsteps.back().swing)),
                   1e-12);
    EXPECT_GE(p.duration, walkDurationLowerBound(p.start_base, p.final_base, 0.0, cfg_, 0.0,
                                                 stepLateralLimit(*model_, cfg_)) -
                              1e-9);
  }
}

TEST_F(FootstepsTest, UnevenAlternationNeverOutstridesTheBound) {
  // Diagonal moves whose outer landings (0.15 m forward, 0.06 m out) would move the base
  // 0.162 m (0.154 m scaled to the split): the sub-moves are held to the bound's stride; a
  // diagonal and a turning crab.
  const double stride = std::hypot(cfg_.max_forward, stepLateralLimit(*model_, cfg_));
  for (const WalkCommand& c :
       {WalkCommand::move(1.29, 0.516, 0.0), WalkCommand::move(1.29, -0.516, 0.0),
        WalkCommand::move(0.3, 0.2, 0.0), WalkCommand::move(0.3, 0.3, 0.5)}) {
    const FootstepPlan p = plan({c});
    checkInvariants(p);
    expectPoseNear(p.final_base, {c.dx, c.dy, c.dtheta}, 1e-12);
    const std::vector<SolePose> bases = stepBases(p, *model_);
    double longest = 0.0;
    for (std::size_t k = 0; k + 1 < bases.size(); ++k)
      longest =
          std::max(longest, std::hypot(bases[k + 1].x - bases[k].x, bases[k + 1].y - bases[k].y));
    EXPECT_LE(longest, stride + 1e-9) << c.dx << " " << c.dy;
    if (c.dx == 1.29) {
      // Near the cap (the shares are scaled to sum to 1); the landing limits alone would let
      // the outer foot's sub-moves move the base 0.154 m.
      EXPECT_GT(longest, 0.98 * stride);
      EXPECT_EQ(p.footsteps.size(), 14u);  // closing up: 9 pairs
    }
    EXPECT_GE(p.duration, walkDurationLowerBound(p.start_base, p.final_base, 0.0, cfg_, 0.0,
                                                 stepLateralLimit(*model_, cfg_)) -
                              1e-9);
    // Every landing on the move's arc: each step's base is exp(f log g) at its own share f.
    auto V = [](double th) {
      Eigen::Matrix2d m;
      const double a = std::abs(th) < 1e-12 ? 1.0 : std::sin(th) / th;
      const double b = std::abs(th) < 1e-12 ? 0.0 : (1.0 - std::cos(th)) / th;
      m << a, -b, b, a;
      return m;
    };
    const Eigen::Vector2d v = V(c.dtheta).inverse() * Eigen::Vector2d(c.dx, c.dy);
    for (std::size_t k = 1; k < bases.size(); ++k) {
      const double f = std::abs(c.dtheta) > 1e-12 ? bases[k].yaw / c.dtheta
                                                  : bases[k].position().dot(v) / v.squaredNorm();
      const Eigen::Vector2d on_arc = V(f * c.dtheta) * (f * v);
      EXPECT_NEAR((bases[k].position() - on_arc).norm(), 0.0, 1e-9) << k;
    }
  }
}

TEST_F(FootstepsTest, TurnInPlaceLeadsWithTheOuterFoot) {
  ASSERT_GE(cfg_.max_turn_inward, cfg_.max_turn);  // the packaged config toes in fully
  for (double dth : {M_PI / 2, -M_PI / 2}) {
    const FootstepPlan p = plan({WalkCommand::move(0.0, 0.0, dth)}, {0.5, -0.5, 0.2});
    checkInvariants(p);
    expectPoseNear(p.final_base, SolePose{0.5, -0.5, 0.2}.compose({0, 0, dth}), 1e-12);
    ASSERT_FALSE(p.footsteps.empty());
    const Side outer = dth > 0 ? Side::Left : Side::Right;
    EXPECT_EQ(p.footsteps.front().swing, outer);
    // 90 / 15 = 6 steps, each turning max_turn (the outer foot toeing out, the inner one toeing
    // in), and the closing step.
    ASSERT_EQ(p.footsteps.size(), 7u);
    for (std::size_t k = 0; k + 1 < p.footsteps.size(); ++k) {
      const Footstep& f = p.footsteps[k];
      EXPECT_FALSE(f.squaring) << k;
      const Phase& ss = p.phases[p.phaseIndexAtTick(std::lround(f.t_liftoff / cfg_.dt))];
      const SolePose& support = f.swing == Side::Left ? ss.right_begin : ss.left_begin;
      const double yaw = landingRelativeToSupport(support, f.to, f.swing).yaw;
      EXPECT_NEAR(std::abs(yaw), cfg_.max_turn, 1e-9) << k;
      EXPECT_EQ(yaw > 0, f.swing == outer) << k;  // toe-out outer, toe-in inner
      // Each foot turns two steps' worth, the first one from the square stance.
      EXPECT_NEAR(std::abs(wrapAngle(f.to.yaw - f.from.yaw)), (k == 0 ? 1 : 2) * cfg_.max_turn,
                  1e-9)
          << k;
    }
    EXPECT_TRUE(p.footsteps.back().squaring);
    // As fast as the bound: it turns max_turn per step.
    EXPECT_NEAR(p.duration, walkDurationLowerBound(p.start_base, p.final_base, 0.0, cfg_), 1e-9);
  }
}

TEST_F(FootstepsTest, WithoutToeInTheInnerFootClosesUp) {
  WalkingConfig c = cfg_;
  c.max_turn_inward = 0.0;
  const FootstepPlan p = planFootsteps({WalkCommand::move(0.0, 0.0, M_PI / 2)}, {},
                                       model_->halfSittingWaistHeight(), *model_, c);
  ASSERT_EQ(p.footsteps.size(), 12u);  // 90 / 15 = 6 pairs: out, then the inner foot beside
  for (std::size_t k = 0; k < p.footsteps.size(); ++k) {
    EXPECT_EQ(p.footsteps[k].swing, k % 2 == 0 ? Side::Left : Side::Right) << k;
    EXPECT_EQ(p.footsteps[k].squaring, k % 2 == 1) << k;
  }
}

TEST_F(FootstepsTest, PartialToeInTakesMoreSmallerTurnsWhenThatIsFewerSteps) {
  const double deg = M_PI / 180.0;
  auto walk = [&](double inward_deg, const WalkCommand& cmd) {
    WalkingConfig c = cfg_;
    c.max_turn_inward = inward_deg * deg;
    const FootstepPlan p = planFootsteps({cmd}, {}, model_->halfSittingWaistHeight(), *model_, c);
    for (const Footstep& f : p.footsteps) {
      const Phase& ss = p.phases[p.phaseIndexAtTick(std::lround(f.t_liftoff / c.dt))];
      const SolePose& support = f.swing == Side::Left ? ss.right_begin : ss.left_begin;
      EXPECT_GE(landingRelativeToSupport(support, f.to, f.swing).yaw, -c.max_turn_inward - 1e-9);
    }
    return p.footsteps;
  };
  auto closing = [](const std::vector<Footstep>& steps) {
    int n = 0;
    for (const Footstep& f : steps) n += f.squaring;
    return n;
  };
  const WalkCommand turn = WalkCommand::move(0.0, 0.0, M_PI / 2);
  // The uneven alternation: the outer foot turns 15 deg, the inner one 10 (4 x 15 + 3 x 10 = 90)
  // + closing, not 9 equal turns of 10 deg + closing or 6 pairs of 15 deg.
  EXPECT_EQ(walk(10, turn).size(), 8u);
  EXPECT_EQ(walk(5, turn).size(), 10u);  // 5 x 15 + 4 x 5 >= 90 deg, not 6 pairs
  EXPECT_EQ(walk(15, turn).size(), 7u);
  // Turning while walking forward: the feet alternate (the inner foot toes in) instead of the
  // inner one closing up after every step.
  const WalkCommand arc = WalkCommand::move(1.0, 0.3, 60 * deg);
  const std::vector<Footstep> without = walk(0, arc), with = walk(15, arc);
  EXPECT_EQ(closing(without), static_cast<int>(without.size()) / 2);
  EXPECT_EQ(closing(with), 1);  // only the last step
  EXPECT_LT(with.size(), without.size());
}

TEST_F(FootstepsTest, SumOfStepsEqualsComposedCommands) {
  const SolePose start{1.0, 2.0, 0.5};
  const WalkCommands cmds = {WalkCommand::move(0.3, 0.1, 0.2),   WalkCommand::move(-0.1, 0, 0),
                             WalkCommand::move(0.0, -0.2, -0.3), WalkCommand::waist(-0.1),
                             WalkCommand::move(0.25, 0.05, 0.4), WalkCommand::move(0.4, 0, -0.1)};
  const FootstepPlan p = plan(cmds, start);
  checkInvariants(p);
  SolePose expect = start;
  for (const WalkCommand& c : cmds)
    if (c.type == WalkCommand::Type::Move) expect = expect.compose({c.dx, c.dy, c.dtheta});
  expectPoseNear(p.final_base, expect, 1e-12);
  expectPoseNear(p.final_left, expect.compose(nominalFootOffset(*model_, Side::Left)), 1e-12);
  expectPoseNear(p.final_right, expect.compose(nominalFootOffset(*model_, Side::Right)), 1e-12);
  EXPECT_NEAR(p.final_waist, model_->halfSittingWaistHeight() - 0.1, 1e-12);
  // Every step is attributed to a move command.
  for (const Footstep& f : p.footsteps) {
    ASSERT_GE(f.command, 0);
    EXPECT_EQ(cmds[f.command].type, WalkCommand::Type::Move);
  }
}

TEST_F(FootstepsTest, WaistChangeStopsChangesSmoothlyAndContinues) {
  const double h0 = model_->halfSittingWaistHeight();
  const WalkCommands cmds = {WalkCommand::move(0.3, 0, 0), WalkCommand::waist(-0.15),
                             WalkCommand::move(0.3, 0, 0)};
  const FootstepPlan p = plan(cmds);
  checkInvariants(p);
  int changes = 0;
  for (const Phase& ph : p.phases) {
    if (!ph.waistChange()) continue;
    ++changes;
    EXPECT_EQ(ph.support, Support::Double);
    EXPECT_EQ(ph.command, 1);
    // Feet side by side and still: walking has stopped.
    const SolePose rel = ph.right_begin.relative(ph.left_begin);
    EXPECT_NEAR(rel.x, 0.0, 1e-12);
    EXPECT_NEAR(rel.yaw, 0.0, 1e-12);
    EXPECT_NEAR(ph.waist_end - ph.waist_begin, -0.15, 1e-12);
    EXPECT_GE(ph.duration(), 1.875 * 0.15 / cfg_.waist_change_speed - 1e-9);
  }
  EXPECT_EQ(changes, 1);
  // Smooth, speed-limited height; steps before at h0, after at h0 - 0.15.
  double max_speed = 0.0, prev = p.waistHeightAtTick(0);
  for (int i = 1; i <= p.num_ticks; ++i) {
    double v = 0.0;
    const double h = p.waistHeightAtTick(i, &v);
    EXPECT_LT(std::abs(h - prev), cfg_.waist_change_speed * cfg_.dt * 1.001);
    max_speed = std::max(max_speed, std::abs(v));
    prev = h;
  }
  EXPECT_LE(max_speed, cfg_.waist_change_speed + 1e-9);
  EXPECT_GT(max_speed, 0.5 * cfg_.waist_change_speed);
  for (const Footstep& f : p.footsteps) {
    const double h = p.waistHeightAtTick(std::lround(f.t_liftoff / cfg_.dt));
    EXPECT_NEAR(h, f.command == 0 ? h0 : h0 - 0.15, 1e-12);
  }
  EXPECT_GT(p.footsteps.back().command, 1);  // walking continued
}

TEST_F(FootstepsTest, LoweredWaistWalk) {
  // Near the lowest waist the legs can still step at (the model's minWaistHeight() only stands).
  const double low = lowestWalkingWaistHeight(*model_, cfg_) + 0.02;
  const FootstepPlan p = plan({WalkCommand::move(0.6, 0.0, 0.3)}, {}, low);
  checkInvariants(p);
  EXPECT_NEAR(p.waistHeightAtTick(p.num_ticks / 2), low, 1e-12);
  expectPoseNear(p.final_base, {0.6, 0.0, 0.3}, 1e-12);
}

TEST_F(FootstepsTest, QueriesFollowThePhases) {
  const FootstepPlan p = plan({WalkCommand::move(0.3, 0, 0)});
  for (std::size_t k = 0; k < p.phases.size(); ++k) {
    const Phase& ph = p.phases[k];
    EXPECT_EQ(p.phaseIndexAtTick(ph.tick_begin), static_cast<int>(k));
    EXPECT_EQ(p.phaseIndexAtTick(ph.tick_end - 1), static_cast<int>(k));
    EXPECT_EQ(p.supportAtTick(ph.tick_begin), ph.support);
  }
  const Phase& ph = p.phases[1];  // the first (linear) ZMP transfer
  const Eigen::Vector2d mid = p.zmpReferenceAtTick((ph.tick_begin + ph.tick_end) / 2);
  EXPECT_NEAR((mid - 0.5 * (ph.zmp_begin + ph.zmp_end)).norm(), 0.0, 1e-9);
  EXPECT_NEAR((p.zmpReferenceAtTick(p.num_ticks + 100) - p.phases.back().zmp_end).norm(), 0.0, 0.0);
  const Quintic q0 = quinticProfile(0.0), q1 = quinticProfile(1.0), qh = quinticProfile(0.5);
  EXPECT_DOUBLE_EQ(q0.p, 0.0);
  EXPECT_DOUBLE_EQ(q1.p, 1.0);
  EXPECT_DOUBLE_EQ(q0.dp + q1.dp + q0.ddp + q1.ddp, 0.0);
  EXPECT_DOUBLE_EQ(qh.dp, 1.875);
}

TEST_F(FootstepsTest, StepLimitsComeFromTheConfig) {
  cfg_.max_forward = 0.1;
  const FootstepPlan p = plan({WalkCommand::move(1.0, 0.0, 0.0)});
  checkInvariants(p);
  EXPECT_EQ(p.footsteps.size(), 11u);
  cfg_.step_period = 1.0;
  const FootstepPlan q = plan({WalkCommand::move(0.3, 0.0, 0.0)});
  checkInvariants(q);
}

// ---------------------------------------------------------------------------------------------
// Bad input: rejected before anything is produced, the message names the command and reason.

TEST_F(FootstepsTest, RejectsNaNAndInfinity) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  int index = -2;
  std::string msg = error({WalkCommand::move(0.1, 0, 0), WalkCommand::move(nan, 0, 0)}, &index);
  EXPECT_EQ(index, 1);
  EXPECT_NE(msg.find("command 1"), std::string::npos) << msg;
  EXPECT_NE(msg.find("finite"), std::string::npos) << msg;
  msg =
      error({WalkCommand::move(0.1, 0, 0), WalkCommand::move(0.1, 0, 0), WalkCommand::waist(-inf)},
            &index);
  EXPECT_EQ(index, 2);
  EXPECT_NE(msg.find("command 2 (waist"), std::string::npos) << msg;
  msg = error({WalkCommand::move(0, 0, inf)}, &index);
  EXPECT_EQ(index, 0);
  EXPECT_NE(msg.find("finite"), std::string::npos) << msg;
}

TEST_F(FootstepsTest, RejectsWaistHeightOutsideTheModelRange) {
  int index = -2;
  std::string msg = error({WalkCommand::move(0.2, 0, 0), WalkCommand::waist(-0.5)}, &index);
  EXPECT_EQ(index, 1);
  EXPECT_NE(msg.find("command 1"), std::string::npos) << msg;
  EXPECT_NE(msg.find("outside the model's range"), std::string::npos) << msg;
  msg = error({WalkCommand::waist(0.2)}, &index);
  EXPECT_EQ(index, 0);
  EXPECT_NE(msg.find("outside"), std::string::npos) << msg;
  // The start height is checked too.
  msg = error({WalkCommand::move(0.1, 0, 0)}, &index, model_->maxWaistHeight() + 0.01);
  EXPECT_EQ(index, -1);
  EXPECT_NE(msg.find("start waist height"), std::string::npos) << msg;
}

TEST_F(FootstepsTest, RejectsAStepBeyondTheLegsReach) {
  // Near the top of the range the bent-knee leg has almost no horizontal reach left.
  const double high = model_->maxWaistHeight() - 0.005;
  const double dz = high - model_->halfSittingWaistHeight();
  int index = -2;
  const std::string msg =
      error({WalkCommand::move(0.1, 0, 0), WalkCommand::waist(dz), WalkCommand::move(0.15, 0, 0)},
            &index);
  EXPECT_EQ(index, 2);
  EXPECT_NE(msg.find("command 2 (move"), std::string::npos) << msg;
  EXPECT_NE(msg.find("footstep 2 exceeds the leg's reach"), std::string::npos) << msg;
  // The same stride with a lower waist is within reach (reach grows as the waist drops).
  EXPECT_NO_THROW(plan({WalkCommand::move(0.15, 0, 0)}));
  // (2 mm above the lowest waist the legs can step at; at it only millimetre strides.)
  EXPECT_NO_THROW(
      plan({WalkCommand::move(0.15, 0, 0)}, {}, lowestWalkingWaistHeight(*model_, cfg_) + 0.002));
  // Standing up there is fine: only steps need reach.
  EXPECT_NO_THROW(plan({WalkCommand::waist(dz)}));
}

TEST_F(FootstepsTest, LowWaistTakesMoreShorterStepsWithinTheJointLimits) {
  // The same 1 m walk: at 0.40 m the rear leg's ankle pitch would leave its limit with the
  // step-limit split, so the planner takes more, shorter steps; at the half-sitting waist not.
  const WalkCommands cmds = {WalkCommand::move(1.0, 0, 0)};
  const FootstepPlan high = plan(cmds);
  const FootstepPlan low = plan(cmds, {}, 0.40);
  checkInvariants(low);
  expectPoseNear(low.final_base, {1.0, 0.0, 0.0}, 1e-12);
  EXPECT_EQ(high.footsteps.size(), 8u);  // ceil(1.0 / max_forward) = 7 sub-moves + the stop
  EXPECT_GT(low.footsteps.size(), high.footsteps.size());
  // The margin is a config value: without it the split is coarser (or equal), never finer.
  WalkingConfig loose = cfg_;
  loose.joint_limit_margin = 0.0;
  EXPECT_LE(planFootsteps(cmds, {}, 0.40, *model_, loose).footsteps.size(), low.footsteps.size());
}

TEST_F(FootstepsTest, LowestWalkingWaistHeight) {
  const double h = lowestWalkingWaistHeight(*model_, cfg_);
  EXPECT_GT(h, model_->minWaistHeight());
  EXPECT_LT(h, 0.40);
  EXPECT_NO_THROW(plan({WalkCommand::move(0.3, 0.1, 0.2)}, {}, h + 1e-4));
  int index = -2;
  const std::string msg = error({WalkCommand::move(0.05, 0, 0)}, &index, h - 1e-3);
  EXPECT_EQ(index, 0);
  EXPECT_NE(msg.find("step in place"), std::string::npos) << msg;
}

TEST_F(FootstepsTest, RejectsAMoveNoSplitCanWalkWithinTheJointLimits) {
  // At the model's lowest (standing) waist the knees and ankles are at their limits: lifting a
  // foot at all leaves them. The message names the command, the waist and the joint.
  const double z = model_->halfSittingWaistHeight();
  const double dz = model_->minWaistHeight() - z;
  int index = -2;
  const std::string msg =
      error({WalkCommand::move(0.1, 0, 0), WalkCommand::waist(dz), WalkCommand::move(0.05, 0, 0)},
            &index);
  EXPECT_EQ(index, 2);
  EXPECT_NE(msg.find("command 2 (move"), std::string::npos) << msg;
  EXPECT_NE(msg.find("joint limits at waist height"), std::string::npos) << msg;
  bool names_a_leg_joint = false;
  for (Side side : {Side::Left, Side::Right})
    for (int j : model_->legJoints(side))
      names_a_leg_joint |= msg.find(model_->joints()[j].name + " = ") != std::string::npos;
  EXPECT_TRUE(names_a_leg_joint) << msg;
  // Standing there is fine, and so is changing the waist back up and walking.
  EXPECT_NO_THROW(plan({WalkCommand::waist(dz)}));
  EXPECT_NO_THROW(
      plan({WalkCommand::waist(dz), WalkCommand::waist(-dz), WalkCommand::move(0.1, 0, 0)}));
}

TEST_F(FootstepsTest, RejectsMalformedCommands) {
  int index = -2;
  // A move's dz changes the waist while walking: in place it is a waist command.
  std::string msg = error({WalkCommand::move(0, 0, 0, -0.1)}, &index);
  EXPECT_EQ(index, 0);
  EXPECT_NE(msg.find("a move with dz must move"), std::string::npos) << msg;
  WalkCommand bad_waist = WalkCommand::waist(-0.05);
  bad_waist.dx = 0.1;
  msg = error({bad_waist}, &index);
  EXPECT_NE(msg.find("waist command"), std::string::npos) << msg;
  msg = error({WalkCommand::move(0, 0, 7.0)}, &index);
  EXPECT_NE(msg.find("360"), std::string::npos) << msg;
}

TEST_F(FootstepsTest, ConfigLoadsAndRejectsBadValues) {
  const WalkingConfig file = WalkingConfig::load(WalkingConfig::defaultPath());
  const WalkingConfig def = WalkingConfig::defaults();
  // config/walking.yaml holds exactly the built-in defaults.
  const double WalkingConfig::*fields[] = {&WalkingConfig::dt,
                                           &WalkingConfig::preview_time,
                                           &WalkingConfig::step_period,
                                           &WalkingConfig::double_support_ratio,
                                           &WalkingConfig::initial_standing_time,
                                           &WalkingConfig::final_standing_time,
                                           &WalkingConfig::stop_standing_time,
                                           &WalkingConfig::start_stop_transfer_time,
                                           &WalkingConfig::zmp_inward_offset,
                                           &WalkingConfig::max_forward,
                                           &WalkingConfig::max_backward,
                                           &WalkingConfig::max_lateral,
                                           &WalkingConfig::max_turn_inward,
                                           &WalkingConfig::min_foot_separation,
                                           &WalkingConfig::sole_clearance,
                                           &WalkingConfig::reach_margin,
                                           &WalkingConfig::joint_limit_margin,
                                           &WalkingConfig::swing_height,
                                           &WalkingConfig::waist_change_speed,
                                           &WalkingConfig::min_waist_change_time,
                                           &WalkingConfig::joint_speed_ratio,
                                           &WalkingConfig::min_joint_motion_time,
                                           &WalkingConfig::gravity,
                                           &WalkingConfig::Qe,
                                           &WalkingConfig::Qx,
                                           &WalkingConfig::R,
                                           &WalkingConfig::gain_height_quantum};
  for (std::size_t k = 0; k < sizeof(fields) / sizeof(fields[0]); ++k)
    EXPECT_DOUBLE_EQ(file.*fields[k], def.*fields[k]) << "field " << k;
  EXPECT_NEAR(file.max_turn, def.max_turn, 1e-15);  // 15 deg in the YAML
  EXPECT_NEAR(file.max_turn, 15.0 * M_PI / 180.0, 1e-15);
  EXPECT_DOUBLE_EQ(file.step_period, def.step_period);
  EXPECT_DOUBLE_EQ(file.R, def.R);
  EXPECT_EQ(file.previewSamples(), 320);
  EXPECT_NEAR(WalkingConfig::loadString("max_turn_deg: 10", "t").max_turn, 10 * M_PI / 180, 1e-15);
  auto msg = [](const std::string& yaml) {
    try {
      WalkingConfig::loadString(yaml, "cfg.yaml");
    } catch (const WalkingError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(msg("stepp_period: 0.8").find("cfg.yaml: stepp_period: unknown key"),
            std::string::npos);
  EXPECT_NE(msg("step_period: -1").find("step_period must be > 0"), std::string::npos);
  EXPECT_NE(msg("step_period: 0.8123").find("whole number of dt"), std::string::npos);
  EXPECT_NE(msg("double_support_ratio: 1.5").find("double_support_ratio"), std::string::npos);
  EXPECT_NE(msg("zmp_inward_offset: -0.01").find("zmp_inward_offset"), std::string::npos);
  EXPECT_NE(msg("R: fast").find("R: expected a number, got 'fast'"), std::string::npos);
  EXPECT_NE(msg("max_turn_deg: -5").find("max_turn_deg"), std::string::npos);
  EXPECT_NE(msg("preview_time: .nan").find("preview_time: expected a finite number"),
            std::string::npos);
  EXPECT_NE(msg("[1, 2]").find("mapping"), std::string::npos);
  EXPECT_NE(msg("a: [").find("cfg.yaml: YAML syntax error"), std::string::npos);
  try {
    WalkingConfig::load("/nonexistent/walking.yaml");
    ADD_FAILURE();
  } catch (const WalkingError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/walking.yaml"), std::string::npos);
  }
}

TEST_F(FootstepsTest, PaperInputSetSequence) {
  // Table I's inputs, (0.05, 0, 0), (0, +-0.05, 0), (0, 0, +-10 deg) and waist +-0.05 m, as a
  // planner emits them (equal consecutive inputs merged).
  const double d10 = 10.0 * M_PI / 180.0;
  const WalkCommands cmds = {WalkCommand::move(0.5, 0, 0),   WalkCommand::move(0, 0.05, 0),
                             WalkCommand::move(0.3, 0, 0),   WalkCommand::move(0, 0, d10),
                             WalkCommand::move(0.05, 0, 0),  WalkCommand::move(0, -0.05, 0),
                             WalkCommand::move(0, 0, -d10),  WalkCommand::waist(-0.05),
                             WalkCommand::waist(-0.15),      WalkCommand::move(0.6, 0, 0),
                             WalkCommand::waist(0.2),        WalkCommand::move(0, 0, -2 * d10),
                             WalkCommand::move(0.5, 0.05, 0)};
  const SolePose start{-3.0, 0.5, 0.0};
  const FootstepPlan p = plan(cmds, start);
  checkInvariants(p);
  SolePose expect = start;
  for (const WalkCommand& c : cmds)
    if (c.type == WalkCommand::Type::Move) expect = expect.compose({c.dx, c.dy, c.dtheta});
  expectPoseNear(p.final_base, expect, 1e-12);
  EXPECT_NEAR(p.final_waist, p.start_waist, 1e-12);
  int changes = 0;
  for (const Phase& ph : p.phases) changes += ph.waistChange();
  EXPECT_EQ(changes, 3);
}

// --- the sequencer behind planFootsteps -------------------------------------------------------

TEST_F(FootstepsTest, SequencerGivesPlanFootstepsSteps) {
  const WalkCommands cmds = {WalkCommand::move(0.4, 0.1, 0.3), WalkCommand::waist(-0.1),
                             WalkCommand::move(0.2, 0, 0)};
  const FootstepSequencer sequencer(*model_, cfg_);
  const FootstepSequence seq = sequencer.sequence(cmds, {}, model_->halfSittingWaistHeight());
  ASSERT_TRUE(seq.ok()) << seq.failure->message;
  const FootstepPlan p = plan(cmds);
  std::vector<SequencedStep> steps;
  int waist_changes = 0;
  for (const SequenceItem& it : seq.items) {
    if (it.is_step)
      steps.push_back(it.step);
    else
      ++waist_changes;
  }
  EXPECT_EQ(waist_changes, 1);
  ASSERT_EQ(steps.size(), p.footsteps.size());
  for (std::size_t k = 0; k < steps.size(); ++k) {
    EXPECT_EQ(steps[k].swing, p.footsteps[k].swing);
    EXPECT_EQ(steps[k].command, p.footsteps[k].command);
    EXPECT_EQ(steps[k].squaring, p.footsteps[k].squaring);
    expectPoseNear(steps[k].to, p.footsteps[k].to, 0.0);
  }
  expectPoseNear(seq.final_base, p.final_base, 0.0);
  EXPECT_EQ(seq.final_waist, p.final_waist);
  // The sequencer keeps no state between calls: the same input, the same sequence.
  const FootstepSequence again = sequencer.sequence(cmds, {}, model_->halfSittingWaistHeight());
  ASSERT_EQ(again.items.size(), seq.items.size());
  expectPoseNear(again.final_left, seq.final_left, 0.0);
  expectPoseNear(again.final_right, seq.final_right, 0.0);
}

TEST_F(FootstepsTest, SequencerFailureNamesTheCommandAndTheJoint) {
  const double z = model_->halfSittingWaistHeight();
  const double dz = model_->minWaistHeight() - z;
  const FootstepSequencer sequencer(*model_, cfg_);
  const FootstepSequence seq = sequencer.sequence(
      {WalkCommand::move(0.1, 0, 0), WalkCommand::waist(dz), WalkCommand::move(0.05, 0, 0)}, {}, z);
  ASSERT_FALSE(seq.ok());
  EXPECT_EQ(seq.failure->reason, SequenceFailure::Reason::JointLimits);
  EXPECT_EQ(seq.failure->command, 2);
  bool leg_joint = false;
  for (Side side : {Side::Left, Side::Right})
    for (int j : model_->legJoints(side))
      leg_joint |= seq.failure->joint == model_->joints()[j].name;
  EXPECT_TRUE(leg_joint) << "'" << seq.failure->joint << "'";
  EXPECT_NE(seq.failure->message.find(seq.failure->joint + " = "), std::string::npos)
      << seq.failure->message;
  // Bad input fails the same way, without a joint.
  const FootstepSequence nan = sequencer.sequence({WalkCommand::move(std::nan(""), 0, 0)}, {}, z);
  ASSERT_FALSE(nan.ok());
  EXPECT_EQ(nan.failure->reason, SequenceFailure::Reason::Input);
  EXPECT_EQ(nan.failure->command, 0);
  EXPECT_TRUE(nan.failure->joint.empty());
}

// --- joint motions (Joints commands) -----------------------------------------------------------

TEST_F(FootstepsTest, JointsCommandStopsMovesTheJointsAndThePosturePersists) {
  const model::RobotModel& m = *model_;
  const int chest = m.jointIndex("chest_pitch_joint");
  const int lsr = m.jointIndex("l_shoulder_roll_joint");
  const model::JointVector hs = m.halfSitting();
  const WalkCommands cmds = {
      WalkCommand::move(0.4, 0.0, 0.0),
      WalkCommand::jointTargets({{"chest_pitch_joint", 0.5}, {"l_shoulder_roll_joint", 0.0}}),
      WalkCommand::move(0.4, 0.0, 0.0)};
  const FootstepPlan p = plan(cmds);
  checkInvariants(p);
  ASSERT_EQ(p.joint_motions.size(), 1u);
  const JointMotion& jm = p.joint_motions[0];
  EXPECT_EQ(jm.command, 1);
  ASSERT_EQ(jm.joints.size(), 2u);
  EXPECT_EQ(jm.joints[0], chest);
  EXPECT_DOUBLE_EQ(jm.from[0], hs[chest]);
  EXPECT_DOUBLE_EQ(jm.to[0], 0.5);
  EXPECT_EQ(jm.joints[1], lsr);
  int motion_phases = 0;
  for (std::size_t k = 0; k < p.phases.size(); ++k) {
    const Phase& ph = p.phases[k];
    if (!ph.jointMotion()) continue;
    ++motion_phases;
    // Walking stopped: both feet down side by side, nothing but the joints moves.
    EXPECT_EQ(ph.support, Support::Double);
    EXPECT_EQ(ph.command, 1);
    expectPoseNear(ph.left_begin, ph.left_end, 0.0);
    expectPoseNear(ph.right_begin, ph.right_end, 0.0);
    expectPoseNear(ph.left_begin.relative(ph.right_begin),
                   nominalFootOffset(m, Side::Left).relative(nominalFootOffset(m, Side::Right)),
                   1e-9);
    EXPECT_EQ(ph.zmp_begin, ph.zmp_end);
    EXPECT_FALSE(ph.waistChange());
    // Standing still before and after it.
    ASSERT_GT(k, 0u);
    ASSERT_LT(k + 1, p.phases.size());
    EXPECT_EQ(p.phases[k - 1].support, Support::Double);
    EXPECT_EQ(p.phases[k - 1].zmp_begin, p.phases[k - 1].zmp_end);
    EXPECT_NEAR(p.phases[k + 1].duration(), cfg_.stop_standing_time, 1e-9);
    // Its duration: the chest's 0.5 - hs rad at joint_speed_ratio of its 2 rad/s limit.
    const double v = m.joints()[chest].velocity;
    const double expect = std::max(cfg_.min_joint_motion_time, 1.875 * std::abs(0.5 - hs[chest]) /
                                                                   (cfg_.joint_speed_ratio * v));
    EXPECT_GE(ph.duration(), expect - 1e-9);
    EXPECT_LT(ph.duration(), expect + cfg_.dt + 1e-9);
    EXPECT_NEAR(ph.duration(), jointMotionDuration(jm, m, cfg_), 1e-9);
    // The posture: the start before, the quintic in between, the targets after (persisting).
    const model::JointVector before = p.postureAtTick(ph.tick_begin);
    const model::JointVector mid = p.postureAtTick((ph.tick_begin + ph.tick_end) / 2);
    const model::JointVector after = p.postureAtTick(ph.tick_end);
    EXPECT_DOUBLE_EQ(before[chest], hs[chest]);
    EXPECT_NEAR(mid[chest], 0.5 * (hs[chest] + 0.5), 0.01);
    EXPECT_DOUBLE_EQ(after[chest], 0.5);
    EXPECT_DOUBLE_EQ(after[lsr], 0.0);
    EXPECT_DOUBLE_EQ(p.postureAtTick(p.num_ticks)[chest], 0.5);
  }
  EXPECT_EQ(motion_phases, 1);
  // Walking goes on after it, and the plan ends with the posture.
  int after_motion = 0;
  for (const Footstep& f : p.footsteps) after_motion += f.command == 2;
  EXPECT_GT(after_motion, 0);
  EXPECT_DOUBLE_EQ(p.final_posture[chest], 0.5);
  EXPECT_DOUBLE_EQ(p.final_posture[lsr], 0.0);
  EXPECT_DOUBLE_EQ(p.start_posture[chest], hs[chest]);
  for (int j = 0; j < static_cast<int>(m.numJoints()); ++j)
    if (j != chest && j != lsr && j >= 12) {
      EXPECT_EQ(p.final_posture[j], hs[j]) << j;
    }
}

TEST_F(FootstepsTest, JointsAlreadyAtTheirTargetsDoNotStop) {
  const model::JointVector hs = model_->halfSitting();
  const int chest = model_->jointIndex("chest_pitch_joint");
  EXPECT_TRUE(plan({WalkCommand::jointTargets({{"chest_pitch_joint", hs[chest]}})}).empty());
  // From a given start posture, the same: only a change moves.
  model::JointVector bent = hs;
  bent[chest] = 0.3;
  const FootstepPlan p = planFootsteps({WalkCommand::jointTargets({{"chest_pitch_joint", 0.3}})},
                                       {}, model_->halfSittingWaistHeight(), *model_, cfg_, &bent);
  EXPECT_TRUE(p.empty());
  EXPECT_DOUBLE_EQ(p.final_posture[chest], 0.3);
  const FootstepPlan back =
      planFootsteps({WalkCommand::jointTargets({{"chest_pitch_joint", hs[chest]}})}, {},
                    model_->halfSittingWaistHeight(), *model_, cfg_, &bent);
  ASSERT_EQ(back.joint_motions.size(), 1u);
  EXPECT_DOUBLE_EQ(back.joint_motions[0].from[0], 0.3);
  EXPECT_DOUBLE_EQ(back.final_posture[chest], hs[chest]);
}

TEST_F(FootstepsTest, RejectsBadJointsNamingTheJoint) {
  struct Case {
    WalkCommand command;
    std::string joint, reason;
  };
  WalkCommand moving = WalkCommand::jointTargets({{"chest_pitch_joint", 0.2}});
  moving.dx = 0.1;
  WalkCommand move_with_joints = WalkCommand::move(0.1, 0, 0);
  move_with_joints.joints = {{"chest_pitch_joint", 0.2}};
  const std::vector<Case> cases = {
      {WalkCommand::jointTargets({{"elbow_of_nobody", 0.2}}), "elbow_of_nobody", "unknown joint"},
      {WalkCommand::jointTargets({{"l_knee_joint", 0.5}}), "l_knee_joint", "is a leg joint"},
      {WalkCommand::jointTargets({{"chest_pitch_joint", 2.0}}), "chest_pitch_joint",
       "outside its URDF limits [-0.087, 1.047] rad"},
      {WalkCommand::jointTargets({{"l_shoulder_roll_joint", -0.5}}), "l_shoulder_roll_joint",
       "outside its URDF limits"},
      {WalkCommand::jointTargets({{"head_pitch_joint", std::nan("")}}), "head_pitch_joint",
       "must be finite"},
      {WalkCommand::jointTargets({{"chest_yaw_joint", 0.1}, {"chest_yaw_joint", 0.2}}),
       "chest_yaw_joint", "named twice"},
      {WalkCommand::jointTargets({}), "", "names no joint"},
      {moving, "", "dx = dy = dtheta = dz = 0"},
      {move_with_joints, "", "only a joints command names joints"},
  };
  for (const Case& c : cases) {
    int index = -2;
    const std::string msg = error({WalkCommand::move(0.2, 0, 0), c.command}, &index);
    EXPECT_EQ(index, 1) << msg;
    EXPECT_NE(msg.find("command 1"), std::string::npos) << msg;
    if (!c.joint.empty()) {
      EXPECT_NE(msg.find("'" + c.joint + "'"), std::string::npos) << msg;
    }
    EXPECT_NE(msg.find(c.reason), std::string::npos) << msg;
  }
  // A bad start posture is named too.
  model::JointVector q = model_->halfSitting();
  q[model_->jointIndex("r_elbow_joint")] = 1.0;
  try {
    planFootsteps({}, {}, model_->halfSittingWaistHeight(), *model_, cfg_, &q);
    ADD_FAILURE() << "bad start posture accepted";
  } catch (const WalkingError& e) {
    EXPECT_NE(std::string(e.what()).find("'r_elbow_joint'"), std::string::npos) << e.what();
  }
}

TEST_F(FootstepsTest, WalkBoundCountsTheJointMotionsOutAndBack) {
  const model::RobotModel& m = *model_;
  const model::JointVector hs = m.halfSitting();
  const int chest = m.jointIndex("chest_pitch_joint");
  const WalkCommands cmds = {
      WalkCommand::jointTargets({{"chest_pitch_joint", 0.3}}), WalkCommand::move(0.5, 0, 0),
      WalkCommand::jointTargets({{"chest_pitch_joint", 0.9}}), WalkCommand::move(0.5, 0, 0),
      WalkCommand::jointTargets({{"chest_pitch_joint", hs[chest]}})};
  const WalkFigures f = walkFigures(cmds, {}, m.halfSittingWaistHeight(), m, cfg_);
  const FootstepPlan p = plan(cmds);
  EXPECT_NEAR(f.duration_s, p.duration, 1e-12);
  // Out to the farthest position (0.9) and back, each one quintic at the speed limit.
  JointMotion out;
  out.joints = {chest};
  out.from = {hs[chest]};
  out.to = {0.9};
  const double t_out = jointMotionDuration(out, m, cfg_);
  EXPECT_NEAR(jointMotionLowerBound(cmds, hs, m, cfg_), 2.0 * t_out, 1e-12);
  EXPECT_NEAR(f.lower_bound_s,
              walkDurationLowerBound(p.start_base, p.final_base, 0.0, cfg_, 0.0,
                                     stepLateralLimit(m, cfg_)) +
                  2.0 * t_out,
              1e-9);
  EXPECT_LE(f.lower_bound_s, f.duration_s);
  // Moves only: no joint time.
  EXPECT_EQ(jointMotionLowerBound({WalkCommand::move(0.5, 0, 0)}, hs, m, cfg_), 0.0);
}

TEST_F(FootstepsTest, NoWalkIsShorterThanTheBound) {
  // Diagonal, turning and mixed single moves: the walk never beats walkDurationLowerBound.
  const double h = model_->halfSittingWaistHeight();
  int walks = 0;
  for (double dx : {-0.4, 0.0, 0.3, 0.75, 1.5, 2.0})
    for (double dy : {-0.4, 0.0, 0.1, 0.3})
      for (double dth : {-1.6, 0.0, 0.5, 3.0}) {
        if (dx == 0.0 && dy == 0.0 && dth == 0.0) continue;
        const WalkFigures f = walkFigures({WalkCommand::move(dx, dy, dth)}, {}, h, *model_, cfg_);
        EXPECT_LE(f.lower_bound_s, f.duration_s + 1e-9)
            << "move " << dx << " " << dy << " " << dth << ": " << f.steps << " steps";
        ++walks;
      }
  EXPECT_EQ(walks, 95);
}

// --- waist ramps: a Move with dz changes the waist height while walking --------------------------

TEST_F(FootstepsTest, WaistRampChangesTheHeightWhileWalkingWithoutAStop) {
  const double z0 = model_->halfSittingWaistHeight();
  // Lowering 0.2 m over a 6-step walk after a 2-step move (the ramp starts mid-segment), then
  // a turn at the new height.
  const WalkCommands cmds = {WalkCommand::move(0.3, 0, 0), WalkCommand::move(0.85, 0, 0, -0.2),
                             WalkCommand::move(0.2, 0.05, 0.3)};
  const FootstepPlan p = plan(cmds);
  checkInvariants(p);
  EXPECT_NEAR(p.final_waist, z0 - 0.2, 1e-12);
  EXPECT_NEAR(p.waistHeightAtTick(p.num_ticks), z0 - 0.2, 1e-12);
  // One walking segment: no standing waist change, no stop (the only standing phases are the
  // first and the last ones).
  int ramp_phases = 0, first_ramp = -1, last_ramp = -1;
  for (std::size_t k = 0; k < p.phases.size(); ++k) {
    const Phase& ph = p.phases[k];
    EXPECT_FALSE(ph.standingWaistChange()) << k;
    if (!ph.ramp.active()) continue;
    ++ramp_phases;
    if (first_ramp < 0) first_ramp = static_cast<int>(k);
    last_ramp = static_cast<int>(k);
    EXPECT_EQ(ph.command, 1) << k;
  }
  ASSERT_GT(ramp_phases, 0);
  int stands = 0;
  for (std::size_t k = 1; k + 1 < p.phases.size(); ++k)
    stands += p.phases[k].support == Support::Double && p.phases[k].footstep < 0 &&
              p.phases[k].duration() > cfg_.doubleSupportTime() + 1e-9;
  EXPECT_EQ(stands, 2);  // the segment's start and stop transfers only
  // The ramp: from the first step's double support of move 1 to its last touchdown, at least
  // the quintic's time at waist_change_speed, one profile (the waist's first and second
  // differences bounded, its velocity zero at both ends).
  const Phase& a = p.phases[static_cast<std::size_t>(first_ramp)];
  const Phase& b = p.phases[static_cast<std::size_t>(last_ramp)];
  EXPECT_EQ(a.support, Support::Double);
  EXPECT_NE(b.support, Support::Double);
  EXPECT_NEAR(b.t_end - a.t_begin, a.ramp.duration, 1e-9);
  EXPECT_GE(a.ramp.duration, waistChangeTime(-0.2, cfg_) - 1e-9);
  EXPECT_DOUBLE_EQ(a.ramp.s_begin, 0.0);
  EXPECT_DOUBLE_EQ(b.ramp.s_end, 1.0);
  EXPECT_NEAR(a.waist_begin, z0, 1e-12);
  EXPECT_NEAR(b.waist_end, z0 - 0.2, 1e-12);
  double peak = 0.0;
  for (int t = 1; t <= p.num_ticks; ++t) {
    double v = 0.0, acc = 0.0;
    const double h = p.waistHeightAtTick(t, &v, &acc);
    const double dh = h - p.waistHeightAtTick(t - 1);
    ASSERT_LE(dh, 1e-12) << t;  // monotone
    ASSERT_LT(-dh, cfg_.waist_change_speed * cfg_.dt + 1e-9) << t;
    peak = std::max(peak, std::abs(v));
  }
  EXPECT_LE(peak, cfg_.waist_change_speed + 1e-9);
  double v0 = 1.0, v1 = 1.0;
  p.waistHeightAtTick(a.tick_begin, &v0);
  p.waistHeightAtTick(b.tick_end, &v1);
  EXPECT_EQ(v0, 0.0);
  EXPECT_EQ(v1, 0.0);
  // The same walk standing for the change takes two walking segments and seconds longer.
  const FootstepPlan stop = plan({WalkCommand::move(0.3, 0, 0), WalkCommand::move(0.85, 0, 0),
                                  WalkCommand::waist(-0.2), WalkCommand::move(0.2, 0.05, 0.3)});
  EXPECT_LT(p.duration + 5.0, stop.duration);
}

TEST_F(FootstepsTest, WaistRampStepsAreCheckedAtTheHeightsTheySpan) {
  // Lowering to 0.40 m: the steps near the ramp's end are walked nearly that low, so the move
  // takes the shorter steps of 0.40 m (the same split as walking it there), not those of the
  // half-sitting height.
  const double z0 = model_->halfSittingWaistHeight();
  const WalkCommands flat = {WalkCommand::move(1.0, 0, 0)};
  const std::size_t high = plan(flat).footsteps.size();
  const std::size_t low = plan(flat, {}, 0.40).footsteps.size();
  ASSERT_GT(low, high);
  const FootstepPlan down = plan({WalkCommand::move(1.0, 0, 0, 0.40 - z0)});
  checkInvariants(down);
  EXPECT_GT(down.footsteps.size(), high);
  EXPECT_NEAR(down.final_waist, 0.40, 1e-12);
  // Raising from 0.40 m: the first steps are low.
  const FootstepPlan up =
      planFootsteps({WalkCommand::move(1.0, 0, 0, z0 - 0.40)}, {}, 0.40, *model_, cfg_);
  EXPECT_GT(up.footsteps.size(), high);
  EXPECT_NEAR(up.final_waist, z0, 1e-12);
}

TEST_F(FootstepsTest, WaistRampTooShortForItsChangeIsRejected) {
  const double z0 = model_->halfSittingWaistHeight();
  // 0.2 m needs 3.75 s at 0.1 m/s peak (quintic): 2 steps of 0.3 m take 2.24 s.
  int index = -2;
  std::string msg = error({WalkCommand::move(0.3, 0, 0, -0.2)}, &index);
  EXPECT_EQ(index, 0);
  EXPECT_NE(msg.find("too short for the waist change"), std::string::npos) << msg;
  EXPECT_NE(msg.find("needs 3.75 s"), std::string::npos) << msg;
  // Mid-segment, 4 steps (3.2 s) are still too short, 5 (4.0 s) do it.
  msg = error({WalkCommand::move(0.3, 0, 0), WalkCommand::move(0.6, 0, 0, -0.2)}, &index);
  EXPECT_EQ(index, 1);
  EXPECT_NE(msg.find("its 4 steps take 3.2 s"), std::string::npos) << msg;
  EXPECT_NO_THROW(plan({WalkCommand::move(0.3, 0, 0), WalkCommand::move(0.75, 0, 0, -0.2)}));
  // Out of the model's range at the move's end.
  msg = error({WalkCommand::move(1.0, 0, 0, 0.2)}, &index);
  EXPECT_NE(msg.find("outside the model's range"), std::string::npos) << msg;
  EXPECT_LT(z0 + 0.2, 1.0);
}

TEST_F(FootstepsTest, WalkBoundCountsWaistRampsNotStops) {
  const double z0 = model_->halfSittingWaistHeight();
  const double lateral = stepLateralLimit(*model_, cfg_);
  // Down and back up while walking, from the first step on: the walk is never shorter than
  // the bound, and the bound counts no standing time for the changes.
  for (const WalkCommands& cmds :
       {WalkCommands{WalkCommand::move(0.6, 0, 0, -0.2), WalkCommand::move(0.75, 0, 0, 0.2)},
        WalkCommands{WalkCommand::move(0.3, 0, 0), WalkCommand::move(0.75, 0, 0, -0.2),
                     WalkCommand::move(0.3, 0.1, 0.2), WalkCommand::move(0.8, -0.1, 0, 0.2)},
        WalkCommands{WalkCommand::move(0.2, 0, 0), WalkCommand::waist(-0.2),
                     WalkCommand::move(0.2, 0, 0), WalkCommand::waist(0.2)}}) {
    const WalkFigures f = walkFigures(cmds, {}, z0, *model_, cfg_);
    EXPECT_LE(f.lower_bound_s, f.duration_s + 1e-9);
    const FootstepPlan p = plan(cmds);
    const double flat = walkDurationLowerBound(p.start_base, p.final_base, 0.0, cfg_, 0.0, lateral);
    const double stops = 2.0 * (2.0 * cfg_.stop_standing_time + waistChangeTime(0.2, cfg_));
    EXPECT_GE(f.lower_bound_s, flat);
    EXPECT_LT(f.lower_bound_s, flat + stops);  // no stop
  }
  // A ramp needs its steps: a 0.4 m walk (3 steps) down and up needs 2 x 4.
  EXPECT_NEAR(walkDurationLowerBound({}, {0.4, 0, 0}, 0.2, cfg_, 0.0, lateral),
              walkDurationLowerBound({}, {8 * cfg_.max_forward, 0, 0}, 0.0, cfg_, 0.0, lateral),
              1e-9);
  // The shortest ramp walk down and up: 4 steps from the start (its long first transfer), 5
  // mid-segment, the closing step: within 2 steps of the bound's 8 + 1.
  const WalkCommands shortest = {WalkCommand::move(0.6, 0, 0, -0.2),
                                 WalkCommand::move(0.75, 0, 0, 0.2)};
  const WalkFigures f = walkFigures(shortest, {}, z0, *model_, cfg_);
  EXPECT_EQ(f.steps, 10);
  EXPECT_LE(f.duration_s, f.lower_bound_s + 2 * cfg_.step_period + 1e-9);
  // Too short for the first ramp by a step.
  EXPECT_NE(error({WalkCommand::move(0.45, 0, 0, -0.2), WalkCommand::move(0.75, 0, 0, 0.2)})
                .find("too short"),
            std::string::npos);
}
