// OMPL's own planners set up on the humanoid's (x, y, θ, z) problem, as the benchmark's peers of
// the multi-level DOF planners:
//
//   "ompl-rrtconnect"   ompl::geometric::RRTConnect on SE2 × R(z)
//   "ompl-rrt"          ompl::geometric::RRT        on SE2 × R(z)
//   "ompl-bitrrt"       ompl::geometric::BiTRRT     on SE2 × R(z) (its default objective)
//   "ompl-kpiece1"      ompl::geometric::KPIECE1    on SE2 × R(z), projection (x, y)
//   "ompl-lbkpiece1"    ompl::geometric::LBKPIECE1  on SE2 × R(z), projection (x, y)
//   "ompl-prm"          ompl::geometric::PRM        on SE2 × R(z) (no range parameter)
//   "ompl-lazyprm"      ompl::geometric::LazyPRM    on SE2 × R(z)
//   "ompl-qrrt"         ompl::geometric::QRRT (OMPL 1.5 quotient-space RRT), levels SE2 = (x, y, θ)
//                       then SE2 × R(z) = (x, y, θ, z)
//   "ompl-control-rrt"  ompl::control::RRT with the SAME discrete inputs as the multi-level
//                       planner's full level (Table I), through a StatePropagator applying one
//                       input per step; its DirectedControlSampler tries every input and keeps
//                       the collision-free result nearest to the target (GEN_STATE's rule).
//
// Range. Every geometric peer is made as an OMPL user makes it: every parameter at OMPL's
// default, so setup() picks the range with ompl::tools::SelfConfig::configurePlannerRange (0.2 ×
// the space's maximum extent; QRRT: per level, of that level's space). makePlanner(name, range)
// with range > 0 sets it instead (all levels of QRRT), for the benchmark's range sweep.
// The space's default projection, (x, y) of the SE2 part, serves KPIECE1 and LBKPIECE1 (OMPL
// infers its cell sizes: a twentieth of the bounds per axis).
//
// The space. SE2 × R(z): SE2 (x, y, θ) with the SO2 subspace weighted so that one turn input
// (10°) measures as far as one translation input (0.05 m), times R(z) with weight 1, so a step of
// `range` = one input's size along any single DOF. OMPL compound distances add the weighted
// component distances; this is the standard space a ROS user would pick, not the paper's metric.
//
// Validity. Every peer calls the same function as the multi-level planners (PeerProblem::is_free
// — in the bench, the PlanningContext's WholeBodyChecker::isFree), so collision checks are
// counted by the same counter. Motions are validated like the multi-level planners validate an
// input's step: the end state is checked, then the optional motion_free decides (in the bench:
// PlanningContext::stepFree, the multi-level planners' own step test); without it the motion is
// interpolated at check_step_m / check_step_rad and every intermediate state is checked. The
// same motion test
// guards ompl-control-rrt's propagated steps.
//
// QRRT's first level (x, y, θ) needs a relaxation of the full problem: a base pose is valid when
// the robot is free there at the lowest waist height OR at the nominal (start) height. Lowering
// the waist clears overhead obstacles; the nominal height covers the few cases where the bent
// legs of the lowest posture reach further than the nominal ones. It is not an exact projection
// (some intermediate height might be the only free one), which only makes the relaxation
// slightly tighter than "free for some z"; it costs up to two checks per base state.
//
// Goal. All peers share the multi-level planners' goal test: NEAR_ENOUGH, i.e. the problem's
// goal_distance (the paper's metric) within goal_tolerance (a GoalState subclass, sampleable, so
// goal bias and RRTConnect's goal tree work as usual).
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <ompl/base/Planner.h>
#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/base/goals/GoalState.h>
#include <ompl/control/SpaceInformation.h>

