// An immutable snapshot of the map that planning reads, and the store that swaps it atomically.
//
// fcl::OcTree wraps the octomap::OcTree it was built from, so changing that tree while a planner
// reads it is a data race. A MapSnapshot owns a const tree that nobody may change, the fcl::OcTree
// built on it, and the sparse occupancy grid the fast checker uses; a new map is a new snapshot.
//
// The grid stores occupied space only, so its memory and query cost follow the occupied volume,
// not the map's extent: 4×4×4 bricks of one bit per voxel (a uint64 each) for the bricks that hold
// an occupied voxel, grouped in chunks of 8×8×8 bricks (32³ voxels). A chunk keeps one bit per
// brick (eight uint64 layers of 8×8) and the offset of its packed bricks; a coarse table over the
// occupied bounding box maps chunk cells to chunks, with 3-D prefix sums of non-empty chunks for
// an O(1) "nothing here" answer. It is built from the octree's leaves directly (a pruned leaf
// fills whole bricks at once).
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

/// How a snapshot reads its octree.
struct MapOptions {
  /// Occupied voxels whose top is at most this high above z = 0 are the floor the soles stand
  /// on, not obstacles [m]. Negative: one voxel of the map (the default). Sensor maps hold the
  /// floor plane z = 0 in the layer [0, r) or, with noise, [-r, 0): one voxel tolerates both, and
  /// anything that reaches into the next layer (a 3 cm box at r = 0.02 m, a one-voxel obstacle
  /// standing on the floor at r = 0.05 m) stays an obstacle. 0 ignores only voxels below z = 0.
  double floor_band = -1.0;
};

class MapSnapshot {
 public:
  /// The coarse table of chunk cells over the occupied bounding box is not built beyond this
  /// many cells (~ a 5,000 m³·(r/0.02 m)³ box, e.g. 250 × 250 × 10 m at 0.02 m is 2.4 Mi
  /// cells). Beyond it the checker falls back to FCL's octree for every query (correct, ~1000×
  /// slower); create() then warns on stderr and usesFallback() says so.
  static constexpr std::size_t kMaxChunkCells = std::size_t{1} << 24;
  /// Largest brick-level prefix-sum table (4 bytes a cell) that create() builds for O(1)
  /// mayBeOccupied; larger maps answer it from the chunk layers (same answer, slower).
  static constexpr std::size_t kMaxBrickSumCells = std::size_t{1} << 22;

  /// Takes ownership of `tree` (it must not change afterwards). Throws CollisionError for a null
  /// tree, a resolution <= 0 / NaN or a floor band that is NaN or above 0.5 m. An empty tree is
  /// a valid, obstacle-free map.
  static std::shared_ptr<const MapSnapshot> create(std::shared_ptr<const octomap::OcTree> tree,
                                                   const MapOptions& options = {});

  /// Deep-copies `tree` first: for a caller that keeps changing its own tree (e.g. a mapping
  /// node integrating scans), the snapshot stays as it was.
  static std::shared_ptr<const MapSnapshot> copyOf(const octomap::OcTree& tree,
                                                   const MapOptions& options = {});

  const octomap::OcTree& octree() const { return *tree_; }
  std::shared_ptr<const octomap::OcTree> octreePtr() const { return tree_; }
  /// FCL's view of the same tree (unknown space = free, as everywhere in this package). It holds
  /// the floor voxels too; only the fallback and the naïve baseline use it.
  std::shared_ptr<const fcl::OcTree<double>> fclOctree() const { return fcl_tree_; }
  double resolution() const { return resolution_; }
  /// The floor band in effect [m] (MapOptions::floor_band resolved).
  double floorBand() const { return floor_band_; }

  /// Number of occupied voxels above the floor band (leaves of the finest size; pruned leaves
  /// count all their voxels).
  std::size_t occupiedVoxels() const { return occupied_voxels_; }
  /// World AABB of all occupied voxels above the floor band (min > max when there are none).
  const Eigen::Vector3d& occupiedMin() const { return occ_min_; }
  const Eigen::Vector3d& occupiedMax() const { return occ_max_; }

