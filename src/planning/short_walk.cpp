#include "humanoid_mldof/planning/short_walk.h"

#include "humanoid_mldof/common/uneven_split.h"
#include "humanoid_mldof/planning/turn_blend.h"
#include "humanoid_mldof/planning/walk_memo.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <functional>
#include <limits>
#include <optional>
#include <unordered_map>
#include <unordered_set>
#include <utility>

namespace humanoid_mldof {
namespace planning {

bool& shortWalkShortcuts() {
  static bool on = true;
  return on;
}

bool samePose(const PathState& a, const PathState& b) {
  return std::hypot(a.x - b.x, a.y - b.y) < 1e-9 && std::fabs(wrapAngle(a.theta - b.theta)) < 1e-9;
}

collision::MotionKind kindInto(const std::vector<PathState>& p, std::size_t i) {
  if (i == 0 || samePose(p[i - 1], p[i])) return collision::MotionKind::Waist;
  return PlanningContext::moveKind(toGlobalState(p[i - 1]), toGlobalState(p[i]));
}

// The legs checked (walkLegFree: the kind before, both postures by their index, both poses) and
// the postures seen, shared by shortenWalk's passes: a second pass meets the first one's legs.
struct LegCache {
  std::unordered_map<std::array<double, 9>, bool, ArrayHash<9>> checked;
  std::unordered_set<std::array<double, 9>, ArrayHash<9>> probed;  // probes passed, not checked
  std::vector<std::vector<double>> postures;                       // z and joints
  // estimatedSteps per move, when no plan's memo holds them (WalkMemo::steps, shared with the
  // other callers): the passes price the same moves many times over.
  StepsTable steps;
};

namespace {

// arcMotionFree of a part of a leg (forEachWalkLegPart), memoised in the plan's memo; `probed`:
// its probes passed (not made again; the same answer).
bool partFree(const PlanningContext& ctx, WalkMemo* memo, const GlobalState& from,
              const GlobalState& to, collision::MotionKind kind, double clearance, bool probed) {
  if (!memo) return ctx.arcMotionFree(from, to, kind, clearance, probed);
  BitsKey key = bitsKey({static_cast<double>(kind), clearance}, from, to);
  const auto it = memo->arcs.find(key);
  if (it != memo->arcs.end()) return it->second;
  const bool free = ctx.arcMotionFree(from, to, kind, clearance, probed);
  memo->arcs.emplace(std::move(key), free);
  return free;
}

// The same for arcProbesFree.
bool partProbesFree(const PlanningContext& ctx, WalkMemo* memo, const GlobalState& from,
                    const GlobalState& to, collision::MotionKind kind) {
  if (!memo) return ctx.arcProbesFree(from, to, kind);
  BitsKey key = bitsKey({static_cast<double>(kind)}, from, to);
  const auto it = memo->arc_probes.find(key);
  if (it != memo->arc_probes.end()) return it->second;
  const bool free = ctx.arcProbesFree(from, to, kind);
  memo->arc_probes.emplace(std::move(key), free);
  return free;
}

// walkLegFree through the plan's memo: the leg's answer if it holds one, else its parts
// (partFree); `probed` as there.
bool memoLegFree(const PlanningContext& ctx, WalkMemo* memo, collision::MotionKind previous,
                 const GlobalState& a, const GlobalState& b, const ShortWalkLimits& limits,
                 double clearance, bool probed) {
  BitsKey key;
  if (memo) {
    key = bitsKey({static_cast<double>(previous), clearance}, a, b);
    const auto it = memo->legs.find(key);
    if (it != memo->legs.end()) return it->second;
  }
  const bool free = forEachWalkLegPart(
      previous, a, b, limits,
      [&](const GlobalState& from, const GlobalState& to, collision::MotionKind kind) {
        return partFree(ctx, memo, from, to, kind, clearance, probed);
      });
  if (memo) memo->legs.emplace(std::move(key), free);
  return free;
}

// End poses tried per shortcut from one pose: at least this many along a run, and one every
// kMovesPerCandidate tree moves on a long one, at most kMaxCandidates.
constexpr std::size_t kCandidates = 10;
constexpr std::size_t kMovesPerCandidate = 6;
constexpr std::size_t kMaxCandidates = 24;
// How many moves of the tree later than it a lowered stretch's raise is also tried (8 and 12
// as well find a little more for twice the time).
constexpr std::size_t kLaterRaise[] = {4};
// How far on [tree moves] a run's end looks for the direction the walk goes on in.
constexpr std::size_t kLookAhead = 10;
// And how many earlier its lowering.
constexpr std::size_t kEarlierLower[] = {4};

using collision::MotionKind;

// Waist height and planned joints: what stays constant during a move.
struct Posture {
  double z = 0.0;
  std::vector<double> joints;
  bool operator==(const Posture& o) const {
    if (std::fabs(z - o.z) > 1e-9 || joints.size() != o.joints.size()) return false;
    for (std::size_t i = 0; i < joints.size(); ++i)
      if (std::fabs(joints[i] - o.joints[i]) > 1e-9) return false;
    return true;
  }
  bool operator!=(const Posture& o) const { return !(*this == o); }
};

Posture postureOf(const PathState& p) { return {p.z, p.joints}; }

PathState withPosture(PathState p, const Posture& q) {
  p.z = q.z;
  p.joints = q.joints;
  return p;
}

// The path as poses P_0..P_m joined by moves, move k (P_k → P_k+1) at posture[k]; posture
// changes happen standing at the poses.
struct Walk {
  std::vector<PathState> poses;
  std::vector<Posture> posture;  // one per move
  Posture start, end;
};

// False when an edge changes pose and posture at once (not a walker motion: keep the path).
bool split(const std::vector<PathState>& path, Walk& w) {
  w.poses = {path.front()};
  w.start = postureOf(path.front());
  Posture current = w.start;
  for (std::size_t i = 1; i < path.size(); ++i) {
    const Posture next = postureOf(path[i]);
    if (samePose(path[i], w.poses.back())) {
      current = next;
      continue;
    }
    if (next != current) return false;
    w.poses.push_back(path[i]);
    w.posture.push_back(current);
  }
  w.end = current;
  return true;
}

struct Row;

// Legs walked one after the other, their estimated footsteps and their kinds.
struct Option {
  double cost = 0.0;
  // optionsFor's are made when reach() first weighs the option (most are never weighed): until
  // then `legs` is empty, and the option is its n poses (x, y, θ), each at the posture of the
  // option's start state (from_c) or of its target.
  mutable std::vector<GlobalState> legs;
  mutable std::vector<MotionKind> kinds;
  std::array<std::array<double, 3>, 3> poses{};
  std::array<bool, 3> from_c{};
  std::size_t n = 0;
  // reach()'s answers per kind of the leg before it (the option's start state is fixed): known
  // blocked, or maybe free while no more legs were found blocked than at known_at - 1.
  mutable std::array<std::uint32_t, collision::kNumMotionKinds> known_at{};
  mutable unsigned blocked_kinds = 0;
  // The tree's own moves (treeMoves): its legs after the first (their kinds fixed) maybe free
  // while no more legs were found blocked than at tail_at - 1, or blocked.
  mutable std::uint32_t tail_at = 0;
  mutable bool tail_blocked = false;
  // The DP's row from the option's end state (walkRunOnce), for the run of row_run.
  mutable Row* row = nullptr;
  mutable std::array<double, 4> row_run{};
};
// optionsFor's ways, cheapest first, and the state their target stands at.
struct Options : std::vector<Option> {
  GlobalState target;
};

// The ways from one state to each end of a run (walkRunOnce): optionsFor of each (null until
// asked) and the fewest steps any of them takes (a stride is at most stride_bound long: 1 +
// distance / stride_bound, NaN until asked), which prunes a way whose budget it reaches.
struct Row {
  std::vector<const Options*> options;
  std::vector<double> bound;
};

class Shortener {
 public:
  Shortener(const PlanningContext& ctx, Walk& w, const ShortWalkLimits& limits, LegCache& cache)
      : ctx_(ctx),
        w_(&w),
        limits_(limits),
        checked_(cache.checked),
        probed_(cache.probed),
        postures_(cache.postures),
        steps_(stepsTable(ctx, limits, cache)) {
    const GlobalState n = ctx.nominalState(0.0, 0.0, 0.0);
    nominal_.z = n[kDofZ];
    nominal_.joints.assign(n.begin() + kNumBaseDofs, n.end());
    // The stance's lateral slack: how far the inner foot may step inwards of the nominal stance.
    if (ctx.robot) slack_ = stanceSlack(*ctx.robot, limits);
  }

  void run() {
    const std::vector<Posture> tree = w_->posture;
    raiseToNominal();
    fillShortGaps();
    lowestOfRuns();
    keepFreePostureChanges(tree);
  }

  // The tree's move k (pose k to k + 1) at posture q, as the walker executes it: with the tree's
  // move k - 1 flowing into it when `flows` (same posture, one walking segment), else from
  // standing. The final walk checks every leg again with the leg walked before it.
  bool moveFree(std::size_t k, const Posture& q, bool flows) const {
    const GlobalState a = toGlobalState(withPosture(w_->poses[k], q));
    const GlobalState b = toGlobalState(withPosture(w_->poses[k + 1], q));
    const MotionKind prev =
        flows ? PlanningContext::moveKind(toGlobalState(w_->poses[k - 1]), a) : MotionKind::Waist;
    return legFree(prev, a, b);
  }

