// Maps of a whole building floor: the sparse grid on maps whose bounding box is far beyond what a
// dense grid could hold agrees with brute-force FCL (checks and previews), matches the octree
// voxel for voxel, ingests an octomap_binary message of a 60 × 40 m floor, and a map replaced
// while a plan runs leaves that plan on its own snapshot.
#include <atomic>
#include <chrono>
#include <cmath>
#include <random>
#include <thread>

#include <gtest/gtest.h>
#include <octomap/OcTree.h>

#include "brute_force_reference.h"
#include "humanoid_mldof/collision/whole_body_checker.h"
#include "humanoid_mldof/planning/plan.h"
#include "humanoid_mldof/planning/planner_config.h"
#include "humanoid_mldof/planning/state_space.h"
#include "humanoid_mldof/world/octomap_io.h"
#include "humanoid_mldof/world/scenario.h"

namespace hc = humanoid_mldof::collision;
namespace hm = humanoid_mldof::model;
namespace hp = humanoid_mldof::planning;
namespace hw = humanoid_mldof::world;
using namespace brute_force;  // NOLINT: the reference's names read as the test's own

namespace {

// The dense grid of the previous checker stopped at this many voxels (then: FCL for everything).
constexpr double kOldDenseCap = 512.0 * 1024 * 1024;

hw::Box box(double sx, double sy, double sz, double cx, double cy, double cz, double yaw = 0.0) {
  hw::Box b;
  b.size = {sx, sy, sz};
  b.center = {cx, cy, cz};
  b.yaw = yaw;
  return b;
}

// A size × size floor with `n` pillars (0.4 × 0.4 m, 0.6-2 m tall, some yawed) and one pillar in
// each corner, so the occupied bounding box is the whole floor.
hw::Scenario pillarFloor(double size, int n, double res, unsigned seed) {
  hw::Scenario s;
  s.name = "pillar_floor";
  const double h = 0.5 * size;
  s.bounds = {-h, h, -h, h};
  s.resolution = res;
  s.start = {-1.5, 0.0, 0.0};
  s.goal = {1.5, 0.0, 0.0};
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-h + 0.3, h - 0.3), height(0.6, 2.0), yaw(0, M_PI);
  for (double cx : {-h + 0.2, h - 0.2})
    for (double cy : {-h + 0.2, h - 0.2}) s.obstacles.push_back(box(0.4, 0.4, 2.0, cx, cy, 1.0));
  while (static_cast<int>(s.obstacles.size()) < n + 4) {
    const double x = u(rng), y = u(rng), z = height(rng);
    if (std::hypot(x - s.start.x, y) < 0.9 || std::hypot(x - s.goal.x, y) < 0.9) continue;
    s.obstacles.push_back(box(0.4, 0.4, z, x, y, 0.5 * z, s.obstacles.size() % 3 ? 0.0 : yaw(rng)));
  }
  return s;
}

double gridVoxels(const hc::MapSnapshot& m) {
  return double(m.gridSize()[0]) * m.gridSize()[1] * m.gridSize()[2];
}

}  // namespace

// 60 × 60 m at 0.02 m: a 3000 × 3000 × 100 voxel box (1.7× the old cap), states near pillars.
TEST(LargeMap, ChecksAgreeWithBruteForceBeyondTheOldCap) {
  const double res = 0.02;
  const hw::Scenario sc = pillarFloor(60.0, 60, res, 3);
  auto map = hc::MapSnapshot::create(hw::buildOctree(sc));
  ASSERT_TRUE(map->hasGrid());
  ASSERT_FALSE(map->usesFallback());
  ASSERT_GT(gridVoxels(*map), kOldDenseCap);
  // Memory follows the occupied voxels, not the box.
  EXPECT_LT(map->gridBytes(), 2 * map->occupiedVoxels());
  hc::CheckerOptions exact;
  exact.step_envelope = false;
  hc::WholeBodyChecker checker(robot(), map, exact);
  hc::WholeBodyChecker with_envelope(robot(), map);
  ExactCount count;
  compareExact(checker, with_envelope, map->octree(), map->floorBand(), randomStates(sc, 3000, 21),
               res, count);
  const int colliding = count.colliding;
  EXPECT_GT(colliding, 100) << "too few colliding states to test anything";
  EXPECT_LT(colliding, 2900);
  EXPECT_EQ(checker.fallbackQueries(), 0u);
  EXPECT_EQ(with_envelope.fallbackQueries(), 0u);
}