namespace humanoid_mldof {
namespace benchmark {

/// A base pose plus waist height: (x [m], y [m], θ [rad], z [m]).
using Xytz = std::array<double, 4>;

struct PeerProblem {
  double x_min = 0, x_max = 0, y_min = 0, y_max = 0;  // base position bounds [m]
  double z_min = 0.33, z_max = 0.67;                  // waist range [m]
  double nominal_z = 0.649;                           // start/goal waist height [m]
  Xytz start{0, 0, 0, 0}, goal{0, 0, 0, 0};
  /// Discrete inputs in the robot frame (dx, dy, dθ, dz): the multi-level planner's full level.
  std::vector<Xytz> inputs;
  /// Size of one translation input [m] and one turn input [rad] (range and SO2 weight).
  double step_m = 0.05;
  double step_rad = 0.17453292519943295;
  /// Whole-body validity of (x, y, θ, z); counts its own checks.
  std::function<bool(const Xytz&)> is_free;
  /// Optional: whether the whole motion a→b is free (b already checked); decides when set.
  std::function<bool(const Xytz&, const Xytz&)> motion_free;
  /// Interpolation steps of the motion check [m] (x, y, z) and [rad] (θ).
  double check_step_m = 0.02;
  double check_step_rad = 0.08726646259971647;
  /// The multi-level planners' metric and NEAR_ENOUGH tolerance, for the shared goal test.
  std::function<double(const Xytz&, const Xytz&)> goal_distance;
  double goal_tolerance = 0.1;
};

/// The goal region x: goal_distance(x, goal) <= goal_tolerance (sampleable: the goal state).
class NearEnoughGoal : public ompl::base::GoalState {
 public:
  NearEnoughGoal(const ompl::base::SpaceInformationPtr& si,
                 std::function<double(const ompl::base::State*)> distance_to_goal);
  double distanceGoal(const ompl::base::State* st) const override;

 private:
  std::function<double(const ompl::base::State*)> distance_to_goal_;
};

/// The spaces, validity checkers and problem definitions of the peers on one scene.
/// Not thread-safe (like the checker behind is_free).
class PeerSetup {
 public:
  explicit PeerSetup(PeerProblem problem);  // throws std::invalid_argument naming the field
  ~PeerSetup();
  PeerSetup(const PeerSetup&) = delete;  // the validity checkers point at this object
  PeerSetup& operator=(const PeerSetup&) = delete;

  /// "ompl-rrtconnect", "ompl-rrt", "ompl-bitrrt", "ompl-kpiece1", "ompl-lbkpiece1",
  /// "ompl-prm", "ompl-lazyprm", "ompl-qrrt", "ompl-control-rrt".
  static const std::vector<std::string>& plannerNames();
  static bool isControlPlanner(const std::string& name) { return name == "ompl-control-rrt"; }
  /// Whether the planner has a range (maximum motion length) to set or sweep.
  static bool hasRange(const std::string& name);
  /// The range of a planner made by makePlanner (after setup(): the one it plans with; QRRT: its
  /// last, full level's); NaN when it has none.
  static double rangeOf(const ompl::base::Planner& planner);

  const PeerProblem& problem() const { return problem_; }
  /// SE2 × R(z): the space of ompl-rrtconnect, ompl-rrt and QRRT's last level.
  const ompl::base::SpaceInformationPtr& geometricSi() const { return si_; }
  /// SE2: QRRT's first level (relaxed validity, see above).
  const ompl::base::SpaceInformationPtr& baseSi() const { return base_si_; }
  /// SE2 × R(z) with the discrete-input control space: ompl-control-rrt.
  const ompl::control::SpaceInformationPtr& controlSi() const { return control_si_; }

  /// Sets the start state and the NearEnoughGoal on a problem definition of geometricSi() or
  /// controlSi() (e.g. a SimpleSetup's).
  void setStartAndGoal(ompl::base::ProblemDefinition& pdef) const;
  /// A problem definition on geometricSi() (control = false) or controlSi(), start and goal set.
  ompl::base::ProblemDefinitionPtr makeProblemDefinition(bool control) const;
  /// A fresh planner at OMPL's defaults (range <= 0) or with the given range [space units; m
  /// along a translation], not yet given a problem. OMPL seeds each RNG from ompl::RNG::setSeed's
  /// stream at construction: call setSeed first for a reproducible run. Throws
  /// std::invalid_argument for an unknown name.
  ompl::base::PlannerPtr makePlanner(const std::string& name, double range = 0.0) const;

  Xytz toXytz(const ompl::base::State* s) const;
  void fromXytz(const Xytz& v, ompl::base::State* s) const;
  /// Applies input `index` once from `from` (robot frame: dx, dy rotate by θ; θ wraps).
  Xytz applyInput(const Xytz& from, int index) const;
  /// The motion a→b excluding a (see "Validity" above): b valid, then motion_free or the
  /// interpolated states valid.
  bool motionValid(const Xytz& a, const Xytz& b) const;

 private:
  PeerProblem problem_;
  ompl::base::StateSpacePtr space_, base_space_;
  ompl::base::SpaceInformationPtr si_, base_si_;
  ompl::control::SpaceInformationPtr control_si_;
};

}  // namespace benchmark
}  // namespace humanoid_mldof
