#include "humanoid_mldof/collision/whole_body_checker.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <sstream>

#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/cylinder.h>
#include <fcl/geometry/shape/sphere.h>
#include <fcl/narrowphase/detail/gjk_solver_libccd.h>

#include "humanoid_mldof/collision/collision_error.h"

namespace humanoid_mldof {
namespace collision {

using model::CollisionShape;

BodyPart bodyPartFromName(const std::string& name) {
  BodyPart part;
  if (!common::bodyPartFromName(name, &part))
    throw CollisionError("unknown body part '" + name + "' (expected " + common::bodyPartNames() +
                         ")");
  return part;
}

void shapeAabb(const PlacedShape& s, Eigen::Vector3d* lo, Eigen::Vector3d* hi) {
  const Eigen::Matrix3d& R = s.pose.linear();
  Eigen::Vector3d e = Eigen::Vector3d::Zero();
  switch (s.type) {
    case CollisionShape::Type::Box:
      e = R.cwiseAbs() * s.half;
      break;
    case CollisionShape::Type::Sphere:
      e.setConstant(s.half.x());
      break;
    case CollisionShape::Type::Cylinder: {
      const Eigen::Vector3d a = R.col(2);
      for (int i = 0; i < 3; ++i)
        e[i] = std::abs(a[i]) * s.half.z() + s.half.x() * std::sqrt(std::max(0.0, 1 - a[i] * a[i]));
      break;
    }
  }
  *lo = s.pose.translation() - e;
  *hi = s.pose.translation() + e;
}

double horizontalReach(const PlacedShapes& shapes, double x, double y, Eigen::Vector3d* all_lo,
                       Eigen::Vector3d* all_hi) {
  double r2 = 0.0;
  *all_lo = Eigen::Vector3d::Constant(1e300);
  *all_hi = -*all_lo;
  for (const auto& sh : shapes) {
    Eigen::Vector3d lo, hi;
    shapeAabb(sh, &lo, &hi);
    *all_lo = all_lo->cwiseMin(lo);
    *all_hi = all_hi->cwiseMax(hi);
    for (double cx : {lo.x(), hi.x()})
      for (double cy : {lo.y(), hi.y()})
        r2 = std::max(r2, (cx - x) * (cx - x) + (cy - y) * (cy - y));
  }
  return std::sqrt(r2);
}

double horizontalReach(const PlacedShapes& shapes, double x, double y) {
  Eigen::Vector3d lo, hi;
  return horizontalReach(shapes, x, y, &lo, &hi);
}

namespace {

// Signed distance from p (in the shape's frame) to the shape.
double pointDistance(const PlacedShape& s, const Eigen::Vector3d& p) {
  switch (s.type) {
    case CollisionShape::Type::Box: {
      const Eigen::Vector3d q = p.cwiseAbs() - s.half;
      return q.cwiseMax(0.0).norm() + std::min(q.maxCoeff(), 0.0);
    }
    case CollisionShape::Type::Sphere:
      return p.norm() - s.half.x();
    case CollisionShape::Type::Cylinder: {
      const double rad = std::hypot(p.x(), p.y()) - s.half.x();
      const double ax = std::abs(p.z()) - s.half.z();
      return std::hypot(std::max(rad, 0.0), std::max(ax, 0.0)) + std::min(std::max(rad, ax), 0.0);
    }
  }
  return 0.0;
}

PlacedShape placeShape(const CollisionShape& cs, const Eigen::Isometry3d& link_pose) {
  PlacedShape ps;
  ps.type = cs.type;
  switch (cs.type) {
    case CollisionShape::Type::Box:
      ps.half = 0.5 * cs.size;
      break;
    case CollisionShape::Type::Cylinder:
      ps.half = Eigen::Vector3d(cs.size.x(), cs.size.x(), 0.5 * cs.size.z());
      break;
    case CollisionShape::Type::Sphere:
      ps.half.setConstant(cs.size.x());
      break;
  }
  ps.pose = link_pose * cs.origin;
  ps.link = cs.link;
  return ps;
}

Eigen::Isometry3d stateTransform(const model::BodyState& s) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::AngleAxisd(s.theta, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  T.translation() = Eigen::Vector3d(s.x, s.y, s.waist_height);
  return T;
}

void transformAabb(const Eigen::Isometry3d& T, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi,
                   Eigen::Vector3d* wlo, Eigen::Vector3d* whi) {
  const Eigen::Vector3d c = T * (0.5 * (lo + hi));
  const Eigen::Vector3d e = T.linear().cwiseAbs() * (0.5 * (hi - lo));
  *wlo = c - e;
  *whi = c + e;
}

}  // namespace

struct WholeBodyChecker::SwayedSet {
  // One posture shape grown by the sway, in base_link: `box` (boxSwayed), and `round`
  // (roundSwayed) where the box alone does not decide; lo/hi bound the box.
  struct Shape {
    PlacedShape box, round;
    bool try_round = false;
    Eigen::Vector3d lo, hi;
  };
  std::vector<Shape, Eigen::aligned_allocator<Shape>> shapes;
  Eigen::Vector3d lo, hi;  // the posture's AABB grown by the whole body's sway growth
};

struct WholeBodyChecker::Posture {
  PlacedShapes shapes;  // in base_link
  // Per motion kind, built on first use (see swayed()).
  mutable std::array<std::unique_ptr<SwayedSet>, kNumMotionKinds> swayed;
  Eigen::Vector3d lo{1e9, 1e9, 1e9}, hi{-1e9, -1e9, -1e9};
  std::array<Eigen::Vector3d, kNumBodyParts> part_lo, part_hi;
  std::array<bool, kNumBodyParts> has_part{};