TEST(LargeMap, PreviewAgreesWithBruteForceDistance) {
  const double res = 0.02;
  const hw::Scenario sc = pillarFloor(60.0, 60, res, 4);
  auto map = hc::MapSnapshot::create(hw::buildOctree(sc));
  ASSERT_GT(gridVoxels(*map), kOldDenseCap);
  hc::WholeBodyChecker checker(robot(), map);
  PreviewCount count;
  comparePreviews(checker, map->octree(), map->floorBand(), randomStates(sc, 1000, 5), res, count);
  const int fired = count.fired, n = count.n;
  EXPECT_GT(fired, n / 100);
  EXPECT_LT(fired, n - n / 100);
  EXPECT_EQ(checker.fallbackQueries(), 0u);
}

// Voxel for voxel against the octree: every voxel of every pillar's neighbourhood, and random
// voxels anywhere in the 100 × 100 m box; counts per range equal the octree's.
TEST(LargeMap, GridMatchesTheOctree) {
  const double res = 0.02;
  const hw::Scenario sc = pillarFloor(100.0, 300, res, 5);
  auto tree = hw::buildOctree(sc);
  auto map = hc::MapSnapshot::create(tree);
  ASSERT_TRUE(map->hasGrid());
  EXPECT_GT(gridVoxels(*map), 4.0 * kOldDenseCap);
  std::size_t floor_layer = 0;  // the floor band drops the layer [0, r)
  for (auto it = tree->begin_leafs(); it != tree->end_leafs(); ++it)
    if (tree->isNodeOccupied(*it) && it.getIndexKey()[2] == 32768) {
      const std::size_t n = std::size_t{1} << (tree->getTreeDepth() - it.getDepth());
      floor_layer += n * n;
    }
  EXPECT_GT(floor_layer, 0u);
  EXPECT_EQ(map->occupiedVoxels(), hw::countOccupiedVoxels(*tree) - floor_layer);
  auto expectMatch = [&](int i, int j, int k) {
    const Eigen::Vector3d c = map->voxelCenter(i, j, k);
    const octomap::OcTreeNode* node = tree->search(c.x(), c.y(), c.z());
    const bool occ = node && tree->isNodeOccupied(node) && c.z() > map->floorBand();
    ASSERT_EQ(map->occupied(i, j, k), occ) << i << " " << j << " " << k;
  };
  std::size_t counted = 0;
  for (std::size_t p = 0; p < sc.obstacles.size(); p += 7) {
    const hw::Box& b = sc.obstacles[p];
    const Eigen::Vector3d lo = b.center - Eigen::Vector3d(0.35, 0.35, b.size.z() / 2 + 0.05);
    const Eigen::Vector3d hi = b.center + Eigen::Vector3d(0.35, 0.35, b.size.z() / 2 + 0.05);
    const hc::VoxelRange r = map->voxelRange(lo, hi);
    ASSERT_FALSE(r.empty());
    std::size_t n = 0;
    for (int k = r.lo[2]; k <= r.hi[2]; ++k)
      for (int j = r.lo[1]; j <= r.hi[1]; ++j)
        for (int i = r.lo[0]; i <= r.hi[0]; ++i) {
          expectMatch(i, j, k);
          n += map->occupied(i, j, k);
        }
    EXPECT_EQ(map->countOccupied(r), n);
    EXPECT_TRUE(map->mayBeOccupied(r));
    counted += n;
  }
  EXPECT_GT(counted, 0u);
  std::mt19937 rng(8);
  for (int t = 0; t < 200000; ++t) {
    const auto& g = map->gridSize();
    expectMatch(rng() % g[0], rng() % g[1], rng() % g[2]);
  }
  // Free space between pillars: nothing, at the chunk level and at the brick level.
  EXPECT_FALSE(map->mayBeOccupied(map->voxelRange({-1.2, -0.3, 0.0}, {1.2, 0.3, 2.0})));
}

