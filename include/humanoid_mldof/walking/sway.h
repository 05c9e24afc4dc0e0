// How far the executed walk strays from the planned path: base_link against the constant-curvature
// arcs of the commands (the path the planner checked), in the robot frame of the nearest point of
// the path, separately sideways (lateral), along the heading (fore-aft) and in yaw. The collision
// model grows the upper body by these margins (config/sway.yaml, written from these measurements).
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "humanoid_mldof/collision/motion_kind.h"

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

}  // namespace walking
}  // namespace humanoid_mldof
