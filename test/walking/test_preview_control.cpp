// ZMP preview control: the DARE solution and closed loop, and CoM trajectories whose cart-table
// ZMP tracks the footstep reference for straight, sideways, turning, low-waist and
// stop-change-height-continue walks.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>

#include <Eigen/Eigenvalues>

#include "humanoid_mldof/walking/com_trajectory.h"
#include "humanoid_mldof/walking/footsteps.h"
#include "humanoid_mldof/walking/preview_control.h"

using namespace humanoid_mldof;
using namespace humanoid_mldof::walking;

namespace {

const WalkingConfig kCfg = WalkingConfig::defaults();

struct WalkRun {
  FootstepPlan plan;
  CoMTrajectory com;
  double seconds = 0.0;  // wall time of generateCoM (reported, not asserted)
};

class PreviewTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { model_ = model::RobotModel::loadDefault(); }
  static model::RobotModelConstPtr model_;

  WalkRun run(const WalkCommands& cmds, double waist = -1, const WalkingConfig& cfg = kCfg) const {
    WalkRun r;
    r.plan = planFootsteps(cmds, {0.2, -0.1, 0.3},
                           waist < 0 ? model_->halfSittingWaistHeight() : waist, *model_, cfg);
    const auto t0 = std::chrono::steady_clock::now();
    r.com = generateCoM(r.plan, *model_, cfg);
    r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return r;
  }

  // The physical checks on the cart-table model: ZMP tracking, the cart-table relation, continuity.
  void checkWalk(const WalkRun& r, const char* name) const {
    const CoMTrajectory& c = r.com;
    const double dt = kCfg.dt, g = kCfg.gravity;
    ASSERT_EQ(c.size(), static_cast<std::size_t>(r.plan.num_ticks + 1));
    ASSERT_EQ(c.zmp_ref.size(), c.size());
    EXPECT_LE(c.maxZmpTrackingError(), 0.01);
    double max_jump = 0.0, max_dacc = 0.0, max_speed = 0.0;
    for (std::size_t i = 0; i < c.size(); ++i) {
      // The reference is the plan's, the support phase too.
      EXPECT_EQ(c.support[i], r.plan.supportAtTick(static_cast<int>(i)));
      EXPECT_NEAR((c.zmp_ref[i] - r.plan.zmpReferenceAtTick(static_cast<int>(i))).norm(), 0.0,
                  1e-12);
      // CoM height follows the waist height through the model.
      EXPECT_NEAR(c.com[i].z(), comHeight(*model_, c.waist_height[i]), 1e-9);
      // Cart-table relation p = c - z/(g + z'') c''.
      const double zeff = c.com[i].z() * g / (g + c.com_acc[i].z());
      const Eigen::Vector2d p = c.com[i].head<2>() - zeff / g * c.com_acc[i].head<2>();
      EXPECT_NEAR((p - c.zmp_cart[i]).norm(), 0.0, 1e-9);
      max_speed = std::max(max_speed, c.com_vel[i].head<2>().norm());
      if (i + 1 < c.size()) {
        const Eigen::Vector3d step = c.com[i + 1] - c.com[i];
        max_jump = std::max(max_jump, step.norm());
        // Consistent integration: position advances by the velocity (no jumps).
        EXPECT_NEAR(
            (step.head<2>() - dt * 0.5 * (c.com_vel[i] + c.com_vel[i + 1]).head<2>()).norm(), 0.0,
            1e-6);
        max_dacc = std::max(max_dacc, (c.com_acc[i + 1] - c.com_acc[i]).head<2>().norm());
      }
    }
    EXPECT_LT(max_speed, 0.5);       // [m/s]
    EXPECT_LT(max_jump, 0.5 * dt);   // no per-tick CoM jump beyond 0.5 m/s
    EXPECT_LT(max_dacc, 40.0 * dt);  // jerk below 40 m/s^3: no discontinuity
    // Ends at rest over the middle of the feet.
    const Eigen::Vector2d mid =
        0.5 * (r.plan.final_left.position() + r.plan.final_right.position());
    EXPECT_LT((c.com.back().head<2>() - mid).norm(), 0.005);
    EXPECT_LT(c.com_vel.back().norm(), 0.02);
    std::printf(
        "[figures] %-28s %6.2f s, %2zu steps, max ZMP error %.2f mm, max CoM speed %.3f "
        "m/s, max jerk %.1f m/s^3, %zu gain set(s), CoM generation %.2f ms\n",
        name, r.plan.duration, r.plan.footsteps.size(), 1e3 * c.maxZmpTrackingError(), max_speed,
        max_dacc / dt, c.gain_sets, r.seconds * 1e3);
  }
};
model::RobotModelConstPtr PreviewTest::model_;

}  // namespace

