#include "humanoid_mldof/walking/multibody_zmp.h"

#include <algorithm>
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

std::vector<Eigen::Vector2d> multibodyZmp(const model::RobotModel& model,
                                          const std::vector<model::LinkPoses>& poses, double dt,
                                          bool angular_momentum) {
  if (!(dt > 0.0)) throw WalkingError("multibodyZmp: dt must be positive");
  const std::size_t n = poses.size();
  const auto& links = model.links();
  std::vector<Eigen::Vector2d> zmp(n, Eigen::Vector2d::Zero());
  if (n == 0) return zmp;
  for (const auto& p : poses)
    if (p.size() != links.size())
      throw WalkingError("multibodyZmp: every tick needs " + std::to_string(links.size()) +
                         " link poses");
  // Neighbouring tick indices, one-sided at the ends.
  auto prev = [](std::size_t k) { return k == 0 ? 0 : k - 1; };
  auto next = [n](std::size_t k) { return k + 1 >= n ? n - 1 : k + 1; };
  auto com = [&](std::size_t k, std::size_t i) -> Eigen::Vector3d {
    return poses[k][i] * links[i].com;
  };
  // Angular momentum of each link about its own CoM, per tick (odom axes).
  std::vector<Eigen::Vector3d> h;
  if (angular_momentum) {
    h.assign(n * links.size(), Eigen::Vector3d::Zero());
    for (std::size_t k = 0; k < n; ++k) {
      const std::size_t a = prev(k), b = next(k);
      if (a == b) continue;
      const double span = dt * static_cast<double>(b - a);
      for (std::size_t i = 0; i < links.size(); ++i) {
        if (links[i].mass <= 0.0) continue;
        const Eigen::Matrix3d dr = poses[b][i].linear() * poses[a][i].linear().transpose();
        const Eigen::AngleAxisd aa(dr);
        const Eigen::Vector3d w = aa.angle() * aa.axis() / span;
        const Eigen::Matrix3d& r = poses[k][i].linear();
        h[k * links.size() + i] = r * links[i].inertia * r.transpose() * w;
      }
    }
  }
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t a = prev(k), b = next(k);
    double den = 0.0, num_x = 0.0, num_y = 0.0;
    for (std::size_t i = 0; i < links.size(); ++i) {
      const double m = links[i].mass;
      if (m <= 0.0) continue;
      const Eigen::Vector3d c = com(k, i);
      Eigen::Vector3d acc = Eigen::Vector3d::Zero();
      if (k > 0 && k + 1 < n) acc = (com(k + 1, i) - 2.0 * c + com(k - 1, i)) / (dt * dt);
      den += m * (acc.z() + kGravity);
      num_x += m * ((acc.z() + kGravity) * c.x() - acc.x() * c.z());
      num_y += m * ((acc.z() + kGravity) * c.y() - acc.y() * c.z());
      if (angular_momentum && a != b) {
        const Eigen::Vector3d hd =
            (h[b * links.size() + i] - h[a * links.size() + i]) / (dt * static_cast<double>(b - a));
        num_x -= hd.y();
        num_y += hd.x();
      }
    }
    zmp[k] = Eigen::Vector2d(num_x / den, num_y / den);
  }
  return zmp;
}

std::vector<Eigen::Vector2d> multibodyZmp(const model::RobotModel& model, const WalkMotion& motion,
                                          bool angular_momentum) {
  std::vector<model::LinkPoses> poses(motion.frames.size());
  for (std::size_t k = 0; k < motion.frames.size(); ++k) {
    poses[k] = model.forwardKinematics(motion.jointPositions(k));
    for (auto& p : poses[k]) p = motion.frames[k].base * p;
  }
  return multibodyZmp(model, poses, motion.dt, angular_momentum);
}

}  // namespace walking
}  // namespace humanoid_mldof
