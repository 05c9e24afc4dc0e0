// Waist changes walked instead of stood (config/planner.yaml waist_change_while_walking): the
// last step of the post-processing (after shortenWalk). The walker changes the waist height
// while it walks a Move with dz (walking/footsteps.h: one quintic over the move's steps, which
// must last long enough). A standing change at pose P between two legs becomes a ramp on the leg
// that ends at P when lowering (the body is low when it gets under what needed it) or on the leg
// that starts at P when raising, when that leg is free at every waist height between the two:
// its arc (walkLegFree's kinds) checked at heights at most check_step apart, each with the
// clearance of half the gap to the next height (sweepBound's rule: a waist change moves no body
// point farther than the change), so the whole rectangle leg x [z_lo, z_hi] is covered and any
// monotone profile along it is free (the top height alone first, the ones below it together:
// PlanningContext::arcMotionFreeOverHeights, one check for several where they have room); and when
// its estimated steps (estimatedSteps, less the closing step) take at least the change's time
// (waistChangeTime at the walker's waist_change_speed). The leg after a lowering ramp now flows
// from it (no stop): it is re-checked with that transition. When the leg next to the change does
// not fit (too short, or blocked at some height), up to two legs farther away are tried, the legs
// in between walked at the low height (the change sooner when lowering, later when raising; each
// checked by walkLegFree there). Else the standing change stays.
#pragma once

#include <string>
#include <vector>

#include "humanoid_mldof/planning/plan.h"
#include "humanoid_mldof/planning/planner_config.h"
#include "humanoid_mldof/planning/short_walk.h"
#include "humanoid_mldof/planning/state_space.h"

namespace humanoid_mldof {
namespace planning {

struct WalkMemo;

/// The quintic waist change's shortest time for dz at this timing [s] (the walker's
/// walking::waistChangeTime).
double waistRampTime(double dz, const WaistRampTiming& timing);

/// `path` (shortenWalk's result: moves and standing posture changes) with every standing waist
/// change that can be walked as a ramp merged into its leg: the state between the leg and the
/// change is dropped, so that edge changes pose and waist height at once (relativeCommands makes
/// it a Move with dz). *ramps, if given, counts them.
std::vector<PathState> walkWaistChanges(const PlanningContext& ctx,
                                        const std::vector<PathState>& path,
                                        const ShortWalkLimits& limits, int* ramps = nullptr);

/// The leg a->b (one pose change; a's and b's waist heights are ignored) is free as the walker
/// walks it at every waist height in [z_lo, z_hi], flowing from a motion of kind `previous`.
bool rampLegFree(const PlanningContext& ctx, collision::MotionKind previous, const GlobalState& a,
                 const GlobalState& b, double z_lo, double z_hi, const ShortWalkLimits& limits);

/// estimatedSteps(a, b, limits, slack), held in the plan's memo (walk_memo.h, WalkMemo::steps,
/// the table shortenWalk prices its moves in) by the poses' and slack's bits (it reads nothing
/// else of a and b): the walks' legs are priced again by approachGoal's candidates, the turn
/// blends, the finished walks' estimates and plan()'s comparison.
double estimatedStepsShared(const PlanningContext& ctx, const GlobalState& a, const GlobalState& b,
                            const ShortWalkLimits& limits, double slack);
/// The same with the memo (walkMemo(ctx, limits), null: none) looked up by the caller.
double estimatedStepsShared(WalkMemo* memo, const GlobalState& a, const GlobalState& b,
                            const ShortWalkLimits& limits, double slack);

}  // namespace planning
}  // namespace humanoid_mldof