TEST(PreviewGains, CartTableModel) {
  Eigen::Matrix3d A;
  Eigen::Vector3d b;
  Eigen::RowVector3d c;
  cartTableModel(0.8, 0.005, 9.8, &A, &b, &c);
  EXPECT_DOUBLE_EQ(A(0, 2), 0.005 * 0.005 / 2);
  EXPECT_DOUBLE_EQ(A(1, 2), 0.005);
  EXPECT_DOUBLE_EQ(b(0), 0.005 * 0.005 * 0.005 / 6);
  EXPECT_DOUBLE_EQ(c(2), -0.8 / 9.8);
}

TEST(PreviewGains, RiccatiSolutionAndStableClosedLoop) {
  for (double zc : {0.45, 0.6, 0.79, 0.85}) {
    const PreviewGains g = computePreviewGains(zc, kCfg);
    EXPECT_LT(dareResidual(g), 1e-9) << "zc " << zc;
    EXPECT_LT(closedLoopSpectralRadius(g), 1.0) << "zc " << zc;
    // P symmetric positive definite.
    EXPECT_LT((g.P - g.P.transpose()).norm(), 1e-12 * g.P.norm());
    EXPECT_GT(Eigen::SelfAdjointEigenSolver<Eigen::Matrix4d>(g.P).eigenvalues().minCoeff(), 0.0);
    ASSERT_EQ(g.Gp.size(), 320);
    EXPECT_DOUBLE_EQ(g.Gp(0), -g.Gi);
    // The preview gains fade over the 1.6 s horizon: the horizon is long enough.
    EXPECT_LT(std::abs(g.Gp(319)), 0.02 * std::abs(g.Gp(0)));
    // The residual discriminates: a 1% wrong P is far from a solution.
    PreviewGains wrong = g;
    wrong.P *= 1.01;
    EXPECT_GT(dareResidual(wrong), 1e-4);
  }
  // The gains depend on the CoM height.
  EXPECT_GT(std::abs(computePreviewGains(0.5, kCfg).Gx(2) - computePreviewGains(0.8, kCfg).Gx(2)),
            1.0);
}

TEST(PreviewGains, RejectsBadHeight) {
  EXPECT_THROW(computePreviewGains(-0.1, kCfg), WalkingError);
  EXPECT_THROW(computePreviewGains(std::nan(""), kCfg), WalkingError);
  try {
    computePreviewGains(0.0, kCfg);
    ADD_FAILURE();
  } catch (const WalkingError& e) {
    EXPECT_NE(std::string(e.what()).find("CoM height"), std::string::npos);
  }
}

TEST(PreviewGains, CacheByQuantisedHeight) {
  PreviewGainCache cache(kCfg);
  const PreviewGains& a = cache.get(0.79);
  EXPECT_EQ(&cache.get(0.7901), &a);  // same 5 mm bin
  const PreviewGains& b = cache.get(0.80);
  EXPECT_NE(&b, &a);
  EXPECT_EQ(cache.size(), 2u);
  // A shared cache skips the DARE on reuse; gain_sets counts the sets one trajectory used.
  const auto model = model::RobotModel::loadDefault();
  const FootstepPlan plan = planFootsteps({WalkCommand::move(0.2, 0, 0)}, {},
                                          model->halfSittingWaistHeight(), *model, kCfg);
  const CoMTrajectory t1 = generateCoM(plan, *model, kCfg, &cache);
  const std::size_t cached = cache.size();
  const CoMTrajectory t2 = generateCoM(plan, *model, kCfg, &cache);
  EXPECT_EQ(cache.size(), cached);
  EXPECT_EQ(t1.gain_sets, 1u);
  EXPECT_EQ(t2.gain_sets, 1u);
  EXPECT_EQ(t1.com.back(), t2.com.back());
  EXPECT_NEAR(a.zc, 0.79, 1e-12);
}

