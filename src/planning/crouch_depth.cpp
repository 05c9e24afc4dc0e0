#include "humanoid_mldof/planning/crouch_depth.h"

#include <algorithm>
#include <cmath>

#include "humanoid_mldof/collision/motion_kind.h"

namespace humanoid_mldof {
namespace planning {

using collision::MotionKind;

namespace {

constexpr double kTol = 1e-9;

bool samePose(const PathState& a, const PathState& b) {
  return std::hypot(a.x - b.x, a.y - b.y) < kTol && std::fabs(wrapAngle(a.theta - b.theta)) < kTol;
}

// path[first..last] at waist height z over [a, b] (the stretch), the standing changes that no
// longer change anything dropped.
std::vector<PathState> raisedRange(const std::vector<PathState>& path, std::size_t first,
                                   std::size_t last, std::size_t a, std::size_t b, double z) {
  std::vector<PathState> out;
  for (std::size_t i = first; i <= last; ++i) {
    PathState p = path[i];
    if (i >= a && i <= b) p.z = z;
    if (!out.empty() && samePose(out.back(), p) && std::fabs(out.back().z - p.z) < kTol) continue;
    out.push_back(std::move(p));
  }
  return out;
}

}  // namespace

bool crouchStretchFree(const PlanningContext& ctx, const std::vector<PathState>& path,
                       std::size_t first, std::size_t last, const ShortWalkLimits& limits) {
  MotionKind before = MotionKind::Waist;  // the range starts standing
  // The moves first: under the obstacle a too high stretch fails there, with few checks.
  for (std::size_t i = first + 1; i <= last; ++i) {
    if (samePose(path[i - 1], path[i])) {
      before = MotionKind::Waist;  // walking stopped for the change
      continue;
    }
    const GlobalState a = toGlobalState(path[i - 1]), b = toGlobalState(path[i]);
    if (!walkLegFree(ctx, before, a, b, limits)) return false;
    before = PlanningContext::moveKind(a, b);
  }
  for (std::size_t i = first + 1; i <= last; ++i)
    if (samePose(path[i - 1], path[i]) &&
        !ctx.motionFree(toGlobalState(path[i - 1]), toGlobalState(path[i]), MotionKind::Waist))
      return false;
  return true;
}

std::vector<PathState> shallowestCrouch(const PlanningContext& ctx,
                                        const std::vector<PathState>& path,
                                        const ShortWalkLimits& limits, int* raised) {
  const double nominal = ctx.nominal_waist_height;
  std::vector<PathState> out;
  out.reserve(path.size());
  int count = 0;
  std::size_t i = 0;
  while (i < path.size()) {
    if (path[i].z >= nominal - kTol || i == 0) {
      out.push_back(path[i++]);
      continue;
    }
    // The stretch [a, b] below nominal, between the standing states a - 1 and b + 1.
    const std::size_t a = i;
    std::size_t b = a;
    while (b + 1 < path.size() && path[b + 1].z < nominal - kTol) ++b;
    i = b + 1;
    auto keep = [&] { out.insert(out.end(), path.begin() + a, path.begin() + b + 1); };
    if (b + 1 >= path.size() || path[a - 1].z < nominal - kTol) {  // a peer's walk may: kept
      keep();
      continue;
    }
    // Entered and left standing, every motion inside a move at one height or a standing waist
    // change, the joints unchanged throughout (a joint motion's order with the waist is kept).
    bool plain = samePose(path[a - 1], path[a]) && samePose(path[b], path[b + 1]);
    double z_max = path[a].z;
    bool uniform = true;
    for (std::size_t k = a - 1; plain && k <= b + 1; ++k) {
      plain = path[k].joints == path[a].joints;
      if (k > a && k <= b + 1)
        plain = plain &&
                (samePose(path[k - 1], path[k]) || std::fabs(path[k - 1].z - path[k].z) < kTol);
      if (k >= a && k <= b) {
        z_max = std::max(z_max, path[k].z);
        uniform = uniform && std::fabs(path[k].z - path[a].z) < kTol;
      }
    }
    if (!plain) {
      keep();
      continue;
    }
    auto height = [&](int k) { return z_max + k * kCrouchGrid; };
    auto freeAt = [&](int k) {
      const std::vector<PathState> r = raisedRange(path, a - 1, b + 1, a, b, height(k));
      return crouchStretchFree(ctx, r, 0, r.size() - 1, limits);
    };
    // Grid heights strictly below nominal: k = 1..top (k = 0: the stretch's highest height,
    // its current one when uniform, else every state of it raised to that).
    const int top = static_cast<int>(std::ceil((nominal - z_max) / kCrouchGrid - 1e-6)) - 1;
    int lo = 0, hi = top + 1;  // lo free, hi blocked (nominal: the reason the stretch is low)
    if (!uniform && !freeAt(0)) {
      keep();
      continue;
    }
    while (hi - lo > 1) {
      const int mid = lo + (hi - lo) / 2;
      (freeAt(mid) ? lo : hi) = mid;
    }
    if (lo == 0 && uniform) {
      keep();
      continue;
    }
    // The raised stretch, without its first standing state's duplicate (already in out).
    const std::vector<PathState> r = raisedRange(path, a - 1, b + 1, a, b, height(lo));
    out.insert(out.end(), r.begin() + 1, r.end() - 1);
    ++count;
  }
  if (raised) *raised = count;
  return out;
}

}  // namespace planning
}  // namespace humanoid_mldof
