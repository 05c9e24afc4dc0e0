// How far the executed walk strays from the planned path: base_link against the constant-curvature
// arcs of the commands (the path the planner checked), in the robot frame of the nearest point of
// the path, separately sideways (lateral), along the heading (fore-aft) and in yaw. The collision
// model grows the upper body by these margins (config/sway.yaml, written from these measurements).
#pragma once

#include <array>
#include <string>
#include <utility>
#include <vector>

#include "humanoid_mldof/collision/motion_kind.h"
#include "humanoid_mldof/collision/sway_margins.h"

#include "humanoid_mldof/walking/footsteps.h"
#include "humanoid_mldof/walking/pattern_generator.h"
#include "humanoid_mldof/walking/walk_command.h"

namespace humanoid_mldof {
namespace walking {

/// Largest deviations of base_link from the planned path over a motion.
struct SwayDeviation {
  double lateral = 0.0;   // [m] sideways in the robot frame of the nearest path point
  double fore_aft = 0.0;  // [m] along its heading (beyond the ends of the path, or across it)
  double yaw = 0.0;       // [rad]

  void max(const SwayDeviation& o);
};

/// The planned path of the commands from start_base: each Move as its constant-curvature arc
/// (the walker's δ^n = g), sampled at most `step` [m] (or 1°) apart; a waist change stays in place.
std::vector<SolePose> plannedPath(const WalkCommands& commands, const SolePose& start_base,
                                  double step = 0.002);

/// Deviation of one ground pose of base_link from the path: the path point nearest in
/// (Δx² + Δy² + (r·Δyaw)²), r = `yaw_radius` [m] (a body point's distance from the base axis),
/// and the offset in that point's frame.
SwayDeviation deviationFromPath(const std::vector<SolePose>& path, const SolePose& base,
                                double yaw_radius = 0.3);

/// The largest deviation over every frame of the motion.
SwayDeviation measureSway(const WalkMotion& motion, const WalkCommands& commands,
                          const SolePose& start_base, double yaw_radius = 0.3);

/// The walks the sway margins are measured on, per kind: the planner's inputs (0.05 m, 10°,
/// 0.05 m of waist) and longer moves; Any gets the raw tree's alternation of inputs and arcs.
std::vector<std::pair<collision::MotionKind, std::vector<WalkCommands>>> swayMeasurementWalks();

/// The waist heights [m] the margins are measured at (the planner's range and the nominal).
std::vector<double> swayMeasurementHeights(double nominal_waist);

/// The largest deviation of the walks of `kind` at waist height z (waist steps that would leave
/// [0.39, 0.67] m go the other way). *min_zmp_margin, if given, gets the least multibody-ZMP
/// margin in the support polygon over those walks (minZmpSupportMargin) [m].
SwayDeviation measureKind(const PatternGenerator& generator, const std::vector<WalkCommands>& walks,
                          double z, double* min_zmp_margin = nullptr);

/// A point of the planned path and the kind the collision model checks it with.
struct CheckedPoint {
  SolePose pose;
  collision::MotionKind kind = collision::MotionKind::Any;
};
/// plannedPath's points (every Move flowing from the one before it, one walking segment, as the
/// short walk's legs), each with the kind it is checked with: a move of kind K after a motion of
/// another kind is checked as combine(previous, K) up to collision::transitionFraction of its
/// arc and as collision::kindAfterTransition beyond; a waist change or the walk's start is
/// standing (Waist). A move's start pose appears twice, with the previous move's kind and with
/// its own first kind.
std::vector<CheckedPoint> checkedPath(const WalkCommands& commands, const SolePose& start_base,
                                      const common::StepLimits& limits, double step = 0.002);

/// How a walk is covered by the margins of the kinds checkedPath() gives its points. A frame is
/// covered when some path point holds it within its kind's margins (the body
/// checked there, grown by them, holds the frame's body); it counts for the nearest such point
/// (deviationFromPath's metric), an uncovered frame for the nearest point.
struct KindSway {
  std::array<SwayDeviation, collision::kNumMotionKinds> kind;  // per kind of the point counted
  int uncovered = 0;              // frames no checked point's margins hold
  SwayDeviation worst_uncovered;  // their largest deviation from the nearest point
  const SwayDeviation& operator[](collision::MotionKind k) const {
    return kind[static_cast<int>(k)];
  }
};
KindSway measureByCheckedKind(const WalkMotion& motion, const WalkCommands& commands,
                              const SolePose& start_base, const common::StepLimits& limits,
                              const collision::SwayMargins& margins, double yaw_radius = 0.3);

/// The walk of *commands from `start_base` at waist height z, each waist change that would
/// leave the measured range (0.39-0.67 m) turned the other way in *commands first, so that one
/// list of walks serves every waist height.
WalkResult walkWithinWaistRange(const PatternGenerator& generator, WalkCommands* commands,
                                const SolePose& start_base, double z);

/// Walks in which long moves of one kind flow into moves of another within one walking
/// segment (turn then walk, walk then sidestep, arcs into straight moves, ...): the short walk's.
std::vector<WalkCommands> swayTransitionWalks();

/// measureByCheckedKind over `walks` at waist height z (the generator's step limits): maxima and
/// the uncovered frames of all.
KindSway measureTransitions(const PatternGenerator& generator,
                            const std::vector<WalkCommands>& walks, double z,
                            const collision::SwayMargins& margins);

}  // namespace walking
}  // namespace humanoid_mldof
