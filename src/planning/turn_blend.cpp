#include "humanoid_mldof/planning/turn_blend.h"
#include "humanoid_mldof/planning/waist_ramp.h"

#include <algorithm>
#include <cmath>
#include <utility>

#include "humanoid_mldof/collision/motion_kind.h"
#include "humanoid_mldof/planning/walk_memo.h"

namespace humanoid_mldof {
namespace planning {

using collision::MotionKind;

namespace {

constexpr double kTol = 1e-9;

bool moves(const PathState& a, const PathState& b) { return !samePose(a, b); }

bool samePosture(const PathState& a, const PathState& b) {
  return std::fabs(a.z - b.z) < kTol && a.joints == b.joints;
}

// A move at one posture that changes the heading only.
bool turnInPlace(const PathState& a, const PathState& b) {
  return samePosture(a, b) && std::hypot(a.x - b.x, a.y - b.y) < kTol &&
         std::fabs(wrapAngle(b.theta - a.theta)) > kTol;
}

// A move at one posture that keeps the heading.
bool translation(const PathState& a, const PathState& b) {
  return samePosture(a, b) && std::hypot(a.x - b.x, a.y - b.y) > kTol &&
         std::fabs(wrapAngle(b.theta - a.theta)) < kTol;
}

MotionKind kindOf(const PathState& a, const PathState& b) {
  return PlanningContext::moveKind(toGlobalState(a), toGlobalState(b));
}

PathState at(PathState p, double x, double y, double theta) {
  p.x = x;
  p.y = y;
  p.theta = theta;
  return p;
}

std::vector<PathState> blend(const PlanningContext& ctx, const std::vector<PathState>& path,
                             const ShortWalkLimits& limits, int& count);

}  // namespace

double arcCrab(const PathState& a, const PathState& b) {
  const double c = std::cos(a.theta), s = std::sin(a.theta);
  const double ex = b.x - a.x, ey = b.y - a.y;
  const double dx = c * ex + s * ey, dy = -s * ex + c * ey;
  const double h = 0.5 * wrapAngle(b.theta - a.theta);  // a pure arc's chord, robot frame
  return std::fabs(-std::sin(h) * dx + std::cos(h) * dy);
}

std::vector<PathState> blendTurns(const PlanningContext& ctx, const std::vector<PathState>& path,
                                  const ShortWalkLimits& limits, int* blended) {
  // approachGoal finishes its candidates so, and plan() the one it keeps once more.
  WalkMemo* memo = walkMemo(ctx, limits);
  if (memo)
    if (const WalkMemo::PathResult* r = WalkMemo::find(memo->blends, path)) {
      if (blended) *blended = r->count;
      return r->out;
    }
  int count = 0;
  std::vector<PathState> out = blend(ctx, path, limits, count);
  if (memo) memo->blends.push_back({path, out, count});
  if (blended) *blended = count;
  return out;
}

namespace {

std::vector<PathState> blend(const PlanningContext& ctx, const std::vector<PathState>& path,
                             const ShortWalkLimits& limits, int& count) {
  std::vector<PathState> p = path;
  const double slack = ctx.robot ? stanceSlack(*ctx.robot, limits) : 0.0;
  WalkMemo* const memo = walkMemo(ctx, limits);
  auto steps = [&](const PathState& a, const PathState& b) {
    return estimatedStepsShared(memo, toGlobalState(a), toGlobalState(b), limits, slack);
  };
  auto crab = [](const PathState& a, const PathState& b) { return arcCrab(a, b); };
  auto legFree = [&](MotionKind before, const PathState& a, const PathState& b) {
    return walkLegFree(ctx, before, toGlobalState(a), toGlobalState(b), limits);
  };
  // A full stride per max-turn sub-move, and a little wider and tighter.
  const double r0 = limits.max_turn > 0.0 ? limits.max_forward / limits.max_turn : 0.0;
  const double radii[] = {r0, 1.25 * r0, 1.6 * r0, 0.8 * r0};
  // How much of the translation next to the turn is walked with it [m] (and all of it).
  const double lengths[] = {0.05, 0.1, 0.15, 0.2, 0.3, 0.45};
  for (std::size_t i = 1; i < p.size() && r0 > 0.0; ++i) {
    if (!turnInPlace(p[i - 1], p[i])) continue;
    const double th1 = p[i - 1].theta, delta = wrapAngle(p[i].theta - th1);
    const double bearing = th1 + 0.5 * delta;  // of a pure arc's chord
    const double ux = std::cos(bearing), uy = std::sin(bearing);
    const bool before = i >= 2 && translation(p[i - 2], p[i - 1]);
    const bool after = i + 1 < p.size() && translation(p[i], p[i + 1]);
    struct Candidate {
      double saved;      // estimated steps
      bool end_at_turn;  // the arc ends at the turn's end (the leg before it shortened)
      PathState q;       // the arc's other end
      bool whole;        // q is the translation's far end: the arc replaces both
    };
    std::vector<Candidate> candidates;
    if (before) {
      const PathState &a = p[i - 2], &b = p[i - 1], &t = p[i];
      const double old_cost = steps(a, b) + steps(b, t);
      auto add = [&](const PathState& q, bool whole) {
        if (!ctx.inBounds(toGlobalState(q)) || crab(whole ? a : q, t) > kMaxCrab) return;
        const double cost = whole ? steps(a, t) : steps(a, q) + steps(q, t);
        candidates.push_back({old_cost - cost, true, q, whole});
      };
      for (double r : radii) {
        const double c = 2.0 * r * std::sin(0.5 * std::fabs(delta));
        const PathState q = at(b, t.x - c * ux, t.y - c * uy, th1);
        if (moves(a, q)) add(q, false);
      }
      const double len = std::hypot(a.x - b.x, a.y - b.y);
      for (double l : lengths)
        if (l < len - 0.02)
          add(at(b, b.x + l / len * (a.x - b.x), b.y + l / len * (a.y - b.y), th1), false);
      add(a, true);
    }
    if (after) {
      const PathState &a = p[i - 1], &t = p[i], &e = p[i + 1];
      const double old_cost = steps(a, t) + steps(t, e);
      auto add = [&](const PathState& q, bool whole) {
        if (!ctx.inBounds(toGlobalState(q)) || crab(a, whole ? e : q) > kMaxCrab) return;
        const double cost = whole ? steps(a, e) : steps(a, q) + steps(q, e);
        candidates.push_back({old_cost - cost, false, q, whole});
      };
      for (double r : radii) {
        const double c = 2.0 * r * std::sin(0.5 * std::fabs(delta));
        const PathState q = at(t, a.x + c * ux, a.y + c * uy, t.theta);
        if (moves(q, e)) add(q, false);
      }
      const double len = std::hypot(e.x - t.x, e.y - t.y);
      for (double l : lengths)
        if (l < len - 0.02)
          add(at(t, t.x + l / len * (e.x - t.x), t.y + l / len * (e.y - t.y), t.theta), false);
      add(e, true);
    }
    std::stable_sort(candidates.begin(), candidates.end(),
                     [](const Candidate& x, const Candidate& y) { return x.saved > y.saved; });
    for (const Candidate& cand : candidates) {
      if (cand.saved < 1.0 - 1e-9) break;
      // The new legs in walking order, from the state the first of them starts at, and the leg
      // after them (it now flows from the last new leg).
      std::vector<PathState> legs;  // the states after `from`
      std::size_t from, next;       // p's index of the first new leg's start, of the state after
      if (cand.end_at_turn) {
        from = i - 2;
        if (!cand.whole) legs.push_back(cand.q);
        legs.push_back(p[i]);
        next = i + 1;
      } else {
        from = i - 1;
        if (!cand.whole) legs.push_back(cand.q);
        legs.push_back(p[i + 1]);
        next = i + 2;
      }
      bool free = true;
      MotionKind kind = kindInto(p, from);
      const PathState* s0 = &p[from];
      for (const PathState& s1 : legs) {
        free = free && legFree(kind, *s0, s1);
        kind = kindOf(*s0, s1);
        s0 = &s1;
      }
      if (free && next < p.size() && moves(legs.back(), p[next]))
        free = legFree(kind, legs.back(), p[next]);
      if (!free) continue;
      p.erase(p.begin() + static_cast<std::ptrdiff_t>(from) + 1,
              p.begin() + static_cast<std::ptrdiff_t>(next));
      p.insert(p.begin() + static_cast<std::ptrdiff_t>(from) + 1, legs.begin(), legs.end());
      ++count;
      i = from + legs.size();  // the state the new legs end at; a turn after it is looked at next
      break;
    }
  }
  return p;
}

}  // namespace

}  // namespace planning
}  // namespace humanoid_mldof
