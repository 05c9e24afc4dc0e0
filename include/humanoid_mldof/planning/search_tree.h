// The search tree of the multi-level planners: tree nodes (x^G plus the DOF level that expands
// them) and OMPL's nearest-neighbour structure over them (NEAREST_NEIGHBOR of Fig. 5).
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include <ompl/datastructures/NearestNeighbors.h>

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
  /// Nothing occupied within this distance [m] of the node's checked body, as far as its step's
  /// queries showed (0: unknown). GEN_STATE asks for the preview distance from its children only
  /// when it was that open here (near obstacles the wider query would just hit).
  double clearance = 0.0;
};

/// The search tree of one RRT: nodes (owned) plus a nearest-neighbour search: a scan of the
/// nodes while the tree is small, OMPL's GNAT (pivots seeded for determinism) once it is large.
/// Both find the node at the least metric distance (ties: the scan takes the oldest node).
class SearchTree {
 public:
  /// scan_nodes: the most nodes NEAREST_NEIGHBOR scans (kScanNodes; tests make it small).
  SearchTree(const Metric& metric, std::uint_fast32_t seed, bool goal_tree,
             std::size_t scan_nodes = kScanNodes);
  ~SearchTree();
  TreeNode* add(TreeNode node);
  /// NEAREST_NEIGHBOR; nullptr for an empty tree.
  const TreeNode* nearestNeighbor(const GlobalState& x) const;
  const std::vector<std::unique_ptr<TreeNode>>& nodes() const { return nodes_; }
  std::size_t size() const { return nodes_.size(); }
  bool goalTree() const { return goal_tree_; }
  void clear();
  /// Up to this many nodes NEAREST_NEIGHBOR scans them; beyond, it asks the GNAT. (The pruned
  /// scan costs ~15 instructions a node; on narrow_opening's trees of 500-3000 nodes it takes
  /// 12 % fewer of the tree's instructions than the GNAT from 256 nodes on, callgrind.)
  static constexpr std::size_t kScanNodes = 8192;

 private:
  Metric metric_;
  std::uint_fast32_t seed_;
  bool goal_tree_;
  std::size_t scan_nodes_;
  std::vector<std::unique_ptr<TreeNode>> nodes_;
  // Per node, in nodes_' order: x, y, z, cos(θ/2), sin(θ/2), the scan's lower bound on the
  // distance read from one array.
  static constexpr int kKey = 5;
  std::vector<double> keys_;
  std::unique_ptr<ompl::NearestNeighbors<TreeNode*>> nn_;  // made when the tree outgrows the scan
  mutable TreeNode query_;
};

}  // namespace planning
}  // namespace humanoid_mldof
