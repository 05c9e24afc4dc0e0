// What the user of a planner gets: its path as walking commands, walked by the pattern generator
// and the executed motion checked against the map. The benchmark judges every planner by this.
//
// Conversion of a geometric peer's path (OMPL interpolates x, y, θ and the waist height z
// together along a segment; the walker changes z only standing, between walking segments):
// each segment a → b becomes
//   - a standing waist change first when b is lower (the robot crouches before it moves),
//   - the planar move a → b at the lower of the two heights, split into k equal pieces along the
//     segment's straight line so that the walker's constant-curvature arc of each piece (a move
//     with translation AND turn) stays within max_sagitta_m of the segment,
//   - a standing waist change last when b is higher (it stands up after it has moved).
// So the executed posture is never higher than the planned one along the segment, and it stands
// or walks at states the planner never checked: the walk check below decides. Consecutive equal
// commands are merged (planning::mergeCommands).
//
// The benchmark gives the peers' walks the same post-processing as the multi-level planners':
// peerWalk() takes that conversion as path states (peerPathToPathStates: the states the walker
// stands at, in order) through planning::shortenWalk, planning::shallowestCrouch,
// planning::blendTurns and (with waist_change_while_walking) planning::walkCrouchedWaistChanges
// on the same PlanningContext, and its commands are made from the result exactly as planning::plan
// makes the multi-level planners'.
#pragma once

#include <cstddef>
#include <memory>
#include <string>
#include <vector>

#include "humanoid_mldof/benchmark/ompl_peers.h"
#include "humanoid_mldof/collision/whole_body_checker.h"
#include "humanoid_mldof/model/robot_model.h"
#include "humanoid_mldof/planning/path_skeleton.h"
#include "humanoid_mldof/planning/plan.h"
#include "humanoid_mldof/planning/short_walk.h"
#include "humanoid_mldof/walking/pattern_generator.h"
#include "humanoid_mldof/walking/walk_command.h"

namespace humanoid_mldof {
namespace benchmark {

/// max_sagitta_m: bound on a piece's arc-to-segment deviation [m]; epsilon: smaller differences
/// are no motion [m, rad].
using PeerConversion = planning::SegmentConversion;

/// The walking commands of a geometric path (see above). A path of fewer than two states gives
/// no commands.
walking::WalkCommands peerPathToWalkCommands(const std::vector<Xytz>& path,
                                             const PeerConversion& options = {});

/// The same conversion as path states of `context` (planning::segmentsToPathStates, which
/// plan()'s path skeleton goes through too; planned joints at the nominal posture): the
/// path's first state, then per segment the state after the standing waist change (going down),
/// the ends of the move's pieces, the state after the waist change (going up). Consecutive
/// states differ either in pose or in waist height, never both.
std::vector<planning::PathState> peerPathToPathStates(const std::vector<Xytz>& path,
                                                      const planning::PlanningContext& context,
                                                      const PeerConversion& options = {});

/// A peer's walk post-processed like the multi-level planners' walks.
struct PeerWalk {
  std::vector<planning::PathState> path;  // shortenWalk's result
  walking::WalkCommands commands;         // its commands, equal consecutive ones merged
};

/// peerPathToPathStates, planning::shortenWalk on `context` (its collision checks count on the
/// context's checker), the commands between consecutive states (planning::relativeCommands,
/// planning::mergeCommands). A path of fewer than two states gives no commands.
PeerWalk peerWalk(const planning::PlanningContext& context, const std::vector<Xytz>& path,
                  const planning::ShortWalkLimits& limits = planning::ShortWalkLimits(),
                  const PeerConversion& options = {});

struct WalkVerdict {
  bool walkable = false;
  std::string reason;     // why not: the walker's error, the colliding link and time, a joint limit
  std::size_t steps = 0;  // footsteps of the walk
  double duration_s = 0.0;   // duration of the generated motion
  double end_error_m = 0.0;  // xy distance of the walk's end from `expected_end`
};

/// Walks commands with the pattern generator and checks the executed motion frame by frame
/// (walking::checkMotion) on its own WholeBodyChecker, so the planners' check counters do not
/// see it. Not thread-safe.
class WalkJudge {
 public:
  WalkJudge(model::RobotModelConstPtr robot, collision::MapSnapshotConstPtr map,
            const walking::WalkingConfig& config);
  ~WalkJudge();
  /// Walkable: the generator accepts the commands, no frame collides, no joint leaves its
  /// limits. start: (x, y, θ, waist height) where the walk starts.
  WalkVerdict judge(const walking::WalkCommands& commands, const Xytz& start,
                    const Xytz& expected_end) const;

 private:
  std::unique_ptr<walking::PatternGenerator> generator_;
  std::unique_ptr<collision::WholeBodyChecker> checker_;
};

}  // namespace benchmark
}  // namespace humanoid_mldof
