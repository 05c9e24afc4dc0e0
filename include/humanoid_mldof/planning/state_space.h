// The OMPL state space of the global state x^G with the paper's metric, and the planning
// context (robot + map + checker + config + OMPL SpaceInformation) every planner shares.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include <ompl/base/SpaceInformation.h>
#include <ompl/base/StateValidityChecker.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>

#include "humanoid_mldof/collision/motion_kind.h"
#include "humanoid_mldof/common/angles.h"
#include "humanoid_mldof/common/planar_pose.h"
#include "humanoid_mldof/model/body_state.h"
#include "humanoid_mldof/model/robot_model.h"
#include "humanoid_mldof/planning/level_set.h"
#include "humanoid_mldof/planning/planner_config.h"

namespace humanoid_mldof {
namespace collision {
class MapSnapshot;
class WholeBodyChecker;
}  // namespace collision
namespace world {
struct Bounds;
}  // namespace world

namespace planning {

struct WalkMemo;

/// x^G as a plain vector in GlobalDof layout: [x, y, θ, z, joints...]. θ in (-π, π].
using GlobalState = std::vector<double>;

/// The paper's metric √(Δx² + Δy² + w_z Δz² + w_q Σ_i Δq_i² + w_joint Σ Δjoint²), q the unit
/// quaternion of the yaw. q and -q are the same rotation, so the quaternion term uses the nearer
/// of the two: Σ Δq_i² = 2 − 2|cos(Δθ/2)|, which also makes θ wrap around correctly.
struct Metric {
  double w_z = 400.0, w_q = 2.0, w_joint = 1.0;
  double distance(const double* a, const double* b, int n) const;
  double distance(const GlobalState& a, const GlobalState& b) const {
    return distance(a.data(), b.data(), static_cast<int>(a.size()));
  }
};

using common::wrapAngle;  // to (-π, π]

/// The state at t ∈ [0, 1] on the constant-curvature arc from a to b in (x, y, θ): the base
/// pose a·exp(t·log(a⁻¹·b)) in SE(2) (the walker's sub-moves δ with δⁿ = a⁻¹·b lie on it);
/// the other components are a's.
GlobalState arcState(const GlobalState& a, const GlobalState& b, double t);

/// The base's motion from a to arcState(a, b, t), in a's frame: for t = 1/n, one of the n equal
/// sub-moves the footstep sequencer divides the move a→b into.
common::PlanarPose arcStep(const GlobalState& a, const GlobalState& b, double t);

/// arcStep(a, b, t) for many t, the arc's twist found once (the same values).
class ArcSteps {
 public:
  ArcSteps(const GlobalState& a, const GlobalState& b);
  common::PlanarPose at(double t) const;
  /// The twist: at(t) is exp(t·(vx, vy, w)).
  double vx() const { return vx_; }
  double vy() const { return vy_; }
  double w() const { return w_; }

 private:
  double vx_ = 0.0, vy_ = 0.0, w_ = 0.0;
};

/// RealVectorStateSpace over x^G: bounds x, y from the scenario, θ ∈ [-π, π], z in the waist
/// range, joints in their limits. distance() is the paper's metric; interpolate() takes the
/// short way round in θ; enforceBounds() wraps θ.
class GlobalStateSpace : public ompl::base::RealVectorStateSpace {
 public:
  GlobalStateSpace(int dimension, const Metric& metric);
  double distance(const ompl::base::State* a, const ompl::base::State* b) const override;
  void interpolate(const ompl::base::State* from, const ompl::base::State* to, double t,
                   ompl::base::State* state) const override;
  void enforceBounds(ompl::base::State* state) const override;
  bool satisfiesBounds(const ompl::base::State* state) const override;
  double getMaximumExtent() const override;
  const Metric& metric() const { return metric_; }

  GlobalState toGlobal(const ompl::base::State* s) const;
  void fromGlobal(const GlobalState& g, ompl::base::State* s) const;

 private:
  Metric metric_;
};

/// Everything a planner on one scene needs. One per thread (the checker's counters are not
/// atomic). Built by makePlanningContext().
struct PlanningContext {
  model::RobotModelConstPtr robot;
  std::shared_ptr<const collision::MapSnapshot> map;
  std::shared_ptr<collision::WholeBodyChecker> checker;
  PlannerConfig config;
  /// Per global joint DOF (index - kNumBaseDofs): the joint's index in robot->jointNames().
  std::vector<int> joint_model_index;
  double nominal_waist_height = 0.0;  // resolved (config or half-sitting)
  std::shared_ptr<GlobalStateSpace> space;
  ompl::base::SpaceInformationPtr si;  // validity checker = checker->isFree, set up
  /// The active-level combinations the planners use (tree nodes' `level` indexes them).
  std::shared_ptr<LevelSet> levels;
  /// One plan's memo of the post-processing's answers (walk_memo.h), while a WalkMemoScope is
  /// open; null otherwise.
  mutable std::shared_ptr<WalkMemo> walk_memo;

