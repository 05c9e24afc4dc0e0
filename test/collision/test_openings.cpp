// Openings in a wall: the collision model, with the step limits of walking.yaml and the sway
// margins of sway.yaml, lets the robot stand in a 0.60 m opening sideways (sidestepping through
// it), and facing forward in an ordinary 0.85 m doorway (walking forward). The narrowest free
// opening is found by bisection, and 1 cm narrower than that the model collides, so the widths
// are the model's own limits and the test cannot pass vacuously.
#include <cmath>
#include <cstdio>
#include <random>

#include <gtest/gtest.h>
#include <octomap/OcTree.h>

#include "humanoid_mldof/collision/map_snapshot.h"
#include "humanoid_mldof/collision/sway_margins.h"
#include "humanoid_mldof/collision/whole_body_checker.h"
#include "humanoid_mldof/common/step_limits.h"
#include "humanoid_mldof/model/robot_model.h"
#include "humanoid_mldof/world/scenario.h"

namespace hc = humanoid_mldof::collision;
namespace hm = humanoid_mldof::model;
namespace hw = humanoid_mldof::world;

namespace {

hm::RobotModelConstPtr robot() {
  static const hm::RobotModelConstPtr r = hm::RobotModel::loadDefault();
  return r;
}

// A 2 m high, 0.1 m thick wall across y at x = 1, with an opening of `width` centred on y = 0.
hc::MapSnapshotConstPtr wallWithOpening(double width) {
  hw::Scenario s;
  s.bounds = {-1.0, 3.0, -1.5, 1.5};
  s.resolution = 0.02;
  const double lo = -1.5, hi = 1.5;
  hw::Box a, b;
  a.size = {0.1, -0.5 * width - lo, 2.0};
  a.center = {1.0, 0.5 * (lo - 0.5 * width), 1.0};
  b.size = {0.1, hi - 0.5 * width, 2.0};
  b.center = {1.0, 0.5 * (hi + 0.5 * width), 1.0};
  s.obstacles = {a, b};
  return hc::MapSnapshot::create(hw::buildOctree(s));
}

hc::CheckerOptions plannerOptions() {
  hc::CheckerOptions o;
  static_cast<humanoid_mldof::common::StepLimits&>(o.step_limits) =
      humanoid_mldof::common::loadStepLimits();
  o.step_limits.sway = hc::loadSwayMargins();
  return o;
}

// Free standing in the opening (yawed by theta, at the nominal waist height), for a walk of
// `kind`, at some offset along the opening's width within ±4 cm?
bool freeInOpening(const hc::CheckerOptions& options, double width, double theta,
                   hc::MotionKind kind) {
  hc::WholeBodyChecker checker(robot(), wallWithOpening(width), options);
  hm::BodyState s;
  s.x = 1.0;
  s.theta = theta;
  s.waist_height = robot()->halfSittingWaistHeight();
  for (int k = -4; k <= 4; ++k) {
    s.y = 0.01 * k;
    if (checker.isFree(s, 0.0, kind)) return true;
  }
  return false;
}

// The narrowest free opening (to 1 mm): free is monotone in the width.
double narrowestOpening(const hc::CheckerOptions& options, double theta, hc::MotionKind kind) {
  double lo = 0.2, hi = 1.6;
  EXPECT_TRUE(freeInOpening(options, hi, theta, kind));
  EXPECT_FALSE(freeInOpening(options, lo, theta, kind));
  while (hi - lo > 1e-3) {
    const double mid = 0.5 * (lo + hi);
    (freeInOpening(options, mid, theta, kind) ? hi : lo) = mid;
  }
  return hi;
}

}  // namespace

TEST(Openings, FacingForwardThroughADoorway) {
  // Walking forward the base sways sideways by the forward kind's lateral margin (sway.yaml, the
  // walker's measured sway + safety), so the swept width is at least the wrists' span (their
  // links surround the frames) + twice that margin; with the single-support ZMP reference inside
  // the soles' centres (walking.yaml's zmp_inward_offset) an ordinary 0.85 m doorway is free.
  const hc::CheckerOptions o = plannerOptions();
  EXPECT_TRUE(freeInOpening(o, 0.85, 0.0, hc::MotionKind::Forward));
  const double limit = narrowestOpening(o, 0.0, hc::MotionKind::Forward);
  EXPECT_LE(limit, 0.85);
  const hm::LinkPoses poses = robot()->forwardKinematics(robot()->halfSitting());
  const double wrists = poses[robot()->linkIndex("l_wrist")].translation().y() -
                        poses[robot()->linkIndex("r_wrist")].translation().y();
  EXPECT_GT(wrists, 0.5);
  EXPECT_GE(limit, wrists + 2.0 * o.step_limits.sway[hc::MotionKind::Forward].lateral);
  EXPECT_FALSE(freeInOpening(o, limit - 0.01, 0.0, hc::MotionKind::Forward));
  std::printf("facing forward: narrowest opening %.3f m (walking forward), %.3f m (any motion)\n",
              limit, narrowestOpening(o, 0.0, hc::MotionKind::Any));
}

