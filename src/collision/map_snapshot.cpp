#include "humanoid_mldof/collision/map_snapshot.h"

#include <algorithm>
#include <cmath>
#include <iostream>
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
constexpr double kMaxFloorBand = 0.5;

// Bits lo..hi (inclusive) of a word.
inline std::uint64_t bits(int lo, int hi) {
  const std::uint64_t upto = hi >= 63 ? ~std::uint64_t{0} : (std::uint64_t{1} << (hi + 1)) - 1;
  return upto & ~((std::uint64_t{1} << lo) - 1);
}

// The 8×8 brick bits of one chunk layer with bi in [x0, x1] and bj in [y0, y1].
inline std::uint64_t layerMask(int x0, int x1, int y0, int y1) {
  const std::uint64_t row = bits(x0, x1);
  std::uint64_t m = 0;
  for (int j = y0; j <= y1; ++j) m |= row << (8 * j);
  return m;
}

// Inclusive voxel-index box (grid indices).
struct IndexBox {
  std::array<int, 3> lo, hi;
};

// Bits of a brick inside an index box, given the brick's first voxel index per axis.
inline std::uint64_t brickMask(const IndexBox& b, int i0, int j0, int k0) {
  auto axis = [](int lo, int hi, int first) {
    const int a = std::max(lo - first, 0), z = std::min(hi - first, 3);
    return z < a ? 0u : ((1u << (z + 1)) - 1u) & ~((1u << a) - 1u);
  };
  const unsigned mx = axis(b.lo[0], b.hi[0], i0), my = axis(b.lo[1], b.hi[1], j0),
                 mz = axis(b.lo[2], b.hi[2], k0);
  if (mx == 15u && my == 15u && mz == 15u) return ~std::uint64_t{0};
  std::uint64_t row = 0;
  for (int j = 0; j < 4; ++j)
    if (my & (1u << j)) row |= static_cast<std::uint64_t>(mx) << (4 * j);
  std::uint64_t m = 0;
  for (int k = 0; k < 4; ++k)
    if (mz & (1u << k)) m |= row << (16 * k);
  return m;
}

}  // namespace