  void add(const PlacedShape& s) {
    shapes.push_back(s);
    Eigen::Vector3d a, b;
    shapeAabb(s, &a, &b);
    lo = lo.cwiseMin(a);
    hi = hi.cwiseMax(b);
    for (int p = 0; p < kNumBodyParts; ++p) {
      if (!(s.parts & (1u << p))) continue;
      if (!has_part[p]) {
        part_lo[p] = a;
        part_hi[p] = b;
        has_part[p] = true;
      } else {
        part_lo[p] = part_lo[p].cwiseMin(a);
        part_hi[p] = part_hi[p].cwiseMax(b);
      }
    }
  }
};

struct WholeBodyChecker::Fcl {
  fcl::detail::GJKSolver_libccd<double> solver;
  std::unique_ptr<NaiveChecker> fallback;  // for maps too large for the grid (logged, counted)
};

WholeBodyChecker::WholeBodyChecker(model::RobotModelConstPtr robot, MapSnapshotConstPtr map,
                                   CheckerOptions options)
    : robot_(std::move(robot)), options_(options), fcl_(std::make_unique<Fcl>()) {
  if (!robot_) throw CollisionError("WholeBodyChecker: the robot model is null");
  if (!(options_.preview_distance >= 0.0) || !std::isfinite(options_.preview_distance)) {
    std::ostringstream os;
    os << "WholeBodyChecker: preview_distance " << options_.preview_distance
       << " must be a finite number >= 0";
    throw CollisionError(os.str());
  }
  setMap(std::move(map));
  min_waist_ = robot_->minWaistHeight();  // (a bisection in the model: not per query)
  max_waist_ = robot_->maxWaistHeight();
  envelope_ = StepEnvelope::get(robot_, options_.step_limits);

  const auto& links = robot_->links();
  link_parts_.assign(links.size(), 0);
  auto mark_subtree = [&](const char* root, BodyPart part) {
    const int r = robot_->linkIndex(root);
    if (r < 0)
      throw CollisionError(std::string("WholeBodyChecker: the model has no link '") + root +
                           "' (body part " + toString(part) + ")");
    const std::uint8_t bit = 1u << static_cast<int>(part);
    link_parts_[r] |= bit;
    for (std::size_t i = r + 1; i < links.size(); ++i)
      if (links[i].parent >= 0 && (link_parts_[links[i].parent] & bit)) link_parts_[i] |= bit;
  };
  mark_subtree("head", BodyPart::Head);
  mark_subtree("l_wrist", BodyPart::LeftHand);
  mark_subtree("r_wrist", BodyPart::RightHand);
  mark_subtree("l_forearm", BodyPart::LeftElbow);
  mark_subtree("r_forearm", BodyPart::RightElbow);
  for (const char* name : {"torso", "base_link"}) {
    const int r = robot_->linkIndex(name);
    if (r < 0)
      throw CollisionError(std::string("WholeBodyChecker: the model has no link '") + name +
                           "' (body part torso)");
    link_parts_[r] |= 1u << static_cast<int>(BodyPart::Torso);
  }

  half_sitting_ = robot_->halfSitting();
  balance_ = std::make_unique<model::StandingBalance>(*robot_);
  leg_joint_.assign(robot_->numJoints(), false);
  for (std::size_t j = 0; j < robot_->numJoints(); ++j)
    leg_joint_[j] = envelope_->legLinks()[robot_->linkIndex(robot_->joints()[j].child_link)];

  // The standing upper body is the same at every waist height (only the legs bend).
  nominal_upper_ = std::make_unique<Posture>();
  const model::JointVector q = robot_->halfSitting();
  const model::LinkPoses poses = robot_->forwardKinematics(q);
  for (const CollisionShape& cs : robot_->collisionShapes()) {
    if (envelope_->legLinks()[cs.link]) continue;
    PlacedShape ps = placeShape(cs, poses[cs.link]);
    ps.parts = link_parts_[cs.link];
    nominal_upper_->add(ps);
  }
  scratch_ = std::make_unique<Posture>();
}

WholeBodyChecker::~WholeBodyChecker() = default;

void WholeBodyChecker::setMap(MapSnapshotConstPtr map) {
  if (!map) throw CollisionError("WholeBodyChecker: the map snapshot is null");
  map_ = std::move(map);
  fcl_->fallback.reset();
  if (!map_->hasGrid()) fcl_->fallback = std::make_unique<NaiveChecker>(map_);
}

void WholeBodyChecker::validate(const model::BodyState& s) const {
  // Every query passes here: the message stream is built only for an error.
  const bool finite = std::isfinite(s.x) && std::isfinite(s.y) && std::isfinite(s.theta) &&
                      std::isfinite(s.waist_height);
  bool overrides_ok = true;
  for (const auto& o : s.joint_overrides)
    overrides_ok = overrides_ok && o.first >= 0 &&
                   o.first < static_cast<int>(robot_->numJoints()) && std::isfinite(o.second);
  if (finite && overrides_ok && s.waist_height >= min_waist_ - 1e-9 &&
      s.waist_height <= max_waist_ + 1e-9)
    return;
  std::ostringstream os;
  if (!std::isfinite(s.x) || !std::isfinite(s.y) || !std::isfinite(s.theta) ||
      !std::isfinite(s.waist_height)) {
    os << "WholeBodyChecker: non-finite state (x " << s.x << ", y " << s.y << ", theta " << s.theta
       << ", waist " << s.waist_height << ")";
    throw CollisionError(os.str());
  }
  if (s.waist_height < min_waist_ - 1e-9 || s.waist_height > max_waist_ + 1e-9) {
    os << "WholeBodyChecker: waist height " << s.waist_height << " m is outside the robot's range ["
       << min_waist_ << ", " << max_waist_ << "] m";
    throw CollisionError(os.str());
  }
  for (const auto& o : s.joint_overrides) {
    if (o.first < 0 || o.first >= static_cast<int>(robot_->numJoints()) ||
        !std::isfinite(o.second)) {
      os << "WholeBodyChecker: bad joint override (index " << o.first << ", value " << o.second
         << ")";
      throw CollisionError(os.str());
    }
  }
}

const WholeBodyChecker::Posture& WholeBodyChecker::posture(const model::BodyState& s,
                                                           bool envelope) {
  // With the envelope only the upper body is built, and it does not depend on the waist height;
  // leg overrides are then irrelevant (the envelope covers every leg posture of a step).
  const std::vector<bool>& leg = envelope_->legLinks();
  if (envelope && s.joint_overrides.empty()) return *nominal_upper_;
  std::vector<double>& key = key_;  // reused: no allocation per query
  key.clear();
  key.push_back(envelope ? 1.0 : 0.0);
  key.push_back(envelope ? 0.0 : s.waist_height);
  bool upper = false;  // an upper-body joint off half-sitting: the walker shifts base_link
  for (const auto& o : s.joint_overrides) {
    if (leg_joint_[o.first]) {
      if (envelope) continue;
    } else {
      upper = upper || o.second != half_sitting_[o.first];
    }
    key.push_back(o.first);
    key.push_back(o.second);
  }
  if (envelope && !upper) return *nominal_upper_;
  if (upper) key[1] = s.waist_height;  // the shift depends (a little) on the legs' bend
  auto it = cache_.find(key);
  if (it != cache_.end()) return *it->second;
  if (cache_.size() >= options_.posture_cache_size) cache_.clear();

  model::JointVector q = robot_->standingPosture(s.waist_height);
  for (const auto& o : s.joint_overrides) q[o.first] = o.second;
  // Where the walker puts the body standing at this posture (CoM over the feet): base_link
  // shifted, the legs bent to keep the soles on the planned stance. The upper body moves with
  // base_link; with the envelope the legs are its boxes, which stay on the stance.
  Eigen::Isometry3d shift = Eigen::Isometry3d::Identity();
  if (upper) {
    const model::StandingBalance::Result b = balance_->at(s.waist_height, q);
    shift.translation().head<2>() = b.shift;
    q = b.q;
    for (const auto& o : s.joint_overrides)
      if (leg_joint_[o.first]) q[o.first] = o.second;  // explicit leg overrides win
  }
  const model::LinkPoses poses = robot_->forwardKinematics(q);
  auto p = std::make_unique<Posture>();
  for (const CollisionShape& cs : robot_->collisionShapes()) {
    if (envelope && leg[cs.link]) continue;
    PlacedShape ps = placeShape(cs, shift * poses[cs.link]);
    ps.parts = link_parts_[cs.link];
    p->add(ps);
  }
  const Posture& ref = *p;
  cache_.emplace(key, std::move(p));
  return ref;
}

namespace {

// The search of one world shape (inflated by `inflation`) against the snapshot's sparse grid.
struct GridSearch {
  const MapSnapshot& map;
  const PlacedShape& shape;
  double inflation;
  const fcl::detail::GJKSolver_libccd<double>& solver;
  Eigen::Matrix3d Rt, Rt_abs;
  Eigen::Vector3d t;
  Eigen::Vector3d reach;  // half extents, in the shape's axes, of a box holding the inflated shape
  double res, near_r, far_r, brick_half_diag;

