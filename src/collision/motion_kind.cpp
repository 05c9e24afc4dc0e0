#include "humanoid_mldof/collision/motion_kind.h"

#include <algorithm>
#include <cmath>

#include "humanoid_mldof/collision/collision_error.h"

namespace humanoid_mldof {
namespace collision {

std::string toString(MotionKind kind) {
  switch (kind) {
    case MotionKind::Any:
      return "any";
    case MotionKind::Forward:
      return "forward";
    case MotionKind::Backward:
      return "backward";
    case MotionKind::Sideways:
      return "sideways";
    case MotionKind::Turn:
      return "turn";
    case MotionKind::Waist:
      return "waist";
  }
  return "?";
}

MotionKind motionKindFromName(const std::string& name) {
  for (MotionKind k : kAllMotionKinds)
    if (toString(k) == name) return k;
  throw CollisionError("unknown motion kind '" + name +
                       "' (expected any, forward, backward, sideways, turn or waist)");
}

MotionKind motionKindOf(double dx, double dy, double dtheta, double dz) {
  // Rounding of composed poses is no motion (a move computed from two states is never exact).
  constexpr double kEps = 1e-9;
  const bool x = std::abs(dx) > kEps, y = std::abs(dy) > kEps, t = std::abs(dtheta) > kEps;
  if (!x && !y && !t) return MotionKind::Waist;  // a waist change, or standing
  if (dz != 0.0) return MotionKind::Any;         // a waist change and a move in one input
  if (x && !y && !t) return dx > 0.0 ? MotionKind::Forward : MotionKind::Backward;
  if (y && !x && !t) return MotionKind::Sideways;
  if (t && !x && !y) return MotionKind::Turn;
  return MotionKind::Any;
}

MotionKind combine(MotionKind previous, MotionKind next) {
  if (previous == next) return next;
  if (previous == MotionKind::Waist) return next;
  if (next == MotionKind::Waist) return previous;
  return MotionKind::Any;
}

int subMovesLowerBound(double dx, double dy, double dtheta, const common::StepLimits& limits) {
  // Slightly generous limits: a sub-move exactly at a limit is one sub-move.
  constexpr double kTol = 1e-9;
  const double x = dx >= 0.0 ? dx / limits.max_forward : -dx / limits.max_backward;
  const double n =
      std::max({x, std::abs(dy) / limits.max_lateral, std::abs(dtheta) / limits.max_turn});
  return std::max(1, static_cast<int>(std::ceil(n - kTol)));
}

double transitionFraction(double dx, double dy, double dtheta, const common::StepLimits& limits) {
  if (motionKindOf(dx, dy, dtheta) == MotionKind::Any) return 1.0;
  return std::min(
      1.0, static_cast<double>(kTransitionSubMoves) / subMovesLowerBound(dx, dy, dtheta, limits));
}

MotionKind kindAfterTransition(MotionKind previous, MotionKind next) {
  const MotionKind c = combine(previous, next);
  return c == MotionKind::Any ? next : c;
}

}  // namespace collision
}  // namespace humanoid_mldof