TEST_F(PreviewTest, StraightWalk) {
  const WalkRun r = run({WalkCommand::move(1.0, 0.0, 0.0)});
  checkWalk(r, "straight walk 1.0 m");
  EXPECT_EQ(r.com.gain_sets, 1u);
  // The CoM sways toward each support foot and advances monotonically on average.
  EXPECT_GT(r.com.com.back().x() - r.com.com.front().x(), 0.5);
}

TEST_F(PreviewTest, SideStep) {
  checkWalk(run({WalkCommand::move(0.0, 0.3, 0.0)}), "side step 0.3 m");
}

TEST_F(PreviewTest, TurnInPlace) {
  checkWalk(run({WalkCommand::move(0.0, 0.0, M_PI / 2)}), "turn in place 90 deg");
}

TEST_F(PreviewTest, LoweredWaistWalk) {
  // Just above the lowest waist the legs can step at within their joint limits (footsteps.h).
  const double low = lowestWalkingWaistHeight(*model_, WalkingConfig::defaults()) + 0.005;
  const WalkRun r = run({WalkCommand::move(0.6, 0.1, 0.2)}, low);
  checkWalk(r, "lowered-waist walk");
  EXPECT_LT(r.com.com[0].z(), comHeight(*model_, model_->halfSittingWaistHeight()) - 0.2);
}

TEST_F(PreviewTest, StopChangeHeightContinue) {
  const WalkRun r =
      run({WalkCommand::move(0.4, 0, 0), WalkCommand::waist(-0.15), WalkCommand::move(0.4, 0, 0.2),
           WalkCommand::waist(0.1), WalkCommand::move(0.0, -0.1, 0.0)});
  checkWalk(r, "stop-change-height-continue");
  // Gains are scheduled over the height change (one set per 5 mm bin passed).
  EXPECT_GE(r.com.gain_sets, 25u);
  const double h0 = model_->halfSittingWaistHeight();
  EXPECT_NEAR(r.com.waist_height.back(), h0 - 0.05, 1e-12);
  EXPECT_NEAR(r.com.com.back().z(), comHeight(*model_, h0 - 0.05), 1e-12);
}

TEST_F(PreviewTest, PaperInputSetSequence) {
  const double d10 = 10.0 * M_PI / 180.0;
  checkWalk(
      run({WalkCommand::move(0.5, 0, 0), WalkCommand::move(0, 0.05, 0),
           WalkCommand::move(0, 0, d10), WalkCommand::move(0.05, 0, 0),
           WalkCommand::move(0, -0.05, 0), WalkCommand::waist(-0.2), WalkCommand::move(0.6, 0, 0),
           WalkCommand::waist(0.2), WalkCommand::move(0, 0, -d10), WalkCommand::move(0.3, 0, 0)}),
      "paper input-set sequence");
}

TEST_F(PreviewTest, LongerPreviewTracksBetter) {
  WalkingConfig short_cfg = kCfg;
  short_cfg.preview_time = 0.8;
  const WalkCommands cmds = {WalkCommand::move(0.6, 0.0, 0.0)};
  const double e_long = run(cmds).com.maxZmpTrackingError();
  const double e_short = run(cmds, -1, short_cfg).com.maxZmpTrackingError();
  std::printf("[figures] max ZMP error, preview 1.6 s: %.2f mm, 0.8 s: %.2f mm\n", 1e3 * e_long,
              1e3 * e_short);
  EXPECT_GT(e_short, 2.0 * e_long);
}

TEST_F(PreviewTest, DeterministicAndEmptyPlan) {
  const WalkCommands cmds = {WalkCommand::move(0.3, 0.05, 0.1)};
  const WalkRun a = run(cmds), b = run(cmds);
  ASSERT_EQ(a.com.size(), b.com.size());
  for (std::size_t i = 0; i < a.com.size(); ++i) ASSERT_EQ(a.com.com[i], b.com.com[i]);
  const WalkRun e = run({});
  ASSERT_EQ(e.com.size(), 1u);
  const Eigen::Vector2d mid = 0.5 * (e.plan.start_left.position() + e.plan.start_right.position());
  EXPECT_NEAR((e.com.com[0].head<2>() - mid).norm(), 0.0, 1e-12);
  EXPECT_DOUBLE_EQ(e.com.maxZmpTrackingError(), 0.0);
}
