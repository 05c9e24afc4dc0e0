#include "humanoid_mldof/planning/goal_approach.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <utility>

#include "humanoid_mldof/collision/motion_kind.h"
#include "humanoid_mldof/planning/crouch_depth.h"
#include "humanoid_mldof/planning/turn_blend.h"

namespace humanoid_mldof {
namespace planning {

using collision::MotionKind;

namespace {

constexpr double kTol = 1e-9;
// How many of the walk's last states are tried as the start of the new tail.
constexpr std::size_t kAnchors = 8;
// At most this many candidate tails are checked, cheapest first (in the 8 scenes x 20 seeds
// the tail kept was among the first 11).
constexpr std::size_t kMaxChecked = 16;
// At most this many free tails are finished (blendTurns, walkCrouchedWaistChanges) and priced.
constexpr std::size_t kMaxFinished = 2;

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
  auto chainCost = [&](const std::vector<GlobalState>& c, std::size_t from) {
    double cost = 0.0;
    for (std::size_t i = from + 1; i < c.size(); ++i) {
      if (!samePoseOf(c[i - 1], c[i]))
        cost += steps(c[i - 1], c[i]);
      else if (!samePostureOf(c[i - 1], c[i]))
        cost += postureChangeSteps(c[i][kDofZ] - c[i - 1][kDofZ], ctx.config.waist_ramp_timing);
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
        const double delta = sign * k * M_PI / 12.0;
        const double theta1 = wrapAngle(goal[kDofTheta] - delta);
        const double chord = 2.0 * r * std::sin(0.5 * std::fabs(delta));
        const double bearing = theta1 + 0.5 * delta;
        const GlobalState e = posed(goal, goal[kDofX] - chord * std::cos(bearing),
                                    goal[kDofY] - chord * std::sin(bearing), theta1);
        if (!ctx.inBounds(e)) continue;
        entries.push_back({e, steps(e, goal)});
      }
  const double stride = std::hypot(limits.max_forward, slack);  // the longest stride
  const double turn = std::max(limits.max_turn, limits.max_turn_inward);
  struct Candidate {
    double cost;  // the new tail's estimate less the old one's: the whole walk's change
    std::size_t anchor;
    std::vector<GlobalState> tail;  // after g[anchor], ending at the goal
  };
  std::vector<Candidate> candidates;
  const std::size_t first = n - 1 > kAnchors ? n - 1 - kAnchors : 0;
  for (std::size_t k = first; k + 1 < n; ++k) {
    const GlobalState& a = g[k];  // A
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
    const PathState& pa = path[k];
    for (const Entry& en : entries) {
      // No way there takes fewer sub-moves than its distance over the longest stride, nor than
      // its turn over the largest turn per step, and one closing step.
      const double d = std::hypot(en.at[kDofX] - a[kDofX], en.at[kDofY] - a[kDofY]);
      const double w = std::fabs(wrapAngle(en.at[kDofTheta] - a[kDofTheta]));
      const double budget = old_cost - 1.0 + kTol - en.cost - change_cost;
      if (d > kTol || w > kTol ? 1.0 + std::max(d / stride, w / turn) > budget : budget < 0.0)
        continue;
      const GlobalState e = posed(a, en.at[kDofX], en.at[kDofY], en.at[kDofTheta]);
      const double theta1 = e[kDofTheta];
      // The ways from A to the entry at A's posture (the states after A): one move, a
      // translation and a turn, a turn to face it, the translation and a turn, a turn and
      // a translation.
      std::vector<std::vector<GlobalState>> ways;
      PathState pe = pa;
      pe.x = e[kDofX];
      pe.y = e[kDofY];
      pe.theta = theta1;
      if (arcCrab(pa, pe) <= kMaxCrab) ways.push_back({e});
      ways.push_back({posed(a, e[kDofX], e[kDofY], a[kDofTheta]), e});
      if (d > kTol) {
        const double phi = std::atan2(e[kDofY] - a[kDofY], e[kDofX] - a[kDofX]);
        ways.push_back({posed(a, a[kDofX], a[kDofY], phi), posed(a, e[kDofX], e[kDofY], phi), e});
      }
      ways.push_back({posed(a, a[kDofX], a[kDofY], theta1), e});
      for (std::vector<GlobalState>& way : ways) {
        std::vector<GlobalState> tail;
        tail.reserve(way.size() + 2);  // `from` points into it
        double cost = 0.0;
        const GlobalState* from = &a;
        for (const GlobalState& s : way) {
          if (samePoseOf(*from, s)) continue;
          cost += steps(*from, s);
          if (cost > budget) break;
          tail.push_back(s);
          from = &tail.back();
        }
        if (cost > budget) continue;
        if (change) tail.push_back(posed(goal, e[kDofX], e[kDofY], theta1));
        tail.push_back(goal);
        candidates.push_back({cost + en.cost + change_cost - old_cost, k, std::move(tail)});
      }
    }
  }
  if (candidates.empty()) return path;
  std::stable_sort(candidates.begin(), candidates.end(),
                   [](const Candidate& x, const Candidate& y) { return x.cost < y.cost; });
  // Legs and waist changes checked once (the same arc to the goal ends many candidates).
  std::map<std::vector<double>, bool> checked;
  auto motionFree = [&](bool probes, MotionKind before, const GlobalState& a,
                        const GlobalState& b) {
    if (probes && samePoseOf(a, b)) return true;  // a waist change: checked in full only
    std::vector<double> key = {probes ? 1.0 : 0.0, static_cast<double>(before)};
    key.insert(key.end(), a.begin(), a.end());
    key.insert(key.end(), b.begin(), b.end());
    auto it = checked.find(key);
    if (it != checked.end()) return it->second;
    bool free;
    if (samePoseOf(a, b))
      free = ctx.bisectedMotionFree(a, b, MotionKind::Waist);
    else if (probes)
      free = forEachWalkLegPart(before, a, b, limits,
                                [&](const GlobalState& s, const GlobalState& t, MotionKind kind) {
                                  return ctx.arcProbesFree(s, t, kind);
                                });
    else
      free = walkLegFree(ctx, before, a, b, limits);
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
    // Every motion by its probes first (a blocked tail is most often found so, for a few
    // checks), then in full.
    bool free = true;
    for (bool probes : {true, false}) {
      MotionKind kind = kindInto(path, cand.anchor);
      const GlobalState* from = &g[cand.anchor];
      for (const GlobalState& s : cand.tail) {
        free = motionFree(probes, kind, *from, s);
        if (!free) break;
        kind = samePoseOf(*from, s) ? MotionKind::Waist : PlanningContext::moveKind(*from, s);
        from = &s;
      }
      if (!free) break;
    }
    if (!free) continue;
    std::vector<PathState> out(path.begin(),
                               path.begin() + static_cast<std::ptrdiff_t>(cand.anchor) + 1);
    for (const GlobalState& s : cand.tail) out.push_back(withState(path[cand.anchor], s));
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
