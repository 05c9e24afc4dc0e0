// The kinds of motion the walker executes, for a collision model as tight as the walk: each kind
// has its own step set (the steps that motion produces) and its own sway (how far base_link
// strays from the planned path, lateral and fore-aft in the robot frame, measured per kind).
#pragma once

#include <array>
#include <string>

#include "humanoid_mldof/common/step_limits.h"

namespace humanoid_mldof {
namespace collision {

/// Any: every step the walker could take (the conservative model, for moves of unknown or mixed
/// kind). Forward/Backward: pure translations along the heading; Sideways: pure lateral
/// translations; Turn: turns in place; Waist: a waist-height change (walking stopped, feet side
/// by side).
enum class MotionKind { Any = 0, Forward = 1, Backward = 2, Sideways = 3, Turn = 4, Waist = 5 };
constexpr int kNumMotionKinds = 6;
constexpr std::array<MotionKind, kNumMotionKinds> kAllMotionKinds = {
    MotionKind::Any,      MotionKind::Forward, MotionKind::Backward,
    MotionKind::Sideways, MotionKind::Turn,    MotionKind::Waist};

/// "any", "forward", "backward", "sideways", "turn", "waist".
std::string toString(MotionKind kind);
/// Throws CollisionError naming an unknown name.
MotionKind motionKindFromName(const std::string& name);

/// The kind of one relative move (robot frame) or waist change; zero motion is Waist (standing).
/// A move that both translates and turns, or translates along both axes, is Any.
MotionKind motionKindOf(double dx, double dy, double dtheta, double dz = 0.0);

/// The kind that covers a motion of kind `next` right after one of kind `previous`: a foot may
/// still stand where the previous motion put it while the next one starts. Equal kinds stay;
/// a waist change (feet side by side) adds nothing; any other pair is Any.
MotionKind combine(MotionKind previous, MotionKind next);

/// A move of kind K that flows from a motion of another kind (one walking segment) starts with
/// the feet, and the base yaw (their mean), where that motion left them: over its first
/// kTransitionSubMoves sub-moves (the walker's equal splits of a move, walking/footsteps.h) it
/// is walked as Any, beyond them as K. Measured, not assumed: `sway --transitions` and test_sway
/// measure the walker beyond the transition against K's margins.
constexpr int kTransitionSubMoves = 2;

/// The fewest sub-moves the walker can split the relative move (dx, dy, dθ) into: each obeys
/// the per-step limits (forward or backward stride, lateral step, turn), so the walker's count
/// is at least this.
int subMovesLowerBound(double dx, double dy, double dtheta, const common::StepLimits& limits);

/// The fraction of the move's arc after which a transition into it is over:
/// min(1, kTransitionSubMoves / subMovesLowerBound) — at least the walker's, whose sub-moves
/// are only shorter. 1 for a move of kind Any (it is Any throughout).
double transitionFraction(double dx, double dy, double dtheta, const common::StepLimits& limits);

/// The kind a move of kind `next` is checked with beyond transitionFraction when it flows from
/// `previous`: combine(previous, next) where that is not Any, else next (Any stays Any).
/// Over [0, fraction) combine(previous, next).
MotionKind kindAfterTransition(MotionKind previous, MotionKind next);

}  // namespace collision
}  // namespace humanoid_mldof
