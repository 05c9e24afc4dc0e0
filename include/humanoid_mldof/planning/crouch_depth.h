// Crouch no deeper than needed: a step of the post-processing between shortenWalk and
// walkWaistChanges. The tree lowers its waist in 0.05 m inputs wherever the RRT happened to
// take them, and shortenWalk walks each lowered stretch at the (lowest) height the tree chose:
// often deeper than the obstacle needs. A deep crouch costs twice: the walker's stride shrinks
// near the legs' reach (at 0.25 m below nominal a 1.2 m move takes 13 steps instead of 9), and
// the waist change's quintic lasts longer (1.875 |dz| / waist_change_speed), so its ramp needs
// a longer leg or is stood. Each lowered stretch (a maximal run of path states below the
// nominal waist, entered and left by standing changes) is raised to the highest height on a
// grid of kCrouchGrid above its current one at which every motion of the stretch is free with
// the post-processing's own checks: its moves by walkLegFree with the kind of the motion walked
// before each (standing changes stop the walk), its standing waist changes by
// PlanningContext::motionFree (Waist). Found by bisection on the grid (a beam overhead blocks
// every height above the one it needs); the result is checked, so the guarantee of the path it
// is given carries over whatever the map.
#pragma once

#include <vector>

#include "humanoid_mldof/planning/plan.h"
#include "humanoid_mldof/planning/short_walk.h"
#include "humanoid_mldof/planning/state_space.h"

namespace humanoid_mldof {
namespace planning {

/// The grid the raised height is searched on, above the stretch's height [m].
constexpr double kCrouchGrid = 0.01;

/// `path` (shortenWalk's result: moves at one posture and standing posture changes) with each
/// lowered stretch walked at the highest free height below nominal (see above); stretches with
/// joint motions, or not entered and left standing, are kept. *raised, if given, counts the
/// stretches raised.
std::vector<PathState> shallowestCrouch(const PlanningContext& ctx,
                                        const std::vector<PathState>& path,
                                        const ShortWalkLimits& limits, int* raised = nullptr);

/// Every motion of path[first..last] (moves and standing waist changes) is free as the walker
/// makes it, by the checks shallowestCrouch uses: a move flows from the move before it unless
/// a standing change (or the start of the range) comes between.
bool crouchStretchFree(const PlanningContext& ctx, const std::vector<PathState>& path,
                       std::size_t first, std::size_t last, const ShortWalkLimits& limits);

/// `path` (after shallowestCrouch) with each lowered stretch that is one leg of at least 1.5 m
/// (entered and left standing) walked at several heights where it passes obstacles that need
/// different depths: per 0.25 m piece the highest free grid height; runs of pieces blocked
/// below nominal, each at its lowest, the pieces between two with the shallower one; standing
/// changes between the segments, every motion checked (crouchStretchFree). *profiled counts.
std::vector<PathState> profiledCrouch(const PlanningContext& ctx,
                                      const std::vector<PathState>& path,
                                      const ShortWalkLimits& limits, int* profiled = nullptr);

/// walkWaistChanges of `path`, or of profiledCrouch(path) when that has no more standing waist
/// changes left (the segments' changes walked as ramps).
std::vector<PathState> walkCrouchedWaistChanges(const PlanningContext& ctx,
                                                const std::vector<PathState>& path,
                                                const ShortWalkLimits& limits);

}  // namespace planning
}  // namespace humanoid_mldof
