// Post-processing of the tree's path into the walk the robot makes (on by default: the
// `shortcut` key of config/planner.yaml).
//
// The tree's path is a chain of Table I inputs: 0.05 m moves, 10° turns and 0.05 m waist steps,
// with the waist lowered wherever the RRT happened to lower it inside the preview zone. Walked
// as it is, that is several times longer than needed. shortenWalk():
//  1. splits the path into moves (pose to pose at one posture: waist height and joints) and
//     posture changes (standing);
//  2. posture: every move that is free at the nominal posture (half-sitting waist) is walked at
//     it, so the waist goes down only where an obstacle needs it and comes back up as soon as
//     it clears; a run of lowered moves is walked at its lowest waist height when that is free,
//     so it takes one change down and one back up;
//  3. shortens each run of moves at one posture: the fewest estimated footsteps
//     (estimatedSteps) over about 10 to 24 of the run's tree poses, by dynamic programming;
//     between two poses one arc to the pose, the circular arc to its position (tangent to the
//     heading), a translation and a turn (or the turn first), or a turn to face it (or to face
//     within the stance's slack of it, or across the way: a sidestep, the slow way through an
//     opening narrower than the robot) and a translation, every leg checked by walkLegFree
//     (PlanningContext::arcMotionFree along the constant-curvature arc the footstep sequencer
//     walks, Any only over the first sub-moves after a change of kind); headings in between are
//     free (a run's end counts the turn towards where the walk goes on), the goal's is kept.
//     Lazily: the cheapest chain over the legs not known to be blocked is found, then its legs
//     are checked, and a blocked one makes it look again (each leg checked once per call);
//     the walk is also tried with lowered stretches joined across the nominal moves between
//     them (at the lowest posture of the span, where every move is free there: one stop down
//     and one up instead of two of each; the tree often dips its waist for a single turn near
//     an obstacle, and a standing change costs about 5 step periods and its change time), then
//     with each lowered stretch raised a few tree moves later and then lowered a few earlier
//     (the tree changes its waist where its heading happens to fit), and with each lowered
//     stretch whose moves are all free at the nominal posture from standing walked at it (the
//     tree often dips for a turn in place by a wall that only needs the walk to stop: free
//     standing, not flowing from the forward walk, whose change of kind's envelope reaches
//     farther; the walk then turns where it can go on without stopping), and the cheapest
//     estimate (chainCost: footsteps plus each posture change's stop and change time) is kept;
//  4. checks every posture change where it now happens (standing,
//     PlanningContext::bisectedMotionFree: motionFree's guarantee, coarse to fine), else turns to
//     the tree's heading there first; a run that cannot go on from where the one before it ended
//     makes that one end at the tree's heading; where that fails too, the tree's path is returned
//     unchanged;
//  5. merges consecutive legs of one kind along one line (or turns at one spot) into one leg;
//  6. where that walk sidesteps far (a translation of 0.2 m or more sideways: two steps per
//     max_lateral, about four times slower than walking forward; or an arc that crabs as far
//     sideways of a pure circular arc, as slow), runs steps 1-5 again over the walk itself
//     with each such leg cut into 0.25 m pieces (along its arc), and keeps the cheaper: the
//     tree's poses seldom lie where a sidestep is best begun (just before an opening narrower
//     than the robot), the pieces give the programme the poses to walk forward to and turn at.
//     Likewise over the walk without the tree's stops (above) when that was not the cheapest:
//     as it is, it often turns at the start and sidesteps the whole way. The legs checked in the
//     first pass are not checked again.
// Every motion of the result is collision-checked with the same checker as the planner's, so
// the guarantee of the raw path (the executed walk clears the map) carries over.
#pragma once

#include <cmath>
#include <vector>

#include "humanoid_mldof/collision/motion_kind.h"
#include "humanoid_mldof/common/step_limits.h"
#include "humanoid_mldof/planning/plan.h"
#include "humanoid_mldof/planning/state_space.h"

