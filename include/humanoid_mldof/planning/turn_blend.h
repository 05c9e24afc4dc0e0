// Turns in place blended into the walk: a step of the post-processing after shallowestCrouch,
// before walkWaistChanges. shortenWalk's legs often meet with a turn in place (to face the next
// leg, or the goal's heading after the last one); walked as one arc with a piece of the
// translation next to it, the turn often takes a step less (its steps carry the piece along).
// A turn in place at B (heading θ1 to θ2) next to a translation at one posture becomes an arc:
//   - ending at B at θ2, from a point on the translation before it (0.05 to 0.45 m back, or
//     its start: the arc replaces both), or from the start of a pure circular arc there
//     (B - 2R sin(|Δ|/2) u(θ1 + Δ/2), heading θ1; R around max_forward / max_turn), or
//   - starting at B at θ1 and ending on the translation after it (likewise), heading θ2.
// Only arcs that crab at most kMaxCrab sideways of a pure circular arc are tried (beyond, the
// walker takes more steps than estimatedSteps counts). The cheapest by estimatedSteps is kept
// when it saves at least a step and every leg it changes (and the leg after, which now flows
// from the arc) is free by walkLegFree with the kind of the leg before it: the guarantee of the
// path it is given carries over.
#pragma once

#include <vector>

#include "humanoid_mldof/planning/plan.h"
#include "humanoid_mldof/planning/short_walk.h"
#include "humanoid_mldof/planning/state_space.h"

namespace humanoid_mldof {
namespace planning {

/// The largest sideways crab of a blended arc [m] (arcCrab). Beyond it the walker's leg joint
/// limits split a turning, crabbing arc into more steps than estimatedSteps counts (turning
/// 1.52 rad over 0.2 m straight ahead, 0.137 m of crab: 9 steps, estimated 7); within it the
/// estimate is the walker's count (test_crouch_depth checks both).
constexpr double kMaxCrab = 0.08;

/// How far the move a->b's end lies sideways of the chord of the pure circular arc (no crab)
/// with its turn, in a's frame [m]: 0 for a pure arc or a straight translation ahead.
double arcCrab(const PathState& a, const PathState& b);

/// `path` (moves at one posture and standing posture changes) with turns in place blended into
/// a neighbouring translation where that is free and saves steps (see above). *blended, if
/// given, counts them.
std::vector<PathState> blendTurns(const PlanningContext& ctx, const std::vector<PathState>& path,
                                  const ShortWalkLimits& limits, int* blended = nullptr);

}  // namespace planning
}  // namespace humanoid_mldof
