// The common machinery of the multi-level DOF RRT of Yoshida 2005 (Fig. 5) as an OMPL planner
// base: the paper's functions (GET_INPUTS, CONVERT_STATE, GEN_STATE, GLOBAL_STATE, NEAR_ENOUGH,
// EXTEND_STATE_MULTIDOF, CONNECT, RAND_STATE) and the level rule. The planners derived from it
// (multilevel_rrt.h, multilevel_rrt_connect.h) implement solve().
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <limits>
#include <memory>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

#include <ompl/base/Planner.h>
#include <ompl/util/RandomNumbers.h>

#include "humanoid_mldof/collision/motion_kind.h"
#include "humanoid_mldof/collision/whole_body_checker.h"
#include "humanoid_mldof/planning/search_tree.h"
#include "humanoid_mldof/planning/state_space.h"

namespace humanoid_mldof {
namespace planning {

/// Counters of one solve().
struct PlannerStats {
  std::uint64_t collision_checks = 0;  // WholeBodyChecker::isFree calls (incl. motion sub-steps)
  std::uint64_t preview_checks = 0;    // the level rule's previews (previewFires)
  std::uint64_t level_switches = 0;    // tree edges whose endpoints have different levels
  std::uint64_t extensions = 0;
  std::uint64_t sweep_checks = 0;     // stepFree's proximity queries (preview-like, not collisions)
  std::uint64_t previews_reused = 0;  // levels known from a clearance >= D (no preview query)
                                      // or from the node's input checked before (verdicts)
  std::uint64_t verdicts_reused = 0;  // GEN_STATE inputs answered from an earlier check
  std::uint64_t duplicates_skipped = 0;  // extensions that made a node's existing child again
};

/// Common machinery of Fig. 5. Subclasses implement solve().
///
/// Parameters (ompl::base::ParamSet, so ompl::tools::Benchmark records and varies them):
/// "near_enough" (NEAR_ENOUGH tolerance, metric units) and "max_connect_steps" (CONNECT gives up
/// after this many Advanced steps); both start at the context's PlannerConfig values.
class MultiLevelPlannerBase : public ompl::base::Planner {
 public:
  MultiLevelPlannerBase(const ompl::base::SpaceInformationPtr& si, PlanningContextPtr context,
                        const std::string& name, bool full_dof);
  ~MultiLevelPlannerBase() override;

  /// Every solve() restarts its RNG from this seed (same seed, same trees): ompl::tools::Benchmark
  /// users set a new seed per run (e.g. in the pre-run event).
  void setSeed(std::uint_fast32_t seed) { seed_ = seed; }
  std::uint_fast32_t seed() const { return seed_; }
  bool fullDof() const { return full_dof_; }
  const PlanningContext& context() const { return *context_; }

  void setNearEnough(double tolerance) { near_enough_ = tolerance; }
  double getNearEnough() const { return near_enough_; }
  void setMaxConnectSteps(int steps) { max_connect_steps_ = steps; }
  int getMaxConnectSteps() const { return max_connect_steps_; }

  void clear() override;
  /// Vertices tagged with their level; edges parent→child (goal tree: child→parent).
  void getPlannerData(ompl::base::PlannerData& data) const override;

  const SearchTree* startTree() const { return start_tree_.get(); }
  const SearchTree* goalTree() const { return goal_tree_.get(); }
  const PlannerStats& stats() const { return stats_; }
  /// The solution as tree nodes from start root to goal (root of the goal tree for Connect).
  const std::vector<const TreeNode*>& solutionNodes() const { return solution_; }
  /// Why the last solve() failed (empty after a success).
  const std::string& lastError() const { return last_error_; }

 protected:
  enum class ExtendResult { Trapped, Advanced, Reached };

  /// Why a problem definition cannot be planned on (mapped to a PlannerStatus by beginSolve).
  enum class ProblemError { None, NoStart, GoalNotAState, BadStart, BadGoal };