  // --- the grid over the occupied bounding box: voxel (i,j,k) is the octomap voxel whose lower
  //     corner is origin + (i,j,k)·resolution; brick (bi,bj,bk) holds voxels 4·b .. 4·b+3. ------
  static constexpr int kBrick = 4;
  static constexpr int kChunkBricks = 8;  // bricks per chunk edge
  bool hasGrid() const { return has_grid_; }
  /// The map is too large for the grid: every check goes to FCL (see kMaxChunkCells).
  bool usesFallback() const { return !has_grid_; }
  const std::array<int, 3>& gridSize() const { return n_; }
  const Eigen::Vector3d& gridOrigin() const { return origin_; }
  /// Grid indices of the voxels that touch the world AABB [lo, hi], clipped to the grid.
  VoxelRange voxelRange(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) const;
  /// Conservative: false guarantees that no voxel of r is occupied; true: some brick (4³ voxels)
  /// that r touches holds an occupied voxel. O(1) with the brick prefix sums, else it tests the
  /// occupied-brick bits of the chunks r touches after an O(1) chunk prefix-sum test (the same
  /// answer). Requires hasGrid().
  bool mayBeOccupied(const VoxelRange& r) const;
  /// Exact number of occupied voxels in r (visits the bricks of r; for tests and tools).
  std::size_t countOccupied(const VoxelRange& r) const;
  bool occupied(int i, int j, int k) const {
    return (brick(i >> 2, j >> 2, k >> 2) >> bitIndex(i, j, k)) & 1u;
  }
  Eigen::Vector3d voxelCenter(int i, int j, int k) const {
    return origin_ + (Eigen::Vector3d(i, j, k) + Eigen::Vector3d::Constant(0.5)) * resolution_;
  }
  const std::array<int, 3>& brickGridSize() const { return nb_; }
  /// The brick's bits (0 for a brick outside the grid or without occupied voxels).
  std::uint64_t brick(int bi, int bj, int bk) const {
    const Chunk* c = chunk(bi >> 3, bj >> 3, bk >> 3);
    if (!c) return 0;
    const int lz = bk & 7, bit = ((bj & 7) << 3) | (bi & 7);
    const std::uint64_t layer = c->layer[lz];
    if (!((layer >> bit) & 1u)) return 0;
    return bricks_[c->base + c->rank[lz] +
                   __builtin_popcountll(layer & ((std::uint64_t{1} << bit) - 1))];
  }
  static int bitIndex(int i, int j, int k) { return ((k & 3) << 4) | ((j & 3) << 2) | (i & 3); }
  /// Mask of the bits of brick (bi,bj,bk) that lie inside r.
  std::uint64_t rangeMask(const VoxelRange& r, int bi, int bj, int bk) const;

  /// Bytes held by the grid (coarse table, prefix sums, chunks, bricks), the octree excluded.
  std::size_t gridBytes() const;
  std::size_t occupiedBricks() const { return bricks_.size(); }
  std::size_t occupiedChunks() const { return chunks_.size(); }

 private:
  struct Chunk {
    std::uint64_t layer[8];  // bit (bj & 7)·8 + (bi & 7) of layer (bk & 7): brick occupied
    std::uint32_t base;      // index of its first brick in bricks_
    std::uint16_t rank[8];   // occupied bricks in the layers below
  };
  const Chunk* chunk(int ci, int cj, int ck) const {
    if (ci < 0 || cj < 0 || ck < 0 || ci >= nc_[0] || cj >= nc_[1] || ck >= nc_[2]) return nullptr;
    const std::uint32_t c = cell_[(static_cast<std::size_t>(ck) * nc_[1] + cj) * nc_[0] + ci];
    return c ? &chunks_[c - 1] : nullptr;
  }
  std::uint32_t chunkCount(const std::array<int, 3>& c0, const std::array<int, 3>& c1) const;

  MapSnapshot() = default;
  std::shared_ptr<const octomap::OcTree> tree_;
  std::shared_ptr<const fcl::OcTree<double>> fcl_tree_;
  double resolution_ = 0.0;
  double floor_band_ = 0.0;
  std::size_t occupied_voxels_ = 0;
  Eigen::Vector3d occ_min_{1, 1, 1}, occ_max_{-1, -1, -1};
  bool has_grid_ = false;
  std::array<int, 3> n_{0, 0, 0};
  Eigen::Vector3d origin_{0, 0, 0};
  std::array<int, 3> nb_{0, 0, 0};   // bricks per axis
  std::array<int, 3> nc_{0, 0, 0};   // chunk cells per axis
  std::vector<std::uint32_t> cell_;  // nc0·nc1·nc2, x fastest: chunk index + 1, or 0
  std::vector<std::uint32_t> csum_;  // (nc0+1)(nc1+1)(nc2+1) prefix sums of chunks
  std::vector<std::uint32_t> bsum_;  // (nb0+1)(nb1+1)(nb2+1) prefix sums of bricks, or empty
  std::vector<Chunk> chunks_;
  std::vector<std::uint64_t> bricks_;  // the occupied bricks, chunk by chunk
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