  GridSearch(const MapSnapshot& m, const PlacedShape& s, double infl,
             const fcl::detail::GJKSolver_libccd<double>& sv)
      : map(m), shape(s), inflation(infl), solver(sv) {
    Rt = s.pose.linear().transpose();
    t = s.pose.translation();
    res = m.resolution();
    near_r = infl + 0.5 * res;                  // the voxel's inscribed ball reaches the shape
    far_r = infl + 0.5 * res * std::sqrt(3.0);  // its circumscribed ball does not
    brick_half_diag = 2.0 * res * std::sqrt(3.0);
    Rt_abs = Rt.cwiseAbs();
    switch (s.type) {
      case CollisionShape::Type::Box:
        reach = s.half;
        break;
      case CollisionShape::Type::Cylinder:
        reach = Eigen::Vector3d(s.half.x(), s.half.x(), s.half.z());
        break;
      case CollisionShape::Type::Sphere:
        reach.setConstant(s.half.x());
        break;
    }
    // 0.1 mm more: a voxel that close to the bound still goes to the exact tests.
    reach.array() += infl + 1e-4;
  }

  // The world box (centre c, half extents e) and the box `reach` around the inflated shape are
  // separated along one of the shape's axes: no point of the box is within reach of the shape.
  bool outOfReach(const Eigen::Vector3d& c, const Eigen::Vector3d& e) const {
    const Eigen::Vector3d cl = Rt * (c - t);
    return ((cl.cwiseAbs() - Rt_abs * e - reach).array() > 0.0).any();
  }