  // --- the paper's functions (Fig. 5) -------------------------------------------------------
  /// Level active at x^G, an index into context().levels: the last base-type level whose
  /// trigger previews, else 0, with every joint-group level whose trigger previews, and the
  /// returning ones (level_set.h); full_dof: every level.
  /// clearance: nothing occupied within it of x's checked body (which holds every trigger part);
  /// at least D means no preview can fire, so no query is made.
  int levelAt(const GlobalState& x, double clearance = 0.0);
  /// GET_INPUTS(x_near): the inputs of the node's level.
  const std::vector<std::vector<double>>& getInputs(int level) const;
  /// CONVERT_STATE: the controlled components x^c of x^G at `level`.
  std::vector<double> convertState(const GlobalState& x, int level) const;
  /// GLOBAL_STATE: x^G from x^c at `level`, the uncontrolled components taken from `base`
  /// (they keep their value: when the z level drops the node keeps its waist height).
  GlobalState globalState(const std::vector<double>& xc, int level, const GlobalState& base) const;
  /// Applies one input to x through the walking model (robot-frame move, z step, joint step);
  /// reversed = the goal tree's inverse input. Writes the result to out.
  void applyInput(const GlobalState& x, int level, int input, bool reversed,
                  GlobalState& out) const;
  /// cos and sin of an angle, remembered for the last few angles: applyInput turns by the same
  /// few headings (near's, near's less each turn input) for every input of a node.
  void cosSin(double angle, double* c, double* s) const;
  /// GEN_STATE: every input of near's level applied; the in-bounds, collision-free result nearest
  /// to target wins (collision checks in order of distance, so usually one). The motion of the
  /// step is checked too (checkStep). A free-space input counts only where its whole sweep is
  /// clear (with free_space_inputs_near_obstacles also where its step is free, from a node with
  /// some clearance). Goal tree (reversed): the new node x is walked forward to near by the input,
  /// so the input must be one of x's own level (the level rule in the executed direction); out gets
  /// it as (input_level, input) of that level. out.level is set (the level rule at the new state).
  /// False = Trapped. max_distance: only candidates strictly nearer than this to target
  /// (CONNECT's progress).
  bool genState(const TreeNode& near, const GlobalState& target, bool reversed, TreeNode& out,
                double max_distance = std::numeric_limits<double>::infinity());
  /// NEAR_ENOUGH: metric distance within the near_enough tolerance.
  bool nearEnough(const GlobalState& a, const GlobalState& b) const;
  /// EXTEND_STATE_MULTIDOF(T, x): NEAREST_NEIGHBOR, GET_INPUTS, GEN_STATE, add. `added` gets
  /// the new node (or nullptr).
  ExtendResult extendStateMultiDof(SearchTree& tree, const GlobalState& x, TreeNode** added);
  /// Extends from a given node instead of the nearest (CONNECT's repetition).
  ExtendResult extendFrom(SearchTree& tree, const TreeNode& near, const GlobalState& x,
                          TreeNode** added,
                          double max_distance = std::numeric_limits<double>::infinity());
  /// CONNECT (RRT-Connect): repeat EXTEND toward x while Advanced, each step from the node just
  /// added and strictly closer to x. `last` gets the last node (the nearest if none added;
  /// nullptr for an empty tree, which is Trapped). `stop(node)` may end it early (true = stop).
  ExtendResult connect(SearchTree& tree, const GlobalState& x, const TreeNode** last,
                       const ompl::base::PlannerTerminationCondition& ptc,
                       const std::function<bool(const TreeNode&)>& stop = {});
  /// RAND_STATE: uniform in bounds, θ, waist range, joint limits.
  void randState(GlobalState& out);

