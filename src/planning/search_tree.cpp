#include "humanoid_mldof/planning/search_tree.h"

#include <ompl/datastructures/GreedyKCenters.h>
#include <ompl/datastructures/NearestNeighborsGNATNoThreadSafety.h>

namespace humanoid_mldof {
namespace planning {

namespace {

// GNAT picks its first pivot with an RNG seeded from OMPL's global seed sequence, so two solves
// in one process would build different GNATs and break ties differently. Seed it from ours.
class SeededKCenters : public ompl::GreedyKCenters<TreeNode*> {
 public:
  explicit SeededKCenters(std::uint_fast32_t seed) { rng_.setLocalSeed(seed); }
};

class SeededGNAT : public ompl::NearestNeighborsGNATNoThreadSafety<TreeNode*> {
 public:
  explicit SeededGNAT(std::uint_fast32_t seed) { pivotSelector_ = SeededKCenters(seed); }
};

}  // namespace

SearchTree::SearchTree(const Metric& metric, std::uint_fast32_t seed, bool goal_tree)
    : metric_(metric), seed_(seed), goal_tree_(goal_tree) {
  clear();
}

SearchTree::~SearchTree() = default;

void SearchTree::clear() {
  nodes_.clear();
  nn_ = std::make_unique<SeededGNAT>(seed_);
  const Metric m = metric_;
  nn_->setDistanceFunction([m](TreeNode* const& a, TreeNode* const& b) {
    return m.distance(a->state.data(), b->state.data(), static_cast<int>(a->state.size()));
  });
}

TreeNode* SearchTree::add(TreeNode node) {
  nodes_.push_back(std::make_unique<TreeNode>(std::move(node)));
  TreeNode* n = nodes_.back().get();
  nn_->add(n);
  return n;
}

const TreeNode* SearchTree::nearestNeighbor(const GlobalState& x) const {
  if (nodes_.empty()) return nullptr;
  query_.state = x;
  return nn_->nearest(&query_);
}

}  // namespace planning
}  // namespace humanoid_mldof
