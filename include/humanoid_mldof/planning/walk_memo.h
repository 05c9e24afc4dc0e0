// One plan's memo of the post-processing's answers (shortenWalk, approachGoal, blendTurns,
// walkCrouchedWaistChanges): the same leg, ramp and footstep estimate come up again in later
// passes and in approachGoal's candidates (each finished as the walker walks it, then the kept
// one finished once more by plan()), and each is answered as before from the same exact inputs.
// Keys are the inputs' bits (a 0.0 and a -0.0 are two keys), so every answer is the one the
// uncached call gives: the walks are the same bit for bit, only with fewer collision checks.
// Valid while the context's map and config stay as they are: a WalkMemoScope holds it for one
// plan() call (or one peer's post-processing); without one nothing is memoised.
#pragma once

#include <algorithm>
#include <array>
#include <cstdint>
#include <cstring>
#include <initializer_list>
#include <memory>
#include <unordered_map>
#include <vector>

#include "humanoid_mldof/common/step_limits.h"
#include "humanoid_mldof/planning/plan.h"
#include "humanoid_mldof/planning/state_space.h"

namespace humanoid_mldof {
namespace planning {

/// Doubles compared and hashed by their bits.
struct BitsKey {
  std::vector<double> v;
  bool operator==(const BitsKey& o) const {
    return v.size() == o.v.size() &&
           (v.empty() || std::memcmp(v.data(), o.v.data(), v.size() * sizeof(double)) == 0);
  }
};
/// The key of `head` then the states a and b.
inline BitsKey bitsKey(std::initializer_list<double> head, const std::vector<double>& a,
                       const std::vector<double>& b) {
  BitsKey k;
  k.v.reserve(head.size() + a.size() + b.size());
  k.v.insert(k.v.end(), head.begin(), head.end());
  k.v.insert(k.v.end(), a.begin(), a.end());
  k.v.insert(k.v.end(), b.begin(), b.end());
  return k;
}
/// One double's bits mixed into a hash (the caches' hashes below).
inline std::uint64_t mixBits(std::uint64_t h, double v) {
  std::uint64_t b;
  std::memcpy(&b, &v, sizeof b);
  h = (h ^ b) * 0x9e3779b97f4a7c15ULL;
  return h ^ (h >> 29);
}
struct BitsKeyHash {
  std::size_t operator()(const BitsKey& k) const {
    std::uint64_t h = 0x84222325cbf29ce4ULL ^ k.v.size();
    for (double d : k.v) h = mixBits(h, d);
    return static_cast<std::size_t>(h);
  }
};

/// The caches' keys of fixed size: exact values, mixed bits (std::hash<double> goes through
/// _Hash_bytes: as much time as the lookup); a 0.0 and a -0.0 hash alike.
template <std::size_t N>
struct ArrayHash {
  std::size_t operator()(const std::array<double, N>& a) const {
    std::uint64_t h = 0;
    for (double v : a) h = mixBits(h, v == 0.0 ? 0.0 : v);
    return static_cast<std::size_t>(h);
  }
};

/// The same doubles bit for bit (a 0.0 and a -0.0 differ), hashed as ArrayHash.
template <std::size_t N>
struct SameBits {
  bool operator()(const std::array<double, N>& a, const std::array<double, N>& b) const {
    return std::memcmp(a.data(), b.data(), sizeof(double) * N) == 0;
  }
};

/// estimatedSteps per move: the stance slack and both poses (x, y, θ), by their bits (a 0.0 and
/// a -0.0 are two keys), open addressing: shortenWalk's passes price some 10^4 moves each, and a
/// node apiece (or a BitsKey's vector) cost as much as the estimate.
class StepsTable {
 public:
  using Key = std::array<double, 7>;
  const double* find(const Key& k) const {
    if (slots_.empty()) return nullptr;
    for (std::size_t i = ArrayHash<7>()(k) & mask_;; i = (i + 1) & mask_) {
      const Slot& s = slots_[i];
      if (!s.used) return nullptr;
      if (SameBits<7>()(s.key, k)) return &s.value;
    }
  }
  /// k not in the table.
  void insert(const Key& k, double value) {
    if (2 * (size_ + 1) > slots_.size()) grow();
    place(k, value);
    ++size_;
  }
  std::size_t size() const { return size_; }
  /// f(key, value) for every entry (in no particular order).
  template <class F>
  void forEach(F&& f) const {
    for (const Slot& s : slots_)
      if (s.used) f(s.key, s.value);
  }