  // --- helpers of solve() -------------------------------------------------------------------
  /// Start and goal x^G from the problem definition; validates (bounds, collisions). Returns
  /// why they are unusable (None when usable), with a message in error.
  ProblemError readProblem(GlobalState& start, GlobalState& goal, std::string& error);
  /// PlanningContext::motionFree / stepFree (the latter counted in stats_.sweep_checks).
  bool motionFree(const GlobalState& a, const GlobalState& b);
  bool stepFree(const GlobalState& a, const GlobalState& b,
                collision::MotionKind kind = collision::MotionKind::Any);
  /// The step near → x (x from one input, walked as a motion of `kind`) is collision-free, x
  /// included: one proximity query at x's shapes (of that kind) with max(sweep, D) when near's
  /// clearance is at least D, else with the sweep (nothing that close: free; with D, no preview
  /// can fire at x either); else with the sweep; else (free-space inputs stop here unless
  /// free_space_inputs_near_obstacles and near's clearance is above 0) isFree(x) and
  /// bisectedMotionFree (coarse to fine). clearance: what the queries proved clear around x's body
  /// (0 if nothing).
  bool checkStep(const TreeNode& near, const GlobalState& x, bool free_space_only,
                 collision::MotionKind kind, double* clearance);
  /// Any occupied voxel within `inflation` of the shapes? (whole-set AABB cull first.) Counted
  /// in stats_.sweep_checks.
  bool occupiedNear(const collision::PlacedShapes& shapes, double inflation);
  /// The same, given the shapes' AABB (lo, hi).
  bool occupiedNear(const collision::PlacedShapes& shapes, const Eigen::Vector3d& lo,
                    const Eigen::Vector3d& hi, double inflation);
  /// (x, y, θ) part of the metric only: the goal of the single-tree RRT is a pose (Table I gives
  /// no goal waist height).
  double poseDistance(const GlobalState& a, const GlobalState& b) const;
  /// Turns solution_ into an OMPL path on the problem definition.
  void publishSolution();
  void freePlannerDataStates() const;
  void beginStats();
  void endStats();
  /// The common start of solve() (after the trees are made): solution, error, counters and RNG
  /// reset, the problem read. False, with `status` set and lastError() saying why, when the
  /// start or the goal is unusable.
  bool beginSolve(GlobalState& start, GlobalState& goal, ompl::base::PlannerStatus& status);
  /// A tree root at x, at the level its preview gives.
  TreeNode rootAt(const GlobalState& x, bool goal_tree);
  /// The index of input `input` of level `from` among the inputs of level `to` (the same motion),
  /// or -1 when that level has no such input.
  int inputAtLevel(int from, int input, int to) const {
    return context_->levels->sameInput(from, input, to);
  }
  /// Any trigger part of config level `level` previews an obstacle within the level's D.
  bool triggered(const model::BodyState& body, int level);

  PlanningContextPtr context_;
  bool full_dof_;
  std::uint_fast32_t seed_ = 1;
  double near_enough_;
  int max_connect_steps_;
  ompl::RNG rng_;
  std::unique_ptr<SearchTree> start_tree_, goal_tree_;
  std::vector<const TreeNode*> solution_;
  PlannerStats stats_;
  std::uint64_t checks_at_begin_ = 0, previews_at_begin_ = 0;
  // Scratch buffers of GEN_STATE (no allocation in the hot loop).
  std::vector<GlobalState> candidates_;
  std::vector<std::pair<double, int>> order_;
  std::vector<std::vector<collision::BodyPart>> parts_;  // triggers of each config level
  double max_preview_ = 0.0;                             // the largest D of any level
  int full_level_ = 0;                                   // full_dof: the combination of every level
  collision::PlacedShapes shapes_;                       // checkStep's scratch
  struct TrigEntry {
    double angle = std::numeric_limits<double>::quiet_NaN(), c = 1.0, s = 0.0;
  };
  mutable std::array<TrigEntry, 4> trig_;  // cosSin's memory (NaN: empty; never equal)
  mutable std::size_t trig_next_ = 0;
  // GEN_STATE's verdict on each input of a node, found once: whether the input's step was
  // accepted (checkStep, the goal tree's recheck, the level rule) and what it made, which depend
  // on the node and the input alone. RRT extends from the same nodes again and again (the
  // nearest to many samples, CONNECT's last node). Keyed by the node, and valid while the
  // node's fields are the ones they were found for; cleared with the trees.
  struct InputVerdict {
    std::int8_t known = 0;  // 0: not yet checked, 1: rejected, 2: accepted
    int level = 0, input = -1, input_level = 0;
    double clearance = 0.0;
    TreeNode* child = nullptr;  // the node this input made from the node, once added
  };
  struct NodeVerdicts {
    GlobalState state;
    const TreeNode* parent = nullptr;
    int level = 0, input = -1, input_level = 0;
    double clearance = 0.0;
    bool reversed = false;
    std::vector<InputVerdict> inputs;
    // Goal tree: near's own edge rechecked for a pair kind (index: the MotionKind), 0: not yet,
    // 1: not free, 2: free.
    std::array<std::int8_t, collision::kNumMotionKinds> edge_free{};
  };
  std::unordered_map<const TreeNode*, NodeVerdicts> verdicts_;
  InputVerdict* chosen_ = nullptr;  // the verdict of the input the last successful genState chose
  std::string last_error_;
  mutable std::vector<ompl::base::State*> pd_states_;  // states handed out by getPlannerData
};

}  // namespace planning
}  // namespace humanoid_mldof