  // The short walk along the run of moves [r0, r1) at one posture, from the actual pose c
  // (the tree's pose r0, or wherever the previous run ended): appends its poses to out and
  // returns false when not even the tree's own moves can be followed from c.
  // Fewest estimated footsteps over the run's poses (dynamic programming in path order over
  // 10 to 24 of them; from each the later ones are tried, pruned by a lower bound; lazily, see
  // short_walk.h). Walked the same from the same state, so memoised.
  // Headings in between are free (walking forward is faster than sideways); the run ends at the
  // tree's heading when `exact_end` (the goal). The run starts standing (after a posture change
  // or at the start); every leg, the tree's own moves included, is checked with the kind of the
  // leg before it; `last` returns the kind of the run's last leg.
  // A run that does not end at the goal ends at a free heading; `next_bearing` (NaN: none) is
  // the direction the walk goes on in after it, and the turn in place towards it (to within the
  // slack) counts at the end, so the run ends facing where the next one goes.
  bool walkRun(std::size_t r0, std::size_t r1, bool exact_end, double next_bearing, GlobalState& c,
               MotionKind& last, std::vector<GlobalState>& out) const {
    // The same run from the same state (in another variant of the walk) walks the same way.
    const RunKey key = {static_cast<double>(r0),
                        static_cast<double>(r1),
                        exact_end ? 1.0 : 0.0,
                        std::isfinite(next_bearing) ? next_bearing : 10.0,
                        c[kDofX],
                        c[kDofY],
                        c[kDofTheta],
                        postureIndex(c),
                        static_cast<double>(last),
                        postureIndex(toGlobalState(withPosture(w_->poses[r0], w_->posture[r0])))};
    auto found = runs_.find(key);
    if (found == runs_.end()) {
      RunResult r;
      r.c = c;
      r.last = last;
      r.ok = walkRunOnce(r0, r1, exact_end, next_bearing, r.c, r.last, r.legs);
      found = runs_.emplace(key, std::move(r)).first;
    }
    const RunResult& r = found->second;
    if (!r.ok) return false;
    out.insert(out.end(), r.legs.begin(), r.legs.end());
    c = r.c;
    last = r.last;
    return true;
  }

  bool walkRunOnce(std::size_t r0, std::size_t r1, bool exact_end, double next_bearing,
                   GlobalState& c, MotionKind& last, std::vector<GlobalState>& out) const {
    const Posture& q = w_->posture[r0];
    const std::size_t n = r1 - r0 + 1;
    const double pq = postureIndex(toGlobalState(withPosture(w_->poses[r0], q)));
    // Three labels per pose: the cheapest arrival at any heading, the cheapest at the tree's
    // heading, and the arrival along the tree's own moves only (from which the tree's next move
    // continues with the kinds the planner checked: a cheaper arrival at the tree's heading may
    // come with a leg of another kind before it). Legs and states point into the caches.
    struct Label {
      double cost = std::numeric_limits<double>::infinity();
      std::size_t pred = 0;
      int pred_label = 0;
      const Option* legs = nullptr;
      const GlobalState* at = nullptr;
      MotionKind kind = MotionKind::Waist;  // of the last leg into this label
      double term = 0.0;                    // the turn to next_bearing, at the run's end
    };
    const double cone = std::atan2(slack_, limits_.max_forward);
    auto terminal = [&](std::size_t j, const GlobalState& g) {
      if (j != n - 1 || exact_end || !std::isfinite(next_bearing)) return 0.0;
      const double a = std::fabs(wrapAngle(next_bearing - g[kDofTheta])) - cone;
      return a > 1e-9 ? 2.0 * std::ceil(a / limits_.max_turn - 1e-9) : 0.0;
    };
    // The poses tried as ends of a move, evenly along the run, its end included.
    const std::size_t count = std::clamp((n - 1) / kMovesPerCandidate, min_candidates_,
                                         std::max(min_candidates_, kMaxCandidates));
    const std::size_t stride = (n - 1 + count - 1) / count;
    std::vector<std::size_t> ends;
    for (std::size_t j = 0; j < n - 1; j += stride) ends.push_back(j);
    ends.push_back(n - 1);
    const GlobalState start = c;
    const bool c_exact = std::fabs(wrapAngle(c[kDofTheta] - w_->poses[r0].theta)) < 1e-9;
    // At another heading (where the previous run ended): a turn in place to the tree's heading
    // lets the tree's own moves be followed.
    Option turn;
    if (!c_exact) {
      GlobalState t = c;
      t[kDofTheta] = w_->poses[r0].theta;
      if (legFree(last, c, t)) {
        turn.cost = walkCost(c, {t});
        turn.legs = {t};
        turn.kinds = {MotionKind::Turn};
      }
    }
    // Lazily: the cheapest chain over the legs not known to be blocked, then its legs checked;
    // a blocked one is remembered and the chain found again (checking only the legs of chains
    // that could be the cheapest, not every leg the programme weighs).
    std::vector<std::array<Label, 3>> label(n);
    const double stride_bound = std::hypot(limits_.max_forward, slack_);  // the longest stride
    for (;;) {
      for (auto& l : label) l = {};
      label[0][0].cost = 0.0;
      label[0][0].at = &start;
      label[0][0].kind = last;
      if (c_exact)
        label[0][1] = label[0][2] = label[0][0];
      else if (!turn.legs.empty())
        label[0][1] = {turn.cost, 0, 0, &turn, &turn.legs.back(), MotionKind::Turn, 0.0};
      auto relax = [&](std::size_t i, int li, std::size_t j, const Option& o, bool tree_only) {
        const GlobalState& to = o.legs.back();
        const bool exact = std::fabs(wrapAngle(to[kDofTheta] - w_->poses[r0 + j].theta)) < 1e-9;
        const double total = label[i][li].cost + o.cost;
        const double term = terminal(j, to);
        for (int lj : {0, 1, 2}) {
          if (lj == 1 && !exact) continue;
          if (lj == 2 && !tree_only) continue;
          Label& l = label[j][lj];
          if (total + term >= l.cost + l.term) continue;
          l = {total, i, li, &o, &to, o.kinds.back(), term};
        }
      };
      const double inf = std::numeric_limits<double>::infinity();
      for (std::size_t a = 0; a + 1 < ends.size(); ++a) {
        const std::size_t i = ends[a];
        for (int li : {0, 1, 2}) {
          const Label& from = label[i][li];
          if (from.cost == inf) continue;
          if (li >= 1) {  // the tree's own moves to the next end
            const Option& tree = treeMoves(r0 + i, r0 + ends[a + 1], q, pq);
            if (treeMaybeFree(tree, from.kind, *from.at, pq))
              relax(i, li, ends[a + 1], tree, li == 2);
          }
          // The ways from this label's state to every end, found once (per run and state).
          Row& row = rowOf(from, pq, r0, r1, exact_end);
          if (row.options.empty()) {
            row.options.assign(ends.size(), nullptr);
            row.bound.assign(ends.size(), std::numeric_limits<double>::quiet_NaN());
          }
          for (std::size_t b = ends.size() - 1; b > a; --b) {
            const std::size_t j = ends[b];
            const PathState& pj = w_->poses[r0 + j];
            const bool want_exact = exact_end && j == n - 1;
            const Label& best = label[j][want_exact ? 1 : 0];
            const double budget = best.cost + best.term - from.cost;
            // The fewest steps of any way there (a stride is at most this long) prune it where
            // they reach the budget (the larger coordinate difference's bound too, as it always
            // was: it is no more than the distance's); none where the end is not reached yet.
            if (budget < inf) {
              double& bound = row.bound[b];
              if (std::isnan(bound)) {
                const double ex = pj.x - (*from.at)[kDofX], ey = pj.y - (*from.at)[kDofY];
                bound = std::max(1.0 + std::max(std::fabs(ex), std::fabs(ey)) / stride_bound,
                                 1.0 + std::hypot(ex, ey) / stride_bound);
              }
              if (bound >= budget) continue;
            }
            if (!row.options[b]) row.options[b] = &optionsFor(*from.at, r0 + j, q, want_exact);
            if (const Option* o = reach(*row.options[b], *from.at, budget, from.kind, pq))
              relax(i, li, j, *o, false);
          }
        }
      }
      const int end = exact_end ? 1 : 0;
      if (label[n - 1][end].cost == inf) return false;
      std::vector<const Label*> chain;
      std::size_t lj = end;
      for (std::size_t j = n - 1; j != 0;) {
        const Label& l = label[j][lj];
        chain.push_back(&l);
        lj = l.pred_label;
        j = l.pred;
      }
      if (label[0][lj].legs) chain.push_back(&label[0][lj]);  // the turn to the tree's heading
      std::reverse(chain.begin(), chain.end());
      // The legs, checked now, in walking order (each with the kind of the leg before it):
      // first all of them by their exact probes (a few checks each: a blocked leg is most often
      // found so, without checking in full the legs before it on a chain that is then dropped),
      // then in full.
      bool free = true;
      for (bool probes : {true, false}) {
        const GlobalState* at = &start;
        MotionKind kind = last;
        for (const Label* l : chain) {
          for (std::size_t k = 0; free && k < l->legs->legs.size(); ++k) {
            const GlobalState& leg = l->legs->legs[k];
            free = probes ? legProbesFree(kind, *at, leg) : legFree(kind, *at, leg);
            kind = l->legs->kinds[k];
            at = &leg;
          }
          if (!free) break;
        }
        if (!free) break;
      }
      if (!free) continue;  // that leg is known now: the cheapest chain again
      for (const Label* l : chain)
        out.insert(out.end(), l->legs->legs.begin(), l->legs->legs.end());
      c = *label[n - 1][end].at;
      last = label[n - 1][end].kind;
      return true;
    }
  }