 private:
  struct Slot {
    Key key;
    double value;
    bool used;
  };
  void place(const Key& k, double value) {
    std::size_t i = ArrayHash<7>()(k) & mask_;
    while (slots_[i].used) i = (i + 1) & mask_;
    slots_[i] = {k, value, true};
  }
  void grow() {
    std::vector<Slot> old(std::max<std::size_t>(1024, 2 * slots_.size()), Slot{{}, 0.0, false});
    old.swap(slots_);
    mask_ = slots_.size() - 1;
    for (const Slot& s : old)
      if (s.used) place(s.key, s.value);
  }
  std::vector<Slot> slots_;
  std::size_t mask_ = 0, size_ = 0;
};

struct LegCache;  // shortenWalk's (short_walk.cpp)

struct WalkMemo {
  /// The step limits every answer is for (the first caller's); other limits are not memoised.
  common::StepLimits limits;
  bool has_limits = false;
  /// walkLegFree: kind before, clearance, a, b.
  std::unordered_map<BitsKey, bool, BitsKeyHash> legs;
  /// The exact probes of walkLegFree's arcs (PlanningContext::arcProbesFree): kind before, a, b.
  std::unordered_map<BitsKey, bool, BitsKeyHash> probes;
  /// rampLegFree: kind before, z_lo, z_hi, a, b.
  std::unordered_map<BitsKey, bool, BitsKeyHash> ramps;
  /// estimatedSteps, for every caller (estimatedStepsShared and shortenWalk).
  StepsTable steps;
  /// Whole results of blendTurns and walkCrouchedWaistChanges per input path (few: linear).
  struct PathResult {
    std::vector<PathState> in, out;
    int count = 0;
  };
  std::vector<PathResult> blends, crouched_changes;
  /// shortenWalk's own caches (its legs by posture index), kept from call to call: the tree's
  /// path, the skeleton and the nudged skeleton share many moves.
  std::shared_ptr<LegCache> shorten_cache;

  /// This memo when `l` are its limits (the first call sets them), else null.
  WalkMemo* forLimits(const common::StepLimits& l);
  /// The result stored for `in` (every field equal, doubles by their bits), else null.
  static const PathResult* find(const std::vector<PathResult>& results,
                                const std::vector<PathState>& in);

  /// approachGoal's arcs to the goal (entry state, estimate) per goal state and stance slack
  /// (the key: slack, then the goal's doubles): the two pipelines' calls share one goal.
  struct GoalArcs {
    BitsKey key;
    std::vector<std::pair<GlobalState, double>> arcs;
  };
  std::vector<GoalArcs> goal_arcs;

  /// The parts of walkLegFree's legs (forEachWalkLegPart), each checked once: the part beyond the
  /// transition has one kind whatever came before, so legs after legs of other kinds share it.
  /// arcMotionFree: kind, clearance, from, to; arcProbesFree: kind, from, to.
  std::unordered_map<BitsKey, bool, BitsKeyHash> arcs, arc_probes;
};

/// The context's memo for `limits`, null when no WalkMemoScope is open (or other limits).
WalkMemo* walkMemo(const PlanningContext& ctx, const common::StepLimits& limits);

/// Opens a memo on ctx for its lifetime (an enclosing scope's is kept and used).
class WalkMemoScope {
 public:
  explicit WalkMemoScope(const PlanningContext& ctx);
  ~WalkMemoScope();
  WalkMemoScope(const WalkMemoScope&) = delete;
  WalkMemoScope& operator=(const WalkMemoScope&) = delete;

 private:
  const PlanningContext& ctx_;
  bool owner_ = false;
};

}  // namespace planning
}  // namespace humanoid_mldof