TEST(Openings, SidewaysThroughANarrowOpening) {
  const hc::CheckerOptions o = plannerOptions();
  for (double theta : {M_PI / 2, -M_PI / 2}) {
    EXPECT_TRUE(freeInOpening(o, 0.60, theta, hc::MotionKind::Sideways)) << theta;
    const double limit = narrowestOpening(o, theta, hc::MotionKind::Sideways);
    EXPECT_LE(limit, 0.60);
    EXPECT_FALSE(freeInOpening(o, limit - 0.01, theta, hc::MotionKind::Sideways));
    std::printf(
        "sideways (theta %+.0f deg): narrowest opening %.3f m (sidestepping), %.3f m (any)\n",
        theta * 180 / M_PI, limit, narrowestOpening(o, theta, hc::MotionKind::Any));
  }
}

TEST(Openings, TheConservativeModelNeedsWiderOpenings) {
  // The model of every step with 0.10 m of sway all round (the defaults): the kinds matter.
  const hc::CheckerOptions o;
  EXPECT_FALSE(freeInOpening(o, 0.85, 0.0, hc::MotionKind::Any));
  EXPECT_FALSE(freeInOpening(o, 0.60, M_PI / 2, hc::MotionKind::Any));
  std::printf("default margins, any motion: forward %.3f m, sideways %.3f m\n",
              narrowestOpening(o, 0.0, hc::MotionKind::Any),
              narrowestOpening(o, M_PI / 2, hc::MotionKind::Any));
}

// What the swayed upper body stands for: free for a kind at a state, the exact upper body is free
// at every base pose within that kind's margins of it (lateral and fore-aft in the state's frame,
// and yaw). Random states next to a pillar and random displacements, many of them close calls.
TEST(Openings, SwayedBodyCoversEveryDisplacementWithinTheMargins) {
  hw::Scenario sc;
  sc.bounds = {-1.0, 1.0, -1.0, 1.0};
  sc.resolution = 0.02;
  hw::Box pillar;
  pillar.size = {0.2, 0.2, 2.0};
  pillar.center = {0.0, 0.0, 1.0};
  sc.obstacles = {pillar};
  const hc::CheckerOptions o = plannerOptions();
  hc::WholeBodyChecker checker(robot(), hc::MapSnapshot::create(hw::buildOctree(sc)), o);
  const std::vector<bool>& legs = checker.stepEnvelope().legLinks();
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  int free_states = 0, close_calls = 0, hits_twice_as_far = 0;
  for (hc::MotionKind kind : hc::kAllMotionKinds) {
    const hc::Sway& m = o.step_limits.sway[kind];
    for (int i = 0; i < 400; ++i) {
      hm::BodyState s;
      const double r = 0.45 + 0.25 * (u(rng) + 1.0), a = M_PI * u(rng);
      s.x = r * std::cos(a);
      s.y = r * std::sin(a);
      s.theta = M_PI * u(rng);
      s.waist_height = robot()->halfSittingWaistHeight() - 0.1 * (u(rng) + 1.0);
      if (!checker.isFree(s, 0.0, kind)) continue;
      ++free_states;
      for (int k = 0; k < 40; ++k) {
        // Half of them at the corners of the margins, where the growth is tightest.
        auto pick = [&](double v) { return k % 2 ? v * u(rng) : (u(rng) < 0 ? -v : v); };
        const double df = pick(m.fore_aft), dl = pick(m.lateral), dy = pick(m.yaw);
        hm::BodyState d = s;
        d.x += std::cos(s.theta) * df - std::sin(s.theta) * dl;
        d.y += std::sin(s.theta) * df + std::cos(s.theta) * dl;
        d.theta += dy;
        hc::PlacedShapes upper;
        for (const hc::PlacedShape& p : checker.exactWorldShapes(d))
          if (!legs[p.link]) upper.push_back(p);
        ASSERT_FALSE(checker.anyOccupiedNear(upper, 0.0))
            << hc::toString(kind) << " at (" << s.x << ", " << s.y << ", " << s.theta
            << "), displaced by fore-aft " << df << ", lateral " << dl << ", yaw " << dy;
        if (checker.anyOccupiedNear(upper, 0.03)) ++close_calls;
        // Twice as far, the body does hit the pillar at times: the margins are what is tested.
        hm::BodyState far = s;
        far.x += 2.0 * (d.x - s.x);
        far.y += 2.0 * (d.y - s.y);
        far.theta += 2.0 * dy;
        upper.clear();
        for (const hc::PlacedShape& p : checker.exactWorldShapes(far))
          if (!legs[p.link]) upper.push_back(p);
        if (checker.anyOccupiedNear(upper, 0.0)) ++hits_twice_as_far;
      }
    }
  }
  EXPECT_GT(free_states, 300);
  EXPECT_GT(close_calls, 50);
  EXPECT_GT(hits_twice_as_far, 0);
  std::printf(
      "%d free states, %d displacements within 3 cm of the pillar, %d hit it at twice "
      "the displacement\n",
      free_states, close_calls, hits_twice_as_far);
}
