#include "humanoid_mldof/planning/search_tree.h"

#include <algorithm>
#include <cmath>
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

SearchTree::SearchTree(const Metric& metric, std::uint_fast32_t seed, bool goal_tree,
                       std::size_t scan_nodes)
    : metric_(metric), seed_(seed), goal_tree_(goal_tree), scan_nodes_(scan_nodes) {
  clear();
}

SearchTree::~SearchTree() = default;

void SearchTree::clear() {
  nodes_.clear();
  keys_.clear();
  nn_.reset();
}

TreeNode* SearchTree::add(TreeNode node) {
  nodes_.push_back(std::make_unique<TreeNode>(std::move(node)));
  TreeNode* n = nodes_.back().get();
  const double half = 0.5 * n->state[kDofTheta];
  keys_.insert(keys_.end(),
               {n->state[kDofX], n->state[kDofY], n->state[kDofZ], std::cos(half), std::sin(half)});
  if (nn_) {
    nn_->add(n);
  } else if (nodes_.size() > scan_nodes_) {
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
  // A lower bound of the metric's square from each node's key, summed in the metric's order
  // (Δx² + Δy² + w_z Δz², then w_q (2 − 2|cos(Δθ/2)|) from the half angles' cosines and sines,
  // less a margin for their rounding; the joint term is not negative): a node whose bound is
  // beyond the best distance so far (squared, with a margin) cannot be nearer, so the full
  // distance is computed for few nodes.
  const int n = static_cast<int>(x.size());
  const double qx = x[kDofX], qy = x[kDofY], qz = x[kDofZ], wz = metric_.w_z, wq = metric_.w_q;
  const double qc = std::cos(0.5 * x[kDofTheta]), qs = std::sin(0.5 * x[kDofTheta]);
  double best = std::numeric_limits<double>::infinity(), bound = best;
  const TreeNode* nearest = nullptr;
  const double* k = keys_.data();
  for (std::size_t i = 0; i < nodes_.size(); ++i, k += kKey) {
    const double dx = qx - k[0], dy = qy - k[1], dz = qz - k[2];
    const double dq2 = std::max(0.0, 2.0 - 2.0 * std::fabs(qc * k[3] + qs * k[4]) - 1e-12);
    if (dx * dx + dy * dy + wz * dz * dz + wq * dq2 > bound) continue;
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