namespace humanoid_mldof {
namespace planning {

/// The walker's step limits the post-processing estimates walking time and transitions with
/// (forward, backward and sideways stride [m], turn per step [rad]): config/walking.yaml's.
using ShortWalkLimits = common::StepLimits;

/// shortenWalk's exact shortcuts, on by default: estimatedSteps makes a split's landing tests
/// only where bounds of its sub-move allow a landing, and the search checks an option it found
/// maybe free before only against the legs found blocked since. Each skips only work whose
/// answer it proves, so the walks are the same without them (test_short_walk compares): off for
/// such tests only.
bool& shortWalkShortcuts();

/// The short walk along `path` (the tree's solution, start to goal). The first and last states
/// are kept; the result alternates moves and standing posture changes.
std::vector<PathState> shortenWalk(const PlanningContext& context,
                                   const std::vector<PathState>& path,
                                   const ShortWalkLimits& limits = ShortWalkLimits());

/// The walker's move a→b (one posture) is free when it flows from a motion of kind `previous`
/// in one walking segment (Waist: from standing): arcMotionFree with combine(previous, kind)
/// over the first collision::transitionFraction of its arc (the feet still where the previous
/// motion left them) and collision::kindAfterTransition beyond; the whole arc with its own kind
/// when the kinds agree. Every leg of shortenWalk's result is free by this check. `clearance`:
/// a and b are one pose (position and heading within 1e-9): what changes between them is a
/// posture, changed standing.
bool samePose(const PathState& a, const PathState& b);

/// The kind of motion the walk is in on reaching p[i]: the move's into it
/// (PlanningContext::moveKind), or Waist when p[i] is reached standing (i == 0, a posture change).
collision::MotionKind kindInto(const std::vector<PathState>& p, std::size_t i);

/// extra room around every piece of the arc (arcMotionFree's; waist ramps use it).
bool walkLegFree(const PlanningContext& ctx, collision::MotionKind previous, const GlobalState& a,
                 const GlobalState& b, const ShortWalkLimits& limits = ShortWalkLimits(),
                 double clearance = 0.0);

/// The exact probes of walkLegFree's arcs alone (PlanningContext::arcProbesFree): false proves
/// walkLegFree (clearance 0) false, for a few checks.
bool walkLegProbesFree(const PlanningContext& ctx, collision::MotionKind previous,
                       const GlobalState& a, const GlobalState& b,
                       const ShortWalkLimits& limits = ShortWalkLimits());

/// walkLegFree's arcs, each with the kind it is checked with: the part of a→b beyond the
/// transition (kindAfterTransition) with `free(from, to, kind)`, then, if that is true, the part
/// within it (combine(previous, kind)); or the whole arc with one kind. True when every call is.
template <class Free>
bool forEachWalkLegPart(collision::MotionKind previous, const GlobalState& a, const GlobalState& b,
                        const ShortWalkLimits& limits, Free&& free) {
  const collision::MotionKind kind = PlanningContext::moveKind(a, b);
  const collision::MotionKind during = collision::combine(previous, kind);
  const collision::MotionKind after = collision::kindAfterTransition(previous, kind);
  if (during == after) return free(a, b, during);
  const double c = std::cos(a[kDofTheta]), s = std::sin(a[kDofTheta]);
  const double ex = b[kDofX] - a[kDofX], ey = b[kDofY] - a[kDofY];
  const double f = collision::transitionFraction(c * ex + s * ey, -s * ex + c * ey,
                                                 wrapAngle(b[kDofTheta] - a[kDofTheta]), limits);
  if (f >= 1.0) return free(a, b, during);
  // The part beyond the transition first: it is the longer one, and as a sub-arc of a→b it is
  // the arc the walker walks there.
  const GlobalState m = arcState(a, b, f);
  return free(m, b, after) && free(a, m, during);
}

/// The footsteps the walker takes for the one move a→b (pose to pose), as shortenWalk estimates
/// them from the footstep sequencer's rule (FootstepSequencer::stepLimitSplit): the move is
/// split into the fewest equal sub-moves (along its constant-curvature arc) that one foot can
/// take within the step limits, the other foot closing up beside it after each (two steps
/// each), or, when that takes fewer steps, into a split that both feet can take in turn: the
/// feet alternate (one step per sub-move and the closing step; the inner foot toes in on a turn
/// up to max_turn_inward, and comes no nearer than min_foot_separation: `slack`, stanceSlack,
/// is the stance's room inwards). Matches the sequencer on straight, diagonal, sideways,
/// turning and circular-arc moves (test_short_walk). It ignores the leg joint limits, which
/// split an arc that turns and crabs sideways finer: there it can be below the walker's count
/// (turning 1.52 rad over 0.2 m straight ahead: 7 for the walker's 9; 1.0 rad over 0.3 m: 6
/// for 7). blendTurns keeps its arcs within kMaxCrab for this.
double estimatedSteps(const GlobalState& a, const GlobalState& b, const ShortWalkLimits& limits,
                      double slack);

/// What shortenWalk counts for a standing posture change with waist change dz [step periods]:
/// the stop (transfers, standing: about 5 step periods) and the waist
/// change's quintic at the walker's speed.
double postureChangeSteps(double dz, const WaistRampTiming& timing);

/// The stance's lateral slack: nominal foot separation minus limits.min_foot_separation [m].
double stanceSlack(const model::RobotModel& robot, const ShortWalkLimits& limits);

/// x^G of a path state.
GlobalState toGlobalState(const PathState& p);

/// The inverse: `p` with the pose, waist height and planned joints of `g` (level and its name
/// kept).
PathState withState(PathState p, const GlobalState& g);

}  // namespace planning
}  // namespace humanoid_mldof
