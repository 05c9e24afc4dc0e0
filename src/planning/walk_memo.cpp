#include "humanoid_mldof/planning/walk_memo.h"

namespace humanoid_mldof {
namespace planning {

namespace {

bool sameBits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

bool sameBits(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() &&
         (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0);
}

bool sameState(const PathState& a, const PathState& b) {
  return sameBits(a.x, b.x) && sameBits(a.y, b.y) && sameBits(a.theta, b.theta) &&
         sameBits(a.z, b.z) && sameBits(a.joints, b.joints) && a.level == b.level &&
         a.level_name == b.level_name;
}

}  // namespace

WalkMemo* WalkMemo::forLimits(const common::StepLimits& l) {
  if (!has_limits) {
    limits = l;
    has_limits = true;
    return this;
  }
  // StepLimits is doubles only: its bits compare every field.
  return std::memcmp(&limits, &l, sizeof l) == 0 ? this : nullptr;
}

const WalkMemo::PathResult* WalkMemo::find(const std::vector<PathResult>& results,
                                           const std::vector<PathState>& in) {
  for (const PathResult& r : results) {
    if (r.in.size() != in.size()) continue;
    bool same = true;
    for (std::size_t i = 0; same && i < in.size(); ++i) same = sameState(r.in[i], in[i]);
    if (same) return &r;
  }
  return nullptr;
}

WalkMemo* walkMemo(const PlanningContext& ctx, const common::StepLimits& limits) {
  return ctx.walk_memo ? ctx.walk_memo->forLimits(limits) : nullptr;
}

WalkMemoScope::WalkMemoScope(const PlanningContext& ctx) : ctx_(ctx) {
  if (ctx_.walk_memo) return;
  ctx_.walk_memo = std::make_shared<WalkMemo>();
  owner_ = true;
}

WalkMemoScope::~WalkMemoScope() {
  if (owner_) ctx_.walk_memo.reset();
}

}  // namespace planning
}  // namespace humanoid_mldof
