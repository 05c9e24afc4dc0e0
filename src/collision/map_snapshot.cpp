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
  for (auto it = tree->begin_leafs(), end = tree->end_leafs(); it != end; ++it) {
    if (!tree->isNodeOccupied(*it)) continue;
    const double half = 0.5 * it.getSize();
    const octomap::point3d c = it.getCoordinate();
    if (c.z() + half <= kFloorTop) continue;
    KeyBox b;
    for (int a = 0; a < 3; ++a) {
      b.lo[a] = static_cast<int>(std::floor((c(a) - half) / res + 0.5)) + kKeyOffset;
      b.hi[a] = static_cast<int>(std::floor((c(a) + half) / res + 0.5)) + kKeyOffset - 1;
      kmin[a] = std::min(kmin[a], b.lo[a]);
      kmax[a] = std::max(kmax[a], b.hi[a]);
    }
    // Floor voxels under a pruned leaf that reaches below z = 0 stay out as well.
    const int floor_key = static_cast<int>(std::floor(kFloorTop / res)) + kKeyOffset;
    if (b.lo[2] < floor_key) {
      b.lo[2] = floor_key;
      kmin[2] = std::min(kmin[2], floor_key);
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

  const int n0 = snap->n_[0], n1 = snap->n_[1], n2 = snap->n_[2];
  snap->occ_.assign(total, 0);
  for (const KeyBox& b : boxes) {
    for (int k = b.lo[2]; k <= b.hi[2]; ++k)
      for (int j = b.lo[1]; j <= b.hi[1]; ++j) {
        std::uint8_t* row =
            &snap->occ_[(static_cast<std::size_t>(k - kmin[2]) * n1 + (j - kmin[1])) * n0];
        std::fill(row + (b.lo[0] - kmin[0]), row + (b.hi[0] - kmin[0]) + 1, 1);
      }
  }
  // S(i,j,k) = occupied voxels with indices < (i, j, k).
  const std::size_t s0 = n0 + 1, s1 = n1 + 1;
  snap->sum_.assign(s0 * s1 * (n2 + 1), 0);
  auto S = [&](int i, int j, int k) -> std::uint32_t& {
    return snap->sum_[(static_cast<std::size_t>(k) * s1 + j) * s0 + i];
  };
  for (int k = 1; k <= n2; ++k)
    for (int j = 1; j <= n1; ++j)
      for (int i = 1; i <= n0; ++i) {
        S(i, j, k) = snap->occ_[(static_cast<std::size_t>(k - 1) * n1 + (j - 1)) * n0 + (i - 1)] +
                     S(i - 1, j, k) + S(i, j - 1, k) + S(i, j, k - 1) - S(i - 1, j - 1, k) -
                     S(i - 1, j, k - 1) - S(i, j - 1, k - 1) + S(i - 1, j - 1, k - 1);
      }
  snap->has_grid_ = true;
  return snap;
}

VoxelRange MapSnapshot::voxelRange(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) const {
  VoxelRange r;
  for (int a = 0; a < 3; ++a) {
    const double l = std::floor((lo[a] - origin_[a]) / resolution_);
    const double h = std::floor((hi[a] - origin_[a]) / resolution_);
    r.lo[a] = static_cast<int>(std::max(l, 0.0));
    r.hi[a] = static_cast<int>(std::min(h, static_cast<double>(n_[a] - 1)));
    if (h < 0.0 || l > n_[a] - 1) {
      r.hi[a] = -1;
      r.lo[a] = 0;
    }
  }
  return r;
}

std::uint32_t MapSnapshot::countOccupied(const VoxelRange& r) const {
  if (r.empty()) return 0;
  const std::size_t s0 = n_[0] + 1, s1 = n_[1] + 1;
  auto S = [&](int i, int j, int k) {
    return static_cast<std::int64_t>(sum_[(static_cast<std::size_t>(k) * s1 + j) * s0 + i]);
  };
  const int i0 = r.lo[0], j0 = r.lo[1], k0 = r.lo[2];
  const int i1 = r.hi[0] + 1, j1 = r.hi[1] + 1, k1 = r.hi[2] + 1;
  const std::int64_t c = S(i1, j1, k1) - S(i0, j1, k1) - S(i1, j0, k1) - S(i1, j1, k0) +
                         S(i0, j0, k1) + S(i0, j1, k0) + S(i1, j0, k0) - S(i0, j0, k0);
  return static_cast<std::uint32_t>(c);
}

void MapStore::publish(MapSnapshotConstPtr snapshot) {
  std::atomic_store(&current_, std::move(snapshot));
  version_.fetch_add(1);
}

MapSnapshotConstPtr MapStore::current() const { return std::atomic_load(&current_); }

std::uint64_t MapStore::version() const { return version_.load(); }

}  // namespace collision
}  // namespace humanoid_mldof
