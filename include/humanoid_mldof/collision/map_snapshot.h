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
  static constexpr std::size_t kMaxGridVoxels = std::size_t{512} << 20;

  /// Takes ownership of `tree` (it must not change afterwards). Throws CollisionError for a null
  /// tree or a resolution <= 0 / NaN. An empty tree is a valid, obstacle-free map.
  static std::shared_ptr<const MapSnapshot> create(std::shared_ptr<const octomap::OcTree> tree);

  /// Deep-copies `tree` first: for a caller that keeps changing its own tree (e.g. a mapping
  /// node integrating scans), the snapshot stays as it was.
  static std::shared_ptr<const MapSnapshot> copyOf(const octomap::OcTree& tree);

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
  //     lower corner is origin + (i,j,k)·resolution). Stored as 4×4×4 bricks of one bit per
  //     voxel (a uint64 each) plus 3-D prefix sums of the bricks' voxel counts: 1/8 byte per
  //     voxel, so the whole structure of a room stays in cache. ----------------------------------
  static constexpr int kBrick = 4;
  bool hasGrid() const { return has_grid_; }
  const std::array<int, 3>& gridSize() const { return n_; }
  const Eigen::Vector3d& gridOrigin() const { return origin_; }
  /// Grid indices of the voxels that touch the world AABB [lo, hi], clipped to the grid.
  VoxelRange voxelRange(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) const;
  /// Conservative and O(1): false guarantees that no voxel of r is occupied (it counts the
  /// bricks r touches). Requires hasGrid().
  bool mayBeOccupied(const VoxelRange& r) const { return !r.empty() && brickCount(r) > 0; }
  /// Exact number of occupied voxels in r (visits the bricks of r; for tests and tools).
  std::size_t countOccupied(const VoxelRange& r) const;
  bool occupied(int i, int j, int k) const {
    return (brick(i >> 2, j >> 2, k >> 2) >> bitIndex(i, j, k)) & 1u;
  }
  Eigen::Vector3d voxelCenter(int i, int j, int k) const {
    return origin_ + (Eigen::Vector3d(i, j, k) + Eigen::Vector3d::Constant(0.5)) * resolution_;
  }
  const std::array<int, 3>& brickGridSize() const { return nb_; }
  std::uint64_t brick(int bi, int bj, int bk) const {
    return bricks_[(static_cast<std::size_t>(bk) * nb_[1] + bj) * nb_[0] + bi];
  }
  static int bitIndex(int i, int j, int k) { return ((k & 3) << 4) | ((j & 3) << 2) | (i & 3); }
  /// Mask of the bits of brick (bi,bj,bk) that lie inside r.
  std::uint64_t rangeMask(const VoxelRange& r, int bi, int bj, int bk) const;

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
  std::uint32_t brickCount(const VoxelRange& r) const;
  std::array<int, 3> nb_{0, 0, 0};
  std::vector<std::uint64_t> bricks_;  // nb0·nb1·nb2, x fastest
  std::vector<std::uint32_t> bsum_;    // (nb0+1)(nb1+1)(nb2+1) prefix sums of voxel counts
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