// A 60 × 40 m floor at 0.05 m as octomap_server sends it (the floor layer, one voxel lower in
// places, free space above it, walls and pillars), through the octomap_binary wire format.
TEST(LargeMap, IngestsAFloorMapMessage) {
  const double res = 0.05;
  auto tree = std::make_shared<octomap::OcTree>(res);
  std::mt19937 rng(2);
  std::size_t obstacles = 0;
  for (double x = -30 + res / 2; x < 30; x += res)
    for (double y = -20 + res / 2; y < 20; y += res) {
      const bool low = (static_cast<int>(std::floor(x)) + static_cast<int>(std::floor(y))) % 5 == 0;
      tree->updateNode(x, y, low ? -res / 2 : res / 2, true, true);
      tree->updateNode(x, y, 1.5 * res, false, true);  // seen free above the floor
      const bool wall = std::abs(x) > 29.9 || std::abs(y) > 19.9;
      if (wall)
        for (double z = 1.5 * res; z < 2.5; z += res) {
          tree->updateNode(x, y, z, true, true);
          ++obstacles;
        }
    }
  for (int p = 0; p < 100; ++p) {  // pillars of 8 × 8 voxels, 1 m tall
    const int i0 = static_cast<int>(rng() % 1100) - 550, j0 = static_cast<int>(rng() % 700) - 350;
    for (int i = i0; i < i0 + 8; ++i)
      for (int j = j0; j < j0 + 8; ++j)
        for (int k = 1; k < 21; ++k) {
          octomap::OcTreeNode* n = tree->search((i + 0.5) * res, (j + 0.5) * res, (k + 0.5) * res);
          if (!(n && tree->isNodeOccupied(n))) ++obstacles;
          tree->updateNode((i + 0.5) * res, (j + 0.5) * res, (k + 0.5) * res, true, true);
        }
  }
  tree->updateInnerOccupancy();
  const hw::OctomapMessage msg = hw::encodeOctomap(*tree, true);
  auto decoded = hw::decodeOctomap(msg);
  auto map = hc::MapSnapshot::create(decoded);
  ASSERT_TRUE(map->hasGrid());
  EXPECT_EQ(map->occupiedVoxels(), obstacles);  // the floor layers are no obstacle
  EXPECT_NEAR(map->occupiedMin().z(), res, 1e-9);
  // Standing on the floor anywhere away from walls and pillars is free.
  hc::WholeBodyChecker c(robot(), map);
  int free = 0;
  for (int t = 0; t < 200; ++t) {
    const double x = -25 + 50.0 * (rng() % 1000) / 1000.0, y = -15 + 30.0 * (rng() % 1000) / 1000.0;
    const hc::VoxelRange r = map->voxelRange({x - 0.6, y - 0.6, 0.0}, {x + 0.6, y + 0.6, 2.0});
    const bool clear = map->countOccupied(r) == 0;
    const bool is_free = c.isFree({x, y, 0.0, robot()->halfSittingWaistHeight(), {}});
    if (clear) {
      EXPECT_TRUE(is_free) << x << " " << y;
    }
    free += is_free;
  }
  EXPECT_GT(free, 100);
}

// octomap_server publishes once a second while a plan runs: the plan keeps the snapshot it
// started with (its path is free in that map, whatever was published meanwhile), nothing crashes.
TEST(LargeMap, LiveUpdateWhilePlanning) {
  const double res = 0.05;
  hw::Scenario sc = pillarFloor(60.0, 150, res, 6);
  const auto tree_a = hw::buildOctree(sc);
  // Map B: map A plus a wall across the straight route.
  hw::Scenario sc_b = sc;
  sc_b.obstacles.push_back(box(0.2, 1.2, 2.0, 0.0, 0.0, 1.0));
  const auto tree_b = hw::buildOctree(sc_b);
  const hw::OctomapMessage msg_a = hw::encodeOctomap(*tree_a, true);
  const hw::OctomapMessage msg_b = hw::encodeOctomap(*tree_b, true);

  hc::MapStore store(hc::MapSnapshot::create(hw::decodeOctomap(msg_a)));
  std::atomic<bool> stop{false};
  std::atomic<int> publishes{0};
  std::thread mapper([&] {  // decode + build + swap, as the node's map callback does
    for (int i = 0; !stop.load(); ++i) {
      store.publish(hc::MapSnapshot::create(hw::decodeOctomap(i % 2 ? msg_a : msg_b)));
      ++publishes;
    }
  });
  const hp::PlannerConfig config = hp::loadPlannerConfig(hp::defaultPlannerConfigPath());
  int solved = 0, on_a = 0, on_b = 0;
  const std::size_t voxels_a = store.current()->occupiedVoxels();
  for (std::uint32_t seed = 1; seed <= 8 || publishes.load() < 4; ++seed) {
    // Each plan starts on the latest map (A and B alternate).
    const std::uint64_t seen = store.version();
    for (int w = 0; w < 5000 && store.version() == seen; ++w)
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    hp::PlanRequest req;
    req.scenario = sc;
    req.map = store.current();
    req.robot = robot();
    req.config = config;
    req.planner = seed % 2 ? "multilevel-connect" : "multilevel-rrt";
    req.seed = seed;
    req.time_limit_s = 10.0;
    const hc::MapSnapshotConstPtr snap = req.map;
    (snap->occupiedVoxels() == voxels_a ? on_a : on_b) += 1;
    const hp::PlanResult r = hp::plan(req);
    ASSERT_TRUE(r.solved) << r.error;
    ++solved;
    // Every state of the path is free in the snapshot the plan started with, for the kind of
    // motion it was accepted with (test_planning checks which kind that is; here any kind that
    // leaves it free: the other map's wall blocks every kind), by the planner's own checker
    // (walking.yaml's step limits, sway.yaml's margins; the defaults' 0.10 m sway all round is
    // wider than what the planner accepts).
    const auto ctx = hp::makePlanningContext(robot(), snap, config, sc.bounds);
    for (const hp::PathState& p : r.path) {
      bool free = false;
      for (const hc::MotionKind kind : hc::kAllMotionKinds)
        free = free || ctx->checker->isFree({p.x, p.y, p.theta, p.z, {}}, 0.0, kind);
      EXPECT_TRUE(free) << p.x << " " << p.y;
    }
    if (seed > 40) break;
  }
  stop = true;
  mapper.join();
  EXPECT_GE(publishes.load(), 4);
  EXPECT_GT(solved, 0);
  EXPECT_GT(on_a, 0);
  EXPECT_GT(on_b, 0);
}

