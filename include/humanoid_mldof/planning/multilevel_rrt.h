// The multi-level DOF RRT of Yoshida 2005 (Fig. 5) as OMPL planners:
//   MultiLevelRRT         "multilevel-rrt"      one tree, goal bias
//   MultiLevelRRTConnect  "multilevel-connect"  bidirectional (the paper's Fig. 8 planner)
// With full_dof = true ("full-rrt", "full-connect") they control all DOFs of the last level all
// the time, the paper's comparison.
#pragma once

#include <cstdint>
#include <functional>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include <ompl/base/Planner.h>
#include <ompl/datastructures/NearestNeighbors.h>
#include <ompl/util/RandomNumbers.h>

#include "humanoid_mldof/collision/whole_body_checker.h"
#include "humanoid_mldof/planning/state_space.h"

namespace humanoid_mldof {
namespace planning {

/// A tree node: the global state x^G and the DOF level active at it (the level whose inputs
/// expand it: GET_INPUTS(x_near)).
struct TreeNode {
  GlobalState state;
  int level = 0;
  const TreeNode* parent = nullptr;
  /// Index of the input (in levels[input_level].inputs) that links parent and this node; -1 for
  /// a root. Start tree: this = f(parent, input). Goal tree: parent = f(this, input).
  int input = -1;
  int input_level = 0;
  bool goal_tree = false;
};

enum class ExtendResult { Trapped, Advanced, Reached };

/// The search tree of one RRT: nodes (owned) plus OMPL nearest-neighbour structure (GNAT,
/// pivots seeded for determinism).
class SearchTree {
 public:
  SearchTree(const Metric& metric, std::uint_fast32_t seed, bool goal_tree);
  ~SearchTree();
  TreeNode* add(TreeNode node);
  const TreeNode* nearestNeighbor(const GlobalState& x) const;  // NEAREST_NEIGHBOR
  const std::vector<std::unique_ptr<TreeNode>>& nodes() const { return nodes_; }
  std::size_t size() const { return nodes_.size(); }
  bool goalTree() const { return goal_tree_; }
  void clear();

 private:
  Metric metric_;
  std::uint_fast32_t seed_;
  bool goal_tree_;
  std::vector<std::unique_ptr<TreeNode>> nodes_;
  std::unique_ptr<ompl::NearestNeighbors<TreeNode*>> nn_;
  mutable TreeNode query_;
};

/// Counters of one solve().
struct PlannerStats {
  std::uint64_t collision_checks = 0;  // WholeBodyChecker::isFree calls (incl. motion sub-steps)
  std::uint64_t preview_checks = 0;    // the level rule's previews (previewFires)
  std::uint64_t level_switches = 0;    // tree edges whose endpoints have different levels
  std::uint64_t extensions = 0;
  std::uint64_t sweep_checks = 0;  // stepFree's proximity queries (preview-like, not collisions)
};

/// Common machinery of Fig. 5. Subclasses implement solve().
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

  void clear() override;
  void setup() override;
  /// Vertices tagged with their level; edges parent→child (goal tree: child→parent).
  void getPlannerData(ompl::base::PlannerData& data) const override;