  // Turns in place at c to the tree's heading at pose i (checked after a leg of kind `last`);
  // false when not free.
  bool alignTo(std::size_t i, GlobalState& c, MotionKind& last,
               std::vector<GlobalState>& out) const {
    GlobalState t = c;
    t[kDofTheta] = w_->poses[i].theta;
    if (std::fabs(wrapAngle(t[kDofTheta] - c[kDofTheta])) < 1e-9) return true;
    if (!legFree(last, c, t)) return false;
    out.push_back(t);
    last = MotionKind::Turn;
    c = t;
    return true;
  }

  /// A posture change standing at c from posture a to b is free: the walker has stopped with
  /// its feet side by side (the walk's last steps are its last leg's), so the waist kind; the
  /// waist first, then the joints (the walker makes them one command after the other). Coarse
  /// to fine (bisectedMotionFree): a waist change of 0.3 m is 30 fixed sub-steps of motionFree.
  bool changeFreeAt(const GlobalState& c, const Posture& a, const Posture& b) const {
    if (a == b) return true;
    const Posture mid = midPosture(a, b);
    if (mid != a && mid != b)
      return ctx_.bisectedMotionFree(withPostureG(c, a), withPostureG(c, mid), MotionKind::Waist) &&
             ctx_.bisectedMotionFree(withPostureG(c, mid), withPostureG(c, b), MotionKind::Waist);
    return ctx_.bisectedMotionFree(withPostureG(c, a), withPostureG(c, b), MotionKind::Waist);
  }

  /// After the waist change of a posture change a → b, before its joint motion.
  static Posture midPosture(const Posture& a, const Posture& b) { return {b.z, a.joints}; }

  static GlobalState withPostureG(GlobalState g, const Posture& q) {
    g[kDofZ] = q.z;
    std::copy(q.joints.begin(), q.joints.end(), g.begin() + kNumBaseDofs);
    return g;
  }

  const Posture& postureOfMove(std::size_t k) const { return w_->posture[k]; }

  // Estimated footsteps of a chain of states; a posture change stops the walk and costs about
  // kPostureChangeSteps step periods (transfers, standing), and a waist change as many more as
  // its quintic takes at the walker's speed (walking.yaml's, in its step periods).
  double chainCost(const std::vector<GlobalState>& chain) const {
    double steps = 0.0;
    for (std::size_t i = 1; i < chain.size(); ++i) {
      const GlobalState& a = chain[i - 1];
      const GlobalState& b = chain[i];
      if (std::hypot(b[kDofX] - a[kDofX], b[kDofY] - a[kDofY]) > 1e-9 ||
          std::fabs(wrapAngle(b[kDofTheta] - a[kDofTheta])) > 1e-9)
        steps += moveSteps(a, b);
      else
        steps += postureChangeSteps(b[kDofZ] - a[kDofZ], ctx_.config.waist_ramp_timing);
    }
    return steps;
  }

  // The same for the tree's path as plan() hands it over: consecutive equal moves merged.
  double treeCost(const std::vector<PathState>& path) const {
    std::vector<GlobalState> merged = {toGlobalState(path.front())};
    std::array<double, 3> run{};  // the relative move of the last merged leg
    bool in_run = false;
    for (std::size_t i = 1; i < path.size(); ++i) {
      const GlobalState a = toGlobalState(path[i - 1]), b = toGlobalState(path[i]);
      const double c = std::cos(a[kDofTheta]), sn = std::sin(a[kDofTheta]);
      const double ex = b[kDofX] - a[kDofX], ey = b[kDofY] - a[kDofY];
      const std::array<double, 3> rel = {c * ex + sn * ey, -sn * ex + c * ey,
                                         wrapAngle(b[kDofTheta] - a[kDofTheta])};
      const bool same = in_run && std::fabs(rel[0] - run[0]) < 1e-9 &&
                        std::fabs(rel[1] - run[1]) < 1e-9 && std::fabs(rel[2] - run[2]) < 1e-9 &&
                        std::fabs(b[kDofZ] - a[kDofZ]) < 1e-9;
      if (same)
        merged.back() = b;
      else
        merged.push_back(b);
      run = rel;
      in_run = std::fabs(b[kDofZ] - a[kDofZ]) < 1e-9;
    }
    return chainCost(merged);
  }
  const Posture& endPosture() const { return w_->end; }
  const Walk& walk() const { return *w_; }
  // Every run of at most n + 1 poses tries each of them as an end (kCandidates: the default).
  void setMinCandidates(std::size_t n) { min_candidates_ = n; }
  // The walk the other methods shorten (the cache of checked legs is kept).
  void setWalk(Walk* w) { w_ = w; }

  // Two lowered runs with nominal moves between them cost two posture changes more than one
  // lowered stretch across: every such span is walked at its lowest posture when each of its
  // moves is free there (one walking segment); false when none changed. Staying low is not
  // always free of cost (the lowered body may block a shortcut the nominal one takes), so the
  // caller weighs the walk with and without it.
  bool joinLowered() {
    bool changed = false;
    const std::size_t m = w_->posture.size();
    for (std::size_t a0 = 0; a0 < m;) {
      if (w_->posture[a0] == nominal_) {
        ++a0;
        continue;
      }
      std::size_t a1 = a0;  // the end of this lowered run (any lowered heights)
      while (a1 < m && w_->posture[a1] != nominal_) ++a1;
      std::size_t b0 = a1;  // the next lowered run
      while (b0 < m && w_->posture[b0] == nominal_) ++b0;
      if (b0 == m) break;
      std::size_t b1 = b0;
      while (b1 < m && w_->posture[b1] != nominal_) ++b1;
      Posture low = w_->posture[a0];
      bool same_joints = true;
      for (std::size_t k = a0; k < b1; ++k) {
        if (w_->posture[k] == nominal_) continue;
        same_joints = same_joints && w_->posture[k].joints == low.joints;
        low.z = std::min(low.z, w_->posture[k].z);
      }
      bool ok = same_joints;
      for (std::size_t k = a0; ok && k < b1; ++k) ok = moveFree(k, low, k > a0);
      if (ok) {
        for (std::size_t k = a0; k < b1; ++k) w_->posture[k] = low;
        changed = true;
        continue;  // the joined run may join the next one too
      }
      a0 = b0;
    }
    return changed;
  }

  // A lowered run whose moves are each free at the nominal posture from standing needs no lower
  // waist, only the stops its changes make (a turn in place near a wall: free standing, not
  // flowing from the move before it, whose kind's envelope reaches farther): such runs at the
  // nominal posture, the walk without those stops. False when none changed.
  bool raiseStops() {
    bool changed = false;
    const std::size_t m = w_->posture.size();
    for (std::size_t r0 = 0; r0 < m;) {
      if (w_->posture[r0] == nominal_) {
        ++r0;
        continue;
      }
      std::size_t r1 = r0;
      while (r1 < m && w_->posture[r1] != nominal_) ++r1;
      bool ok = true;
      for (std::size_t k = r0; ok && k < r1; ++k)
        ok = w_->posture[k].joints == nominal_.joints && moveFree(k, nominal_, false);
      if (ok) {
        for (std::size_t k = r0; k < r1; ++k) w_->posture[k] = nominal_;
        changed = true;
      }
      r0 = r1;
    }
    return changed;
  }

  // Every lowered run beside a nominal stretch of more than `extra` moves goes on lowered over
  // `extra` of them: with `earlier`, the last ones before it (it starts lowered sooner; its first
  // move then flows from them), else the first ones after it (it is raised later); where they
  // are free lowered (one walking segment with the run). False when none changed.
  bool extendLowered(std::size_t extra, bool earlier) {
    bool changed = false;
    const std::size_t m = w_->posture.size();
    for (std::size_t r0 = 0; r0 < m;) {
      std::size_t r1 = r0 + 1;
      while (r1 < m && w_->posture[r1] == w_->posture[r0]) ++r1;
      std::size_t n0 = earlier ? r0 : r1, n1 = n0;  // the nominal stretch beside it
      if (earlier)
        while (n0 > 0 && w_->posture[n0 - 1] == nominal_) --n0;
      else
        while (n1 < m && w_->posture[n1] == nominal_) ++n1;
      const Posture low = w_->posture[r0];
      if (low != nominal_ && n1 - n0 > extra) {
        const std::size_t k0 = earlier ? r0 - extra : r1;  // the moves it takes: k0 + [0, extra)
        bool ok = true;
        for (std::size_t k = k0; ok && k < k0 + extra; ++k)
          ok = moveFree(k, low, !earlier || k > k0);
        if (earlier) ok = ok && moveFree(r0, low, true);
        if (ok) {
          for (std::size_t k = k0; k < k0 + extra; ++k) w_->posture[k] = low;
          changed = true;
          if (!earlier) r1 += extra;
        }
      }
      r0 = r1;
    }
    return changed;
  }