  double distance(const Eigen::Vector3d& world) const {
    return pointDistance(shape, Rt * (world - t));
  }

  // The point of the (solid) shape nearest to the world point p.
  Eigen::Vector3d nearestOnShape(const Eigen::Vector3d& p) const {
    Eigen::Vector3d l = Rt * (p - t);
    switch (shape.type) {
      case CollisionShape::Type::Box:
        l = l.cwiseMax(-shape.half).cwiseMin(shape.half);
        break;
      case CollisionShape::Type::Cylinder: {
        const double rr = std::hypot(l.x(), l.y());
        if (rr > shape.half.x()) {
          l.x() *= shape.half.x() / rr;
          l.y() *= shape.half.x() / rr;
        }
        l.z() = std::max(-shape.half.z(), std::min(shape.half.z(), l.z()));
        break;
      }
      case CollisionShape::Type::Sphere: {
        const double rr = l.norm();
        if (rr > shape.half.x()) l *= shape.half.x() / rr;
        break;
      }
    }
    return shape.pose.linear() * l + t;
  }

  // max over the shape of n·x (n a world unit vector).
  double support(const Eigen::Vector3d& n) const {
    const Eigen::Vector3d l = Rt * n;
    double s = n.dot(t);
    switch (shape.type) {
      case CollisionShape::Type::Box:
        s += shape.half.dot(l.cwiseAbs());
        break;
      case CollisionShape::Type::Cylinder:
        s += shape.half.z() * std::abs(l.z()) + shape.half.x() * std::hypot(l.x(), l.y());
        break;
      case CollisionShape::Type::Sphere:
        s += shape.half.x();
        break;
    }
    return s;
  }

  // Decides "the voxel cube at c is within `inflation` of the shape" with rigorous bounds on
  // their distance where they suffice: alternating projections between the two convex sets give
  // a pair of points (an upper bound) and, along the line between them, a separating direction
  // (a lower bound). 1 = within, 0 = not, -1 = undecided (the exact narrow phase decides).
  int boundedVoxel(const Eigen::Vector3d& c) const {
    const double h = 0.5 * res;
    const Eigen::Vector3d lo = c.array() - h, hi = c.array() + h;
    Eigen::Vector3d p = c, q;
    for (int it = 0; it < 12; ++it) {
      q = nearestOnShape(p);
      p = q.cwiseMax(lo).cwiseMin(hi);
      if (it < 1) continue;
      const Eigen::Vector3d d = p - q;
      const double upper = d.norm();
      if (upper <= inflation) return 1;  // (0 with no inflation: a common point)
      const Eigen::Vector3d n = d / upper;
      if ((n.dot(c) - h * n.lpNorm<1>()) - support(n) > inflation) return 0;
    }
    return -1;
  }

