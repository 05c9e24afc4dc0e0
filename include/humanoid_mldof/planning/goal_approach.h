// The approach to the goal as one arc: a step of the post-processing after shallowestCrouch,
// before blendTurns. shortenWalk chooses its legs' ends among the tree's poses only, and the
// tree seldom has one from which one arc ends at the goal's heading: the walk most often
// arrives facing along its way and turns in place at the goal (90° in place: 7 steps, none of
// them carrying the walk on). approachGoal tries ending the walk with a pure circular arc
// instead, from an entry pose computed backwards from the goal (radius R, turn Δ: the entry is
// G - 2R sin(|Δ|/2) u(θG - Δ/2), heading θG - Δ), reached from one of the walk's last poses A
// (at A's posture) by one move (within kMaxCrab of a pure arc, where estimatedSteps is the
// walker's count), a translation and a turn, or a turn, a translation and a turn; where A's
// waist differs from the goal's, the walk changes it standing at the entry (walkWaistChanges
// may ramp it next). The cheapest tail by estimated footsteps (posture changes priced as
// shortenWalk prices them) is kept when it saves at least a step and every motion of it is free:
// each leg by walkLegFree with the kind of the motion before it, the waist change by
// PlanningContext::bisectedMotionFree, so the guarantee of the path it is given carries over.
#pragma once

#include <vector>

#include "humanoid_mldof/planning/plan.h"
#include "humanoid_mldof/planning/short_walk.h"
#include "humanoid_mldof/planning/state_space.h"

namespace humanoid_mldof {
namespace planning {

/// `path` (moves at one posture and standing posture changes, ending at the goal) with its
/// last legs replaced by a way to an entry pose and one arc to the goal, where that is free
/// and saves steps (see above). *approached, if given, is 1 when it did, else 0. `lazy`: a
/// candidate tail is priced only when a lower bound of its estimate could still put it among the
/// ones checked (false: every one priced first; the same result, for the tests).
std::vector<PathState> approachGoal(const PlanningContext& ctx, const std::vector<PathState>& path,
                                    const ShortWalkLimits& limits, int* approached = nullptr,
                                    bool lazy = true);

}  // namespace planning
}  // namespace humanoid_mldof
