#include "humanoid_mldof/collision/map_snapshot.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include <fcl/geometry/octree/octree.h>
#include <octomap/OcTree.h>

#include "humanoid_mldof/collision/collision_error.h"

namespace humanoid_mldof {
namespace collision {
namespace {

// OctoMap's keys are offset by 2^15: voxel `key` spans [(key - 2^15)·r, (key - 2^15 + 1)·r].
constexpr int kKeyOffset = 32768;

// Voxels whose top is at or below this height are the floor the soles stand on, not obstacles
// (scenario maps contain none; a sensor map may).
constexpr double kFloorTop = 1e-9;

}  // namespace

std::shared_ptr<const MapSnapshot> MapSnapshot::create(
    std::shared_ptr<const octomap::OcTree> tree) {
  if (!tree) throw CollisionError("MapSnapshot::create: the octree is null");
  const double res = tree->getResolution();
  if (!(res > 0.0) || !std::isfinite(res)) {
    std::ostringstream os;
    os << "MapSnapshot::create: octree resolution " << res << " is not a positive number";
    throw CollisionError(os.str());
  }
  std::shared_ptr<MapSnapshot> snap(new MapSnapshot());
  snap->tree_ = tree;
  snap->resolution_ = res;
  snap->fcl_tree_ = std::make_shared<const fcl::OcTree<double>>(tree);

  // Occupied leaves as inclusive key boxes (a pruned leaf covers 2^(16-depth) voxels per axis).
  struct KeyBox {
    std::array<int, 3> lo, hi;
  };
  std::vector<KeyBox> boxes;
  std::array<int, 3> kmin{std::numeric_limits<int>::max(), std::numeric_limits<int>::max(),
                          std::numeric_limits<int>::max()};
  std::array<int, 3> kmax{std::numeric_limits<int>::min(), std::numeric_limits<int>::min(),
                          std::numeric_limits<int>::min()};
  const int floor_key = static_cast<int>(std::floor(kFloorTop / res)) + kKeyOffset;
  for (auto it = tree->begin_leafs(), end = tree->end_leafs(); it != end; ++it) {
    if (!tree->isNodeOccupied(*it)) continue;
    const double half = 0.5 * it.getSize();
    const octomap::point3d c = it.getCoordinate();
    if (c.z() + half <= kFloorTop) continue;
    KeyBox b;
    for (int a = 0; a < 3; ++a) {
      b.lo[a] = static_cast<int>(std::floor((c(a) - half) / res + 0.5)) + kKeyOffset;
      b.hi[a] = static_cast<int>(std::floor((c(a) + half) / res + 0.5)) + kKeyOffset - 1;
    }
    // Floor voxels under a pruned leaf that reaches below z = 0 stay out as well.
    b.lo[2] = std::max(b.lo[2], floor_key);
    for (int a = 0; a < 3; ++a) {
      kmin[a] = std::min(kmin[a], b.lo[a]);
      kmax[a] = std::max(kmax[a], b.hi[a]);
    }
    boxes.push_back(b);
  }
  if (boxes.empty()) {  // an obstacle-free map: every query is free in O(1)
    snap->has_grid_ = true;
    return snap;
  }

  std::size_t total = 1;
  for (int a = 0; a < 3; ++a) {
    snap->n_[a] = kmax[a] - kmin[a] + 1;
    snap->origin_[a] = (kmin[a] - kKeyOffset) * res;
    total *= static_cast<std::size_t>(snap->n_[a]);
    snap->occ_min_[a] = snap->origin_[a];
    snap->occ_max_[a] = snap->origin_[a] + snap->n_[a] * res;
  }
  for (const KeyBox& b : boxes) {
    std::size_t v = 1;
    for (int a = 0; a < 3; ++a) v *= static_cast<std::size_t>(b.hi[a] - b.lo[a] + 1);
    snap->occupied_voxels_ += v;
  }
  if (total > kMaxGridVoxels) return snap;  // FCL fallback, see hasGrid()

  for (int a = 0; a < 3; ++a) snap->nb_[a] = (snap->n_[a] + kBrick - 1) / kBrick;
  const int nb0 = snap->nb_[0], nb1 = snap->nb_[1], nb2 = snap->nb_[2];
  snap->bricks_.assign(static_cast<std::size_t>(nb0) * nb1 * nb2, 0);
  for (const KeyBox& b : boxes) {
    for (int k = b.lo[2] - kmin[2]; k <= b.hi[2] - kmin[2]; ++k)
      for (int j = b.lo[1] - kmin[1]; j <= b.hi[1] - kmin[1]; ++j)
        for (int i = b.lo[0] - kmin[0]; i <= b.hi[0] - kmin[0]; ++i)
          snap->bricks_[(static_cast<std::size_t>(k >> 2) * nb1 + (j >> 2)) * nb0 + (i >> 2)] |=
              std::uint64_t{1} << bitIndex(i, j, k);
  }
  // S(i,j,k) = occupied voxels in the bricks with indices < (i, j, k).
  const std::size_t s0 = nb0 + 1, s1 = nb1 + 1;
  snap->bsum_.assign(s0 * s1 * (nb2 + 1), 0);
  auto S = [&](int i, int j, int k) -> std::uint32_t& {
    return snap->bsum_[(static_cast<std::size_t>(k) * s1 + j) * s0 + i];
  };
  for (int k = 1; k <= nb2; ++k)
    for (int j = 1; j <= nb1; ++j)
      for (int i = 1; i <= nb0; ++i) {
        S(i, j, k) = __builtin_popcountll(snap->brick(i - 1, j - 1, k - 1)) + S(i - 1, j, k) +
                     S(i, j - 1, k) + S(i, j, k - 1) - S(i - 1, j - 1, k) - S(i - 1, j, k - 1) -
                     S(i, j - 1, k - 1) + S(i - 1, j - 1, k - 1);
      }
  snap->has_grid_ = true;
  return snap;
}

std::shared_ptr<const MapSnapshot> MapSnapshot::copyOf(const octomap::OcTree& tree) {
  return create(std::make_shared<const octomap::OcTree>(tree));
}

VoxelRange MapSnapshot::voxelRange(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) const {
  VoxelRange r;
  for (int a = 0; a < 3; ++a) {
    const double l = std::floor((lo[a] - origin_[a]) / resolution_);
    const double h = std::floor((hi[a] - origin_[a]) / resolution_);
    if (!(h >= 0.0) || !(l <= n_[a] - 1)) {  // also catches NaN
      r.lo = {0, 0, 0};
      r.hi = {-1, -1, -1};
      return r;
    }
    r.lo[a] = static_cast<int>(std::max(l, 0.0));
    r.hi[a] = static_cast<int>(std::min(h, static_cast<double>(n_[a] - 1)));
  }
  return r;
}

std::uint32_t MapSnapshot::brickCount(const VoxelRange& r) const {
  const std::size_t s0 = nb_[0] + 1, s1 = nb_[1] + 1;
  auto S = [&](int i, int j, int k) {
    return static_cast<std::int64_t>(bsum_[(static_cast<std::size_t>(k) * s1 + j) * s0 + i]);
  };
  const int i0 = r.lo[0] >> 2, j0 = r.lo[1] >> 2, k0 = r.lo[2] >> 2;
  const int i1 = (r.hi[0] >> 2) + 1, j1 = (r.hi[1] >> 2) + 1, k1 = (r.hi[2] >> 2) + 1;
  return static_cast<std::uint32_t>(S(i1, j1, k1) - S(i0, j1, k1) - S(i1, j0, k1) - S(i1, j1, k0) +
                                    S(i0, j0, k1) + S(i0, j1, k0) + S(i1, j0, k0) - S(i0, j0, k0));
}

std::uint64_t MapSnapshot::rangeMask(const VoxelRange& r, int bi, int bj, int bk) const {
  auto axis_bits = [&](int a, int b) {
    const int lo = std::max(r.lo[a] - 4 * b, 0), hi = std::min(r.hi[a] - 4 * b, 3);
    return hi < lo ? 0u : ((1u << (hi + 1)) - 1u) & ~((1u << lo) - 1u);
  };
  const unsigned mx = axis_bits(0, bi), my = axis_bits(1, bj), mz = axis_bits(2, bk);
  std::uint64_t row = 0;  // the x bits of every selected y row of one z layer
  for (int j = 0; j < 4; ++j)
    if (my & (1u << j)) row |= static_cast<std::uint64_t>(mx) << (4 * j);
  std::uint64_t m = 0;
  for (int k = 0; k < 4; ++k)
    if (mz & (1u << k)) m |= row << (16 * k);
  return m;
}

std::size_t MapSnapshot::countOccupied(const VoxelRange& r) const {
  if (r.empty() || !has_grid_ || bricks_.empty()) return 0;
  std::size_t n = 0;
  for (int bk = r.lo[2] >> 2; bk <= r.hi[2] >> 2; ++bk)
    for (int bj = r.lo[1] >> 2; bj <= r.hi[1] >> 2; ++bj)
      for (int bi = r.lo[0] >> 2; bi <= r.hi[0] >> 2; ++bi)
        n += __builtin_popcountll(brick(bi, bj, bk) & rangeMask(r, bi, bj, bk));
  return n;
}

void MapStore::publish(MapSnapshotConstPtr snapshot) {
  std::atomic_store(&current_, std::move(snapshot));
  version_.fetch_add(1);
}

MapSnapshotConstPtr MapStore::current() const { return std::atomic_load(&current_); }

std::uint64_t MapStore::version() const { return version_.load(); }

}  // namespace collision
}  // namespace humanoid_mldof