  int dimension() const { return space->getDimension(); }
  model::BodyState toBodyState(const GlobalState& g) const;
  /// x^G at (x, y, θ) with the nominal waist height and the joint groups at half-sitting.
  GlobalState nominalState(double x, double y, double theta) const;
  /// Bounds (x, y), waist range and joint limits; θ is wrapped, not bounded.
  bool inBounds(const GlobalState& g) const;
  /// Whole-body check (counts one collision check) for a motion of `kind` at g (the step set
  /// and sway of that kind; Any covers every motion). Out of bounds ⇒ false (no check counted).
  /// clearance > 0: nothing occupied within that distance of the body either.
  bool isFree(const GlobalState& g, double clearance = 0.0,
              collision::MotionKind kind = collision::MotionKind::Any) const;
  /// The motion a→b (straight in x, y, z, joints; the short way round in θ) is free, a and b
  /// included, for a walk of `kind`: sub-steps at the config's check step, each checked with a
  /// clearance of half the largest body displacement between two sub-steps, so the checks cover
  /// the whole swept volume (not only samples of it). A rigid motion (no waist or joint
  /// change) is first probed at exact states along the way (every 0.2 m of body displacement):
  /// a blocked motion fails sooner, with the same answer. arcMotionFree probes the same way.
  bool motionFree(const GlobalState& a, const GlobalState& b,
                  collision::MotionKind kind = collision::MotionKind::Any) const;
  /// The same motion and the same guarantee as motionFree (the whole swept volume covered, down
  /// to the check step), checked coarse to fine: a piece of the motion is free when its midpoint
  /// is free with a clearance of half the piece's largest body displacement, else it is halved,
  /// down to the check step (a finest piece that fails fails the motion). Far from obstacles one
  /// check covers the whole step; motionFree's fixed sub-steps cost one check each. The same
  /// exact probes first.
  bool bisectedMotionFree(const GlobalState& a, const GlobalState& b,
                          collision::MotionKind kind = collision::MotionKind::Any) const;
  /// The same, given the motion's sweep, sweepBound(a, b, horizontalReach of b's worldShapes for
  /// kind): for callers that have b's shapes already (saves placing them again).
  bool bisectedMotionFree(const GlobalState& a, const GlobalState& b, collision::MotionKind kind,
                          double sweep) const;
  /// One planner step a→b, b known free: free at once when nothing occupied lies within the
  /// largest displacement of any body point of b's shapes (every swept point is that close to
  /// them); otherwise bisectedMotionFree(a, b, kind) (as the multi-level planners check a step
  /// near obstacles).
  bool stepFree(const GlobalState& a, const GlobalState& b,
                collision::MotionKind kind = collision::MotionKind::Any) const;
  /// A move a→b as the walker executes it (same waist height and joints): base_link along the
  /// constant-curvature arc arcState(a, b, t), t ∈ [0, 1], that the footstep sequencer divides
  /// into equal steps (walking/footsteps.h), every state checked for a motion of `kind` (the
  /// move's own kind, motionKindOf of its relative move, combined with the move walked right
  /// before it when the two flow into one walking segment). Pieces of the arc are bisected until
  /// a piece's midpoint is free with a clearance that covers every point the piece sweeps, down
  /// to the check step, so the whole swept volume is covered (conservative at the finest pieces).
  /// clearance > 0: that much more room around every piece (a waist ramp: the heights between
  /// the checked ones).
  /// `probed`: arcProbesFree(a, b, kind) is known true (its checks are not made again).
  bool arcMotionFree(const GlobalState& a, const GlobalState& b,
                     collision::MotionKind kind = collision::MotionKind::Any,
                     double clearance = 0.0, bool probed = false) const;
  /// arcMotionFree's exact probes alone (b, then states along the arc, one per 0.2 m of body
  /// displacement): false proves arcMotionFree false, for a few checks.
  bool arcProbesFree(const GlobalState& a, const GlobalState& b,
                     collision::MotionKind kind = collision::MotionKind::Any) const;
  /// arcMotionFree(a_k, b_k, kind, gap / 2) for every height z_k = z0 + k·gap, k = 0..count-1
  /// (a_k, b_k: a and b at waist height z_k), the pieces bisected over the heights as well: a
  /// piece of the arc over a span of heights is free when its midpoint at the span's middle
  /// height is free with a clearance that also covers the span (a waist change moves no body
  /// point farther than itself, sweepBound), else the longer side is halved, down to one height
  /// and the check step. The finest pieces are arcMotionFree's at each height, so the checked
  /// volume is the same; where the heights have room, one check covers several of them.
  bool arcMotionFreeOverHeights(const GlobalState& a, const GlobalState& b,
                                collision::MotionKind kind, double z0, double gap, int count) const;
  /// The kind of motion the walker executes for input `input` of level `level` (a move along
  /// one axis, a turn, a waist step; anything else Any); -1 (a tree's root: standing) is Waist.
  collision::MotionKind inputKind(int level, int input) const;
  /// The kind of the move a→b (robot frame at a) as the walker executes it: motionKindOf of the
  /// relative move; a change of waist or joints standing is Waist.
  static collision::MotionKind moveKind(const GlobalState& a, const GlobalState& b);
  /// Largest displacement of any body point between a and b, given b's world shapes' reach r
  /// from the base axis (translation + turn × r + waist change + joints × arm length).
  static double sweepBound(const GlobalState& a, const GlobalState& b, double reach);
};
using PlanningContextPtr = std::shared_ptr<PlanningContext>;

/// Builds the context: the state space with the config's metric and the scenario bounds, a
/// WholeBodyChecker on the map (preview distance D and step limits from the config) and an
/// SpaceInformation whose StateValidityChecker is that checker. Throws PlanningError (unknown joint
/// in a joint group, bad waist range, ...).
PlanningContextPtr makePlanningContext(model::RobotModelConstPtr robot,
                                       std::shared_ptr<const collision::MapSnapshot> map,
                                       const PlannerConfig& config, const world::Bounds& bounds);

/// StateValidityChecker wrapping the context's WholeBodyChecker (used by OMPL's peer planners
/// and by si->isValid); counts through the checker's counters.
class BodyStateValidityChecker : public ompl::base::StateValidityChecker {
 public:
  BodyStateValidityChecker(ompl::base::SpaceInformation* si, const PlanningContext* context);
  bool isValid(const ompl::base::State* state) const override;

 private:
  const PlanningContext* context_;
};

}  // namespace planning
}  // namespace humanoid_mldof