  bool exactVoxel(const Eigen::Vector3d& c) const {
    const int bounded = boundedVoxel(c);
    if (bounded >= 0) return bounded == 1;
    const fcl::Box<double> vox(res, res, res);
    Eigen::Isometry3d tv = Eigen::Isometry3d::Identity();
    tv.translation() = c;
    auto test = [&](const auto& geom) {
      if (inflation <= 0.0) return solver.shapeIntersect(geom, shape.pose, vox, tv, nullptr);
      double d = 0.0;
      const bool separate = solver.shapeDistance(geom, shape.pose, vox, tv, &d);
      return !separate || d <= inflation;
    };
    switch (shape.type) {
      case CollisionShape::Type::Box:
        return test(fcl::Box<double>(2.0 * shape.half));
      case CollisionShape::Type::Cylinder:
        return test(fcl::Cylinder<double>(shape.half.x(), 2.0 * shape.half.z()));
      case CollisionShape::Type::Sphere:
        return test(fcl::Sphere<double>(shape.half.x()));
    }
    return true;
  }

  bool voxel(int i, int j, int k) const {
    const Eigen::Vector3d c = map.voxelCenter(i, j, k);
    const double d = distance(c);
    if (d <= near_r) return true;
    if (d > far_r) return false;
    return exactVoxel(c);
  }

