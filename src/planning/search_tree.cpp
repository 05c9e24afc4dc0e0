#include "humanoid_mldof/planning/search_tree.h"

#include <limits>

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
  xyz_.clear();
  nn_.reset();
}

TreeNode* SearchTree::add(TreeNode node) {
  nodes_.push_back(std::make_unique<TreeNode>(std::move(node)));
  TreeNode* n = nodes_.back().get();
  xyz_.insert(xyz_.end(), {n->state[kDofX], n->state[kDofY], n->state[kDofZ]});
  if (nn_) {
    nn_->add(n);
  } else if (nodes_.size() > kScanNodes) {
    nn_ = std::make_unique<SeededGNAT>(seed_);
    const Metric m = metric_;
    nn_->setDistanceFunction([m](TreeNode* const& a, TreeNode* const& b) {
      return m.distance(a->state.data(), b->state.data(), static_cast<int>(a->state.size()));
    });
    for (const auto& t : nodes_) nn_->add(t.get());
  }
  return n;
}

const TreeNode* SearchTree::nearestNeighbor(const GlobalState& x) const {
  if (nodes_.empty()) return nullptr;
  if (nn_) {
    query_.state = x;
    return nn_->nearest(&query_);
  }
  // The metric's first terms, Δx² + Δy² + w_z Δz², summed in its order, never exceed its
  // square (the other terms are not negative), so a node whose partial sum is beyond the best
  // distance so far (squared, with a margin for rounding) cannot be nearer: the full distance,
  // with its cosine, is computed for few nodes.
  const int n = static_cast<int>(x.size());
  const double qx = x[kDofX], qy = x[kDofY], qz = x[kDofZ], wz = metric_.w_z;
  double best = std::numeric_limits<double>::infinity(), bound = best;
  const TreeNode* nearest = nullptr;
  const double* p = xyz_.data();
  for (std::size_t i = 0; i < nodes_.size(); ++i, p += 3) {
    const double dx = qx - p[0], dy = qy - p[1], dz = qz - p[2];
    if (dx * dx + dy * dy + wz * dz * dz > bound) continue;
    const double d = metric_.distance(x.data(), nodes_[i]->state.data(), n);
    if (d < best) {
      best = d;
      bound = best * best * (1.0 + 1e-12);
      nearest = nodes_[i].get();
    }
  }
  return nearest;
}

}  // namespace planning
}  // namespace humanoid_mldof
