#include "humanoid_mldof/walking/sway.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/Core>

#include "humanoid_mldof/walking/multibody_zmp.h"

namespace humanoid_mldof {
namespace walking {

void SwayDeviation::max(const SwayDeviation& o) {
  lateral = std::max(lateral, o.lateral);
  fore_aft = std::max(fore_aft, o.fore_aft);
  yaw = std::max(yaw, o.yaw);
}

namespace {

// Pose at fraction t of the arc of the relative move g (exp(t log g) in SE(2)).
SolePose arcAt(const WalkCommand& g, double t) {
  const double th = g.dtheta;
  if (std::fabs(th) < 1e-12) return {t * g.dx, t * g.dy, 0.0};
  // g's translation = V(θ) v with V(θ) = [sinθ, -(1-cosθ); 1-cosθ, sinθ] / θ.
  const double a = std::sin(th) / th, b = (1.0 - std::cos(th)) / th;
  const double det = a * a + b * b;
  const double vx = (a * g.dx + b * g.dy) / det, vy = (-b * g.dx + a * g.dy) / det;
  const double p = t * th;
  const double at = std::sin(p) / th, bt = (1.0 - std::cos(p)) / th;
  return {at * vx - bt * vy, bt * vx + at * vy, p};
}


}  // namespace

std::vector<SolePose> plannedPath(const WalkCommands& commands, const SolePose& start_base,
                                  double step) {
  std::vector<SolePose> path{start_base};
  SolePose at = start_base;
  for (const WalkCommand& c : commands) {
    if (c.type != WalkCommand::Type::Move) continue;
    const double len = std::hypot(c.dx, c.dy);
    const int n = std::max(
        1, static_cast<int>(std::ceil(std::max(len / step, std::fabs(c.dtheta) / (M_PI / 180.0)))));
    for (int k = 1; k <= n; ++k) path.push_back(at.compose(arcAt(c, static_cast<double>(k) / n)));
    at = path.back();
  }
  return path;
}

SwayDeviation deviationFromPath(const std::vector<SolePose>& path, const SolePose& base,
                                double yaw_radius) {
  double best = std::numeric_limits<double>::infinity();
  SwayDeviation d;
  for (const SolePose& p : path) {
    const double dyaw = wrapAngle(base.yaw - p.yaw);
    const double ex = base.x - p.x, ey = base.y - p.y;
    const double cost = ex * ex + ey * ey + yaw_radius * yaw_radius * dyaw * dyaw;
    if (cost >= best) continue;
    best = cost;
    const double c = std::cos(p.yaw), s = std::sin(p.yaw);
    d.fore_aft = std::fabs(c * ex + s * ey);
    d.lateral = std::fabs(-s * ex + c * ey);
    d.yaw = std::fabs(dyaw);
  }
  return d;
}

SwayDeviation measureSway(const WalkMotion& motion, const WalkCommands& commands,
                          const SolePose& start_base, double yaw_radius) {
  const std::vector<SolePose> path = plannedPath(commands, start_base);
  SwayDeviation worst;
  for (const WalkFrame& f : motion.frames) {
    const Eigen::Vector3d x = f.base.linear().col(0);
    const SolePose base{f.base.translation().x(), f.base.translation().y(),
                        std::atan2(x.y(), x.x())};
    worst.max(deviationFromPath(path, base, yaw_radius));
  }
  return worst;
}

std::vector<std::pair<collision::MotionKind, std::vector<WalkCommands>>> swayMeasurementWalks() {
  using C = WalkCommand;
  using collision::MotionKind;
  constexpr double kDeg = M_PI / 180.0;
  return {
      {MotionKind::Forward, {{C::move(0.05, 0, 0)}, {C::move(0.2, 0, 0)}, {C::move(1.0, 0, 0)}}},
      {MotionKind::Backward, {{C::move(-0.05, 0, 0)}, {C::move(-0.3, 0, 0)}}},
      {MotionKind::Sideways,
       {{C::move(0, 0.05, 0)},
        {C::move(0, -0.05, 0)},
        {C::move(0, 0.3, 0)},
        {C::move(0, -0.6, 0)}}},
      {MotionKind::Turn,
       {{C::move(0, 0, 10 * kDeg)},
        {C::move(0, 0, -10 * kDeg)},
        {C::move(0, 0, 45 * kDeg)},
        {C::move(0, 0, -90 * kDeg)}}},
      {MotionKind::Waist, {{C::waist(-0.05)}, {C::waist(0.05)}}},
      {MotionKind::Any,
       {{C::move(0.05, 0, 0), C::move(0, 0.05, 0), C::move(0.05, 0, 0), C::move(0, -0.05, 0),
         C::move(0, 0, 10 * kDeg), C::move(0.05, 0, 0), C::move(0, 0, -10 * kDeg),
         C::move(0, 0.05, 0)},
        {C::move(0.6, 0.2, 30 * kDeg)},
        // The short walk's legs: long arcs that translate and turn, and moves flowing into turns.
        {C::move(1.0, 0.3, 60 * kDeg)},
        {C::move(1.5, -0.4, -90 * kDeg)},
        {C::move(0, 0, 45 * kDeg), C::move(1.0, 0, 0), C::move(0, 0, -60 * kDeg),
         C::move(0, -0.3, 0)},
        {C::move(0.5, 0, 0), C::move(0, 0.3, 0), C::move(0, 0, 45 * kDeg)},
        {C::move(0.3, 0, 0), C::waist(-0.1), C::move(0, 0.2, 0)}}},
  };
}

std::vector<double> swayMeasurementHeights(double nominal_waist) {
  return {0.39, 0.45, 0.52, 0.59, nominal_waist, 0.67};
}

WalkResult walkWithinWaistRange(const PatternGenerator& generator, WalkCommands* cmds,
                                const SolePose& start, double z) {
  double at = z;
  for (WalkCommand& c : *cmds) {
    if (c.type != WalkCommand::Type::WaistHeight) continue;
    if (at + c.dz < 0.39 || at + c.dz > 0.67) c.dz = -c.dz;
    at += c.dz;
  }
  return generator.walk(*cmds, start, z);
}

SwayDeviation measureKind(const PatternGenerator& generator, const std::vector<WalkCommands>& walks,
                          double z, double* min_zmp_margin) {
  SwayDeviation worst;
  if (min_zmp_margin) *min_zmp_margin = std::numeric_limits<double>::infinity();
  for (WalkCommands cmds : walks) {
    const SolePose start{0.0, 0.0, 0.0};
    const WalkResult r = walkWithinWaistRange(generator, &cmds, start, z);
    worst.max(measureSway(r.motion, cmds, start));
    if (min_zmp_margin)
      *min_zmp_margin = std::min(*min_zmp_margin, minZmpSupportMargin(generator.model(), r.motion));
  }
  return worst;
}

std::vector<CheckedPoint> checkedPath(const WalkCommands& commands, const SolePose& start_base,
                                      const common::StepLimits& limits, double step) {
  using collision::MotionKind;
  std::vector<CheckedPoint> path{{start_base, MotionKind::Waist}};
  SolePose at = start_base;
  MotionKind previous = MotionKind::Waist;
  for (const WalkCommand& c : commands) {
    if (c.type != WalkCommand::Type::Move) {
      previous = MotionKind::Waist;  // walking stops for a waist change or a joint motion
      continue;
    }
    const MotionKind kind = collision::motionKindOf(c.dx, c.dy, c.dtheta);
    const double f = collision::transitionFraction(c.dx, c.dy, c.dtheta, limits);
    const MotionKind during = collision::combine(previous, kind);
    const MotionKind after = collision::kindAfterTransition(previous, kind);
    const double len = std::hypot(c.dx, c.dy);
    const int n = std::max(
        1, static_cast<int>(std::ceil(std::max(len / step, std::fabs(c.dtheta) / (M_PI / 180.0)))));
    // The move's start is checked with its first kind too (the previous leg's end is the same
    // pose).
    path.push_back({at, during});
    for (int k = 1; k <= n; ++k) {
      const double t = static_cast<double>(k) / n;
      path.push_back({at.compose(arcAt(c, t)), t <= f ? during : after});
    }
    at = path.back().pose;
    previous = kind;
  }
  return path;
}

KindSway measureByCheckedKind(const WalkMotion& motion, const WalkCommands& commands,
                              const SolePose& start_base, const common::StepLimits& limits,
                              const collision::SwayMargins& margins, double yaw_radius) {
  const std::vector<CheckedPoint> checked = checkedPath(commands, start_base, limits);
  std::vector<SolePose> path;
  std::vector<collision::MotionKind> label;
  for (const CheckedPoint& p : checked) {
    path.push_back(p.pose);
    label.push_back(p.kind);
  }
  KindSway out;
  for (const WalkFrame& fr : motion.frames) {
    const Eigen::Vector3d x = fr.base.linear().col(0);
    const SolePose base{fr.base.translation().x(), fr.base.translation().y(),
                        std::atan2(x.y(), x.x())};
    // The nearest point whose kind's margins hold the frame, else the nearest one (uncovered).
    double best = std::numeric_limits<double>::infinity(), best_any = best;
    std::size_t covered = path.size(), nearest = 0;
    SwayDeviation d_covered, d_nearest;
    for (std::size_t i = 0; i < path.size(); ++i) {
      const double dyaw = wrapAngle(base.yaw - path[i].yaw);
      const double ex = base.x - path[i].x, ey = base.y - path[i].y;
      const double cost = ex * ex + ey * ey + yaw_radius * yaw_radius * dyaw * dyaw;
      if (cost >= best && cost >= best_any) continue;
      const double c = std::cos(path[i].yaw), s = std::sin(path[i].yaw);
      const SwayDeviation d{std::fabs(-s * ex + c * ey), std::fabs(c * ex + s * ey),
                            std::fabs(dyaw)};
      if (cost < best_any) {
        best_any = cost;
        nearest = i;
        d_nearest = d;
      }
      const collision::Sway& m = margins[label[i]];
      if (cost < best && d.lateral <= m.lateral && d.fore_aft <= m.fore_aft && d.yaw <= m.yaw) {
        best = cost;
        covered = i;
        d_covered = d;
      }
    }
    if (covered < path.size()) {
      out.kind[static_cast<int>(label[covered])].max(d_covered);
    } else {
      ++out.uncovered;
      out.worst_uncovered.max(d_nearest);
      out.kind[static_cast<int>(label[nearest])].max(d_nearest);
    }
  }
  return out;
}

std::vector<WalkCommands> swayTransitionWalks() {
  using C = WalkCommand;
  constexpr double kDeg = M_PI / 180.0;
  return {
      {C::move(0, 0, 45 * kDeg), C::move(1.0, 0, 0)},
      {C::move(0, 0, -135 * kDeg), C::move(0.6, 0, 0), C::move(0, 0, 90 * kDeg)},
      {C::move(0, 0.3, 0), C::move(1.0, 0, 0), C::move(0, -0.4, 0)},
      {C::move(0.6, 0, 0), C::move(0, 0.8, 0), C::move(0.5, 0, 0)},
      {C::move(0, 0, 60 * kDeg), C::move(0, -0.5, 0), C::move(0, 0, -30 * kDeg)},
      {C::move(0, 0, -30 * kDeg), C::move(-0.3, 0, 0), C::move(0.4, 0, 0)},
      {C::move(0.6, 0.2, 30 * kDeg), C::move(0.8, 0, 0), C::move(1.0, -0.3, -60 * kDeg),
       C::move(0, 0.4, 0)},
      {C::move(0.05, 0, 0), C::move(0, 0, 10 * kDeg), C::move(0.45, 0, 0),
       C::move(0, 0.05, 0), C::move(0, 0.3, 0)},
      {C::move(0.3, 0, 0), C::waist(-0.1), C::move(0, 0, 90 * kDeg), C::move(0.6, 0, 0)},
  };
}

KindSway measureTransitions(const PatternGenerator& generator,
                            const std::vector<WalkCommands>& walks, double z,
                            const collision::SwayMargins& margins) {
  KindSway worst;
  for (WalkCommands cmds : walks) {
    const SolePose start{0.0, 0.0, 0.0};
    const WalkResult r = walkWithinWaistRange(generator, &cmds, start, z);
    const KindSway k = measureByCheckedKind(r.motion, cmds, start, generator.config(), margins);
    for (int i = 0; i < collision::kNumMotionKinds; ++i) worst.kind[i].max(k.kind[i]);
    worst.uncovered += k.uncovered;
    worst.worst_uncovered.max(k.worst_uncovered);
  }
  return worst;
}

}  // namespace walking
}  // namespace humanoid_mldof
