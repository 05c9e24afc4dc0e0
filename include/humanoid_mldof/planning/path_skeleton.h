// A path's skeleton: the few long straight segments OMPL's og::PathSimplifier (reduceVertices,
// then shortcutPath) leaves of it, as OMPL users post-process any geometric path.
//
// The tree's path is a chain of Table I inputs (0.05 m moves, 10° turns, 0.05 m waist steps),
// wiggly where the RRT wandered; shortenWalk picks its walk among the path's poses only, so a
// wiggly path gives it a longer walk and many blocked candidate legs. The OMPL peers of the
// benchmark reach shortenWalk with a simplified path. Both use what is here:
//  - the geometric (x, y, θ, z) space the peers plan in (SE2 × R(z), one turn input weighted as
//    one translation input) and its base motion test (baseMotionFree: the end state free, then
//    PlanningContext::stepFree from the start, at the nominal joints);
//  - the conversion of a geometric path to path states the walker stands at
//    (segmentsToPathStates: each straight segment cut into pieces whose walked arc stays within
//    a small sagitta of it, a waist change standing at the segment's lower end).
// The peers' motion test checks the straight interpolation of (x, y, θ, z), which the walker
// walks as a crab where θ changes along a segment. The tree's skeleton (pathSkeleton) is
// simplified with the walk it becomes instead (facedMotionFree: straight ahead along each
// segment, turning at its vertices; facedPathStates), so shortenWalk gets straight legs where
// they are free. Whatever is kept of a skeleton, shortenWalk checks its legs with the walker's
// own check (walkLegFree).
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <memory>
#include <vector>

#include <ompl/base/MotionValidator.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/base/spaces/SE2StateSpace.h>

#include "humanoid_mldof/planning/plan.h"
#include "humanoid_mldof/planning/short_walk.h"
#include "humanoid_mldof/planning/state_space.h"

namespace humanoid_mldof {
namespace planning {

/// A base pose plus waist height: (x [m], y [m], θ [rad], z [m]).
using Xytz = std::array<double, 4>;

/// SE2 over the bounds; θ weighted step_m / step_rad, so one turn input measures as one
/// translation input.
std::shared_ptr<ompl::base::SE2StateSpace> makeSe2Space(double x_min, double x_max, double y_min,
                                                        double y_max, double step_m,
                                                        double step_rad);

/// SE2 × R(z) (z in [z_min, z_max]), locked, with (x, y) as its default projection.
ompl::base::StateSpacePtr makeSe2xZSpace(double x_min, double x_max, double y_min, double y_max,
                                         double z_min, double z_max, double step_m,
                                         double step_rad);

/// The state of an SE2 × R(z) space as (x, y, θ, z), and back (θ wrapped).
Xytz toXytz(const ompl::base::State* s);
void fromXytz(const Xytz& v, ompl::base::State* s);

/// The largest translation or waist step [m] and turn [rad] of the config's full (last) level's
/// inputs, step_scale applied; joint-group dofs are ignored. 0 where the level has none.
std::array<double, 2> fullLevelSteps(const PlannerConfig& config);

/// Whole-body validity of (x, y, θ, z) at the nominal joints (PlanningContext::isFree).
bool baseStateFree(const PlanningContext& context, const Xytz& v);
/// PlanningContext::stepFree(a, b) at the nominal joints (b not checked on its own).
bool baseStepFree(const PlanningContext& context, const Xytz& a, const Xytz& b);
/// The motion a→b at the nominal joints: baseStateFree(b), then baseStepFree(a, b).
bool baseMotionFree(const PlanningContext& context, const Xytz& a, const Xytz& b);

/// OMPL's motion validator over a motion test on (x, y, θ, z) states of an SE2 × R(z) space (the
/// skeleton's baseMotionFree, the benchmark peers' PeerSetup::motionValid). The last-valid form
/// marches at step_m / step_rad, each sub-motion under the same test as a whole motion, so lazy
/// planners (LBKPIECE1 validates its path this way) accept exactly what the others accept.
class XytzMotionValidator : public ompl::base::MotionValidator {
 public:
  using Test = std::function<bool(const Xytz&, const Xytz&)>;
  XytzMotionValidator(ompl::base::SpaceInformation* si, Test test, double step_m, double step_rad);
  bool checkMotion(const ompl::base::State* s1, const ompl::base::State* s2) const override;
  bool checkMotion(const ompl::base::State* s1, const ompl::base::State* s2,
                   std::pair<ompl::base::State*, double>& last_valid) const override;