 private:
  // The cheapest free way from c to the tree's pose j (every leg one arc-checked move):
  //   direct   one arc to pose j (the tree's heading),
  //   arc      the circular arc to j's position (tangent to c's heading: it turns twice the
  //            bearing, as fast as turning in place while it walks forward),
  //   slide    a translation at c's heading and a turn to j's, or the turn first,
  //   turn-go  turn in place to face j (or to within the stance's sideways slack of facing
  //            it, either side: a smaller turn), then translate;
  // the last ones end at the heading they arrive with unless `exact` asks for j's heading
  // (then a turn in place follows).
  // `kind`: the kind of the leg walked before c on entry, of the last leg on success.
  // The cheapest of `options` (optionsFor(c, j)) below `budget` that is not known to be blocked
  // after a leg of kind `kind`; none if there is none.
  const Option* reach(const Options& options, const GlobalState& c, double budget, MotionKind kind,
                      double pq) const {
    for (const Option& o : options) {
      if (o.cost >= budget) break;
      const unsigned bit = 1u << static_cast<int>(kind);
      std::uint32_t& at = o.known_at[static_cast<std::size_t>(kind)];
      if (o.blocked_kinds & bit) continue;
      if (at == blocked_ + 1) return &o;  // nothing found blocked since it was maybe free
      if (o.legs.empty()) makeLegs(o, c, options.target);
      // Maybe free before: only the legs found blocked since can block it now.
      if (at > 0 && shortcuts_ ? !blockedSince(at - 1, o, 0, kind, c, pq)
                               : optionMaybeFree(o, kind, c, pq)) {
        at = blocked_ + 1;
        return &o;
      }
      o.blocked_kinds |= bit;
    }
    return nullptr;
  }

  // No leg of o (from c, after a leg of kind `kind`, at the posture of index pq) is known to be
  // blocked.
  bool optionMaybeFree(const Option& o, MotionKind kind, const GlobalState& c, double pq) const {
    const GlobalState* from = &c;
    for (std::size_t k = 0; k < o.legs.size(); ++k) {
      if (!maybeFree(k == 0 ? kind : o.kinds[k - 1], pq, *from, o.legs[k])) return false;
      from = &o.legs[k];
    }
    return true;
  }

  // Whether a leg of o from its k-th on (from `from`, after a leg of kind `kind`; the k-th's
  // start and kind before it given) is one of the legs found blocked since `since` legs were.
  bool blockedSince(std::uint32_t since, const Option& o, std::size_t k, MotionKind kind,
                    const GlobalState& from, double pq) const {
    const GlobalState* a = &from;
    for (; k < o.legs.size(); ++k) {
      const GlobalState& b = o.legs[k];
      const LegKey key = {static_cast<double>(kind), pq,       pq,       (*a)[kDofX], (*a)[kDofY],
                          (*a)[kDofTheta],           b[kDofX], b[kDofY], b[kDofTheta]};
      for (std::size_t n = since; n < blocked_keys_.size(); ++n)
        if (blocked_keys_[n] == key) return true;
      kind = o.kinds[k];
      a = &b;
    }
    return false;
  }

  // optionMaybeFree of the tree's own moves o from `from`: their legs after the first, the same
  // whatever their start, known as for reach().
  bool treeMaybeFree(const Option& o, MotionKind kind, const GlobalState& from, double pq) const {
    if (!shortcuts_) return optionMaybeFree(o, kind, from, pq);
    if (!maybeFree(kind, pq, from, o.legs[0])) return false;
    if (o.tail_blocked) return false;
    if (o.tail_at == blocked_ + 1 || o.legs.size() == 1) return true;
    bool free = true;
    if (o.tail_at > 0)
      free = !blockedSince(o.tail_at - 1, o, 1, o.kinds[0], o.legs[0], pq);
    else
      for (std::size_t k = 1; free && k < o.legs.size(); ++k)
        free = maybeFree(o.kinds[k - 1], pq, o.legs[k - 1], o.legs[k]);
    if (free)
      o.tail_at = blocked_ + 1;
    else
      o.tail_blocked = true;
    return free;
  }

  // The tree's own moves from pose i to pose j at posture q.
  // pq: q's index (postureIndex).
  const Option& treeMoves(std::size_t i, std::size_t j, const Posture& q, double pq) const {
    const std::array<double, 3> key = {static_cast<double>(i), static_cast<double>(j), pq};
    auto found = tree_moves_.find(key);
    if (found != tree_moves_.end()) return found->second;
    const GlobalState a = toGlobalState(withPosture(w_->poses[i], q));
    Option o;
    GlobalState from = a;
    for (std::size_t k = i + 1; k <= j; ++k) {
      o.legs.push_back(toGlobalState(withPosture(w_->poses[k], q)));
      o.kinds.push_back(PlanningContext::moveKind(from, o.legs.back()));
      from = o.legs.back();
    }
    o.cost = walkCost(a, o.legs);
    return tree_moves_.emplace(key, std::move(o)).first->second;
  }

  // The ways from c to pose j (reach()), cheapest first, each with its estimated footsteps;
  // built once per start state and pose.
  const Options& optionsFor(const GlobalState& c, std::size_t j, const Posture& q,
                            bool exact) const {
    // c stands at the run's posture q.
    const std::array<double, 6> key = {
        c[kDofX],         c[kDofY], c[kDofTheta], postureIndex(c), static_cast<double>(j),
        exact ? 1.0 : 0.0};
    auto found = options_.find(key);
    if (found != options_.end()) return found->second;
    const PathState& pj = w_->poses[j];
    Options sorted;
    sorted.reserve(9);
    GlobalState& target = sorted.target;
    target = {pj.x, pj.y, pj.theta, q.z};
    target.insert(target.end(), q.joints.begin(), q.joints.end());
    // Two legs are the same states (as GlobalState's ==) when their poses are and their
    // postures, c's or the target's, are.
    const bool same_posture =
        c.size() == target.size() && std::equal(c.begin() + kDofZ, c.end(), target.begin() + kDofZ);
    const std::array<double, 3> pc = {c[kDofX], c[kDofY], c[kDofTheta]};
    const std::array<double, 3> pt = {target[kDofX], target[kDofY], target[kDofTheta]};
    // Each way with its legs that neither move nor turn dropped (none left: the target), tried
    // once (the same legs twice are the first's), priced.
    auto add = [&](Option&& o) {
      std::array<bool, 3> keep{};
      for (std::size_t i = 0; i < o.n; ++i) {
        const std::array<double, 3>& from = i == 0 ? pc : o.poses[i - 1];
        const std::array<double, 3>& to = o.poses[i];
        keep[i] = std::hypot(to[0] - from[0], to[1] - from[1]) > 1e-9 ||
                  std::fabs(wrapAngle(to[2] - from[2])) > 1e-9;
      }
      std::size_t kept = 0;
      for (std::size_t i = 0; i < o.n; ++i)
        if (keep[i]) {
          o.poses[kept] = o.poses[i];
          o.from_c[kept] = o.from_c[i];
          ++kept;
        }
      o.n = kept;
      if (o.n == 0) {
        o.poses[0] = pt;
        o.from_c[0] = false;
        o.n = 1;
      }
      auto same = [&](const Option& e) {
        if (e.n != o.n) return false;
        for (std::size_t i = 0; i < o.n; ++i)
          if (e.poses[i] != o.poses[i] || (e.from_c[i] != o.from_c[i] && !same_posture))
            return false;
        return true;
      };
      if (std::any_of(sorted.begin(), sorted.end(), same)) return;
      const std::array<double, 3>* from = &pc;
      for (std::size_t i = 0; i < o.n; ++i) {
        o.cost += moveSteps(from->data(), o.poses[i].data());
        from = &o.poses[i];
      }
      sorted.push_back(std::move(o));
    };
    // A way of up to three legs: each a pose, at c's posture (true) or the target's.
    auto way = [](std::initializer_list<std::pair<std::array<double, 3>, bool>> legs) {
      Option o;
      for (const auto& [pose, from_c] : legs) {
        o.poses[o.n] = pose;
        o.from_c[o.n] = from_c;
        ++o.n;
      }
      return o;
    };
    auto at = [](std::array<double, 3> p, double theta) {
      p[2] = theta;
      return p;
    };
    const bool turn = std::fabs(wrapAngle(target[kDofTheta] - c[kDofTheta])) > 1e-9;
    add(way({{pt, false}}));
    if (turn) {
      // A translation at the current heading, then the turn; the turn in place first.
      add(way({{at(pt, c[kDofTheta]), false}, {pt, false}}));
      add(way({{at(pc, target[kDofTheta]), true}, {pt, false}}));
    }
    const double ex = target[kDofX] - c[kDofX], ey = target[kDofY] - c[kDofY];
    if (std::hypot(ex, ey) > 1e-6) {
      const double bearing = std::atan2(ey, ex);
      const double rel = wrapAngle(bearing - c[kDofTheta]);
      if (std::fabs(rel) > 1e-9 && std::fabs(rel) < 0.5 * M_PI) {
        const std::array<double, 3> arc = at(pt, wrapAngle(c[kDofTheta] + 2.0 * rel));
        add(exact ? way({{arc, false}, {pt, false}}) : way({{arc, false}}));
      }
      // Within the slack the sub-moves of a full stride still alternate the feet.
      const double cone = 0.999 * std::atan2(slack_, limits_.max_forward);
      // Facing across the way (the target on the left or the right): a sidestep, slow but the
      // only way through an opening narrower than the robot is wide.
      for (double off : {0.0, cone, -cone, -0.5 * M_PI, 0.5 * M_PI}) {
        const double face = wrapAngle(bearing + off);  // face the way, then go
        add(exact ? way({{at(pc, face), true}, {at(pt, face), false}, {pt, false}})
                  : way({{at(pc, face), true}, {at(pt, face), false}}));
      }
    }
    // Cheapest first, ties in the order above (a stable sort; at most 9 options: insertion
    // sort, no buffer to allocate).
    for (std::size_t i = 1; i < sorted.size(); ++i)
      for (std::size_t k = i; k > 0 && sorted[k].cost < sorted[k - 1].cost; --k)
        std::swap(sorted[k], sorted[k - 1]);
    return options_.emplace(key, std::move(sorted)).first->second;
  }

