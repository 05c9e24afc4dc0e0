#include "humanoid_mldof/planning/goal_approach.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <utility>

#include "humanoid_mldof/collision/motion_kind.h"
#include "humanoid_mldof/planning/crouch_depth.h"
#include "humanoid_mldof/planning/turn_blend.h"
#include "humanoid_mldof/planning/waist_ramp.h"
#include "humanoid_mldof/planning/walk_memo.h"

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
                                    const ShortWalkLimits& limits, int* approached, bool lazy) {
  if (approached) *approached = 0;
  const std::size_t n = path.size();
  if (n < 2 || limits.max_turn <= 0.0 || limits.max_forward <= 0.0) return path;
  std::vector<GlobalState> g;
  g.reserve(n);
  for (const PathState& p : path) g.push_back(toGlobalState(p));
  const GlobalState& goal = g.back();
  const double slack = ctx.robot ? stanceSlack(*ctx.robot, limits) : 0.0;
  // The walk's own legs, the arcs to the goal and the candidates' ways come up again (the
  // candidates, the other pipeline's call, plan()'s comparison, shortenWalk's moves): from the
  // memo.
  WalkMemo* const steps_memo = walkMemo(ctx, limits);
  auto steps = [&](const GlobalState& a, const GlobalState& b) {
    return estimatedStepsShared(steps_memo, a, b, limits, slack);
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
  WalkMemo* memo = walkMemo(ctx, limits);
  BitsKey goal_key;
  goal_key.v.push_back(slack);
  goal_key.v.insert(goal_key.v.end(), goal.begin(), goal.end());
  const WalkMemo::GoalArcs* known = nullptr;
  if (memo)
    for (const WalkMemo::GoalArcs& a : memo->goal_arcs)
      if (a.key == goal_key) known = &a;
  if (known) {
    for (const auto& [at, cost] : known->arcs) entries.push_back({at, cost});
  } else {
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
    if (memo) {
      WalkMemo::GoalArcs a{std::move(goal_key), {}};
      for (const Entry& en : entries) a.arcs.emplace_back(en.at, en.cost);
      memo->goal_arcs.push_back(std::move(a));
    }
  }
  const double stride = std::hypot(limits.max_forward, slack);  // the longest stride
  const double turn = std::max(limits.max_turn, limits.max_turn_inward);
  // A candidate tail: from g[anchor] to entry `entry` by way `way` (0: one move, 1: the
  // translation then the turn, 2: turn, translation, turn, 3: the turn then the translation).
  // Its estimate is the whole walk's change: the way's footsteps (estimatedSteps per move, in
  // walking order) + the arc's + the waist change's - the old tail's.
  struct Candidate {
    double key;         // the estimate when `exact`, else a lower bound of it
    std::size_t order;  // generation order: ties go to the earlier, as a stable sort's
    bool exact;
    std::size_t anchor, entry;
    int way;
  };
  // A lower bound of estimatedSteps (its first split tried, `lead`, less rounding room: it
  // returns at least lead + 1 sub-moves' count), so a tail is priced only when its bound could
  // still be among the cheapest.
  const double h = 0.5 * (slack + limits.min_foot_separation);
  const double lb_stride =
      std::hypot(std::max(limits.max_forward, limits.max_backward),
                 std::max(limits.max_lateral, 2.0 * h - limits.min_foot_separation)) +
      h * turn;
  auto stepsBound = [&](double ax, double ay, double ath, double bx, double by, double bth) {
    const double chord = std::hypot(bx - ax, by - ay);
    const double w = std::fabs(wrapAngle(bth - ath));
    if (chord < kTol && w < kTol) return 0.0;
    const double lead = std::floor(0.99 * std::max(chord / lb_stride, w / turn));
    return 1.0 + std::clamp(lead, 1.0, 400.0);
  };
  struct Pose {
    double x, y, theta;
  };
  // The way's poses after A (at most three), as the candidates are built.
  auto wayPoses = [&](std::size_t k, std::size_t entry, int way, Pose* out) -> int {
    const GlobalState& a = g[k];
    const GlobalState& e = entries[entry].at;
    const double ex = e[kDofX], ey = e[kDofY], th1 = e[kDofTheta];
    switch (way) {
      case 0:
        out[0] = {ex, ey, th1};
        return 1;
      case 1:
        out[0] = {ex, ey, a[kDofTheta]};
        out[1] = {ex, ey, th1};
        return 2;
      case 2: {
        const double phi = std::atan2(ey - a[kDofY], ex - a[kDofX]);
        out[0] = {a[kDofX], a[kDofY], phi};
        out[1] = {ex, ey, phi};
        out[2] = {ex, ey, th1};
        return 3;
      }
      default:
        out[0] = {a[kDofX], a[kDofY], th1};
        out[1] = {ex, ey, th1};
        return 2;
    }
  };
  // The tail's states after A: the way's moves (same poses skipped), the waist change, the goal.
  auto tailOf = [&](const Candidate& c) {
    const GlobalState& a = g[c.anchor];
    Pose w[3];
    const int m = wayPoses(c.anchor, c.entry, c.way, w);
    std::vector<GlobalState> tail;
    tail.reserve(static_cast<std::size_t>(m) + 2);
    const GlobalState* from = &a;
    for (int i = 0; i < m; ++i) {
      GlobalState s = posed(a, w[i].x, w[i].y, w[i].theta);
      if (samePoseOf(*from, s)) continue;
      tail.push_back(std::move(s));
      from = &tail.back();
    }
    const GlobalState& e = entries[c.entry].at;
    if (std::fabs(a[kDofZ] - goal[kDofZ]) > kTol)
      tail.push_back(posed(goal, e[kDofX], e[kDofY], e[kDofTheta]));
    tail.push_back(goal);
    return tail;
  };
  struct AnchorCost {
    double old_cost, change_cost;
  };
  std::vector<AnchorCost> anchor_cost(n);
  // The way's estimate, summed as the walker walks it, or +inf past `budget`.
  auto wayCost = [&](const Candidate& c, double budget) {
    const GlobalState& a = g[c.anchor];
    Pose w[3];
    const int m = wayPoses(c.anchor, c.entry, c.way, w);
    double cost = 0.0;
    GlobalState prev = a, s = a;
    const GlobalState* from = &a;
    for (int i = 0; i < m; ++i) {
      s[kDofX] = w[i].x;
      s[kDofY] = w[i].y;
      s[kDofTheta] = w[i].theta;
      if (samePoseOf(*from, s)) continue;
      cost += steps(*from, s);
      if (cost > budget) return std::numeric_limits<double>::infinity();
      prev = s;
      from = &prev;
    }
    return cost;
  };
  auto later = [](const Candidate& x, const Candidate& y) {
    return x.key > y.key || (x.key == y.key && x.order > y.order);
  };
  std::vector<Candidate> heap;  // a min-heap by (key, order)
  std::size_t order = 0;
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
    anchor_cost[k] = {old_cost, change_cost};
    const PathState& pa = path[k];
    for (std::size_t ei = 0; ei < entries.size(); ++ei) {
      const Entry& en = entries[ei];
      // No way there takes fewer sub-moves than its distance over the longest stride, nor than
      // its turn over the largest turn per step, and one closing step.
      const double d = std::hypot(en.at[kDofX] - a[kDofX], en.at[kDofY] - a[kDofY]);
      const double w = std::fabs(wrapAngle(en.at[kDofTheta] - a[kDofTheta]));
      const double budget = old_cost - 1.0 + kTol - en.cost - change_cost;
      if (d > kTol || w > kTol ? 1.0 + std::max(d / stride, w / turn) > budget : budget < 0.0)
        continue;
      PathState pe = pa;
      pe.x = en.at[kDofX];
      pe.y = en.at[kDofY];
      pe.theta = en.at[kDofTheta];
      for (int way = 0; way < 4; ++way) {
        if (way == 0 && arcCrab(pa, pe) > kMaxCrab) continue;
        if (way == 2 && !(d > kTol)) continue;
        Pose wp[3];
        const int m = wayPoses(k, ei, way, wp);
        // The way's bound, summed in the order its estimate is.
        double bound = 0.0;
        Pose from = {a[kDofX], a[kDofY], a[kDofTheta]};
        for (int i = 0; i < m; ++i) {
          const Pose& s = wp[i];
          if (std::hypot(from.x - s.x, from.y - s.y) < kTol &&
              std::fabs(wrapAngle(from.theta - s.theta)) < kTol)
            continue;  // samePoseOf
          bound += stepsBound(from.x, from.y, from.theta, s.x, s.y, s.theta);
          from = s;
        }
        if (bound > budget) continue;  // its estimate is too
        Candidate c{bound + en.cost + change_cost - old_cost, order++, false, k, ei, way};
        if (!lazy) {
          const double cost = wayCost(c, budget);
          if (cost > budget) continue;
          c.key = cost + en.cost + change_cost - old_cost;
          c.exact = true;
        }
        heap.push_back(c);
        std::push_heap(heap.begin(), heap.end(), later);
      }
    }
  }
  // The next candidate by (estimate, order), pricing the bounds that could come before it.
  auto next = [&](Candidate* out) {
    while (!heap.empty()) {
      std::pop_heap(heap.begin(), heap.end(), later);
      Candidate c = heap.back();
      heap.pop_back();
      if (c.exact) {
        *out = c;
        return true;
      }
      const Entry& en = entries[c.entry];
      const AnchorCost& ac = anchor_cost[c.anchor];
      const double budget = ac.old_cost - 1.0 + kTol - en.cost - ac.change_cost;
      const double cost = wayCost(c, budget);
      if (cost > budget) continue;
      c.key = cost + en.cost + ac.change_cost - ac.old_cost;
      c.exact = true;
      heap.push_back(c);
      std::push_heap(heap.begin(), heap.end(), later);
    }
    return false;
  };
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
    else if (probes)  // a leg the memo knows free passes them
      free = walkLegProbesFree(ctx, before, a, b, limits);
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
  Candidate cand;
  for (std::size_t c = 0; c < kMaxChecked && finished < kMaxFinished && next(&cand); ++c) {
    const std::vector<GlobalState> tail = tailOf(cand);
    // Every motion by its probes first (a blocked tail is most often found so, for a few
    // checks), then in full.
    bool free = true;
    for (bool probes : {true, false}) {
      MotionKind kind = kindInto(path, cand.anchor);
      const GlobalState* from = &g[cand.anchor];
      for (const GlobalState& s : tail) {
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
    for (const GlobalState& s : tail) out.push_back(withState(path[cand.anchor], s));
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