 private:
  Test test_;
  double step_m_, step_rad_;
};

struct SegmentConversion {
  double max_sagitta_m = 0.01;  // bound on the arc-to-segment deviation of a piece [m]
  double epsilon = 1e-9;        // smaller differences are no motion [m, rad]
};

/// The states the walker stands at along a geometric path, planned joints at the nominal
/// posture, level 0 (no level name): the path's first state, then per segment a → b the state after
/// a standing waist change when b is lower (it crouches before it moves), the ends of the k equal
/// pieces of the planar move along the segment's straight line (at the lower of the two heights; k
/// so that the walker's constant-curvature arc of each piece stays within max_sagitta_m of the
/// segment), the state after a standing waist change when b is higher (it stands up after it has
/// moved). Consecutive states differ either in pose or in waist height, never both.
std::vector<PathState> segmentsToPathStates(const std::vector<Xytz>& path,
                                            const PlanningContext& context,
                                            const SegmentConversion& options = {});

/// og::PathSimplifier's reduceVertices then shortcutPath on `path`, in `si` (an SE2 × R(z)
/// space, e.g. makeSe2xZSpace's, with its motion validator), the simplifier's random choices
/// drawn from `seed`: same seed, same skeleton. The first and last states are kept.
std::vector<Xytz> simplifiedPath(const ompl::base::SpaceInformationPtr& si,
                                 const std::vector<Xytz>& path, std::uint32_t seed);

/// The states the walker stands at along a geometric path, each segment walked facing its
/// direction of travel: at a segment's start a turn in place to the heading of its (x, y)
/// direction, then a straight forward walk to its end, a waist change standing at the
/// segment's lower end as in segmentsToPathStates; at the end a turn to the path's last heading.
/// The simplifier interpolates θ along a segment, which the walker walks as a crab (sideways
/// while it turns) and shortenWalk as a sidestep. A faced segment whose turn or straight leg is
/// not free as walked (walkLegFree from the kind of the move into it) is walked as given
/// instead: `detours[i]` (segment i's states after its start, up to its end: what the
/// simplifier took out) when given and not empty, else the simplifier's segment (a turn in
/// place to its start heading, then segmentsToPathStates' pieces; an opening narrower than the
/// robot needs the sidestep). Planned joints nominal, level 0 (detour states as given).
/// `faced` (out, optional): per segment, whether it was walked faced.
std::vector<PathState> facedPathStates(const std::vector<Xytz>& path,
                                       const PlanningContext& context,
                                       const ShortWalkLimits& limits,
                                       const std::vector<std::vector<PathState>>* detours = nullptr,
                                       std::vector<bool>* faced = nullptr,
                                       const SegmentConversion& options = {});

/// The motion test of pathSkeleton's simplifier: a segment at one waist height as
/// facedPathStates walks it (b free facing a→b's direction, and the straight walk from a facing
/// it free by walkLegFree after a turn); a waist change or a turn in place by baseMotionFree.
bool facedMotionFree(const PlanningContext& context, const Xytz& a, const Xytz& b,
                     const ShortWalkLimits& limits = ShortWalkLimits());

/// nudgedFacedSegments' search: how far it moves a blocked segment's ends, where it joins.
struct FacedNudge {
  double min_length_m = 0.4;  // shorter blocked segments are left as they are [m]
  double offset_m = 0.05;     // each end moved across the segment in steps of this [m]
  int offsets = 4;            // ... up to this many steps either way
  int window = 3;             // vertices before (after) the segment it may join the line from (to)
};

/// `path` with each segment at one waist height whose faced walk is blocked (facedMotionFree
/// false; at least nudge.min_length_m long) moved onto a faced walk next to it where one is
/// free: its two ends moved across it (each by up to nudge.offsets steps of nudge.offset_m
/// either way, the smallest total first) until the faced walk between them is free (and its
/// start state), that line joined from the earliest of the `window` vertices before it and to
/// the farthest of the `window` after it that are faced-free from (to) its ends, the vertices
/// in between dropped (else from the segment's start, and back to its end). The tree's path
/// seldom runs where a faced walk passes a gap a little wider than the robot (it sidesteps
/// through slightly off the middle) and the simplifier keeps only its lines: this finds the
/// faced passage beside them. Deterministic; a blocked segment with no free nudge is kept.
std::vector<Xytz> nudgedFacedSegments(const PlanningContext& context, const std::vector<Xytz>& path,
                                      const ShortWalkLimits& limits,
                                      const FacedNudge& nudge = FacedNudge());

/// The walk along `simple`, a simplified path of `path` (its first and last states kept):
/// facedPathStates with the path's own states as the detours of segments between two of them
/// (what the simplifier took out). Each state gets the level of the path state nearest to it.
/// `faced` (out, optional): facedPathStates'.
std::vector<PathState> skeletonStates(const PlanningContext& context,
                                      const std::vector<PathState>& path,
                                      const std::vector<Xytz>& simple,
                                      const ShortWalkLimits& limits = ShortWalkLimits(),
                                      std::vector<bool>* faced = nullptr);

/// The skeleton of a path of `context` (poses and waist heights; joints are not simplified):
/// each run of the path at one waist height simplifiedPath'ed on its own (SE2 × R(z) over
/// `bounds` and the config's waist range, motions checked by facedMotionFree, the run's seed
/// drawn from `seed`), the waist changes between runs kept, then skeletonStates.
/// `faced` (out, optional): facedPathStates'. `simplified` (out, optional): the simplified path
/// (empty where the path is returned as it is: fewer than 3 states).
std::vector<PathState> pathSkeleton(const PlanningContext& context, const world::Bounds& bounds,
                                    const std::vector<PathState>& path, std::uint32_t seed,
                                    const ShortWalkLimits& limits = ShortWalkLimits(),
                                    std::vector<bool>* faced = nullptr,
                                    std::vector<Xytz>* simplified = nullptr);

}  // namespace planning
}  // namespace humanoid_mldof