  bool search(const VoxelRange& r) const {
    if (!map.mayBeOccupied(r)) return false;
    const int b0[3] = {r.lo[0] >> 2, r.lo[1] >> 2, r.lo[2] >> 2};
    const int b1[3] = {r.hi[0] >> 2, r.hi[1] >> 2, r.hi[2] >> 2};
    const int nb[3] = {b1[0] - b0[0] + 1, b1[1] - b0[1] + 1, b1[2] - b0[2] + 1};
    // (Up to 3³ bricks a leaf: fewer splits, each a prefix-sum test and a sphere test; fewer
    // instructions in the tree than 8 or 64, callgrind.)
    if (nb[0] * nb[1] * nb[2] <= 27) {
      // r's voxels as one box, wholly beside the inflated shape's box: the sphere tests miss
      // that for long or thin shapes.
      const Eigen::Vector3d lo =
          map.gridOrigin() + Eigen::Vector3d(r.lo[0], r.lo[1], r.lo[2]) * res;
      const Eigen::Vector3d e =
          0.5 * res *
          Eigen::Vector3d(r.hi[0] - r.lo[0] + 1, r.hi[1] - r.lo[1] + 1, r.hi[2] - r.lo[2] + 1);
      if (outOfReach(lo + e, e)) return false;
      // A few bricks: visit their occupied voxels inside r bit by bit, each axis from the side
      // of the shape's centre (as the halves above).
      int from[3], step[3], count[3];
      for (int a = 0; a < 3; ++a) {
        const bool down = t[a] >= map.gridOrigin()[a] + 2 * (b0[a] + b1[a] + 1) * res;
        from[a] = down ? b1[a] : b0[a];
        step[a] = down ? -1 : 1;
        count[a] = nb[a];
      }
      for (int ik = 0, bk = from[2]; ik < count[2]; ++ik, bk += step[2])
        for (int ij = 0, bj = from[1]; ij < count[1]; ++ij, bj += step[1])
          for (int ii = 0, bi = from[0]; ii < count[0]; ++ii, bi += step[0]) {
            std::uint64_t m = map.brick(bi, bj, bk);
            if (!m) continue;
            const Eigen::Vector3d bc =
                map.gridOrigin() +
                (Eigen::Vector3d(bi, bj, bk) * 4 + Eigen::Vector3d::Constant(2)) * res;
            const double d = distance(bc);
            if (d > inflation + brick_half_diag) continue;
            if (d <= inflation - brick_half_diag) return true;  // the brick is inside the shape
            if (outOfReach(bc, Eigen::Vector3d::Constant(2 * res))) continue;
            m &= map.rangeMask(r, bi, bj, bk);
            while (m) {
              const int bit = __builtin_ctzll(m);
              m &= m - 1;
              if (voxel(4 * bi + (bit & 3), 4 * bj + ((bit >> 2) & 3), 4 * bk + (bit >> 4)))
                return true;
            }
          }
      return false;
    }
    // The bricks r touches, as one box: wholly out of the (inflated) shape's reach, or wholly
    // inside it (then the occupied voxel the brick counts promise is a hit)?
    const Eigen::Vector3d lo = map.gridOrigin() + Eigen::Vector3d(b0[0], b0[1], b0[2]) * (4 * res);
    const Eigen::Vector3d ext = Eigen::Vector3d(nb[0], nb[1], nb[2]) * (4 * res);
    const double half_diag = 0.5 * ext.norm();
    const double d = distance(lo + 0.5 * ext);
    if (d > inflation + half_diag) return false;
    if (d <= inflation - half_diag) return true;
    // Split at a brick boundary across the axis with the most bricks.
    const int axis = nb[0] >= nb[1] && nb[0] >= nb[2] ? 0 : (nb[1] >= nb[2] ? 1 : 2);
    const int mid = (b0[axis] + b1[axis]) / 2;
    VoxelRange a = r, b = r;
    a.hi[axis] = 4 * mid + 3;
    b.lo[axis] = 4 * mid + 4;
    // The half holding the shape's centre first: a hit ends the search, and hits lie nearer the
    // shape (the answer does not depend on the order).
    if (t[axis] >= map.gridOrigin()[axis] + (4 * mid + 4) * res) return search(b) || search(a);
    return search(a) || search(b);
  }
};

}  // namespace

bool WholeBodyChecker::shapeHits(const PlacedShape& s, double inflation) const {
  if (!map_->hasGrid()) {
    ++fallback_queries_;
    PlacedShapes one{s};
    return inflation <= 0.0 ? fcl_->fallback->collides(one)
                            : fcl_->fallback->distance(one) <= inflation;
  }
  Eigen::Vector3d lo, hi;
  shapeAabb(s, &lo, &hi);
  const VoxelRange r = map_->voxelRange(lo.array() - inflation, hi.array() + inflation);
  if (!map_->mayBeOccupied(r)) return false;
  // Shortcut for a shape deep in an obstacle: the voxel holding its centre (a point of the shape).
  const VoxelRange c = map_->voxelRange(s.pose.translation(), s.pose.translation());
  if (!c.empty() && map_->occupied(c.lo[0], c.lo[1], c.lo[2])) return true;
  return GridSearch(*map_, s, inflation, fcl_->solver).search(r);
}

bool WholeBodyChecker::anyOccupiedNear(const PlacedShapes& world_shapes, double inflation) const {
  // The shape that hit last time first: queries come in runs of nearby states, and a hit ends
  // the query before the (costlier) free shapes are searched. The answer does not depend on the
  // order.
  const std::size_t n = world_shapes.size();
  const std::size_t first = near_hint_ < n ? near_hint_ : 0;
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t i = k == 0 ? first : (k <= first ? k - 1 : k);
    if (shapeHits(world_shapes[i], inflation)) {
      near_hint_ = i;
      return true;
    }
  }
  return false;
}

namespace {
// The upper body sways with the CoM while walking: base_link strays from the planned path by up
// to the kind's margins, lateral and fore-aft in the robot frame, plus a yaw ψ (|ψ| <= yaw).
// Turning by ψ about the base axis moves a point (x, y) of base_link by
// (x(cos ψ - 1) - y sin ψ, x sin ψ + y(cos ψ - 1)), so along x by at most
// |y| sin(yaw) + |x|(1 - cos(yaw)) and along y by at most |x| sin(yaw) + |y|(1 - cos(yaw)).
// With |x|, |y| bounded over the shape's AABB, every point of the shape moves by at most g per
// horizontal axis of base_link. Two supersets of the swept shape: `boxSwayed` (the shape's box
// in its own axes, each half extent grown by g's component along that axis: exact for boxes),
// and `roundSwayed` for cylinders and spheres (radius and length grown by |g|). A shape
// collides only if both do.
Eigen::Vector2d swayGrowth(const PlacedShape& s, const Sway& w) {
  if (w.yaw <= 0.0) return {w.fore_aft, w.lateral};
  Eigen::Vector3d lo, hi;
  shapeAabb(s, &lo, &hi);
  const double rx = std::max(std::abs(lo.x()), std::abs(hi.x()));
  const double ry = std::max(std::abs(lo.y()), std::abs(hi.y()));
  if (w.yaw >= M_PI / 2) {  // the bounds above are monotone up to a quarter turn only
    const double r = 2.0 * std::hypot(rx, ry);
    return {w.fore_aft + r, w.lateral + r};
  }
  const double sn = std::sin(w.yaw), vc = 1.0 - std::cos(w.yaw);
  return {w.fore_aft + ry * sn + rx * vc, w.lateral + rx * sn + ry * vc};
}

// `s` in base_link.
PlacedShape boxSwayed(PlacedShape s, const Eigen::Vector2d& g) {
  if (g.isZero()) return s;
  const Eigen::Matrix3d& R = s.pose.linear();
  if (s.type != CollisionShape::Type::Box) {
    // The box around the cylinder (r, r, half length) or sphere (r, r, r) in its own axes.
    if (s.type == CollisionShape::Type::Sphere) s.half.z() = s.half.x();
    s.type = CollisionShape::Type::Box;
  }
  for (int i = 0; i < 3; ++i) s.half[i] += g.x() * std::abs(R(0, i)) + g.y() * std::abs(R(1, i));
  return s;
}

PlacedShape roundSwayed(PlacedShape s, const Eigen::Vector2d& g) {
  const double rho = g.norm();
  if (s.type == CollisionShape::Type::Sphere) {
    s.half.setConstant(s.half.x() + rho);
  } else {  // cylinder: the radius, and the length by the axis' horizontal part
    const Eigen::Vector3d a = s.pose.linear().col(2);
    s.half.x() += rho;
    s.half.y() += rho;
    s.half.z() += rho * std::sqrt(std::max(0.0, 1.0 - a.z() * a.z()));
  }
  return s;
}
}  // namespace

const WholeBodyChecker::SwayedSet& WholeBodyChecker::swayed(const Posture& p,
                                                            MotionKind kind) const {
  std::unique_ptr<SwayedSet>& slot = p.swayed[static_cast<int>(kind)];
  if (slot) return *slot;
  const Sway sway = options_.step_envelope ? options_.step_limits.sway[kind] : Sway{0.0, 0.0, 0.0};
  auto set = std::make_unique<SwayedSet>();
  // The whole body's growth bounds every shape's (the reach of the body's AABB).
  PlacedShape body;
  body.type = CollisionShape::Type::Box;
  body.pose.translation() = 0.5 * (p.lo + p.hi);
  body.half = 0.5 * (p.hi - p.lo);
  const Eigen::Vector2d gb = swayGrowth(body, sway);
  const Eigen::Vector3d grow(gb.x(), gb.y(), 0.0);
  set->lo = p.lo - grow;
  set->hi = p.hi + grow;
  for (const PlacedShape& b : p.shapes) {
    SwayedSet::Shape e;
    const Eigen::Vector2d g = swayGrowth(b, sway);
    e.box = boxSwayed(b, g);
    shapeAabb(e.box, &e.lo, &e.hi);
    e.try_round = b.type != CollisionShape::Type::Box && !g.isZero();
    if (e.try_round) e.round = roundSwayed(b, g);
    set->shapes.push_back(e);
  }
  slot = std::move(set);
  return *slot;
}

bool WholeBodyChecker::isFree(const model::BodyState& s, double clearance, MotionKind kind) {
  ++collision_checks_;
  validate(s);
  const bool envelope = options_.step_envelope;
  const Posture& p = posture(s, envelope);
  const SwayedSet& sw = swayed(p, kind);
  const Eigen::Isometry3d T = stateTransform(s);
  Eigen::Vector3d lo = sw.lo, hi = sw.hi;
  const Eigen::Vector3d margin = Eigen::Vector3d::Constant(clearance);
  std::array<PlacedShape, 2> env;
  if (envelope) {
    const std::array<EnvelopeBox, 2> boxes = envelope_->boxes(s.waist_height, kind);
    for (int i = 0; i < 2; ++i) {
      env[i].type = CollisionShape::Type::Box;
      env[i].half = 0.5 * (boxes[i].max - boxes[i].min);
      env[i].pose.setIdentity();
      env[i].pose.translation() =
          0.5 * (boxes[i].max + boxes[i].min) - Eigen::Vector3d(0, 0, s.waist_height);
      env[i].side = i;
      lo = lo.cwiseMin(boxes[i].min - Eigen::Vector3d(0, 0, s.waist_height));
      hi = hi.cwiseMax(boxes[i].max - Eigen::Vector3d(0, 0, s.waist_height));
    }
  }
  const bool grid = map_->hasGrid();
  if (grid) {
    Eigen::Vector3d wlo, whi;
    transformAabb(T, lo - margin, hi + margin, &wlo, &whi);
    if (!map_->mayBeOccupied(map_->voxelRange(wlo, whi))) return true;
  }
  PlacedShape w;
  // A little more than the clearance: the AABB of the base_link AABB must contain the world AABB
  // that shapeHits computes, rounding included.
  const Eigen::Vector3d pad = margin.array() + 1e-9;
  // Shape i: 0, 1 the envelope boxes, 2 + j the posture's shape j.
  auto hits = [&](std::size_t i) {
    if (i < 2) {
      w = env[i];
      w.pose = T * env[i].pose;
      return shapeHits(w, clearance);
    }
    const SwayedSet::Shape& b = sw.shapes[i - 2];
    if (grid) {  // the shape's base_link box, placed: a cheap superset of shapeHits' first test
      Eigen::Vector3d wlo, whi;
      transformAabb(T, b.lo - pad, b.hi + pad, &wlo, &whi);
      if (!map_->mayBeOccupied(map_->voxelRange(wlo, whi))) return false;
    }
    w = b.box;
    w.pose = T * b.box.pose;
    if (!shapeHits(w, clearance)) return false;
    if (!b.try_round) return true;
    w = b.round;
    w.pose = T * b.round.pose;
    return shapeHits(w, clearance);
  };
  // The shape that collided last time first (as in anyOccupiedNear): motion checks ask about
  // runs of nearby states. Free or not does not depend on the order.
  const std::size_t n = sw.shapes.size() + 2, start = envelope ? 0 : 2;
  const std::size_t first = free_hint_ >= start && free_hint_ < n ? free_hint_ : start;
  if (hits(first)) return false;
  for (std::size_t i = start; i < n; ++i)
    if (i != first && hits(i)) {
      free_hint_ = i;
      return false;
    }
  return true;
}

bool WholeBodyChecker::previewFires(const model::BodyState& s, BodyPart part) {
  return previewFires(s, part, options_.preview_distance);
}

bool WholeBodyChecker::previewFires(const model::BodyState& s, BodyPart part, double distance) {
  ++preview_checks_;
  validate(s);
  const int pi = static_cast<int>(part);
  // The parts are upper-body links: the envelope-mode posture holds them exactly.
  const Posture& p = posture(s, true);
  if (!p.has_part[pi]) return false;
  const double D = distance;
  const Eigen::Isometry3d T = stateTransform(s);
  if (map_->hasGrid()) {
    Eigen::Vector3d wlo, whi;
    transformAabb(T, p.part_lo[pi], p.part_hi[pi], &wlo, &whi);
    if (!map_->mayBeOccupied(map_->voxelRange(wlo.array() - D, whi.array() + D))) return false;
  }
  const std::uint8_t bit = 1u << pi;
  PlacedShape w;
  for (const PlacedShape& b : p.shapes) {
    if (!(b.parts & bit)) continue;
    w = b;
    w.pose = T * b.pose;
    if (shapeHits(w, D)) return true;
  }
  return false;
}

std::string WholeBodyChecker::firstCollidingLink(const Eigen::Isometry3d& base_in_world,
                                                 const model::JointVector& q) {
  ++collision_checks_;
  const PlacedShapes shapes = exactWorldShapes(base_in_world, q);
  if (map_->hasGrid() && !shapes.empty()) {
    Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e9), hi = Eigen::Vector3d::Constant(-1e9), a, b;
    for (const PlacedShape& s : shapes) {
      shapeAabb(s, &a, &b);
      lo = lo.cwiseMin(a);
      hi = hi.cwiseMax(b);
    }
    if (!map_->mayBeOccupied(map_->voxelRange(lo, hi))) return {};
  }
  for (const PlacedShape& s : shapes)
    if (shapeHits(s, 0.0)) return robot_->links()[s.link].name;
  return {};
}