  // --- the paper's functions (Fig. 5) -------------------------------------------------------
  /// Level active at x^G: the last level whose trigger preview fires, else 0 (full_dof: last).
  int levelAt(const GlobalState& x);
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
  /// GEN_STATE: every input of near's level applied; the in-bounds, collision-free result nearest
  /// to target wins (collision checks in order of distance, so usually one). The motion of the
  /// step is checked too (stepFree). False = Trapped.
  /// max_distance: only candidates strictly nearer than this to target (CONNECT's progress).
  bool genState(const TreeNode& near, const GlobalState& target, bool reversed, TreeNode& out,
                double max_distance = std::numeric_limits<double>::infinity());
  /// NEAR_ENOUGH: metric distance within the configured tolerance.
  bool nearEnough(const GlobalState& a, const GlobalState& b) const;
  /// EXTEND_STATE_MULTIDOF(T, x): NEAREST_NEIGHBOR, GET_INPUTS, GEN_STATE, add. `added` gets
  /// the new node (or nullptr).
  ExtendResult extendStateMultiDof(SearchTree& tree, const GlobalState& x, TreeNode** added);
  /// Extends from a given node instead of the nearest (CONNECT's repetition).
  ExtendResult extendFrom(SearchTree& tree, const TreeNode& near, const GlobalState& x,
                          TreeNode** added,
                          double max_distance = std::numeric_limits<double>::infinity());
  /// CONNECT (RRT-Connect): repeat EXTEND toward x while Advanced, each step from the node just
  /// added and strictly closer to x. `last` gets the last node (the nearest if none added).
  /// `stop(node)` may end it early (true = stop).
  ExtendResult connect(SearchTree& tree, const GlobalState& x, const TreeNode** last,
                       const ompl::base::PlannerTerminationCondition& ptc,
                       const std::function<bool(const TreeNode&)>& stop = {});
  /// RAND_STATE: uniform in bounds, θ, waist range, joint limits.
  void randState(GlobalState& out);

  /// Public motionFree (shortcutting, tests): the straight motion a→b, at the check step.
  bool motionFreeBetween(const GlobalState& a, const GlobalState& b) { return motionFree(a, b); }

  const SearchTree* startTree() const { return start_tree_.get(); }
  const SearchTree* goalTree() const { return goal_tree_.get(); }
  const PlannerStats& stats() const { return stats_; }
  /// The solution as tree nodes from start root to goal (root of the goal tree for Connect).
  const std::vector<const TreeNode*>& solutionNodes() const { return solution_; }
  /// Why the last solve() failed (empty after a success).
  const std::string& lastError() const { return last_error_; }

 protected:
  /// Start and goal x^G from the problem definition; validates (bounds, collisions). Returns
  /// false with a message in error when unusable.
  bool readProblem(GlobalState& start, GlobalState& goal, std::string& error);
  /// PlanningContext::motionFree / stepFree (the latter counted in stats_.sweep_checks).
  bool motionFree(const GlobalState& a, const GlobalState& b);
  bool stepFree(const GlobalState& a, const GlobalState& b);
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

  PlanningContextPtr context_;
  bool full_dof_;
  std::uint_fast32_t seed_ = 1;
  ompl::RNG rng_;
  std::unique_ptr<SearchTree> start_tree_, goal_tree_;
  std::vector<const TreeNode*> solution_;
  PlannerStats stats_;
  std::uint64_t checks_at_begin_ = 0, previews_at_begin_ = 0;
  // Scratch buffers of GEN_STATE (no allocation in the hot loop).
  std::vector<GlobalState> candidates_;
  std::vector<std::pair<double, int>> order_;
  std::vector<collision::BodyPart> parts_;  // trigger of each level
  std::string last_error_;
  mutable std::vector<ompl::base::State*> pd_states_;  // states handed out by getPlannerData
};

class MultiLevelRRT : public MultiLevelPlannerBase {
 public:
  MultiLevelRRT(const ompl::base::SpaceInformationPtr& si, PlanningContextPtr context,
                bool full_dof = false);
  ompl::base::PlannerStatus solve(const ompl::base::PlannerTerminationCondition& ptc) override;
};

class MultiLevelRRTConnect : public MultiLevelPlannerBase {
 public:
  MultiLevelRRTConnect(const ompl::base::SpaceInformationPtr& si, PlanningContextPtr context,
                       bool full_dof = false);
  ompl::base::PlannerStatus solve(const ompl::base::PlannerTerminationCondition& ptc) override;
};

/// The four planner names, in a fixed order.
const std::vector<std::string>& plannerNames();
/// Creates a planner by name ("multilevel-connect", "multilevel-rrt", "full-connect",
/// "full-rrt") on context->si, seeded. Throws PlanningError for an unknown name.
std::shared_ptr<MultiLevelPlannerBase> makePlanner(const std::string& name,
                                                   PlanningContextPtr context,
                                                   std::uint_fast32_t seed);

}  // namespace planning
}  // namespace humanoid_mldof
