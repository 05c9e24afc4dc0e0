#include "humanoid_mldof/planning/waist_ramp.h"

#include <algorithm>
#include <cmath>

#include "humanoid_mldof/collision/motion_kind.h"
#include "humanoid_mldof/planning/walk_memo.h"

namespace humanoid_mldof {
namespace planning {

using collision::MotionKind;

namespace {

// The previous kinds whose leg a->b checks the same parts as after `previous`
// (forEachWalkLegPart's during and after kinds), `previous` first.
int sameParts(MotionKind previous, const GlobalState& a, const GlobalState& b,
              MotionKind (&out)[collision::kNumMotionKinds]) {
  const MotionKind kind = PlanningContext::moveKind(a, b);
  const MotionKind during = collision::combine(previous, kind);
  const MotionKind after = collision::kindAfterTransition(previous, kind);
  int n = 0;
  out[n++] = previous;
  for (MotionKind k : collision::kAllMotionKinds)
    if (k != previous && collision::combine(k, kind) == during &&
        collision::kindAfterTransition(k, kind) == after)
      out[n++] = k;
  return n;
}

// The memo's answer for the leg under any of `kinds` (key: head[0] the kind, then head[1..]).
template <class Map>
const bool* knownUnder(const Map& map, const MotionKind* kinds, int n, BitsKey& key) {
  for (int i = 0; i < n; ++i) {
    key.v[0] = static_cast<double>(kinds[i]);
    const auto it = map.find(key);
    if (it != map.end()) return &it->second;
  }
  return nullptr;
}

}  // namespace

double estimatedStepsShared(WalkMemo* memo, const GlobalState& a, const GlobalState& b,
                            const ShortWalkLimits& limits, double slack) {
  if (!memo) return estimatedSteps(a, b, limits, slack);
  const StepsTable::Key key = {slack,    a[kDofX], a[kDofY],    a[kDofTheta],
                               b[kDofX], b[kDofY], b[kDofTheta]};
  if (const double* known = memo->steps.find(key)) return *known;
  const double steps = estimatedSteps(a, b, limits, slack);
  memo->steps.insert(key, steps);
  return steps;
}

double estimatedStepsShared(const PlanningContext& ctx, const GlobalState& a, const GlobalState& b,
                            const ShortWalkLimits& limits, double slack) {
  return estimatedStepsShared(walkMemo(ctx, limits), a, b, limits, slack);
}

double waistRampTime(double dz, const WaistRampTiming& t) {
  return common::quinticChangeTime(dz, t.waist_change_speed, t.min_waist_change_time);
}

namespace {

bool moves(const PathState& a, const PathState& b) { return !samePose(a, b); }

// rampLegFree without the memo.
bool rampFree(const PlanningContext& ctx, MotionKind previous, const GlobalState& a,
              const GlobalState& b, double z_lo, double z_hi, const ShortWalkLimits& limits);

// A standing change of the waist alone (same pose, same joints).
bool standingWaistChange(const PathState& a, const PathState& b) {
  return !moves(a, b) && std::fabs(b.z - a.z) > 1e-9 && a.joints == b.joints;
}

// A leg at one posture (the pose changes, waist and joints do not).
bool flatLeg(const PathState& a, const PathState& b) {
  return moves(a, b) && a.z == b.z && a.joints == b.joints;
}

// The ramp of the standing change p[i-1] -> p[i] on part of the low leg next to it: lowering,
// the head P -> M of p[i] -> p[i+1]; raising, the tail M -> P of p[i-2] -> p[i-1]. M is the
// arc's point after the fewest of the leg's sub-moves whose estimate takes the change's time
// (or one more); the rest of the leg is walked low from M (lowering) or up to M (raising).
bool splitRamp(const PlanningContext& ctx, const ShortWalkLimits& limits,
               const WaistRampTiming& timing, double slack, std::vector<PathState>& p,
               std::size_t i, bool lowering) {
  const double dz = p[i].z - p[i - 1].z;
  const double z_lo = std::min(p[i - 1].z, p[i].z), z_hi = std::max(p[i - 1].z, p[i].z);
  const PathState& from = lowering ? p[i] : p[i - 2];
  const PathState& to = lowering ? p[i + 1] : p[i - 1];
  const GlobalState a = toGlobalState(from), b = toGlobalState(to);
  WalkMemo* const memo = walkMemo(ctx, limits);
  const int subs =
      static_cast<int>(std::lround(estimatedStepsShared(memo, a, b, limits, slack))) - 1;
  const double need = waistRampTime(dz, timing);
  int tried = 0;
  for (int k = 1; k <= subs && tried < 2; ++k) {
    const double f = lowering ? static_cast<double>(k) / subs : 1.0 - static_cast<double>(k) / subs;
    const GlobalState m = arcState(a, b, f);
    const GlobalState& r0 = lowering ? a : m;
    const GlobalState& r1 = lowering ? m : b;
    if ((estimatedStepsShared(memo, r0, r1, limits, slack) - 1.0) * timing.step_period <
        need - 1e-9)
      continue;
    ++tried;
    const MotionKind kind = PlanningContext::moveKind(a, b);
    if (lowering) {
      // P (high) -> M ramp, flowing from the leg into P; then M -> end low, flowing from it.
      if (!rampLegFree(ctx, kindInto(p, i - 1), r0, r1, z_lo, z_hi, limits)) continue;
      if (k < subs && !walkLegFree(ctx, kind, m, b, limits)) continue;
    } else {
      // start -> M low; M -> P ramp; the leg after P now flows from it.
      if (k < subs && !walkLegFree(ctx, kindInto(p, i - 2), a, m, limits)) continue;
      if (!rampLegFree(ctx, k < subs ? kind : kindInto(p, i - 2), r0, r1, z_lo, z_hi, limits))
        continue;
      if (i + 1 < p.size() && moves(p[i], p[i + 1]) &&
          !walkLegFree(ctx, kind, toGlobalState(p[i]), toGlobalState(p[i + 1]), limits))
        continue;
    }
    PathState mid = lowering ? p[i] : p[i - 1];  // low, the leg's posture
    mid.x = m[kDofX];
    mid.y = m[kDofY];
    mid.theta = m[kDofTheta];
    const std::size_t low = lowering ? i : i - 1;  // (P, low): M instead, or gone at the end
    if (k < subs)
      p[low] = mid;
    else
      p.erase(p.begin() + static_cast<std::ptrdiff_t>(low));
    return true;
  }
  return false;
}

}  // namespace

bool rampLegFree(const PlanningContext& ctx, MotionKind previous, const GlobalState& a,
                 const GlobalState& b, double z_lo, double z_hi, const ShortWalkLimits& limits) {
  // walkWaistChanges runs on every candidate tail approachGoal finishes and on the walk kept:
  // the same ramps again.
  WalkMemo* memo = walkMemo(ctx, limits);
  BitsKey key;
  if (memo) {
    // rampFree reads `previous` only through the parts walkLegFree checks (sameParts).
    MotionKind kinds[collision::kNumMotionKinds];
    const int n = sameParts(previous, a, b, kinds);
    key = bitsKey({static_cast<double>(previous), z_lo, z_hi}, a, b);
    if (const bool* known = knownUnder(memo->ramps, kinds, n, key)) return *known;
    key.v[0] = static_cast<double>(previous);
  }
  const bool free = rampFree(ctx, previous, a, b, z_lo, z_hi, limits);
  if (memo) memo->ramps.emplace(std::move(key), free);
  return free;
}

namespace {

bool rampFree(const PlanningContext& ctx, MotionKind previous, const GlobalState& a,
              const GlobalState& b, double z_lo, double z_hi, const ShortWalkLimits& limits) {
  const int n =
      std::max(1, static_cast<int>(std::ceil((z_hi - z_lo) / ctx.config.check_step_m - 1e-9)));
  const double gap = (z_hi - z_lo) / n;
  // Every height of [z_lo, z_hi] is within half a gap of a checked one, and a waist change
  // moves no body point farther than itself (sweepBound).
  // The top first: a beam blocks the high end first, so a blocked ramp fails with one check.
  GlobalState ak = a, bk = b;
  ak[kDofZ] = bk[kDofZ] = z_hi;
  if (!walkLegFree(ctx, previous, ak, bk, limits, 0.5 * gap)) return false;
  // The heights below it together: where they have room, one check covers several.
  return forEachWalkLegPart(previous, a, b, limits,
                            [&](const GlobalState& from, const GlobalState& to, MotionKind kind) {
                              return ctx.arcMotionFreeOverHeights(from, to, kind, z_lo, gap, n);
                            });
}

}  // namespace

std::vector<PathState> walkWaistChanges(const PlanningContext& ctx,
                                        const std::vector<PathState>& path,
                                        const ShortWalkLimits& limits, int* ramps) {
  std::vector<PathState> p = path;
  int count = 0;
  const double slack = stanceSlack(*ctx.robot, limits);
  const WaistRampTiming& timing = ctx.config.waist_ramp_timing;
  // The leg's steps but the closing one, at a step period each, against the change's time.
  auto longEnough = [&](const PathState& a, const PathState& b, double dz) {
    const double steps =
        estimatedStepsShared(ctx, toGlobalState(a), toGlobalState(b), limits, slack) - 1.0;
    return steps * timing.step_period >= waistRampTime(dz, timing) - 1e-9;
  };
  auto at = [](const PathState& s, double z) {
    GlobalState g = toGlobalState(s);
    g[kDofZ] = z;
    return g;
  };
  auto kindOf = [](const PathState& a, const PathState& b) {
    return PlanningContext::moveKind(toGlobalState(a), toGlobalState(b));
  };
  for (std::size_t i = 1; i < p.size(); ++i) {
    if (!standingWaistChange(p[i - 1], p[i])) continue;
    const double z_lo = std::min(p[i - 1].z, p[i].z), z_hi = std::max(p[i - 1].z, p[i].z);
    const double dz = p[i].z - p[i - 1].z;
    bool done = false;
    // The ramp on the leg next to the change, else up to kMaxShift legs farther away, the legs
    // in between walked low (the change sooner when lowering, later when raising).
    constexpr std::size_t kMaxShift = 2;
    for (std::size_t shift = 0; shift <= kMaxShift && !done; ++shift) {
      if (dz < 0.0) {
        // Lowering: the ramp on p[j-1] -> p[j], the legs from p[j] to P (= p[i-1]) low.
        if (i < 2 + shift) break;
        const std::size_t j = i - 1 - shift;
        bool flat = true;
        for (std::size_t m = j; m <= i - 1 && flat; ++m) flat = flatLeg(p[m - 1], p[m]);
        if (!flat) break;  // farther away crosses a stop or a ramp
        if (!longEnough(p[j - 1], p[j], dz)) continue;
        if (!rampLegFree(ctx, kindInto(p, j - 1), toGlobalState(p[j - 1]), toGlobalState(p[j]),
                         z_lo, z_hi, limits))
          continue;
        bool free = true;
        for (std::size_t m = j; m + 1 <= i - 1 && free; ++m)
          free =
              walkLegFree(ctx, kindOf(p[m - 1], p[m]), at(p[m], z_lo), at(p[m + 1], z_lo), limits);
        // The leg after the change now flows from the one before it (it started standing).
        if (free && i + 1 < p.size() && moves(p[i], p[i + 1]))
          free = walkLegFree(ctx, kindOf(p[i - 2], p[i - 1]), toGlobalState(p[i]),
                             toGlobalState(p[i + 1]), limits);
        if (!free) continue;
        for (std::size_t m = j; m <= i - 1; ++m) p[m].z = p[i].z;
        p.erase(p.begin() + static_cast<std::ptrdiff_t>(i));  // (P, low) twice
        --i;
        done = true;
      } else {
        // Raising: the ramp on p[j] -> p[j+1], the legs from P (= p[i]) to p[j] low.
        const std::size_t j = i + shift;
        if (j + 1 >= p.size()) break;
        bool flat = true;
        for (std::size_t m = i; m <= j && flat; ++m) flat = flatLeg(p[m], p[m + 1]);
        if (!flat) break;
        if (!longEnough(p[j], p[j + 1], dz)) continue;
        // The legs from P on now flow from the one before the change (no stop).
        MotionKind before = kindInto(p, i - 1);
        bool free = true;
        for (std::size_t m = i; m < j && free; ++m) {
          free = walkLegFree(ctx, before, at(p[m], z_lo), at(p[m + 1], z_lo), limits);
          before = kindOf(p[m], p[m + 1]);
        }
        if (!free || !rampLegFree(ctx, before, toGlobalState(p[j]), toGlobalState(p[j + 1]), z_lo,
                                  z_hi, limits))
          continue;
        for (std::size_t m = i; m <= j; ++m) p[m].z = p[i - 1].z;
        p.erase(p.begin() + static_cast<std::ptrdiff_t>(i));  // (P, low) twice
        done = true;
      }
    }
    // Else the ramp on the first steps of the low leg after the change when lowering (its last
    // steps before it when raising), split off at the fewest of its sub-moves that take the
    // change's time: where the tree changed the waist earlier than the obstacle needs.
    if (!done && dz < 0.0 && i + 1 < p.size() && flatLeg(p[i], p[i + 1]))
      done = splitRamp(ctx, limits, timing, slack, p, i, true);
    else if (!done && dz > 0.0 && i >= 2 && flatLeg(p[i - 2], p[i - 1]))
      done = splitRamp(ctx, limits, timing, slack, p, i, false);
    count += done;
  }
  if (ramps) *ramps = count;
  return p;
}

}  // namespace planning
}  // namespace humanoid_mldof
