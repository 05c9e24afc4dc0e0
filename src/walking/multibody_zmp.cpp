#include "humanoid_mldof/walking/multibody_zmp.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <string>

#include "humanoid_mldof/walking/walking_error.h"

namespace humanoid_mldof {
namespace walking {
namespace {

double cross(const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  return a.x() * b.y() - a.y() * b.x();
}

double segmentDistance(const Eigen::Vector2d& p, const Eigen::Vector2d& a,
                       const Eigen::Vector2d& b) {
  const Eigen::Vector2d ab = b - a;
  const double len2 = ab.squaredNorm();
  double s = len2 > 0.0 ? (p - a).dot(ab) / len2 : 0.0;
  s = std::clamp(s, 0.0, 1.0);
  return (a + s * ab - p).norm();
}

}  // namespace

double SupportPolygon::signedMargin(const Eigen::Vector2d& p) const {
  const std::size_t n = vertices.size();
  if (n < 3) throw WalkingError("SupportPolygon::signedMargin: polygon has fewer than 3 vertices");
  double inside = std::numeric_limits<double>::infinity();
  double outside = std::numeric_limits<double>::infinity();
  bool is_inside = true;
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector2d& a = vertices[i];
    const Eigen::Vector2d& b = vertices[(i + 1) % n];
    const Eigen::Vector2d e = b - a;
    const double d = cross(e, p - a) / e.norm();  // > 0 on the inner (left) side of a CCW edge
    if (d < 0.0) is_inside = false;
    inside = std::min(inside, d);
    outside = std::min(outside, segmentDistance(p, a, b));
  }
  return is_inside ? inside : -outside;
}

std::vector<Eigen::Vector2d> convexHull(std::vector<Eigen::Vector2d> pts) {
  // Andrew's monotone chain.
  std::sort(pts.begin(), pts.end(), [](const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y());
  });
  const std::size_t n = pts.size();
  std::vector<Eigen::Vector2d> hull(2 * n + 1);
  std::size_t k = 0;
  for (std::size_t i = 0; i < n; ++i) {
    while (k >= 2 && cross(hull[k - 1] - hull[k - 2], pts[i] - hull[k - 2]) <= 0.0) --k;
    hull[k++] = pts[i];
  }
  for (std::size_t i = n - 1, t = k + 1; i-- > 0;) {
    while (k >= t && cross(hull[k - 1] - hull[k - 2], pts[i] - hull[k - 2]) <= 0.0) --k;
    hull[k++] = pts[i];
  }
  if (k > 0) --k;  // the last point repeats the first
  hull.resize(k);
  if (hull.size() < 3)
    throw WalkingError("convexHull: need at least 3 non-collinear points, got " +
                       std::to_string(n) + " points spanning " + std::to_string(hull.size()));
  return hull;
}

std::vector<Eigen::Vector2d> soleCorners(const Eigen::Isometry3d& sole, double length,
                                         double width) {
  std::vector<Eigen::Vector2d> c;
  c.reserve(4);
  for (const auto& s : {Eigen::Vector2d(1, 1), Eigen::Vector2d(-1, 1), Eigen::Vector2d(-1, -1),
                        Eigen::Vector2d(1, -1)}) {
    const Eigen::Vector3d p = sole * Eigen::Vector3d(0.5 * length * s.x(), 0.5 * width * s.y(), 0);
    c.emplace_back(p.x(), p.y());
  }
  return c;
}

SupportPolygon supportPolygon(Support support, const Eigen::Isometry3d& l_sole,
                              const Eigen::Isometry3d& r_sole, const model::RobotModel& model) {
  const model::LegGeometry& gl = model.legGeometry(model::Side::Left);
  const model::LegGeometry& gr = model.legGeometry(model::Side::Right);
  std::vector<Eigen::Vector2d> pts;
  if (support != Support::Right) {  // left supports in Left and Double
    const auto c = soleCorners(l_sole, gl.sole_length, gl.sole_width);
    pts.insert(pts.end(), c.begin(), c.end());
  }
  if (support != Support::Left) {
    const auto c = soleCorners(r_sole, gr.sole_length, gr.sole_width);
    pts.insert(pts.end(), c.begin(), c.end());
  }
  return SupportPolygon{convexHull(std::move(pts))};
}

