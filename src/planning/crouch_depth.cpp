#include "humanoid_mldof/planning/crouch_depth.h"

#include <algorithm>
#include <cmath>

#include "humanoid_mldof/collision/motion_kind.h"
#include "humanoid_mldof/planning/waist_ramp.h"
#include "humanoid_mldof/planning/walk_memo.h"

namespace humanoid_mldof {
namespace planning {

using collision::MotionKind;

namespace {

constexpr double kTol = 1e-9;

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

namespace {

std::vector<PathState> crouchedChanges(const PlanningContext& ctx,
                                       const std::vector<PathState>& path,
                                       const ShortWalkLimits& limits);

int standingWaistChanges(const std::vector<PathState>& p) {
  int n = 0;
  for (std::size_t i = 1; i < p.size(); ++i)
    n += samePose(p[i - 1], p[i]) && std::fabs(p[i].z - p[i - 1].z) > kTol;
  return n;
}

}  // namespace

std::vector<PathState> profiledCrouch(const PlanningContext& ctx,
                                      const std::vector<PathState>& path,
                                      const ShortWalkLimits& limits, int* profiled) {
  constexpr double kMinLength = 1.5;  // [m] a leg shorter passes one obstacle at most
  constexpr double kPiece = 0.25;     // [m]
  const double nominal = ctx.nominal_waist_height;
  std::vector<PathState> out;
  int count = 0;
  std::size_t i = 0;
  while (i < path.size()) {
    // (P0, nominal) -> (P0, z) -> (P1, z) -> (P1, nominal): one lowered leg.
    const bool one_leg =
        i + 3 < path.size() && path[i].z >= nominal - kTol && path[i + 1].z < nominal - kTol &&
        samePose(path[i], path[i + 1]) && std::fabs(path[i + 2].z - path[i + 1].z) < kTol &&
        !samePose(path[i + 1], path[i + 2]) && samePose(path[i + 2], path[i + 3]) &&
        path[i + 3].z >= nominal - kTol && path[i].joints == path[i + 1].joints &&
        path[i + 1].joints == path[i + 2].joints && path[i + 2].joints == path[i + 3].joints;
    const double length =
        one_leg ? std::hypot(path[i + 2].x - path[i + 1].x, path[i + 2].y - path[i + 1].y) : 0.0;
    if (!one_leg || length < kMinLength) {
      out.push_back(path[i++]);
      continue;
    }
    const double z = path[i + 1].z;
    const GlobalState g0 = toGlobalState(path[i + 1]), g1 = toGlobalState(path[i + 2]);
    const MotionKind kind = PlanningContext::moveKind(g0, g1);
    const int n = static_cast<int>(std::ceil(length / kPiece - 1e-9));
    const int top = static_cast<int>(std::ceil((nominal - z) / kCrouchGrid - 1e-6)) - 1;
    auto pieceFreeAt = [&](int k, int j) {
      GlobalState a = arcState(g0, g1, static_cast<double>(k) / n);
      GlobalState b = arcState(g0, g1, static_cast<double>(k + 1) / n);
      a[kDofZ] = b[kDofZ] = z + j * kCrouchGrid;
      return walkLegFree(ctx, k == 0 ? MotionKind::Waist : kind, a, b, limits);
    };
    // The pieces blocked at the top height first: a profile needs two runs of them (groups,
    // below), else the leg stays as it is and their depths are not needed.
    std::vector<char> top_free(static_cast<std::size_t>(n));
    int runs = 0;
    for (int k = 0; k < n; ++k) {
      top_free[static_cast<std::size_t>(k)] = pieceFreeAt(k, top);
      runs += !top_free[static_cast<std::size_t>(k)] &&
              (k == 0 || top_free[static_cast<std::size_t>(k - 1)]);
    }
    if (runs < 2) {
      out.push_back(path[i++]);
      continue;
    }
    // Per piece of the leg, the highest grid height it is free at (bisection as above).
    std::vector<int> h(static_cast<std::size_t>(n));
    for (int k = 0; k < n; ++k) {
      int lo = 0, hi = top + 1;
      if (top_free[static_cast<std::size_t>(k)]) lo = top;
      while (hi - lo > 1) {
        const int mid = lo + (hi - lo) / 2;
        (pieceFreeAt(k, mid) ? lo : hi) = mid;
      }
      h[static_cast<std::size_t>(k)] = lo;
    }
    // Groups: runs of pieces blocked at the top height, each at its lowest; a free run between
    // two groups goes with the shallower one (the change at the deeper one's edge), the free
    // pieces before the first and after the last with them.
    std::vector<int> group(static_cast<std::size_t>(n), -1);
    std::vector<int> depth;
    for (int k = 0; k < n; ++k) {
      if (h[static_cast<std::size_t>(k)] >= top) continue;
      if (k == 0 || group[static_cast<std::size_t>(k - 1)] < 0) depth.push_back(top);
      group[static_cast<std::size_t>(k)] = static_cast<int>(depth.size()) - 1;
      depth.back() = std::min(depth.back(), h[static_cast<std::size_t>(k)]);
    }
    if (depth.size() < 2) {
      out.push_back(path[i++]);
      continue;
    }
    std::vector<int> height(static_cast<std::size_t>(n));
    for (int k = 0; k < n; ++k) {
      const int g = group[static_cast<std::size_t>(k)];
      if (g >= 0) {
        height[static_cast<std::size_t>(k)] = depth[static_cast<std::size_t>(g)];
        continue;
      }
      int prev = -1, next = -1;
      for (int j = k - 1; j >= 0 && prev < 0; --j) prev = group[static_cast<std::size_t>(j)];
      for (int j = k + 1; j < n && next < 0; ++j) next = group[static_cast<std::size_t>(j)];
      const int hp = prev >= 0 ? depth[static_cast<std::size_t>(prev)] : -1;
      const int hn = next >= 0 ? depth[static_cast<std::size_t>(next)] : -1;
      height[static_cast<std::size_t>(k)] = std::max(hp, hn);
    }
    // The leg as segments at their heights, standing changes between them (walkWaistChanges
    // then walks what fits as ramps).
    std::vector<PathState> r = {path[i]};
    auto state = [&](int k, int j) {
      const GlobalState g = arcState(g0, g1, static_cast<double>(k) / n);
      PathState p = path[i + 1];
      p.x = g[kDofX];
      p.y = g[kDofY];
      p.theta = g[kDofTheta];
      p.z = z + j * kCrouchGrid;
      return p;
    };
    r.push_back(state(0, height[0]));
    for (int k = 1; k < n; ++k)
      if (height[static_cast<std::size_t>(k)] != height[static_cast<std::size_t>(k - 1)]) {
        r.push_back(state(k, height[static_cast<std::size_t>(k - 1)]));
        r.push_back(state(k, height[static_cast<std::size_t>(k)]));
      }
    PathState end = path[i + 2];
    end.z = z + height.back() * kCrouchGrid;
    r.push_back(end);
    r.push_back(path[i + 3]);
    if (!crouchStretchFree(ctx, r, 0, r.size() - 1, limits)) {
      out.push_back(path[i++]);
      continue;
    }
    out.insert(out.end(), r.begin(), r.end() - 1);  // path[i + 3] comes next
    i += 3;
    ++count;
  }
  if (profiled) *profiled = count;
  return out;
}

std::vector<PathState> walkCrouchedWaistChanges(const PlanningContext& ctx,
                                                const std::vector<PathState>& path,
                                                const ShortWalkLimits& limits) {
  // approachGoal finishes its candidates so, and plan() the one it keeps once more.
  WalkMemo* memo = walkMemo(ctx, limits);
  if (memo)
    if (const WalkMemo::PathResult* r = WalkMemo::find(memo->crouched_changes, path)) return r->out;
  std::vector<PathState> out = crouchedChanges(ctx, path, limits);
  if (memo) memo->crouched_changes.push_back({path, out, 0});
  return out;
}

namespace {

std::vector<PathState> crouchedChanges(const PlanningContext& ctx,
                                       const std::vector<PathState>& path,
                                       const ShortWalkLimits& limits) {
  int profiled = 0;
  const std::vector<PathState> profile = profiledCrouch(ctx, path, limits, &profiled);
  if (profiled == 0) return walkWaistChanges(ctx, path, limits);
  std::vector<PathState> alt = walkWaistChanges(ctx, profile, limits);
  // The profile is kept unless the uniform depth's walk stands for fewer changes: none can
  // when the profile's stands for none.
  const int alt_changes = standingWaistChanges(alt);
  if (alt_changes == 0) return alt;
  std::vector<PathState> walked = walkWaistChanges(ctx, path, limits);
  return alt_changes <= standingWaistChanges(walked) ? alt : walked;
}

}  // namespace

}  // namespace planning
}  // namespace humanoid_mldof
