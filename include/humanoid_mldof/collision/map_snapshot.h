// An immutable snapshot of the map that planning reads, and the store that swaps it atomically.
//
// fcl::OcTree wraps the octomap::OcTree it was built from, so changing that tree while a planner
// reads it is a data race. A MapSnapshot owns a const tree that nobody may change, the fcl::OcTree
// built on it, and the dense occupancy grid the fast checker uses; a new map is a new snapshot.
#pragma once

#include <array>
#include <atomic>
#include <cstdint>
#include <memory>
#include <vector>

#include <Eigen/Core>

namespace octomap {
class OcTree;
}
namespace fcl {
template <typename S>
class OcTree;
}

namespace humanoid_mldof {
namespace collision {

/// Integer voxel box [lo, hi] (inclusive) in grid indices.
struct VoxelRange {
  std::array<int, 3> lo{0, 0, 0};
  std::array<int, 3> hi{-1, -1, -1};
  bool empty() const { return hi[0] < lo[0] || hi[1] < lo[1] || hi[2] < lo[2]; }
};

class MapSnapshot {
 public:
  /// Grids larger than this many voxels are not built; the checker then falls back to FCL's
  /// octree for every query (correct, slower). Scenario maps are far below it.
  static constexpr std::size_t kMaxGridVoxels = std::size_t{48} << 20;

  /// Takes ownership of `tree` (it must not change afterwards). Throws CollisionError for a null
  /// tree or a resolution <= 0 / NaN. An empty tree is a valid, obstacle-free map.
  static std::shared_ptr<const MapSnapshot> create(std::shared_ptr<const octomap::OcTree> tree);

  const octomap::OcTree& octree() const { return *tree_; }
  std::shared_ptr<const octomap::OcTree> octreePtr() const { return tree_; }
  /// FCL's view of the same tree (unknown space = free, as everywhere in this package).
  std::shared_ptr<const fcl::OcTree<double>> fclOctree() const { return fcl_tree_; }
  double resolution() const { return resolution_; }

  /// Number of occupied voxels (leaves of the finest size; pruned leaves count all their voxels).
  std::size_t occupiedVoxels() const { return occupied_voxels_; }
  /// World AABB of all occupied voxels (min > max when there are none).
  const Eigen::Vector3d& occupiedMin() const { return occ_min_; }
  const Eigen::Vector3d& occupiedMax() const { return occ_max_; }

  // --- dense grid over the occupied bounding box (voxel (i,j,k) is the octomap voxel whose
  //     lower corner is origin + (i,j,k)·resolution) -------------------------------------------
  bool hasGrid() const { return has_grid_; }
  const std::array<int, 3>& gridSize() const { return n_; }
  const Eigen::Vector3d& gridOrigin() const { return origin_; }
  /// Grid indices of the voxels that touch the world AABB [lo, hi], clipped to the grid.
  VoxelRange voxelRange(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) const;
  /// Occupied voxels inside r (O(1): 3-D prefix sums). Requires hasGrid().
  std::uint32_t countOccupied(const VoxelRange& r) const;
  bool occupied(int i, int j, int k) const {
    return occ_[(static_cast<std::size_t>(k) * n_[1] + j) * n_[0] + i] != 0;
  }
  Eigen::Vector3d voxelCenter(int i, int j, int k) const {
    return origin_ + (Eigen::Vector3d(i, j, k) + Eigen::Vector3d::Constant(0.5)) * resolution_;
  }

 private:
  MapSnapshot() = default;
  std::shared_ptr<const octomap::OcTree> tree_;
  std::shared_ptr<const fcl::OcTree<double>> fcl_tree_;
  double resolution_ = 0.0;
  std::size_t occupied_voxels_ = 0;
  Eigen::Vector3d occ_min_{1, 1, 1}, occ_max_{-1, -1, -1};
  bool has_grid_ = false;
  std::array<int, 3> n_{0, 0, 0};
  Eigen::Vector3d origin_{0, 0, 0};
  std::vector<std::uint8_t> occ_;   // n0·n1·n2, x fastest
  std::vector<std::uint32_t> sum_;  // (n0+1)(n1+1)(n2+1) inclusive prefix sums
};

using MapSnapshotConstPtr = std::shared_ptr<const MapSnapshot>;

/// Atomic replacement for the ROS node: readers take a shared_ptr (and keep using that snapshot
/// for a whole plan); a new map replaces it for later readers without disturbing current ones.
class MapStore {
 public:
  MapStore() = default;
  explicit MapStore(MapSnapshotConstPtr initial) : current_(std::move(initial)) {}
  void publish(MapSnapshotConstPtr snapshot);
  /// May be null before the first map.
  MapSnapshotConstPtr current() const;
  /// Number of publish() calls so far.
  std::uint64_t version() const;

 private:
  MapSnapshotConstPtr current_;
  std::atomic<std::uint64_t> version_{0};
};

}  // namespace collision
}  // namespace humanoid_mldof