PlacedShapes WholeBodyChecker::worldShapes(const model::BodyState& s, MotionKind kind) {
  PlacedShapes out;
  worldShapes(s, &out, kind);
  return out;
}

void WholeBodyChecker::worldShapes(const model::BodyState& s, PlacedShapes* out, MotionKind kind) {
  validate(s);
  const bool envelope = options_.step_envelope;
  const Posture& p = posture(s, envelope);
  const Eigen::Isometry3d T = stateTransform(s);
  out->clear();
  if (envelope) {
    const std::array<EnvelopeBox, 2> boxes = envelope_->boxes(s.waist_height, kind);
    for (int i = 0; i < 2; ++i) {
      PlacedShape e;
      e.type = CollisionShape::Type::Box;
      e.half = 0.5 * (boxes[i].max - boxes[i].min);
      e.pose = T;
      e.pose.translation() =
          T * (0.5 * (boxes[i].max + boxes[i].min) - Eigen::Vector3d(0, 0, s.waist_height));
      e.side = i;
      out->push_back(e);
    }
  }
  for (const SwayedSet::Shape& b : swayed(p, kind).shapes) {
    out->push_back(b.box);
    out->back().pose = T * b.box.pose;
  }
}

PlacedShapes WholeBodyChecker::exactWorldShapes(const model::BodyState& s) {
  validate(s);
  const Posture& p = posture(s, false);
  const Eigen::Isometry3d T = stateTransform(s);
  PlacedShapes out;
  for (PlacedShape b : p.shapes) {
    b.pose = T * b.pose;
    out.push_back(b);
  }
  return out;
}

PlacedShapes WholeBodyChecker::exactWorldShapes(const Eigen::Isometry3d& base_in_world,
                                                const model::JointVector& q) const {
  if (q.size() != static_cast<Eigen::Index>(robot_->numJoints())) {
    std::ostringstream os;
    os << "WholeBodyChecker: joint vector has " << q.size() << " entries, the model has "
       << robot_->numJoints();
    throw CollisionError(os.str());
  }
  if (!q.allFinite() || !base_in_world.matrix().allFinite())
    throw CollisionError("WholeBodyChecker: non-finite joint vector or base pose");
  const model::LinkPoses poses = robot_->forwardKinematics(q);
  PlacedShapes out;
  for (const CollisionShape& cs : robot_->collisionShapes()) {
    PlacedShape ps = placeShape(cs, base_in_world * poses[cs.link]);
    ps.parts = link_parts_[cs.link];
    out.push_back(ps);
  }
  return out;
}

}  // namespace collision
}  // namespace humanoid_mldof