// buildOctree sets whole octree nodes for the blocks of a box: the same tree as setting every
// voxel whose centre is inside, on top of a map that already holds occupied, pruned and free
// nodes (boxes yawed, overlapping, partly below z = 0, thinner than a voxel).
TEST(LargeMap, BlockFillMatchesPerVoxelFill) {
  for (const double res : {0.02, 0.05}) {
    std::mt19937 rng(static_cast<unsigned>(res * 1000));
    std::uniform_real_distribution<double> u(0.0, 1.0);
    auto base = [&] {
      auto t = std::make_shared<octomap::OcTree>(res);
      for (int i = 0; i < 16; ++i)
        for (int j = 0; j < 16; ++j)
          for (int k = 0; k < 16; ++k)
            t->updateNode((i + 0.5) * res, (j + 0.5) * res, (k + 0.5) * res, true);
      for (int i = 0; i < 40; ++i) t->updateNode(-0.3 + i * res, 0.1, 0.3, false);
      t->updateInnerOccupancy();
      t->prune();
      return t;
    };
    auto fast = base(), slow = base();
    for (int n = 0; n < 25; ++n) {
      hw::Box b = box(0.01 + 0.8 * u(rng), 0.01 + 0.8 * u(rng), 0.01 + 1.2 * u(rng), -0.5 + u(rng),
                      -0.5 + u(rng), -0.2 + u(rng), n % 2 ? 0.0 : 3.0 * u(rng));
      if (n == 3) b = box(4.0, 3.0, 1.0, 1.0, 1.0, 0.5);  // large, with whole 2^k-cubes
      hw::fillBox(*fast, b);
      // The reference: every voxel with its centre inside, one by one.
      const double c = std::cos(b.yaw), s = std::sin(b.yaw), e = 1e-6 * res;
      const Eigen::Vector3d h = 0.5 * b.size;
      for (double x = std::floor((b.center.x() - 3) / res) * res + res / 2; x < b.center.x() + 3;
           x += res)
        for (double y = std::floor((b.center.y() - 3) / res) * res + res / 2; y < b.center.y() + 3;
             y += res) {
          const double dx = x - b.center.x(), dy = y - b.center.y();
          if (std::abs(c * dx + s * dy) > h.x() + e || std::abs(-s * dx + c * dy) > h.y() + e)
            continue;
          for (double z = res / 2; z < b.center.z() + h.z() + res; z += res)
            if (std::abs(z - b.center.z()) <= h.z() + e)
              slow->setNodeValue(x, y, z, slow->getClampingThresMaxLog(), true);
        }
    }
    for (auto t : {fast, slow}) {
      t->updateInnerOccupancy();
      t->prune();
    }
    EXPECT_EQ(hw::occupiedVoxelKeys(*fast), hw::occupiedVoxelKeys(*slow)) << res;
    EXPECT_EQ(fast->getNumLeafNodes(), slow->getNumLeafNodes()) << res;
    std::size_t free_fast = 0, free_slow = 0;
    for (auto it = fast->begin_leafs(); it != fast->end_leafs(); ++it)
      free_fast += !fast->isNodeOccupied(*it);
    for (auto it = slow->begin_leafs(); it != slow->end_leafs(); ++it)
      free_slow += !slow->isNodeOccupied(*it);
    EXPECT_EQ(free_fast, free_slow) << res;
  }
}