namespace {

// One pass over the ticks with a window of link poses k-1 .. k+2 (poses(j) is called for j in
// that window only, so a caller can compute them on the fly) and of link angular momenta.
template <typename PoseFn>
std::vector<Eigen::Vector2d> zmpPass(const model::RobotModel& model, std::size_t n, double dt,
                                     bool angular_momentum, PoseFn&& poses) {
  const auto& links = model.links();
  const std::size_t nl = links.size();
  std::vector<Eigen::Vector2d> zmp(n, Eigen::Vector2d::Zero());
  if (n == 0) return zmp;
  auto prev = [](std::size_t k) { return k == 0 ? 0 : k - 1; };
  auto next = [n](std::size_t k) { return k + 1 >= n ? n - 1 : k + 1; };
  // Angular momentum of each link about its own CoM at tick j (odom axes), ring of 3 ticks.
  std::vector<Eigen::Vector3d> h(3 * nl, Eigen::Vector3d::Zero());
  std::array<long, 3> h_tick{-1, -1, -1};
  auto momentum = [&](std::size_t j) -> const Eigen::Vector3d* {
    Eigen::Vector3d* slot = &h[(j % 3) * nl];
    if (h_tick[j % 3] == static_cast<long>(j)) return slot;
    h_tick[j % 3] = static_cast<long>(j);
    const std::size_t a = prev(j), b = next(j);
    const model::LinkPoses& pa = poses(a);
    const model::LinkPoses& pb = poses(b);
    const model::LinkPoses& pj = poses(j);
    for (std::size_t i = 0; i < nl; ++i) {
      slot[i].setZero();
      if (a == b || links[i].mass <= 0.0) continue;
      const Eigen::AngleAxisd aa(pb[i].linear() * pa[i].linear().transpose());
      const Eigen::Vector3d w = aa.angle() * aa.axis() / (dt * static_cast<double>(b - a));
      const Eigen::Matrix3d& r = pj[i].linear();
      slot[i] = r * links[i].inertia * r.transpose() * w;
    }
    return slot;
  };
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t a = prev(k), b = next(k);
    const Eigen::Vector3d* ha = nullptr;
    const Eigen::Vector3d* hb = nullptr;
    if (angular_momentum && a != b) {
      ha = momentum(a);
      hb = momentum(b);
    }
    const model::LinkPoses& p0 = poses(a);
    const model::LinkPoses& p1 = poses(k);
    const model::LinkPoses& p2 = poses(b);
    double den = 0.0, num_x = 0.0, num_y = 0.0;
    for (std::size_t i = 0; i < nl; ++i) {
      const double m = links[i].mass;
      if (m <= 0.0) continue;
      const Eigen::Vector3d c = p1[i] * links[i].com;
      Eigen::Vector3d acc = Eigen::Vector3d::Zero();
      if (k > 0 && k + 1 < n)
        acc = (p2[i] * links[i].com - 2.0 * c + p0[i] * links[i].com) / (dt * dt);
      den += m * (acc.z() + kGravity);
      num_x += m * ((acc.z() + kGravity) * c.x() - acc.x() * c.z());
      num_y += m * ((acc.z() + kGravity) * c.y() - acc.y() * c.z());
      if (ha) {
        const Eigen::Vector3d hd = (hb[i] - ha[i]) / (dt * static_cast<double>(b - a));
        num_x -= hd.y();
        num_y += hd.x();
      }
    }
    zmp[k] = Eigen::Vector2d(num_x / den, num_y / den);
  }
  return zmp;
}

}  // namespace

std::vector<Eigen::Vector2d> multibodyZmp(const model::RobotModel& model,
                                          const std::vector<model::LinkPoses>& poses, double dt,
                                          bool angular_momentum) {
  if (!(dt > 0.0)) throw WalkingError("multibodyZmp: dt must be positive");
  for (const auto& p : poses)
    if (p.size() != model.links().size())
      throw WalkingError("multibodyZmp: every tick needs " + std::to_string(model.links().size()) +
                         " link poses");
  return zmpPass(model, poses.size(), dt, angular_momentum,
                 [&](std::size_t j) -> const model::LinkPoses& { return poses[j]; });
}

std::vector<Eigen::Vector2d> multibodyZmp(const model::RobotModel& model, const WalkMotion& motion,
                                          bool angular_momentum) {
  return multibodyZmpFrom(model, motion, 0, angular_momentum);
}

std::vector<Eigen::Vector2d> multibodyZmpFrom(const model::RobotModel& model,
                                              const WalkMotion& motion, std::size_t first,
                                              bool angular_momentum) {
  if (!(motion.dt > 0.0)) throw WalkingError("multibodyZmp: dt must be positive");
  const std::size_t n = motion.frames.size();
  if (first > n)
    throw WalkingError("multibodyZmp: frame " + std::to_string(first) + " of a motion of " +
                       std::to_string(n) + " frames");
  // The pass over frames w0 .. n-1 treats w0 as the motion's first frame; from its third frame
  // on (acceleration: one neighbour, angular-momentum rate: two) it equals the whole pass.
  const std::size_t w0 = first >= 3 ? first - 3 : 0;
  // Forward kinematics on demand into a ring of 4 ticks (the pass's window), not the whole
  // motion's link poses (tens of MB for a long walk).
  std::array<model::LinkPoses, 4> ring;
  std::array<long, 4> ring_tick{-1, -1, -1, -1};
  std::vector<Eigen::Vector2d> zmp = zmpPass(
      model, n - w0, motion.dt, angular_momentum, [&](std::size_t i) -> const model::LinkPoses& {
        const std::size_t j = i + w0;
        model::LinkPoses& slot = ring[j % 4];
        if (ring_tick[j % 4] != static_cast<long>(j)) {
          ring_tick[j % 4] = static_cast<long>(j);
          slot = model.forwardKinematics(motion.jointPositions(j));
          for (auto& p : slot) p = motion.frames[j].base * p;
        }
        return slot;
      });
  zmp.erase(zmp.begin(), zmp.begin() + static_cast<std::ptrdiff_t>(first - w0));
  return zmp;
}

double minZmpSupportMargin(const model::RobotModel& model, const WalkMotion& motion,
                           std::size_t from, std::size_t end) {
  const std::vector<Eigen::Vector2d> zmp = multibodyZmpFrom(model, motion, from);
  double worst = std::numeric_limits<double>::infinity();
  for (std::size_t k = from; k < end && k < motion.size(); ++k) {
    const WalkFrame& f = motion.frames[k];
    worst = std::min(
        worst, supportPolygon(f.support, f.l_sole, f.r_sole, model).signedMargin(zmp[k - from]));
  }
  return worst;
}

}  // namespace walking
}  // namespace humanoid_mldof
