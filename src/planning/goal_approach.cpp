#include "humanoid_mldof/planning/goal_approach.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <utility>

#include "humanoid_mldof/collision/motion_kind.h"
#include "humanoid_mldof/common/step_limits.h"
#include "humanoid_mldof/planning/crouch_depth.h"
#include "humanoid_mldof/planning/turn_blend.h"

namespace humanoid_mldof {
namespace planning {

using collision::MotionKind;

namespace {

constexpr double kTol = 1e-9;
constexpr double kPi = 3.14159265358979323846;
// How many of the walk's last states are tried as the start of the new tail.
constexpr std::size_t kAnchors = 8;
// At most this many candidate tails are checked (cheapest first): most are found blocked by
// their first probes, and the first free one is kept.
constexpr std::size_t kMaxChecked = 48;
// At most this many free tails are finished (blendTurns, walkCrouchedWaistChanges) and priced.
constexpr std::size_t kMaxFinished = 4;

bool samePostureOf(const GlobalState& a, const GlobalState& b) {
  if (std::fabs(a[kDofZ] - b[kDofZ]) > kTol) return false;
  for (std::size_t i = kNumBaseDofs; i < a.size(); ++i)
    if (std::fabs(a[i] - b[i]) > kTol) return false;
  return true;
}

bool samePoseOf(const GlobalState& a, const GlobalState& b) {
  return std::hypot(a[kDofX] - b[kDofX], a[kDofY] - b[kDofY]) < kTol &&
         std::fabs(wrapAngle(a[kDofTheta] - b[kDofTheta])) < kTol;
}

GlobalState posed(GlobalState g, double x, double y, double theta) {
  g[kDofX] = x;
  g[kDofY] = y;
  g[kDofTheta] = theta;
  return g;
}

}  // namespace

std::vector<PathState> approachGoal(const PlanningContext& ctx, const std::vector<PathState>& path,
                                    const ShortWalkLimits& limits, int* approached) {
  if (approached) *approached = 0;
  const std::size_t n = path.size();
  if (n < 2 || limits.max_turn <= 0.0 || limits.max_forward <= 0.0) return path;
  std::vector<GlobalState> g;
  g.reserve(n);
  for (const PathState& p : path) g.push_back(toGlobalState(p));
  const GlobalState& goal = g.back();
  const double slack = ctx.robot ? stanceSlack(*ctx.robot, limits) : 0.0;
  auto steps = [&](const GlobalState& a, const GlobalState& b) {
    return estimatedSteps(a, b, limits, slack);
  };
  // shortenWalk's chainCost: footsteps, and a posture change's stop and change time.
  const common::WalkTiming& timing = ctx.config.waist_ramp_timing;
  auto chainCost = [&](const std::vector<GlobalState>& c, std::size_t from) {
    constexpr double kPostureChangeSteps = 5.0;
    double cost = 0.0;
    for (std::size_t i = from + 1; i < c.size(); ++i) {
      if (!samePoseOf(c[i - 1], c[i]))
        cost += steps(c[i - 1], c[i]);
      else if (!samePostureOf(c[i - 1], c[i]))
        cost += kPostureChangeSteps + common::quinticChangeTime(c[i][kDofZ] - c[i - 1][kDofZ],
                                                                timing.waist_change_speed, 0.0) /
                                          timing.step_period;
    }
    return cost;
  };
  // Entry poses of a pure arc to the goal: radii around a full stride per max-turn sub-move,
  // turns in 15° steps either way.
  const double r0 = limits.max_forward / limits.max_turn;
  const double radii[] = {0.5 * r0, 0.75 * r0, r0, 1.25 * r0, 1.6 * r0};
  struct Entry {
    GlobalState at;  // at the goal's posture
    double cost;     // of the arc
  };
  std::vector<Entry> entries;
  for (double r : radii)
    for (int k = 1; k <= 12; ++k)
      for (double sign : {-1.0, 1.0}) {
        const double delta = sign * k * kPi / 12.0;
        const double theta1 = wrapAngle(goal[kDofTheta] - delta);
        const double chord = 2.0 * r * std::sin(0.5 * std::fabs(delta));
        const double bearing = theta1 + 0.5 * delta;
        const GlobalState e = posed(goal, goal[kDofX] - chord * std::cos(bearing),
                                    goal[kDofY] - chord * std::sin(bearing), theta1);
        if (!ctx.inBounds(e)) continue;
        entries.push_back({e, steps(e, goal)});
      }
  const double stride = std::hypot(limits.max_forward, slack);  // the longest stride
  struct Candidate {
    double cost;  // the new tail's estimate less the old one's: the whole walk's change
    std::size_t anchor;
    std::vector<GlobalState> tail;  // after g[anchor], ending at the goal
  };
  std::vector<Candidate> candidates;
  const std::size_t first = n - 1 > kAnchors ? n - 1 - kAnchors : 0;
  for (std::size_t k = first; k + 1 < n; ++k) {
    const GlobalState& a = g[k];
    // Only the waist may differ from the goal's posture (a joint motion is kept where it is).
    bool joints_equal = true;
    for (std::size_t i = kNumBaseDofs; i < a.size(); ++i)
      joints_equal = joints_equal && std::fabs(a[i] - goal[i]) < kTol;
    if (!joints_equal) continue;
    // The tail keeps A's posture up to the change to the goal's: a lowered stretch after A
    // (under an obstacle) is not walked upright.
    bool two_postures = true;
    for (std::size_t i = k + 1; i < n; ++i)
      two_postures = two_postures && (samePostureOf(g[i], a) || samePostureOf(g[i], goal));
    if (!two_postures) continue;
    const double old_cost = chainCost(g, k);
    const bool change = std::fabs(a[kDofZ] - goal[kDofZ]) > kTol;
    const double change_cost =
        change ? chainCost({a, posed(goal, a[kDofX], a[kDofY], a[kDofTheta])}, 0) : 0.0;
    for (const Entry& en : entries) {
      const double d = std::hypot(en.at[kDofX] - a[kDofX], en.at[kDofY] - a[kDofY]);
      const double bound = en.cost + change_cost + (d > kTol ? 1.0 + d / stride : 0.0);
      if (bound > old_cost - 1.0 + kTol) continue;
      const GlobalState e = posed(a, en.at[kDofX], en.at[kDofY], en.at[kDofTheta]);
      const double theta1 = e[kDofTheta];
      // The ways from A to the entry at A's posture (the states after A).
      std::vector<std::vector<GlobalState>> ways;
      if (arcCrab(path[k], [&] {
            PathState p = path[k];
            p.x = e[kDofX];
            p.y = e[kDofY];
            p.theta = theta1;
            return p;
          }()) <= kMaxCrab)
        ways.push_back({e});
      const GlobalState slid = posed(a, e[kDofX], e[kDofY], a[kDofTheta]);
      ways.push_back({slid, e});
      if (d > kTol) {
        const double phi = std::atan2(e[kDofY] - a[kDofY], e[kDofX] - a[kDofX]);
        ways.push_back({posed(a, a[kDofX], a[kDofY], phi), posed(a, e[kDofX], e[kDofY], phi), e});
      }
      ways.push_back({posed(a, a[kDofX], a[kDofY], theta1), e});
      for (std::vector<GlobalState>& way : ways) {
        std::vector<GlobalState> tail = {a};
        for (const GlobalState& s : way)
          if (!samePoseOf(tail.back(), s)) tail.push_back(s);
        if (change) tail.push_back(posed(goal, e[kDofX], e[kDofY], theta1));
        tail.push_back(goal);
        const double cost = chainCost(tail, 0);
        if (cost > old_cost - 1.0 + kTol) continue;
        tail.erase(tail.begin());
        candidates.push_back({cost - old_cost, k, std::move(tail)});
      }
    }
  }
  if (candidates.empty()) return path;
  std::stable_sort(candidates.begin(), candidates.end(),
                   [](const Candidate& x, const Candidate& y) { return x.cost < y.cost; });
  // Legs and waist changes checked once (the same arc to the goal ends many candidates).
  std::map<std::vector<double>, bool> checked;
  auto motionFree = [&](MotionKind before, const GlobalState& a, const GlobalState& b) {
    std::vector<double> key = {static_cast<double>(before)};
    key.insert(key.end(), a.begin(), a.end());
    key.insert(key.end(), b.begin(), b.end());
    auto it = checked.find(key);
    if (it != checked.end()) return it->second;
    const bool free = samePoseOf(a, b) ? ctx.bisectedMotionFree(a, b, MotionKind::Waist)
                                       : walkLegFree(ctx, before, a, b, limits);
    checked.emplace(std::move(key), free);
    return free;
  };
  // A tail is priced as the walker will walk it: after the rest of the post-processing (a
  // standing waist change next to a long leg is walked as a ramp; a turn in place may be
  // blended), so a tail that only moves a change away from the leg it was ramped on is not kept.
  auto finishedCost = [&](const std::vector<PathState>& p) {
    std::vector<PathState> f = blendTurns(ctx, p, limits);
    if (ctx.config.waist_change_while_walking) f = walkCrouchedWaistChanges(ctx, f, limits);
    std::vector<GlobalState> fg;
    for (const PathState& s : f) fg.push_back(toGlobalState(s));
    return chainCost(fg, 0);
  };
  double base = -1.0;
  std::size_t finished = 0;
  const std::size_t count = std::min(candidates.size(), kMaxChecked);
  for (std::size_t c = 0; c < count && finished < kMaxFinished; ++c) {
    const Candidate& cand = candidates[c];
    MotionKind kind = kindInto(path, cand.anchor);
    const GlobalState* from = &g[cand.anchor];
    bool free = true;
    for (const GlobalState& s : cand.tail) {
      free = motionFree(kind, *from, s);
      if (!free) break;
      kind = samePoseOf(*from, s) ? MotionKind::Waist : PlanningContext::moveKind(*from, s);
      from = &s;
    }
    if (!free) continue;
    std::vector<PathState> out(path.begin(),
                               path.begin() + static_cast<std::ptrdiff_t>(cand.anchor) + 1);
    for (const GlobalState& s : cand.tail) {
      PathState p = path[cand.anchor];
      p.x = s[kDofX];
      p.y = s[kDofY];
      p.theta = s[kDofTheta];
      p.z = s[kDofZ];
      p.joints.assign(s.begin() + kNumBaseDofs, s.end());
      out.push_back(p);
    }
    out.back() = path.back();  // the goal state exactly, its level included
    if (base < 0.0) base = finishedCost(path);
    ++finished;
    const double fc = finishedCost(out);
    if (fc > base - 1.0 + kTol) continue;
    if (approached) *approached = 1;
    return out;
  }
  return path;
}

}  // namespace planning
}  // namespace humanoid_mldof