  // Estimated footsteps of a chain of moves from c (estimatedSteps of each).
  double walkCost(const GlobalState& c, const std::vector<GlobalState>& legs) const {
    double steps = 0.0;
    const GlobalState* from = &c;
    for (const GlobalState& to : legs) {
      steps += moveSteps(*from, to);
      from = &to;
    }
    return steps;
  }

  double moveSteps(const GlobalState& from, const GlobalState& to) const {
    return moveSteps(from.data() + kDofX, to.data() + kDofX);
  }
  // The same for poses (x, y, θ).
  double moveSteps(const double* from, const double* to) const {
    const StepsTable::Key key = {slack_, from[0], from[1], from[2], to[0], to[1], to[2]};
    if (const double* known = steps_.find(key)) return *known;
    // estimatedSteps reads the states' poses only.
    std::copy(from, from + 3, pose_a_.begin());
    std::copy(to, to + 3, pose_b_.begin());
    const double steps = estimatedSteps(pose_a_, pose_b_, limits_, slack_);
    steps_.insert(key, steps);
    return steps;
  }

  // optionsFor's option o from c to `target` as states, with their kinds.
  void makeLegs(const Option& o, const GlobalState& c, const GlobalState& target) const {
    o.legs.reserve(o.n);
    o.kinds.reserve(o.n);
    const GlobalState* from = &c;
    for (std::size_t i = 0; i < o.n; ++i) {
      GlobalState g = o.from_c[i] ? c : target;
      std::copy(o.poses[i].begin(), o.poses[i].end(), g.begin() + kDofX);
      o.legs.push_back(std::move(g));
      o.kinds.push_back(PlanningContext::moveKind(*from, o.legs.back()));
      from = &o.legs.back();
    }
  }

  // Raised, move k flows from move k - 1 and into move k + 1 where those are at the nominal
  // posture: both pairs are checked.
  void raiseToNominal() {
    const std::size_t m = w_->posture.size();
    for (std::size_t k = 0; k < m; ++k) {
      if (w_->posture[k] == nominal_) continue;
      if (!moveFree(k, nominal_, k > 0 && w_->posture[k - 1] == nominal_)) continue;
      if (k + 1 < m && w_->posture[k + 1] == nominal_ && !moveFree(k + 1, nominal_, true)) continue;
      w_->posture[k] = nominal_;
    }
  }

  // A few moves at the nominal posture between two lowered ones cost two posture changes (each a
  // stop): walked lowered like the move before them instead, when that is free (a run lowered at
  // several heights is then walked at its lowest, lowestOfRuns).
  void fillShortGaps() {
    constexpr std::size_t kMaxGap = 12;
    const std::size_t m = w_->posture.size();
    for (std::size_t g0 = 1; g0 < m; ++g0) {
      if (w_->posture[g0] != nominal_ || w_->posture[g0 - 1] == nominal_) continue;
      std::size_t g1 = g0;
      while (g1 < m && w_->posture[g1] == nominal_) ++g1;
      if (g1 == m || g1 - g0 > kMaxGap) continue;
      const Posture& low = w_->posture[g0 - 1];
      if (w_->posture[g1].joints != low.joints) continue;
      bool ok = true;
      for (std::size_t k = g0; ok && k < g1; ++k) ok = moveFree(k, low, true);
      ok = ok && (w_->posture[g1] != low || moveFree(g1, low, true));
      if (ok)
        for (std::size_t k = g0; k < g1; ++k) w_->posture[k] = low;
    }
  }

  // A run of lowered moves at several heights is walked at its lowest, when that is free.
  void lowestOfRuns() {
    const std::size_t m = w_->posture.size();
    for (std::size_t r0 = 0; r0 < m;) {
      std::size_t r1 = r0;
      while (r1 < m && w_->posture[r1] != nominal_) ++r1;
      if (r1 > r0 + 1) tryCommonPosture(r0, r1);
      r0 = r1 + 1;
    }
  }

  void tryCommonPosture(std::size_t r0, std::size_t r1) {
    Posture low = w_->posture[r0];
    for (std::size_t k = r0; k < r1; ++k) {
      if (w_->posture[k].joints != low.joints) return;
      low.z = std::min(low.z, w_->posture[k].z);
    }
    // One walking segment at `low` (the moves around the run stay at other postures).
    for (std::size_t k = r0; k < r1; ++k)
      if (!moveFree(k, low, k > r0)) return;
    for (std::size_t k = r0; k < r1; ++k) w_->posture[k] = low;
  }

  // Posture before / after pose i (the start and end postures at the ends).
  const Posture& before(std::size_t i) const { return i == 0 ? w_->start : w_->posture[i - 1]; }
  const Posture& after(std::size_t i) const {
    return i == w_->posture.size() ? w_->end : w_->posture[i];
  }

  bool changeFree(std::size_t i) const {
    return changeFreeAt(toGlobalState(w_->poses[i]), before(i), after(i));
  }

  // A posture change that is not free standing where it now happens: both neighbouring moves go
  // back to the tree's postures (whose changes the planner checked), until none is left.
  void keepFreePostureChanges(const std::vector<Posture>& tree) {
    for (bool changed = true; changed;) {
      changed = false;
      for (std::size_t i = 0; i < w_->poses.size(); ++i) {
        if (changeFree(i)) continue;
        for (std::size_t k : {i - 1, i})
          if (k < w_->posture.size() && w_->posture[k] != tree[k]) {
            w_->posture[k] = tree[k];
            changed = true;
          }
      }
    }
  }

  // False only for a leg already checked and blocked.
  // a and b at the posture of index pq.
  bool maybeFree(MotionKind previous, double pq, const GlobalState& a, const GlobalState& b) const {
    const LegKey key = {static_cast<double>(previous),
                        pq,
                        pq,
                        a[kDofX],
                        a[kDofY],
                        a[kDofTheta],
                        b[kDofX],
                        b[kDofY],
                        b[kDofTheta]};
    const auto it = checked_.find(key);
    return it == checked_.end() || it->second;
  }

  // A leg as a key: the kind before it, both base poses and both postures (by their index
  // among the postures seen; exact comparison).
  using LegKey = std::array<double, 9>;
  LegKey legKey(MotionKind previous, const GlobalState& a, const GlobalState& b) const {
    return {static_cast<double>(previous),
            postureIndex(a),
            postureIndex(b),
            a[kDofX],
            a[kDofY],
            a[kDofTheta],
            b[kDofX],
            b[kDofY],
            b[kDofTheta]};
  }
  double postureIndex(const GlobalState& g) const {
    for (std::size_t i = 0; i < postures_.size(); ++i)
      if (std::equal(g.begin() + kDofZ, g.end(), postures_[i].begin()))
        return static_cast<double>(i);
    postures_.emplace_back(g.begin() + kDofZ, g.end());
    return static_cast<double>(postures_.size() - 1);
  }

  // walkLegFree, each leg checked once: the same leg comes up from several poses and options.
  bool legFree(MotionKind previous, const GlobalState& a, const GlobalState& b) const {
    LegKey key = legKey(previous, a, b);
    const auto it = checked_.find(key);
    if (it != checked_.end()) return it->second;
    // Its probes already passed (legProbesFree): not made again, the answer is the same.
    const bool probed = probed_.count(key) > 0;
    // Or checked already in this plan (another call of shortenWalk, or the walk's merges).
    const bool free =
        memoLegFree(ctx_, walkMemo(ctx_, limits_), previous, a, b, limits_, 0.0, probed);
    if (!free) block(key);
    checked_.emplace(std::move(key), free);
    return free;
  }

  // False when walkLegFree is: the exact probes of its arcs (PlanningContext::arcProbesFree)
  // fail, or it is known blocked. A leg they find blocked is known blocked.
  bool legProbesFree(MotionKind previous, const GlobalState& a, const GlobalState& b) const {
    LegKey key = legKey(previous, a, b);
    const auto it = checked_.find(key);
    if (it != checked_.end()) return it->second;
    if (probed_.count(key) > 0) return true;
    const bool free = walkLegProbesFree(ctx_, previous, a, b, limits_);
    if (free) {
      probed_.insert(std::move(key));
    } else {
      block(key);
      checked_.emplace(std::move(key), false);
    }
    return free;
  }