// Beyond the coarse table's limit (here two voxels 2 km apart and 50 m apart in height) no grid is
// built: every query goes to FCL, and that is reported (snapshot flag, checker and plan counters).
TEST(LargeMap, FallbackIsReported) {
  auto tree = std::make_shared<octomap::OcTree>(0.05);
  tree->updateNode(-1000.0, -1000.0, 0.5, true);
  tree->updateNode(1000.0, 1000.0, 50.0, true);
  tree->updateNode(0.6, 0.0, 1.0, true);  // beside the start
  auto map = hc::MapSnapshot::create(tree);
  ASSERT_TRUE(map->usesFallback());
  EXPECT_FALSE(map->hasGrid());
  EXPECT_EQ(map->occupiedVoxels(), 3u);
  hc::WholeBodyChecker c(robot(), map);
  EXPECT_FALSE(c.isFree({0.6, 0.0, 0.0, robot()->halfSittingWaistHeight(), {}}));
  EXPECT_TRUE(c.isFree({-1.0, 0.0, 0.0, robot()->halfSittingWaistHeight(), {}}));
  EXPECT_GT(c.fallbackQueries(), 0u);

  hp::PlanRequest req;
  req.scenario.bounds = {-3, 3, -2, 2};
  req.scenario.resolution = 0.05;
  req.scenario.start = {-1.5, 0.0, 0.0};
  req.scenario.goal = {-1.0, 1.0, 0.0};
  req.map = map;
  req.robot = robot();
  req.config = hp::loadPlannerConfig(hp::defaultPlannerConfigPath());
  req.time_limit_s = 5.0;
  const hp::PlanResult r = hp::plan(req);
  EXPECT_TRUE(r.solved) << r.error;
  EXPECT_GT(r.map_fallback_queries, 0u);
  // ...and a map that fits reports none.
  req.map = hc::MapSnapshot::create(hw::buildOctree(pillarFloor(20.0, 10, 0.05, 1)));
  EXPECT_EQ(hp::plan(req).map_fallback_queries, 0u);
}

// mayBeOccupied is the brick-level answer "some brick r touches holds an occupied voxel", from
// the brick prefix sums on a small map (8 m: 100 × 100 × 25 bricks) and from the chunk layers on
// a large one (100 m: more bricks than MapSnapshot::kMaxBrickSumCells).
TEST(LargeMap, MayBeOccupiedIsTheBrickLevelAnswerOnSmallAndLargeMaps) {
  for (const double size : {8.0, 100.0}) {
    const hw::Scenario sc = pillarFloor(size, size < 10 ? 12 : 300, 0.02, 3);
    const auto map = hc::MapSnapshot::create(hw::buildOctree(sc));
    ASSERT_TRUE(map->hasGrid());
    const auto& g = map->gridSize();
    std::mt19937 rng(4);
    int hits = 0, misses = 0;
    for (int t = 0; t < 3000; ++t) {
      hc::VoxelRange r;
      for (int a = 0; a < 3; ++a) {
        const int span = 1 + static_cast<int>(rng() % 60);
        r.lo[a] = static_cast<int>(rng() % g[a]);
        r.hi[a] = std::min(g[a] - 1, r.lo[a] + span);
      }
      bool any = false;
      for (int bk = r.lo[2] >> 2; !any && bk <= r.hi[2] >> 2; ++bk)
        for (int bj = r.lo[1] >> 2; !any && bj <= r.hi[1] >> 2; ++bj)
          for (int bi = r.lo[0] >> 2; !any && bi <= r.hi[0] >> 2; ++bi)
            any = map->brick(bi, bj, bk) != 0;
      ASSERT_EQ(map->mayBeOccupied(r), any) << size << " m, range " << t;
      (any ? hits : misses)++;
    }
    EXPECT_GT(hits, 20) << size;
    EXPECT_GT(misses, 100) << size;
  }
}
