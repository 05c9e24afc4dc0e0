// The brute-force collision reference shared by the collision tests: the URDF's primitives
// (placed by the model's FK, not by the checker) against every occupied OctoMap leaf near them,
// each pair by FCL.
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/cylinder.h>
#include <fcl/geometry/shape/sphere.h>
#include <fcl/narrowphase/collision.h>
#include <fcl/narrowphase/distance.h>
#include <gtest/gtest.h>
#include <octomap/OcTree.h>

#include "humanoid_mldof/common/body_part.h"
#include "humanoid_mldof/model/body_state.h"
#include "humanoid_mldof/model/robot_model.h"
#include "humanoid_mldof/world/scenario.h"

namespace brute_force {

namespace hm = humanoid_mldof::model;

inline hm::RobotModelConstPtr robot() {
  static const hm::RobotModelConstPtr r = hm::RobotModel::loadDefault();
  return r;
}

struct RefShape {
  std::shared_ptr<fcl::CollisionGeometry<double>> geom;
  Eigen::Isometry3d pose;
  int link;
};

inline std::vector<RefShape> referenceShapes(const Eigen::Isometry3d& base,
                                             const hm::JointVector& q) {
  const hm::LinkPoses poses = robot()->forwardKinematics(q);
  std::vector<RefShape> out;
  for (const hm::CollisionShape& cs : robot()->collisionShapes()) {
    RefShape r;
    switch (cs.type) {
      case hm::CollisionShape::Type::Box:
        r.geom = std::make_shared<fcl::Box<double>>(cs.size);
        break;
      case hm::CollisionShape::Type::Cylinder:
        r.geom = std::make_shared<fcl::Cylinder<double>>(cs.size.x(), cs.size.z());
        break;
      case hm::CollisionShape::Type::Sphere:
        r.geom = std::make_shared<fcl::Sphere<double>>(cs.size.x());
        break;
    }
    r.pose = base * poses[cs.link] * cs.origin;
    r.link = cs.link;
    out.push_back(r);
  }
  return out;
}

/// The reference's own reading of body_part.h: which links make up a body part.
inline bool linkInBodyPart(const std::string& name, humanoid_mldof::common::BodyPart part) {
  using humanoid_mldof::common::BodyPart;
  auto starts = [&](const char* prefix) { return name.rfind(prefix, 0) == 0; };
  switch (part) {
    case BodyPart::Head:
      return name == "head";
    case BodyPart::Torso:
      return name == "torso" || name == "base_link";
    case BodyPart::LeftHand:
      return starts("l_wrist") || starts("l_gripper");
    case BodyPart::RightHand:
      return starts("r_wrist") || starts("r_gripper");
    case BodyPart::LeftElbow:  // the forearm and below
      return starts("l_forearm") || starts("l_wrist") || starts("l_gripper");
    case BodyPart::RightElbow:
      return starts("r_forearm") || starts("r_wrist") || starts("r_gripper");
  }
  return false;
}

inline Eigen::Isometry3d stateBase(const hm::BodyState& s) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::AngleAxisd(s.theta, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  T.translation() = Eigen::Vector3d(s.x, s.y, s.waist_height);
  return T;
}

// Minimum distance from the shape to occupied leaves within `reach` of its AABB; 0 if touching,
// +inf if none. With `stop_below` the search ends as soon as a distance <= it is found.
// Only the parts of leaves above `floor_top` count (the snapshot's floor band).
inline double referenceDistance(const octomap::OcTree& tree, const RefShape& r, double reach,
                                double stop_below = -1.0, double floor_top = -1e9) {
  fcl::CollisionObject<double> obj(r.geom, r.pose);
  obj.computeAABB();
  const fcl::AABB<double>& bb = obj.getAABB();
  const octomap::point3d lo(bb.min_.x() - reach, bb.min_.y() - reach, bb.min_.z() - reach);
  const octomap::point3d hi(bb.max_.x() + reach, bb.max_.y() + reach, bb.max_.z() + reach);
  double best = std::numeric_limits<double>::infinity();
  for (auto it = tree.begin_leafs_bbx(lo, hi), end = tree.end_leafs_bbx(); it != end; ++it) {
    if (!tree.isNodeOccupied(*it)) continue;
    const double size = it.getSize();
    double z_lo = it.getZ() - 0.5 * size;
    const double z_hi = it.getZ() + 0.5 * size;
    if (z_hi <= floor_top + 1e-9) continue;
    z_lo = std::max(z_lo, floor_top);
    auto box = std::make_shared<fcl::Box<double>>(size, size, z_hi - z_lo);
    Eigen::Isometry3d tf = Eigen::Isometry3d::Identity();
    tf.translation() = Eigen::Vector3d(it.getX(), it.getY(), 0.5 * (z_lo + z_hi));
    fcl::CollisionObject<double> leaf(box, tf);
    fcl::CollisionRequest<double> creq;
    fcl::CollisionResult<double> cres;
    if (fcl::collide(&obj, &leaf, creq, cres) > 0) return 0.0;
    if (reach > 0.0) {
      fcl::DistanceRequest<double> dreq;
      fcl::DistanceResult<double> dres;
      fcl::distance(&obj, &leaf, dreq, dres);
      best = std::min(best, std::max(0.0, dres.min_distance));
      if (best <= stop_below) return best;
    }
  }
  return best;
}

inline bool referenceCollides(const octomap::OcTree& tree, const std::vector<RefShape>& shapes,
                              double floor_top = -1e9) {
  for (const RefShape& r : shapes)
    if (referenceDistance(tree, r, 0.0, -1.0, floor_top) == 0.0) return true;
  return false;
}

inline double referenceBodyDistance(const octomap::OcTree& tree,
                                    const std::vector<RefShape>& shapes, double reach,
                                    double floor_top = -1e9) {
  double best = std::numeric_limits<double>::infinity();
  for (const RefShape& r : shapes)
    best = std::min(best, referenceDistance(tree, r, reach, -1.0, floor_top));
  return best;
}

// Random states: half uniform over the bounds, half near an obstacle (where the answers differ).
inline std::vector<hm::BodyState> randomStates(const humanoid_mldof::world::Scenario& sc, int n,
                                               unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  const double z_lo = std::max(0.33, robot()->minWaistHeight());
  const double z_hi = std::min(0.67, robot()->maxWaistHeight());
  std::vector<hm::BodyState> out(n);
  for (int i = 0; i < n; ++i) {
    hm::BodyState& s = out[i];
    if (i % 2 == 0 || sc.obstacles.empty()) {
      s.x = sc.bounds.x_min + u01(rng) * (sc.bounds.x_max - sc.bounds.x_min);
      s.y = sc.bounds.y_min + u01(rng) * (sc.bounds.y_max - sc.bounds.y_min);
    } else {
      const humanoid_mldof::world::Box& b = sc.obstacles[rng() % sc.obstacles.size()];
      const double r = 0.5 * b.size.head<2>().norm() + 0.6;
      s.x = std::clamp(b.center.x() + (2 * u01(rng) - 1) * r, sc.bounds.x_min, sc.bounds.x_max);
      s.y = std::clamp(b.center.y() + (2 * u01(rng) - 1) * r, sc.bounds.y_min, sc.bounds.y_max);
    }
    s.theta = (2 * u01(rng) - 1) * M_PI;
    s.waist_height = z_lo + u01(rng) * (z_hi - z_lo);
  }
  return out;
}

/// Exact checks compared against the brute-force reference: `colliding` states (reference), of
/// which none is free for the checker; `band` states only the checker refuses (each within one
/// voxel of an obstacle).
struct ExactCount {
  int colliding = 0, band = 0;
};

/// `exact`'s isFree() (no step envelope) of each state against the brute-force collision of the
/// standing body; where `exact` collides, `with_envelope` must too (gtest failures otherwise).
template <class Checker>
void compareExact(Checker& exact, Checker& with_envelope, const octomap::OcTree& tree,
                  double floor_top, const std::vector<hm::BodyState>& states, double res,
                  ExactCount& count) {
  for (const hm::BodyState& s : states) {
    const auto shapes = referenceShapes(stateBase(s), robot()->standingPosture(s.waist_height));
    const bool ref = referenceCollides(tree, shapes, floor_top);
    const bool fast_free = exact.isFree(s);
    count.colliding += ref;
    if (ref) {
      ASSERT_FALSE(fast_free) << "reference collides, checker says free at x " << s.x << " y "
                              << s.y << " theta " << s.theta << " z " << s.waist_height;
    } else if (!fast_free) {
      ++count.band;
      const double d = referenceBodyDistance(tree, shapes, res, floor_top);
      ASSERT_LT(d, res) << "checker collides " << d << " m from the nearest voxel";
    }
    // The envelope contains the standing legs: exact collision implies envelope collision.
    if (!fast_free) {
      EXPECT_FALSE(with_envelope.isFree(s));
    }
  }
}

/// Previews compared against the brute-force distance: `n` (state, part) pairs, `fired` of them.
struct PreviewCount {
  int n = 0, fired = 0;
};

/// The checker's previewFires() of the head on every state, of every part on every 5th, against
/// the brute-force distance of that part's links: outside the one-voxel band around D they must
/// agree, within D the preview must fire (gtest failures otherwise).
template <class Checker>
void comparePreviews(Checker& checker, const octomap::OcTree& tree, double floor_top,
                     const std::vector<hm::BodyState>& states, double res, PreviewCount& count) {
  using humanoid_mldof::common::BodyPart;
  const double D = checker.options().preview_distance;
  for (std::size_t i = 0; i < states.size(); ++i) {
    const hm::BodyState& s = states[i];
    const auto shapes = referenceShapes(stateBase(s), robot()->standingPosture(s.waist_height));
    for (int p = 0; p < humanoid_mldof::common::kNumBodyParts; ++p) {
      if (p > 0 && i % 5 != 0) continue;
      const BodyPart part = static_cast<BodyPart>(p);
      std::vector<RefShape> part_shapes;
      for (const RefShape& r : shapes)
        if (linkInBodyPart(robot()->links()[r.link].name, part)) part_shapes.push_back(r);
      ASSERT_FALSE(part_shapes.empty());
      const double d = referenceBodyDistance(tree, part_shapes, D + res, floor_top);
      const bool fires = checker.previewFires(s, part);
      ++count.n;
      count.fired += fires;
      if (std::abs(d - D) >= res) {
        ASSERT_EQ(fires, d <= D) << humanoid_mldof::common::toString(part) << " at distance " << d;
      }
      if (d <= D) {
        ASSERT_TRUE(fires) << humanoid_mldof::common::toString(part) << " at distance " << d;
      }
    }
  }
}

}  // namespace brute_force
