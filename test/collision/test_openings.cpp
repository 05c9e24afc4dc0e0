// Openings in a wall: the collision model, with the step limits of walking.yaml and the sway
// margins of sway.yaml, lets the robot stand in a 0.60 m opening sideways (sidestepping through
// it), and facing forward in the narrowest opening the measured sway allows. The narrowest free
// opening is found by bisection, and 1 cm narrower than that the model collides, so the widths
// are the model's own limits and the test cannot pass vacuously.
#include <cmath>
#include <cstdio>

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
  // Walking forward the base sways sideways by up to 9 cm (sway.yaml), so the swept width at
  // the hands (0.70 m) is at least 0.87 m: the model's limit lies between that and the model
  // of every step with 0.10 m of sway all round (0.94 m).
  const hc::CheckerOptions o = plannerOptions();
  EXPECT_TRUE(freeInOpening(o, 0.95, 0.0, hc::MotionKind::Forward));
  const double limit = narrowestOpening(o, 0.0, hc::MotionKind::Forward);
  EXPECT_LE(limit, 0.95);
  EXPECT_GE(limit, 0.87);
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
