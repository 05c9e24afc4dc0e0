// What a walk costs, and the least it could cost: the figures `plan --json` and `bench` report
// for the walk a plan makes.
#pragma once

#include <vector>

#include "humanoid_mldof/model/robot_model.h"
#include "humanoid_mldof/walking/footsteps.h"
#include "humanoid_mldof/walking/walk_command.h"
#include "humanoid_mldof/walking/walking_config.h"

namespace humanoid_mldof {
namespace walking {

struct WalkFigures {
  int steps = 0;               // footsteps the sequencer makes of the commands
  double duration_s = 0.0;     // walking time, standing phases included [s]
  double lower_bound_s = 0.0;  // walkDurationLowerBound() for the same start, goal and waist
};

/// A lower bound on the duration of any walk of this walker from `start` to `goal` (base poses
/// on the ground) that lowers the waist by `waist_drop` [m] and raises it back (0: no waist
/// change). It counts only what the walker cannot avoid: the standing time before the first
/// and after the last step, the start and stop transfers, one step period per step of the
/// fewest steps that cover the straight-line distance at max_forward (a diagonal step:
/// hypot(max_forward, step_lateral)) AND the heading change at max_turn (walked at the same
/// time; the feet alternate, the inner one toeing in), and, for a waist drop, the two changes:
/// the cheaper of standing (stopped, with their standing time before and after, at the
/// configured peak speed on the quintic profile) and walking them (two waist ramps, each over
/// the steps of one move and at least the quintic's time long: at least 2 x that many steps,
/// a segment's first step counted with its long start transfer; no standing time).
/// Obstacles are ignored, so the true shortest walk is at least this long.
/// joint_motion_s: the least time the walk spends moving upper-body joints (standing: this walker
/// moves them only while stopped), added as it is. step_lateral: the base's largest sideways move
/// in a step whose feet alternate (stepLateralLimit); a diagonal step covers hypot(max_forward,
/// step_lateral), which the distance is divided by (0: max_forward alone, a bound only for walks
/// that do not step diagonally). The uneven alternation (footsteps.h) moves the base farther
/// sideways in its outer foot's steps, so the sequencer holds each of its sub-moves to that
/// stride: the bound stays one.
double walkDurationLowerBound(const SolePose& start, const SolePose& goal, double waist_drop,
                              const WalkingConfig& config, double joint_motion_s = 0.0,
                              double step_lateral = 0.0);

/// The base's largest sideways move in one step of the alternating gait: the inner foot lands
/// no closer than min_foot_separation to the other, the outer one no farther than max_lateral
/// beyond the nominal stance: min(max_lateral, nominal stance width - min_foot_separation) [m].
double stepLateralLimit(const model::RobotModel& model, const WalkingConfig& config);

/// The least joint-motion time of any walk that takes the upper body from start_posture through
/// the joint motions of `commands` (every joint reaching the farthest position from its start
/// that the commands give it) to their final posture: the motion out, if any, and the motion
/// back from the farthest positions to the final ones, if any, each at least as long as
/// jointMotionDuration() of its largest joint excursion (joints move together). [s]
double jointMotionLowerBound(const WalkCommands& commands, const model::JointVector& start_posture,
                             const model::RobotModel& model, const WalkingConfig& config);

/// Steps and duration of the walk `commands` make from start (base pose, waist height, upper
/// body: nullptr is half-sitting), and the lower bound for its start, its end, the drop from
/// start_waist to the lowest waist height the commands reach and their joint motions
/// (jointMotionLowerBound). Throws WalkingError as planFootsteps does.
WalkFigures walkFigures(const WalkCommands& commands, const SolePose& start, double start_waist,
                        const model::RobotModel& model, const WalkingConfig& config,
                        const model::JointVector* start_posture = nullptr);

}  // namespace walking
}  // namespace humanoid_mldof