  // A leg found blocked (for reach()'s answers since).
  void block(const LegKey& key) const {
    ++blocked_;
    blocked_keys_.push_back(key);
  }

  const PlanningContext& ctx_;
  Walk* w_;
  ShortWalkLimits limits_;
  std::size_t min_candidates_ = kCandidates;
  const bool shortcuts_ = shortWalkShortcuts();
  Posture nominal_;
  double slack_ = 0.0;  // [m]
  std::unordered_map<LegKey, bool, ArrayHash<9>>& checked_;
  std::unordered_set<LegKey, ArrayHash<9>>& probed_;
  mutable std::uint32_t blocked_ = 0;         // legs checked and found blocked
  mutable std::vector<LegKey> blocked_keys_;  // which, in that order
  mutable GlobalState pose_a_ = GlobalState(3), pose_b_ = GlobalState(3);  // moveSteps' states
  std::vector<std::vector<double>>& postures_;                             // z and joints
  static StepsTable& stepsTable(const PlanningContext& ctx, const ShortWalkLimits& limits,
                                LegCache& cache) {
    WalkMemo* memo = walkMemo(ctx, limits);
    return memo ? memo->steps : cache.steps;
  }
  StepsTable& steps_;
  mutable std::unordered_map<std::array<double, 6>, Options, ArrayHash<6>> options_;
  mutable std::unordered_map<std::array<double, 3>, Option, ArrayHash<3>> tree_moves_;
  // Per run and state: optionsFor of each of the run's ends (null until asked).
  mutable std::unordered_map<std::array<double, 7>, Row, ArrayHash<7>> rows_;
  Row& rowFor(const GlobalState& c, double pq, std::size_t r0, std::size_t r1,
              bool exact_end) const {
    return rows_[{c[kDofX], c[kDofY], c[kDofTheta], pq, static_cast<double>(r0),
                  static_cast<double>(r1), exact_end ? 1.0 : 0.0}];
  }
  // The row of a label's state: its option's end (kept with the option), or the run's start.
  template <class Label>
  Row& rowOf(const Label& from, double pq, std::size_t r0, std::size_t r1, bool exact_end) const {
    if (!from.legs) return rowFor(*from.at, pq, r0, r1, exact_end);
    const Option& o = *from.legs;
    const std::array<double, 4> run = {pq, static_cast<double>(r0), static_cast<double>(r1),
                                       exact_end ? 1.0 : 0.0};
    if (!o.row || o.row_run != run) {
      o.row = &rowFor(*from.at, pq, r0, r1, exact_end);
      o.row_run = run;
    }
    return *o.row;
  }
  using RunKey = std::array<double, 10>;
  struct RunResult {
    bool ok = false;
    std::vector<GlobalState> legs;
    GlobalState c;
    MotionKind last = MotionKind::Waist;
  };
  mutable std::unordered_map<RunKey, RunResult, ArrayHash<10>> runs_;