std::shared_ptr<const MapSnapshot> MapSnapshot::create(std::shared_ptr<const octomap::OcTree> tree,
                                                       const MapOptions& options) {
  if (!tree) throw CollisionError("MapSnapshot::create: the octree is null");
  const double res = tree->getResolution();
  if (!(res > 0.0) || !std::isfinite(res)) {
    std::ostringstream os;
    os << "MapSnapshot::create: octree resolution " << res << " is not a positive number";
    throw CollisionError(os.str());
  }
  if (std::isnan(options.floor_band) || options.floor_band > kMaxFloorBand) {
    std::ostringstream os;
    os << "MapSnapshot::create: floor_band " << options.floor_band
       << " m must be <= " << kMaxFloorBand << " m (negative: one voxel)";
    throw CollisionError(os.str());
  }
  std::shared_ptr<MapSnapshot> snap(new MapSnapshot());
  snap->tree_ = tree;
  snap->resolution_ = res;
  snap->floor_band_ = options.floor_band < 0.0 ? res : options.floor_band;
  snap->fcl_tree_ = std::make_shared<const fcl::OcTree<double>>(tree);

  // Occupied leaves as inclusive key boxes (a pruned leaf covers 2^(16-depth) voxels per axis).
  // Voxels whose top is within the floor band are dropped: the first kept layer is floor_key.
  const double tol = 1e-9 * res;
  const int floor_key = static_cast<int>(std::floor((snap->floor_band_ + tol) / res)) + kKeyOffset;
  std::vector<IndexBox> boxes;
  std::array<int, 3> kmin{std::numeric_limits<int>::max(), std::numeric_limits<int>::max(),
                          std::numeric_limits<int>::max()};
  std::array<int, 3> kmax{std::numeric_limits<int>::min(), std::numeric_limits<int>::min(),
                          std::numeric_limits<int>::min()};
  for (auto it = tree->begin_leafs(), end = tree->end_leafs(); it != end; ++it) {
    if (!tree->isNodeOccupied(*it)) continue;
    const int size = 1 << (tree->getTreeDepth() - it.getDepth());
    const octomap::OcTreeKey key = it.getIndexKey();  // the leaf's lowest voxel
    IndexBox b;
    for (int a = 0; a < 3; ++a) {
      b.lo[a] = key[a];
      b.hi[a] = key[a] + size - 1;
    }
    b.lo[2] = std::max(b.lo[2], floor_key);
    if (b.hi[2] < b.lo[2]) continue;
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

  std::array<std::size_t, 3> nc{};
  std::size_t cells = 1;
  for (int a = 0; a < 3; ++a) {
    snap->n_[a] = kmax[a] - kmin[a] + 1;
    snap->origin_[a] = (kmin[a] - kKeyOffset) * res;
    snap->occ_min_[a] = snap->origin_[a];
    snap->occ_max_[a] = snap->origin_[a] + snap->n_[a] * res;
    snap->nb_[a] = (snap->n_[a] + kBrick - 1) / kBrick;
    snap->nc_[a] = (snap->nb_[a] + kChunkBricks - 1) / kChunkBricks;
    nc[a] = snap->nc_[a];
    cells *= nc[a];
  }
  for (IndexBox& b : boxes) {
    std::size_t v = 1;
    for (int a = 0; a < 3; ++a) {
      b.lo[a] -= kmin[a];
      b.hi[a] -= kmin[a];
      v *= static_cast<std::size_t>(b.hi[a] - b.lo[a] + 1);
    }
    snap->occupied_voxels_ += v;
  }
  if (cells > kMaxChunkCells) {
    std::cerr << "humanoid_mldof: warning: the map's occupied bounding box (" << snap->n_[0]
              << " x " << snap->n_[1] << " x " << snap->n_[2]
              << " voxels) exceeds the collision grid's table; every collision check falls back "
                 "to FCL's octree (about 1000x slower, floor band not applied)\n";
    snap->nc_ = {0, 0, 0};
    return snap;
  }

  // Pass 1: which bricks hold an occupied voxel (one bit each, chunk by chunk).
  snap->cell_.assign(cells, 0);
  std::vector<Chunk>& chunks = snap->chunks_;
  auto chunkAt = [&](int ci, int cj, int ck) -> Chunk& {
    std::uint32_t& c = snap->cell_[(static_cast<std::size_t>(ck) * nc[1] + cj) * nc[0] + ci];
    if (!c) {
      chunks.push_back(Chunk{});
      c = static_cast<std::uint32_t>(chunks.size());
    }
    return chunks[c - 1];
  };
  auto forBricks = [](const IndexBox& b, auto&& f) {
    for (int bk = b.lo[2] >> 2; bk <= b.hi[2] >> 2; ++bk)
      for (int bj = b.lo[1] >> 2; bj <= b.hi[1] >> 2; ++bj)
        for (int bi = b.lo[0] >> 2; bi <= b.hi[0] >> 2; ++bi) f(bi, bj, bk);
  };
  for (const IndexBox& b : boxes) {
    // Whole chunk layers at once where the box's bricks cover them.
    const int bk0 = b.lo[2] >> 2, bk1 = b.hi[2] >> 2, bj0 = b.lo[1] >> 2, bj1 = b.hi[1] >> 2,
              bi0 = b.lo[0] >> 2, bi1 = b.hi[0] >> 2;
    for (int ck = bk0 >> 3; ck <= bk1 >> 3; ++ck)
      for (int cj = bj0 >> 3; cj <= bj1 >> 3; ++cj)
        for (int ci = bi0 >> 3; ci <= bi1 >> 3; ++ci) {
          Chunk& c = chunkAt(ci, cj, ck);
          const std::uint64_t m = layerMask(std::max(bi0 - 8 * ci, 0), std::min(bi1 - 8 * ci, 7),
                                            std::max(bj0 - 8 * cj, 0), std::min(bj1 - 8 * cj, 7));
          for (int lz = std::max(bk0 - 8 * ck, 0); lz <= std::min(bk1 - 8 * ck, 7); ++lz)
            c.layer[lz] |= m;
        }
  }
  // Pass 2: pack the bricks chunk by chunk.
  std::size_t total = 0;
  for (Chunk& c : chunks) {
    c.base = static_cast<std::uint32_t>(total);
    std::uint32_t r = 0;
    for (int lz = 0; lz < 8; ++lz) {
      c.rank[lz] = static_cast<std::uint16_t>(r);
      r += __builtin_popcountll(c.layer[lz]);
    }
    total += r;
  }
  if (total > std::numeric_limits<std::uint32_t>::max())
    throw CollisionError("MapSnapshot::create: more than 2^32 occupied bricks");
  snap->bricks_.assign(total, 0);
  // Pass 3: the voxels' bits.
  for (const IndexBox& b : boxes) {
    forBricks(b, [&](int bi, int bj, int bk) {
      const Chunk& c = *snap->chunk(bi >> 3, bj >> 3, bk >> 3);
      const int lz = bk & 7, bit = ((bj & 7) << 3) | (bi & 7);
      const std::size_t idx =
          c.base + c.rank[lz] + __builtin_popcountll(c.layer[lz] & ((std::uint64_t{1} << bit) - 1));
      snap->bricks_[idx] |= brickMask(b, 4 * bi, 4 * bj, 4 * bk);
    });
  }
  // S(i,j,k) = non-empty chunks with cell indices < (i, j, k).
  const std::size_t s0 = nc[0] + 1, s1 = nc[1] + 1;
  snap->csum_.assign(s0 * s1 * (nc[2] + 1), 0);
  auto S = [&](std::size_t i, std::size_t j, std::size_t k) -> std::uint32_t& {
    return snap->csum_[(k * s1 + j) * s0 + i];
  };
  for (std::size_t k = 1; k <= nc[2]; ++k)
    for (std::size_t j = 1; j <= nc[1]; ++j)
      for (std::size_t i = 1; i <= nc[0]; ++i) {
        const std::uint32_t here = snap->cell_[((k - 1) * nc[1] + (j - 1)) * nc[0] + (i - 1)] != 0;
        S(i, j, k) = here + S(i - 1, j, k) + S(i, j - 1, k) + S(i, j, k - 1) - S(i - 1, j - 1, k) -
                     S(i - 1, j, k - 1) - S(i, j - 1, k - 1) + S(i - 1, j - 1, k - 1);
      }
  // B(i,j,k) = non-empty bricks with brick indices < (i, j, k), when the table is small enough:
  // mayBeOccupied then answers in eight reads instead of walking chunk layers.
  const std::size_t b0 = snap->nb_[0] + 1, b1 = snap->nb_[1] + 1, b2 = snap->nb_[2] + 1;
  if (b0 * b1 * b2 <= kMaxBrickSumCells) {
    snap->bsum_.assign(b0 * b1 * b2, 0);
    auto B = [&](std::size_t i, std::size_t j, std::size_t k) -> std::uint32_t& {
      return snap->bsum_[(k * b1 + j) * b0 + i];
    };
    for (std::size_t k = 1; k < b2; ++k)
      for (std::size_t j = 1; j < b1; ++j)
        for (std::size_t i = 1; i < b0; ++i) {
          const Chunk* c = snap->chunk(static_cast<int>(i - 1) >> 3, static_cast<int>(j - 1) >> 3,
                                       static_cast<int>(k - 1) >> 3);
          const int bit = ((static_cast<int>(j - 1) & 7) << 3) | (static_cast<int>(i - 1) & 7);
          const std::uint32_t here = c && ((c->layer[(k - 1) & 7] >> bit) & 1u);
          B(i, j, k) = here + B(i - 1, j, k) + B(i, j - 1, k) + B(i, j, k - 1) -
                       B(i - 1, j - 1, k) - B(i - 1, j, k - 1) - B(i, j - 1, k - 1) +
                       B(i - 1, j - 1, k - 1);
        }
  }
  snap->has_grid_ = true;
  return snap;
}

std::shared_ptr<const MapSnapshot> MapSnapshot::copyOf(const octomap::OcTree& tree,
                                                       const MapOptions& options) {
  return create(std::make_shared<const octomap::OcTree>(tree), options);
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

std::uint32_t MapSnapshot::chunkCount(const std::array<int, 3>& c0,
                                      const std::array<int, 3>& c1) const {
  const std::size_t s0 = nc_[0] + 1, s1 = nc_[1] + 1;
  auto S = [&](int i, int j, int k) {
    return static_cast<std::int64_t>(csum_[(static_cast<std::size_t>(k) * s1 + j) * s0 + i]);
  };
  const int i0 = c0[0], j0 = c0[1], k0 = c0[2];
  const int i1 = c1[0] + 1, j1 = c1[1] + 1, k1 = c1[2] + 1;
  return static_cast<std::uint32_t>(S(i1, j1, k1) - S(i0, j1, k1) - S(i1, j0, k1) - S(i1, j1, k0) +
                                    S(i0, j0, k1) + S(i0, j1, k0) + S(i1, j0, k0) - S(i0, j0, k0));
}

bool MapSnapshot::mayBeOccupied(const VoxelRange& r) const {
  if (r.empty() || chunks_.empty()) return false;
  std::array<int, 3> b0, b1, c0, c1;
  for (int a = 0; a < 3; ++a) {
    b0[a] = r.lo[a] >> 2;
    b1[a] = r.hi[a] >> 2;
    c0[a] = b0[a] >> 3;
    c1[a] = b1[a] >> 3;
  }
  if (!bsum_.empty()) {
    const std::size_t s0 = nb_[0] + 1, s1 = nb_[1] + 1;
    auto B = [&](int i, int j, int k) {
      return static_cast<std::int64_t>(bsum_[(static_cast<std::size_t>(k) * s1 + j) * s0 + i]);
    };
    const int i0 = b0[0], j0 = b0[1], k0 = b0[2];
    const int i1 = b1[0] + 1, j1 = b1[1] + 1, k1 = b1[2] + 1;
    return B(i1, j1, k1) - B(i0, j1, k1) - B(i1, j0, k1) - B(i1, j1, k0) + B(i0, j0, k1) +
               B(i0, j1, k0) + B(i1, j0, k0) - B(i0, j0, k0) >
           0;
  }
  if (chunkCount(c0, c1) == 0) return false;
  for (int ck = c0[2]; ck <= c1[2]; ++ck) {
    const int z0 = std::max(b0[2] - 8 * ck, 0), z1 = std::min(b1[2] - 8 * ck, 7);
    for (int cj = c0[1]; cj <= c1[1]; ++cj) {
      const int y0 = std::max(b0[1] - 8 * cj, 0), y1 = std::min(b1[1] - 8 * cj, 7);
      for (int ci = c0[0]; ci <= c1[0]; ++ci) {
        const Chunk* c = chunk(ci, cj, ck);
        if (!c) continue;
        const int x0 = std::max(b0[0] - 8 * ci, 0), x1 = std::min(b1[0] - 8 * ci, 7);
        const std::uint64_t m = layerMask(x0, x1, y0, y1);
        for (int lz = z0; lz <= z1; ++lz)
          if (c->layer[lz] & m) return true;
      }
    }
  }
  return false;
}

std::size_t MapSnapshot::gridBytes() const {
  return cell_.capacity() * sizeof(std::uint32_t) + csum_.capacity() * sizeof(std::uint32_t) +
         bsum_.capacity() * sizeof(std::uint32_t) + chunks_.capacity() * sizeof(Chunk) +
         bricks_.capacity() * sizeof(std::uint64_t);
}

std::uint64_t MapSnapshot::rangeMask(const VoxelRange& r, int bi, int bj, int bk) const {
  return brickMask(IndexBox{r.lo, r.hi}, 4 * bi, 4 * bj, 4 * bk);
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