 public:
};

}  // namespace

bool walkLegFree(const PlanningContext& ctx, collision::MotionKind previous, const GlobalState& a,
                 const GlobalState& b, const ShortWalkLimits& limits, double clearance) {
  return memoLegFree(ctx, walkMemo(ctx, limits), previous, a, b, limits, clearance, false);
}

bool walkLegProbesFree(const PlanningContext& ctx, collision::MotionKind previous,
                       const GlobalState& a, const GlobalState& b, const ShortWalkLimits& limits) {
  WalkMemo* memo = walkMemo(ctx, limits);
  BitsKey key;
  if (memo) {
    key = bitsKey({static_cast<double>(previous)}, a, b);
    const auto it = memo->probes.find(key);
    if (it != memo->probes.end()) return it->second;
    // A leg free in full passes its probes.
    const auto leg = memo->legs.find(bitsKey({static_cast<double>(previous), 0.0}, a, b));
    if (leg != memo->legs.end() && leg->second) return true;
  }
  const bool free = forEachWalkLegPart(
      previous, a, b, limits, [&](const GlobalState& from, const GlobalState& to, MotionKind kind) {
        return partProbesFree(ctx, memo, from, to, kind);
      });
  if (memo) memo->probes.emplace(std::move(key), free);
  return free;
}

namespace {

// The footstep sequencer's landing test without the sole-rectangle clearance: foot `left` (else
// the right one) landing at d·F(s) from the square stance, F(other) supporting (y and yaw
// mirrored for the right foot, so positive = outward). c, s: cos and sin of d.theta.
// Inlined: estimatedSteps calls it twice per split it tries (a call costs as much as its body).
[[gnu::always_inline]] inline bool landingOk(const common::PlanarPose& d, double c, double s,
                                             bool left, double half_separation,
                                             const ShortWalkLimits& l) {
  constexpr double kEps = 1e-9;
  const double h = left ? half_separation : -half_separation;
  // common::relative({0, -h, 0}, common::compose(d, {0, h, 0})), written out.
  const common::PlanarPose rel = {d.x - s * h, (d.y + c * h) + h, wrapAngle(d.theta)};
  const double ry = left ? rel.y : -rel.y, ryaw = left ? rel.theta : -rel.theta;
  return rel.x <= l.max_forward + kEps && rel.x >= -l.max_backward - kEps &&
         ry >= l.min_foot_separation - kEps && ry <= 2.0 * half_separation + l.max_lateral + kEps &&
         ryaw <= l.max_turn + kEps && ryaw >= -l.max_turn_inward - kEps;
}

// cos and sin of th; of ±0 (a move without a turn: most sidesteps) without calling them, the
// same values (cos ±0 = 1, sin ±0 = ±0).
[[gnu::always_inline]] inline void sinCosOf(double th, double& c, double& s) {
  if (th == 0.0) {
    c = 1.0;
    s = th;
  } else {
    c = std::cos(th);
    s = std::sin(th);
  }
}

}  // namespace

double estimatedSteps(const GlobalState& from, const GlobalState& to, const ShortWalkLimits& limits,
                      double slack) {
  constexpr double kTol = 1e-9;
  constexpr int kMaxSplit = 400;
  const double chord = std::hypot(to[kDofX] - from[kDofX], to[kDofY] - from[kDofY]);
  const double w = std::fabs(wrapAngle(to[kDofTheta] - from[kDofTheta]));
  if (chord < kTol && w < kTol) return 0.0;
  // As FootstepSequencer::stepLimitSplit: the fewest sub-moves (along the arc the walker walks,
  // arcStep) one foot can take (the leading one, the other closing up beside it: two steps
  // each), or, when fewer steps, a split that both feet can take in turn (the feet alternate,
  // toeing in on a turn: one step per sub-move and the closing step).
  const double h = 0.5 * (slack + limits.min_foot_separation);
  const ArcSteps arc(from, to);
  // Whether the left and the right foot can take the sub-move of split m (the last m's kept:
  // one() and both() ask for the same m).
  int tested = 0;
  bool left_ok = false, right_ok = false;
  auto feet = [&](int m) {
    if (m == tested) return;
    const common::PlanarPose d = arc.at(1.0 / m);
    double c, s;
    sinCosOf(d.theta, c, s);
    left_ok = landingOk(d, c, s, true, h, limits);
    right_ok = landingOk(d, c, s, false, h, limits);
    tested = m;
  };
  // Bounds of split m's sub-move d from its twist t·(vx, vy, w) without trigonometry
  // (sin θ / θ >= 1 - θ²/6, |1 - cos θ| / |θ| <= |θ| / 2, |sin θ| <= |θ|, cos θ >= 1 - θ²/2):
  // false proves that no foot (`both`: not both feet) can land it; by a margin far above the
  // rounding of either computation, so one() and both() are only asked where they may pass.
  constexpr double kMargin = 1e-9;
  const double max_yaw = std::max(limits.max_turn, limits.max_turn_inward) + kTol + kMargin;
  const double inner = 2.0 * h - limits.min_foot_separation + kTol + kMargin;
  auto may = [&](int m, bool both_feet) {
    const double t = 1.0 / m;
    const double th = arc.w() * t, x = arc.vx() * t, y = arc.vy() * t;
    const double ath = std::fabs(th);
    if (ath > max_yaw) return false;
    const double a_lo = 1.0 - th * th / 6.0, b_hi = 0.5 * ath;
    const double x_lo = (x >= 0.0 ? a_lo * x : x) - b_hi * std::fabs(y);
    const double x_hi = (x >= 0.0 ? x : a_lo * x) + b_hi * std::fabs(y);
    const double y_lo = a_lo * std::fabs(y) - b_hi * std::fabs(x);
    if (both_feet) {
      // Both: rel.x = d.x ∓ sin θ·h <= max_forward for both, and the inner one's |d.y| within
      // the stance's slack.
      if (x_lo > limits.max_forward + kTol + kMargin || y_lo > inner) return false;
    }
    return x_lo - ath * h <= limits.max_forward + kTol + kMargin &&
           x_hi + ath * h >= -limits.max_backward - kTol - kMargin &&
           y_lo <= std::max(0.5 * th * th * h + limits.max_lateral + kTol + kMargin, inner);
  };
  const bool bounds = shortWalkShortcuts();
  auto one = [&](int m) {
    if (bounds && !may(m, false)) return false;
    feet(m);
    return left_ok || right_ok;
  };
  auto both = [&](int m) {
    if (bounds && !may(m, true)) return false;
    feet(m);
    return left_ok && right_ok;
  };
  // No split below this can be taken (the search starts there; the same count, without the
  // landing tests of the splits too coarse to pass): a landing moves the foot at most `stride`
  // from where it stood, and the body's sub-move (a chord of the arc, the m chords summing to
  // at least the whole move's) at most stride + h·|turn| with it; every sub-move turns |w| / m.
  const double turn = std::max(limits.max_turn, limits.max_turn_inward);
  // This stride and the uneven search's bound_stride depend on the limits and the stance only:
  // kept from the last call (one plan asks with the same ones), two hypot calls fewer.
  struct Strides {
    std::array<double, 5> key{};
    double stride = 0.0, bound = 0.0;
    bool set = false;
  };
  thread_local Strides strides;
  const std::array<double, 5> strides_key = {limits.max_forward, limits.max_backward,
                                             limits.max_lateral, limits.min_foot_separation, h};
  if (!strides.set ||
      std::memcmp(strides.key.data(), strides_key.data(), sizeof strides_key) != 0) {
    strides.key = strides_key;
    strides.stride = std::hypot(std::max(limits.max_forward, limits.max_backward),
                                std::max(limits.max_lateral, 2.0 * h - limits.min_foot_separation));
    strides.bound = std::hypot(limits.max_forward, std::clamp(2.0 * h - limits.min_foot_separation,
                                                              0.0, limits.max_lateral));
    strides.set = true;
  }
  const double stride = strides.stride;
  int lead = 1;
  if (turn > 0.0 && stride > 0.0)
    lead = static_cast<int>(std::clamp(0.999 * std::max(chord / (stride + h * turn), w / turn), 1.0,
                                       static_cast<double>(kMaxSplit)));
  // The first split from m that may() does not reject by y_lo > y_max alone: y_lo >=
  // A·|vy|/m - B/m² (a_lo >= A = 1 - max_yaw²/6, B = |w|·|vx| / 2), above y_max for every m
  // between the roots of y_max·m² - A·|vy|·m + B; the interval narrowed by margins far above
  // rounding (the discriminant's too). The same splits tested, without the ones may() rejects
  // (a long sidestep's dozen).
  auto lateralStart = [&](int m, double y_max) {
    const double A = 1.0 - max_yaw * max_yaw / 6.0, avy = std::fabs(arc.vy());
    const double Y = y_max + 1e-12, B = 0.5 * std::fabs(arc.w()) * std::fabs(arc.vx());
    if (!bounds || !(A > 0.0) || !(avy > 0.0) || !(Y > 0.0)) return m;
    const double disc = A * A * avy * avy - 4.0 * Y * B - 1e-9 * A * A * avy * avy;
    if (!(disc > 0.0)) return m;
    const double c = A * avy / (2.0 * Y), r = std::sqrt(disc) / (2.0 * Y);
    const double lo = (c - r) * (1.0 + 1e-9) + 1e-9, hi = (c + r) * (1.0 - 1e-9) - 1e-9;
    if (!(m > lo && m < hi)) return m;
    return static_cast<int>(std::min<double>(std::ceil(hi), kMaxSplit));
  };
  lead = lateralStart(
      lead, std::max(0.5 * max_yaw * max_yaw * h + limits.max_lateral + kTol + kMargin, inner));
  while (lead < kMaxSplit && !one(lead)) ++lead;
  int steps = 2 * lead;
  for (int m = lateralStart(lead, inner); m + 1 < 2 * lead; ++m)
    if (both(m)) {
      steps = m + 1;
      break;
    }
  // The uneven alternation (common/uneven_split.h) where it takes fewer steps, as the
  // sequencer: only past a split that alternates at lead, led by the outer foot of a lateral or
  // turning move, each sub-move within walkDurationLowerBound's stride and max_turn, the inner
  // foot landing at least uneven_min_separation from the support.
  if (steps <= lead + 1) return steps;
  const common::PlanarPose d_lead = arc.at(1.0 / lead);
  if (std::fabs(d_lead.y) <= 1e-9 && std::fabs(d_lead.theta) <= 1e-9) return steps;
  const bool outer_left = std::fabs(d_lead.y) > 1e-9 ? d_lead.y > 0.0 : d_lead.theta > 0.0;
  const double bound_stride = strides.bound;
  ShortWalkLimits inner_limits = limits;
  inner_limits.min_foot_separation = limits.uneven_min_separation;
  const double stride_sq = (bound_stride + 1e-9) * (bound_stride + 1e-9);
  // arc.at(f) with its sine and cosine kept for the landing test (one sincos per share tried).
  auto share_ok = [&](bool outer, double f) {
    const double th = arc.w() * f;
    if (std::fabs(th) > limits.max_turn + 1e-9) return false;
    double c, s;
    sinCosOf(th, c, s);
    double a = 1.0, b = 0.5 * th;
    if (std::fabs(th) > 1e-9) {
      a = s / th;
      b = (1.0 - c) / th;
    }
    const double vx = arc.vx() * f, vy = arc.vy() * f;
    const common::PlanarPose d = {a * vx - b * vy, b * vx + a * vy, th};
    if (d.x * d.x + d.y * d.y > stride_sq) return false;
    return landingOk(d, c, s, outer == outer_left, h, outer ? limits : inner_limits);
  };
  const common::UnevenSplit u = common::unevenSplit([&](double f) { return share_ok(true, f); },
                                                    [&](double f) { return share_ok(false, f); },
                                                    steps, lead > 1 ? 1.0 / (lead - 1) : 1.0,
                                                    /*count_only=*/true);
  if (u.n == 0 || !share_ok(true, u.outer) || !share_ok(false, u.inner)) return steps;
  return u.n + 1.0;
}

double postureChangeSteps(double dz, const WaistRampTiming& timing) {
  constexpr double kPostureChangeSteps = 5.0;
  return kPostureChangeSteps +
         common::quinticChangeTime(dz, timing.waist_change_speed, 0.0) / timing.step_period;
}

double stanceSlack(const model::RobotModel& robot, const ShortWalkLimits& limits) {
  const double separation =
      robot.legGeometry(model::Side::Left).hip.y() - robot.legGeometry(model::Side::Right).hip.y();
  return std::clamp(separation - limits.min_foot_separation, 0.0, limits.max_lateral);
}

GlobalState toGlobalState(const PathState& p) {
  GlobalState g = {p.x, p.y, p.theta, p.z};
  g.insert(g.end(), p.joints.begin(), p.joints.end());
  return g;
}

PathState withState(PathState p, const GlobalState& g) {
  p.x = g[kDofX];
  p.y = g[kDofY];
  p.theta = g[kDofTheta];
  p.z = g[kDofZ];
  p.joints.assign(g.begin() + kNumBaseDofs, g.end());
  return p;
}

namespace {

// The short walk of sh's walk (its postures set): the states of its legs and posture changes,
// consecutive legs merged; none when it cannot be walked.
std::optional<std::vector<GlobalState>> walkStates(const PlanningContext& context,
                                                   const std::vector<PathState>& path,
                                                   const Shortener& sh,
                                                   const ShortWalkLimits& limits) {
  const Walk& w = sh.walk();
  const std::size_t m = w.posture.size();
  // The walk run by run; run k ends at the tree's heading when exact[k] (the last one always,
  // at the goal), else at a free one. Returns the index of the run it cannot walk (or whose
  // posture change is not free where the walk stands), m + 1 on success.
  std::size_t runs = 0;
  for (std::size_t r0 = 0; r0 < m; ++runs) {
    std::size_t r1 = r0 + 1;
    while (r1 < m && w.posture[r1] == w.posture[r0]) ++r1;
    r0 = r1;
  }
  std::vector<char> exact(runs, 0);
  exact.back() = 1;
  auto assemble = [&](std::vector<GlobalState>& out) -> std::size_t {
    GlobalState c = toGlobalState(path.front());
    out = {c};
    Posture current = w.start;
    collision::MotionKind last = collision::MotionKind::Waist;  // of the leg walked last
    std::size_t run = 0;
    for (std::size_t r0 = 0; r0 < m; ++run) {
      std::size_t r1 = r0 + 1;
      while (r1 < m && w.posture[r1] == w.posture[r0]) ++r1;
      const Posture& q = sh.postureOfMove(r0);
      // The change to this run's posture, where the walk stands now, else at the tree's heading.
      if (!sh.changeFreeAt(c, current, q) &&
          !(sh.alignTo(r0, c, last, out) && sh.changeFreeAt(c, current, q)))
        return run;
      if (current != q) {
        const Posture mid = Shortener::midPosture(current, q);
        if (mid != current && mid != q) out.push_back(Shortener::withPostureG(c, mid));
        out.push_back(c = Shortener::withPostureG(c, q));
        last = collision::MotionKind::Waist;  // walking stopped for the change
      }
      current = q;
      // Where the walk goes on: from this run's end to the tree's pose kLookAhead moves on
      // (not the next run's end: a run's result then stays the same when a later boundary moves).
      double next_bearing = std::numeric_limits<double>::quiet_NaN();
      if (r1 < m) {
        const PathState& p1 = w.poses[r1];
        const PathState& p2 = w.poses[std::min(m, r1 + kLookAhead)];
        if (std::hypot(p2.x - p1.x, p2.y - p1.y) > 1e-6)
          next_bearing = std::atan2(p2.y - p1.y, p2.x - p1.x);
      }
      if (!sh.walkRun(r0, r1, exact[run] != 0, next_bearing, c, last, out)) return run;
      r0 = r1;
    }
    if (!sh.changeFreeAt(c, current, w.end)) return runs;
    if (current != w.end) {
      const Posture mid = Shortener::midPosture(current, w.end);
      if (mid != current && mid != w.end) out.push_back(Shortener::withPostureG(c, mid));
      out.push_back(Shortener::withPostureG(c, w.end));
    }
    return m + 1;
  };
  // A run that ends at a free heading may leave the next one no way on: then that run ends at
  // the tree's heading, and so on back (every run at the tree's heading at worst).
  std::vector<GlobalState> out;
  for (;;) {
    const std::size_t failed = assemble(out);
    if (failed == m + 1) break;
    std::size_t k = failed;
    while (k > 0 && exact[k - 1]) --k;
    if (k == 0) return std::nullopt;
    exact[k - 1] = 1;
  }
  // Consecutive legs of one kind along one line (forward, backward, sideways) or turns in place
  // at one spot become one leg (one command), when that is free as one leg.
  {
    std::vector<GlobalState> merged = {out.front()};
    for (std::size_t i = 1; i < out.size(); ++i) {
      const std::size_t k = merged.size();
      if (k >= 2) {
        const GlobalState& a = merged[k - 2];
        const GlobalState& b = merged[k - 1];
        const collision::MotionKind ab = PlanningContext::moveKind(a, b);
        // The leg walked before a (a posture change, or the start: standing).
        const collision::MotionKind before =
            k >= 3 ? PlanningContext::moveKind(merged[k - 3], a) : collision::MotionKind::Waist;
        if (ab != collision::MotionKind::Any && ab != collision::MotionKind::Waist &&
            PlanningContext::moveKind(b, out[i]) == ab &&
            PlanningContext::moveKind(a, out[i]) == ab &&
            walkLegFree(context, before, a, out[i], limits)) {
          merged.back() = out[i];
          continue;
        }
      }
      merged.push_back(out[i]);
    }
    out = merged;
  }
  return out;
}

}  // namespace

namespace {

// Back to path states; the level of each is that of the tree state it stands at or nearest.
std::vector<PathState> toPathStates(const std::vector<GlobalState>& out,
                                    const std::vector<PathState>& path) {
  std::vector<PathState> result;
  for (const GlobalState& g : out) {
    PathState p = path.front();
    double best = 1e300;
    for (const PathState& t : path) {
      const double d = std::hypot(t.x - g[kDofX], t.y - g[kDofY]);
      if (d < best) {
        best = d;
        p.level = t.level;
        p.level_name = t.level_name;
      }
    }
    result.push_back(withState(p, g));
  }
  return result;
}

// shortenWalk's pass over `path`; `cost` is the result's estimate (chainCost), infinite when it
// is `path` itself (nothing shorter found: plan() then tries the tree's own moves). `stopless`,
// if given, receives the walk with the lowered runs that only stop it raised (raiseStops) when
// that is not the result (empty if none): costlier as it is, it may sidestep where a second
// pass finds a shorter way (shortenWalk).
std::vector<PathState> shortenOnce(const PlanningContext& context,
                                   const std::vector<PathState>& path,
                                   const ShortWalkLimits& limits, LegCache& cache, double& cost,
                                   std::vector<PathState>* stopless = nullptr,
                                   std::size_t min_candidates = kCandidates) {
  cost = std::numeric_limits<double>::infinity();
  if (stopless) stopless->clear();
  Walk w;
  if (path.size() < 2 || !split(path, w) || w.posture.empty()) return path;
  Shortener sh(context, w, limits, cache);
  sh.setMinCandidates(min_candidates);
  sh.run();
  std::optional<std::vector<GlobalState>> best = walkStates(context, path, sh, limits);
  // The tree often lowers its waist for a turn in place by an obstacle that only needs the walk
  // to stop there (the two changes are the stops): the walk at the nominal posture instead.
  std::optional<std::vector<GlobalState>> raised;
  if (stopless) {
    Walk r = w;
    sh.setWalk(&r);
    if (sh.raiseStops()) raised = walkStates(context, path, sh, limits);
    sh.setWalk(&w);
  }
  // Variants of the posture, the cheapest walk kept: lowered stretches joined across the nominal
  // moves between them (one stop down and one up instead of two of each) ...
  Walk chosen = w;
  // The walk of variant v (from `change`, when it changes anything) kept where it is cheaper.
  auto tryVariant = [&](Walk v, auto&& change) {
    sh.setWalk(&v);
    if (!change()) return;
    std::optional<std::vector<GlobalState>> alt = walkStates(context, path, sh, limits);
    if (alt && (!best || sh.chainCost(*alt) < sh.chainCost(*best))) {
      best = alt;
      chosen = v;
    }
  };
  tryVariant(w, [&] { return sh.joinLowered(); });
  // ... raising the waist a little farther on than the tree did (it may let the walk stand up
  // facing where it goes on: the tree stood up where its heading fitted) ...
  for (std::size_t extra : kLaterRaise)
    tryVariant(chosen, [&] { return sh.extendLowered(extra, false); });
  // Likewise lowering a little earlier (the tree lowered where its heading fitted, too).
  for (std::size_t extra : kEarlierLower)
    tryVariant(chosen, [&] { return sh.extendLowered(extra, true); });
  sh.setWalk(&w);  // the variants are gone
  if (raised && (!best || sh.chainCost(*raised) < sh.chainCost(*best)))
    best = raised;
  else if (raised)
    *stopless = toPathStates(*raised, path);
  if (!best) return path;
  const std::vector<GlobalState>& out = *best;
  // Never more estimated footsteps than the tree's own moves.
  if (sh.chainCost(out) >= sh.treeCost(path)) return path;
  cost = sh.chainCost(out);
  return toPathStates(out, path);
}

// The walk with each long sideways translation (a leg of at least kSlowLateral sideways, slow:
// two steps per max_lateral), or arc that crabs as far sideways of a pure circular arc (the
// walker takes as many steps for it, or more: its leg joint limits split it finer), cut into
// pieces of at most kSidestepPiece: poses along it (on its arc), where a second pass may turn
// to walk part of the way forward (the tree's poses seldom lie where a sidestep is best begun,
// e.g. just before an opening narrower than the robot, or ended).
std::vector<PathState> splitSidesteps(const std::vector<PathState>& walk) {
  constexpr double kSlowLateral = 0.2;     // [m]
  constexpr double kSidestepPiece = 0.25;  // [m]
  std::vector<PathState> out = {walk.front()};
  for (std::size_t i = 1; i < walk.size(); ++i) {
    const PathState& a = walk[i - 1];
    const PathState& b = walk[i];
    const double ex = b.x - a.x, ey = b.y - a.y;
    const bool move = std::fabs(b.z - a.z) < 1e-9 && a.joints == b.joints;
    if (move && std::fabs(arcCrab(a, b)) >= kSlowLateral) {
      const int pieces = static_cast<int>(std::ceil(std::hypot(ex, ey) / kSidestepPiece - 1e-9));
      const GlobalState ga = toGlobalState(a), gb = toGlobalState(b);
      for (int k = 1; k < pieces; ++k) {
        const GlobalState g = arcState(ga, gb, static_cast<double>(k) / pieces);
        PathState p = b;
        p.x = g[kDofX];
        p.y = g[kDofY];
        p.theta = g[kDofTheta];
        out.push_back(p);
      }
    }
    out.push_back(b);
  }
  return out;
}

}  // namespace

std::vector<PathState> shortenWalk(const PlanningContext& context,
                                   const std::vector<PathState>& path,
                                   const ShortWalkLimits& limits) {
  // Under a plan's memo the caches outlive the call (their answers depend on the context and
  // the limits only, which the memo is for).
  std::shared_ptr<LegCache> owned;
  WalkMemo* memo = walkMemo(context, limits);
  std::shared_ptr<LegCache>& held = memo ? memo->shorten_cache : owned;
  if (!held) held = std::make_shared<LegCache>();
  LegCache& cache = *held;
  double cost = 0.0;
  std::vector<PathState> stopless;
  std::vector<PathState> first = shortenOnce(context, path, limits, cache, cost, &stopless);
  if (!std::isfinite(cost)) return first;
  // A second pass where the first walk sidesteps far: along it, it may find where to turn. The
  // walk without the tree's stops too: where it sidesteps, the pass may find where to begin.
  for (const std::vector<PathState>* walk : {&first, &stopless}) {
    if (walk->empty()) continue;
    const std::vector<PathState> dense = splitSidesteps(*walk);
    if (dense.size() == walk->size()) continue;
    double second_cost = 0.0;
    // Its poses are few, each a leg's end or a piece's: every one of them (up to kMaxCandidates)
    // is tried as an end, as where a sidestep is best begun may be any.
    std::vector<PathState> second =
        shortenOnce(context, dense, limits, cache, second_cost, nullptr, kMaxCandidates);
    if (second_cost < cost - 1e-9) {
      cost = second_cost;
      first = std::move(second);
    }
  }
  return first;
}

}  // namespace planning
}  // namespace humanoid_mldof
