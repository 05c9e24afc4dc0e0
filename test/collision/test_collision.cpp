// Whole-body checking and the collision preview against a brute-force FCL reference, the floor,
// counters, snapshots under concurrent replacement, and bad input.
#include <algorithm>
#include <atomic>
#include <cmath>
#include <filesystem>
#include <random>
#include <thread>
#include <utility>

#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/cylinder.h>
#include <fcl/geometry/shape/sphere.h>
#include <fcl/narrowphase/collision.h>
#include <fcl/narrowphase/distance.h>
#include <gtest/gtest.h>
#include <octomap/OcTree.h>

#include "brute_force_reference.h"
#include "humanoid_mldof/collision/collision_error.h"
#include "humanoid_mldof/collision/whole_body_checker.h"
#include "humanoid_mldof/model/robot_model.h"
#include "humanoid_mldof/world/scenario.h"

namespace hc = humanoid_mldof::collision;
namespace hm = humanoid_mldof::model;
namespace hw = humanoid_mldof::world;
using namespace brute_force;  // NOLINT: the reference's names read as the test's own

namespace {

std::vector<std::string> scenarioFiles() {
  std::vector<std::string> files;
  for (const auto& e : std::filesystem::directory_iterator("config/scenarios"))
    if (e.path().extension() == ".yaml") files.push_back(e.path().string());
  std::sort(files.begin(), files.end());
  return files;
}

hc::MapSnapshotConstPtr scenarioMap(const std::string& file, double res) {
  return hc::MapSnapshot::create(hw::buildOctree(hw::loadScenario(file), res));
}

}  // namespace

// Exactness on 10,000 random states of every shipped scenario (half uniform in the bounds, half
// near an obstacle), on 0.05 m maps and at the scenarios' own 0.02 m: where the reference
// collides the checker does; where only the checker does, the body is within one voxel.
TEST(WholeBodyChecker, ExactPostureAgreesWithBruteForceOnAllScenarios) {
  for (const auto& [res, seed] : {std::pair{0.05, 7u}, std::pair{0.02, 11u}})
    for (const std::string& file : scenarioFiles()) {
      SCOPED_TRACE(file + " at " + std::to_string(res));
      const hw::Scenario sc = hw::loadScenario(file);
      auto map = hc::MapSnapshot::create(hw::buildOctree(sc, res));
      hc::CheckerOptions exact;
      exact.step_envelope = false;
      hc::WholeBodyChecker checker(robot(), map, exact);
      hc::WholeBodyChecker with_envelope(robot(), map);
      ExactCount count;
      compareExact(checker, with_envelope, map->octree(), map->floorBand(),
                   randomStates(sc, 10000, seed), res, count);
      const int colliding = count.colliding, band = count.band;
      EXPECT_GT(colliding, 200) << "too few colliding states to test anything";
      EXPECT_LT(colliding, 9800);
      std::printf("%s at %.2f m: %d/10000 colliding, %d inside the one-voxel band\n",
                  sc.name.c_str(), res, colliding, band);
    }
}

// The preview fires exactly when an occupied voxel lies within D of the part (modulo one voxel).
TEST(WholeBodyChecker, PreviewAgreesWithBruteForceDistance) {
  for (const double res : {0.05, 0.02})
    for (const std::string& file : scenarioFiles()) {
      SCOPED_TRACE(file + " at " + std::to_string(res));
      const hw::Scenario sc = hw::loadScenario(file);
      auto map = hc::MapSnapshot::create(hw::buildOctree(sc, res));
      hc::WholeBodyChecker checker(robot(), map);
      // 10,000 states at 0.05 m; 2,000 at 0.02 m, where the brute-force distance reference is slow.
      PreviewCount count;
      comparePreviews(checker, map->octree(), map->floorBand(),
                      randomStates(sc, res < 0.03 ? 2000 : 10000, 3), res, count);
      const int fired = count.fired, n = count.n;
      EXPECT_GT(fired, n / 100);
      EXPECT_LT(fired, n - n / 100);
    }
}

// anyOccupiedNear of single long, thin shapes at random 3-D rotations, inflated by 0 to 0.3 m
// (where the grid search prunes by the shape's own axes as well as by distance), against the
// brute-force distance: outside the one-voxel band around the inflation they agree, within it
// the checker finds the voxel.
TEST(WholeBodyChecker, InflatedThinShapesAgreeWithBruteForceDistance) {
  for (const double res : {0.05, 0.02}) {
    SCOPED_TRACE(res);
    const hw::Scenario sc = hw::loadScenario("config/scenarios/cluttered_room.yaml");
    auto map = hc::MapSnapshot::create(hw::buildOctree(sc, res));
    hc::WholeBodyChecker checker(robot(), map);
    std::mt19937 rng(5);
    std::uniform_real_distribution<double> u01(0.0, 1.0);
    int hits = 0, n = 0;
    for (int i = 0; i < (res < 0.03 ? 600 : 2000); ++i) {
      hc::PlacedShape s;
      const int type = i % 3;
      RefShape ref;
      if (type == 0) {
        s.type = hm::CollisionShape::Type::Box;
        s.half = Eigen::Vector3d(0.05 + 0.4 * u01(rng), 0.005 + 0.03 * u01(rng), 0.02);
        ref.geom = std::make_shared<fcl::Box<double>>(2.0 * s.half);
      } else if (type == 1) {
        s.type = hm::CollisionShape::Type::Cylinder;
        const double r = 0.01 + 0.03 * u01(rng);
        s.half = Eigen::Vector3d(r, r, 0.05 + 0.4 * u01(rng));
        ref.geom = std::make_shared<fcl::Cylinder<double>>(r, 2.0 * s.half.z());
      } else {
        s.type = hm::CollisionShape::Type::Sphere;
        s.half.setConstant(0.02 + 0.1 * u01(rng));
        ref.geom = std::make_shared<fcl::Sphere<double>>(s.half.x());
      }
      const hw::Box& b = sc.obstacles[rng() % sc.obstacles.size()];
      const Eigen::Vector3d off(2 * u01(rng) - 1, 2 * u01(rng) - 1, 2 * u01(rng) - 1);
      s.pose.setIdentity();
      s.pose.translation() = b.center + (0.5 * b.size.array() + 0.4).matrix().cwiseProduct(off);
      s.pose.linear() =
          Eigen::Quaterniond(u01(rng) - 0.5, u01(rng) - 0.5, u01(rng) - 0.5, u01(rng) - 0.5)
              .normalized()
              .toRotationMatrix();
      ref.pose = s.pose;
      ref.link = -1;
      const double inflation = (i % 4 == 0) ? 0.0 : 0.3 * u01(rng);
      const double d =
          referenceDistance(map->octree(), ref, inflation + res, -1.0, map->floorBand());
      const bool near = checker.anyOccupiedNear({s}, inflation);
      ++n;
      hits += near;
      if (std::abs(d - inflation) >= res) {
        ASSERT_EQ(near, d <= inflation)
            << "shape " << i << " at distance " << d << ", inflation " << inflation;
      }
      if (d <= inflation) {
        ASSERT_TRUE(near) << "shape " << i << " at distance " << d << ", inflation " << inflation;
      }
    }
    EXPECT_GT(hits, n / 10);
    EXPECT_LT(hits, n - n / 10);
  }
}

// isFree and anyOccupiedNear try the shape that hit last first: one checker asked about a
// sequence of states answers each as a fresh checker does.
TEST(WholeBodyChecker, AnswersDoNotDependOnQueryHistory) {
  const hw::Scenario sc = hw::loadScenario("config/scenarios/cluttered_room.yaml");
  auto map = hc::MapSnapshot::create(hw::buildOctree(sc, 0.02));
  hc::WholeBodyChecker used(robot(), map);
  const std::vector<hm::BodyState> states = randomStates(sc, 400, 17);
  int colliding = 0, near = 0;
  for (std::size_t i = 0; i < states.size(); ++i) {
    const hm::BodyState& s = states[i];
    const auto kind = hc::kAllMotionKinds[i % hc::kNumMotionKinds];
    const double clearance = (i % 3) * 0.05;
    hc::WholeBodyChecker fresh(robot(), map);
    const bool free = used.isFree(s, clearance, kind);
    ASSERT_EQ(free, fresh.isFree(s, clearance, kind)) << "state " << i;
    colliding += !free;
    const hc::PlacedShapes shapes = fresh.worldShapes(s, kind);
    const bool hit = used.anyOccupiedNear(shapes, clearance);
    ASSERT_EQ(hit, hc::WholeBodyChecker(robot(), map).anyOccupiedNear(shapes, clearance))
        << "state " << i;
    near += hit;
  }
  EXPECT_GT(colliding, 40);
  EXPECT_LT(colliding, 360);
  EXPECT_GT(near, 40);
}

TEST(WholeBodyChecker, HorizontalReachAndTheShapesBox) {
  // The reach with the shapes' AABB: the same reach as horizontalReach alone, and the smallest
  // box holding every shape's AABB.
  const hw::Scenario sc = hw::loadScenario("config/scenarios/paper_table1.yaml");
  auto map = hc::MapSnapshot::create(hw::buildOctree(sc, 0.05));
  hc::WholeBodyChecker checker(robot(), map);
  const std::vector<hm::BodyState> states = randomStates(sc, 50, 5);
  for (std::size_t i = 0; i < states.size(); ++i) {
    const hc::PlacedShapes shapes =
        checker.worldShapes(states[i], hc::kAllMotionKinds[i % hc::kNumMotionKinds]);
    ASSERT_FALSE(shapes.empty());
    const double x = states[i].x + 0.1 * (i % 3), y = states[i].y - 0.05 * (i % 2);
    Eigen::Vector3d lo, hi, a, b;
    EXPECT_EQ(hc::horizontalReach(shapes, x, y, &lo, &hi), hc::horizontalReach(shapes, x, y));
    Eigen::Vector3d want_lo = Eigen::Vector3d::Constant(1e300), want_hi = -want_lo;
    for (const auto& sh : shapes) {
      hc::shapeAabb(sh, &a, &b);
      EXPECT_TRUE((a.array() >= lo.array()).all() && (b.array() <= hi.array()).all());
      want_lo = want_lo.cwiseMin(a);
      want_hi = want_hi.cwiseMax(b);
    }
    EXPECT_EQ(lo, want_lo);
    EXPECT_EQ(hi, want_hi);
  }
}

TEST(WholeBodyChecker, PreviewDistanceIsD) {
  // One wall in front of the head: its near face at a known distance from the head box.
  const hm::BodyState s{0.0, 0.0, 0.0, robot()->halfSittingWaistHeight(), {}};
  hc::WholeBodyChecker probe(robot(),
                             hc::MapSnapshot::create(std::make_shared<octomap::OcTree>(0.01)));
  double head_front = -1e9, head_lo = 1e9, head_hi = -1e9;
  for (const hc::PlacedShape& p : probe.exactWorldShapes(s)) {
    if (robot()->links()[p.link].name != "head") continue;
    Eigen::Vector3d lo, hi;
    hc::shapeAabb(p, &lo, &hi);
    head_front = std::max(head_front, hi.x());
    head_lo = std::min(head_lo, lo.z());
    head_hi = std::max(head_hi, hi.z());
  }
  for (double gap : {0.17, 0.23}) {
    auto tree = std::make_shared<octomap::OcTree>(0.01);
    // Wall from head_front + gap (voxel faces on the 1 cm lattice) 0.1 m deep, at head height.
    const double x0 = std::ceil((head_front + gap) / 0.01) * 0.01;
    for (double x = x0 + 0.005; x < x0 + 0.1; x += 0.01)
      for (double y = -0.3; y < 0.3; y += 0.01)
        for (double z = head_lo; z < head_hi; z += 0.01) tree->updateNode(x, y, z, true);
    hc::WholeBodyChecker checker(robot(), hc::MapSnapshot::create(tree));
    EXPECT_EQ(checker.previewFires(s, hc::BodyPart::Head), x0 - head_front <= 0.2) << gap;
    EXPECT_TRUE(checker.isFree(s));
  }
}

TEST(WholeBodyChecker, FirstCollidingLinkAtArbitraryPostures) {
  auto map = scenarioMap("config/scenarios/paper_table1.yaml", 0.05);
  hc::WholeBodyChecker checker(robot(), map);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  int hits = 0;
  for (int i = 0; i < 2000; ++i) {
    const double z = 0.4 + 0.25 * u01(rng);
    hm::JointVector q = robot()->standingPosture(z);
    // Random arms, chest and head inside the joint limits.
    for (std::size_t j = 0; j < robot()->numJoints(); ++j) {
      const std::string& name = robot()->joints()[j].name;
      if (name.find("hip") != std::string::npos || name.find("knee") != std::string::npos ||
          name.find("ankle") != std::string::npos)
        continue;
      const auto& info = robot()->joints()[j];
      q[j] = info.lower + u01(rng) * (info.upper - info.lower);
    }
    Eigen::Isometry3d base = Eigen::Isometry3d::Identity();
    base.linear() =
        Eigen::AngleAxisd(2 * M_PI * u01(rng), Eigen::Vector3d::UnitZ()).toRotationMatrix();
    base.translation() = Eigen::Vector3d(0.3 + 2.2 * u01(rng), -1.0 + 2.0 * u01(rng), z);
    const auto shapes = referenceShapes(base, q);
    const std::string link = checker.firstCollidingLink(base, q);
    const bool ref = referenceCollides(map->octree(), shapes, map->floorBand());
    if (ref) {
      ASSERT_FALSE(link.empty());
    } else if (!link.empty()) {
      ASSERT_LT(referenceBodyDistance(map->octree(), shapes, 0.05, map->floorBand()), 0.05);
    }
    if (!link.empty()) {
      ++hits;
      // The named link itself is (within the band) in collision.
      double d = std::numeric_limits<double>::infinity();
      for (const RefShape& r : shapes)
        if (robot()->links()[r.link].name == link)
          d = std::min(d, referenceDistance(map->octree(), r, 0.05, -1.0, map->floorBand()));
      EXPECT_LT(d, 0.05) << link;
    }
  }
  EXPECT_GT(hits, 50);
  EXPECT_EQ(checker.collisionChecks(), 2000u);
}

TEST(WholeBodyChecker, FloorIsNotAnObstacle) {
  // Scenario maps have no voxel below z = 0.
  for (const std::string& file : scenarioFiles()) {
    auto map = scenarioMap(file, 0.05);
    EXPECT_GE(map->occupiedMin().z(), 0.0) << file;
    for (auto it = map->octree().begin_leafs(); it != map->octree().end_leafs(); ++it) {
      if (map->octree().isNodeOccupied(*it)) {
        ASSERT_GE(it.getZ() - 0.5 * it.getSize(), -1e-9) << file;
      }
    }
  }
  const double res = 0.02;
  const hm::BodyState s{0.0, 0.0, 0.3, robot()->halfSittingWaistHeight(), {}};
  // A sensor map's floor layer (voxels just below z = 0) under the soles is ignored.
  auto floor = std::make_shared<octomap::OcTree>(res);
  for (double x = -1; x < 1; x += res)
    for (double y = -1; y < 1; y += res) floor->updateNode(x + 0.01, y + 0.01, -0.01, true);
  EXPECT_EQ(hc::MapSnapshot::create(floor)->occupiedVoxels(), 0u);
  // A block from z = -0.16 to +0.16 (pruned into 8 cm leaves): only its part above 0 counts.
  auto block = std::make_shared<octomap::OcTree>(res);
  for (double x = 2.0; x < 2.16; x += res)
    for (double y = 0.0; y < 0.16; y += res)
      for (double z = -0.16; z < 0.16; z += res)
        block->updateNode(x + 0.01, y + 0.01, z + 0.01, true);
  block->prune();
  // With floor_band 0 only its part above z = 0 counts; with the default band (one voxel) the
  // layer [0, r) is floor too.
  hc::MapOptions no_band;
  no_band.floor_band = 0.0;
  auto block_map = hc::MapSnapshot::create(block, no_band);
  EXPECT_EQ(block_map->occupiedVoxels(), 8u * 8u * 8u);
  EXPECT_NEAR(block_map->occupiedMin().z(), 0.0, 1e-9);
  auto banded = hc::MapSnapshot::create(block);
  EXPECT_DOUBLE_EQ(banded->floorBand(), res);
  EXPECT_EQ(banded->occupiedVoxels(), 8u * 8u * 7u);
  EXPECT_NEAR(banded->occupiedMin().z(), res, 1e-9);
  hc::CheckerOptions exact;
  exact.step_envelope = false;
  for (bool envelope : {false, true}) {
    exact.step_envelope = envelope;
    hc::WholeBodyChecker c(robot(), hc::MapSnapshot::create(floor), exact);
    EXPECT_TRUE(c.isFree(s));
    EXPECT_EQ(c.firstCollidingLink(Eigen::Isometry3d(Eigen::Translation3d(0, 0, s.waist_height)),
                                   robot()->standingPosture(s.waist_height)),
              "");
  }
  // ...but one voxel resting on the floor layer under a sole is a collision of that foot (and,
  // with floor_band 0, one voxel resting on z = 0).
  const hm::BodyState stand{0.0, 0.0, 0.0, robot()->halfSittingWaistHeight(), {}};
  for (const bool band : {true, false}) {
    auto pebble = std::make_shared<octomap::OcTree>(res);
    pebble->updateNode(0.01, -0.09, band ? 0.03 : 0.01, true);
    if (band) pebble->updateNode(0.01, -0.09, 0.01, true);  // the floor under it
    hc::WholeBodyChecker c(
        robot(), band ? hc::MapSnapshot::create(pebble) : hc::MapSnapshot::create(pebble, no_band));
    EXPECT_FALSE(c.isFree(stand)) << band;
    EXPECT_EQ(c.firstCollidingLink(Eigen::Isometry3d(Eigen::Translation3d(0, 0, s.waist_height)),
                                   robot()->standingPosture(s.waist_height)),
              "r_ankle")
        << band;
  }
  // The same voxel at z in [0, r) with the default band is floor.
  auto flat = std::make_shared<octomap::OcTree>(res);
  flat->updateNode(0.01, -0.09, 0.01, true);
  EXPECT_TRUE(hc::WholeBodyChecker(robot(), hc::MapSnapshot::create(flat)).isFree(stand));
}

TEST(WholeBodyChecker, OverridesMoveTheBodyAndAreCached) {
  // An arm raised straight forward into a wall that the lowered arm clears.
  const double z = robot()->halfSittingWaistHeight();
  auto tree = std::make_shared<octomap::OcTree>(0.02);
  for (double y = -1; y < 1; y += 0.02)
    for (double zz = 0.01; zz < 1.8; zz += 0.02) tree->updateNode(0.55, y, zz, true);
  hc::WholeBodyChecker c(robot(), hc::MapSnapshot::create(tree));
  hm::BodyState s{0.0, 0.0, 0.0, z, {}};
  EXPECT_TRUE(c.isFree(s));
  const int sp = robot()->jointIndex("r_shoulder_pitch_joint");
  s.joint_overrides = {{sp, -M_PI / 2}};
  EXPECT_FALSE(c.isFree(s));
  EXPECT_FALSE(c.isFree(s));  // cached posture, same answer
  EXPECT_TRUE(c.previewFires(s, hc::BodyPart::RightHand));
  EXPECT_FALSE(c.previewFires(s, hc::BodyPart::LeftHand));
  EXPECT_EQ(c.firstCollidingLink(Eigen::Isometry3d(Eigen::Translation3d(0, 0, z)),
                                 [&] {
                                   hm::JointVector q = robot()->standingPosture(z);
                                   q[sp] = -M_PI / 2;
                                   return q;
                                 }())
                .rfind("r_", 0),
            0u);
}

TEST(WholeBodyChecker, CountsEveryCheckAndPreview) {
  hc::WholeBodyChecker c(robot(), scenarioMap("config/scenarios/paper_table1.yaml", 0.05));
  const hm::BodyState s{0.0, 0.0, 0.0, 0.6, {}};
  for (int i = 0; i < 7; ++i) c.isFree(s);
  for (int i = 0; i < 5; ++i) c.previewFires(s, hc::BodyPart::Head);
  c.firstCollidingLink(Eigen::Isometry3d::Identity(), robot()->halfSitting());
  EXPECT_EQ(c.collisionChecks(), 8u);
  EXPECT_EQ(c.previewChecks(), 5u);
  c.resetCounters();
  EXPECT_EQ(c.collisionChecks(), 0u);
  EXPECT_EQ(c.previewChecks(), 0u);
}

TEST(WholeBodyChecker, LowBeamNeedsALowWaist) {
  // Table I: under obstacle 2 (underside 1.4 m) the robot passes only with a lowered waist.
  auto map = scenarioMap("config/scenarios/paper_table1.yaml", 0.02);
  hc::WholeBodyChecker c(robot(), map);
  EXPECT_FALSE(c.isFree({2.0, 1.5, 0.0, robot()->halfSittingWaistHeight(), {}}));
  EXPECT_TRUE(c.isFree({2.0, 1.5, 0.0, 0.40, {}}));
  EXPECT_TRUE(
      c.previewFires({1.6, 1.5, 0.0, robot()->halfSittingWaistHeight(), {}}, hc::BodyPart::Head));
  EXPECT_FALSE(
      c.previewFires({0.0, 2.0, 0.0, robot()->halfSittingWaistHeight(), {}}, hc::BodyPart::Head));
}

TEST(MapSnapshot, GridMatchesTheOctree) {
  const hw::Scenario sc = hw::loadScenario("config/scenarios/cluttered_room.yaml");
  auto tree = hw::buildOctree(sc, 0.05);
  auto map = hc::MapSnapshot::create(tree);
  ASSERT_TRUE(map->hasGrid());
  std::size_t n = 0;
  const auto& g = map->gridSize();
  for (int k = 0; k < g[2]; ++k)
    for (int j = 0; j < g[1]; ++j)
      for (int i = 0; i < g[0]; ++i) {  // NOLINT
        const Eigen::Vector3d c = map->voxelCenter(i, j, k);
        const octomap::OcTreeNode* node = tree->search(c.x(), c.y(), c.z());
        const bool occ = node && tree->isNodeOccupied(node);
        ASSERT_EQ(map->occupied(i, j, k), occ) << i << " " << j << " " << k;
        n += occ;
      }
  EXPECT_EQ(n, map->occupiedVoxels());
  hc::VoxelRange all;
  all.lo = {0, 0, 0};
  all.hi = {g[0] - 1, g[1] - 1, g[2] - 1};
  EXPECT_EQ(map->countOccupied(all), n);
  EXPECT_TRUE(map->voxelRange({100, 100, 100}, {101, 101, 101}).empty());
}

// A MapStore replaced while a reader checks: the reader always sees one whole snapshot (its
// answers are those of map A or of map B, never a mix), and a replaced snapshot stays valid for
// the reader that holds it.
TEST(MapStore, ReplacementWhileReading) {
  const hw::Scenario sc = hw::loadScenario("config/scenarios/paper_table1.yaml");
  std::shared_ptr<const octomap::OcTree> tree_a = hw::buildOctree(sc, 0.05);
  std::shared_ptr<const octomap::OcTree> tree_b = std::make_shared<octomap::OcTree>(0.05);
  const auto states = randomStates(sc, 200, 9);
  std::vector<bool> expect_a, expect_b;
  {
    hc::WholeBodyChecker a(robot(), hc::MapSnapshot::create(tree_a));
    for (const auto& s : states) expect_a.push_back(a.isFree(s));
  }
  ASSERT_NE(std::count(expect_a.begin(), expect_a.end(), false), 0);
  expect_b.assign(states.size(), true);

  hc::MapStore store(hc::MapSnapshot::create(tree_a));
  std::atomic<bool> stop{false};
  std::atomic<int> rounds{0}, bad{0};
  std::thread reader([&] {
    hc::WholeBodyChecker checker(robot(), store.current());
    while (!stop.load()) {
      auto snap = store.current();
      checker.setMap(snap);
      const bool is_a = snap->occupiedVoxels() > 0;
      for (std::size_t i = 0; i < states.size(); ++i)
        if (checker.isFree(states[i]) != (is_a ? expect_a[i] : expect_b[i])) ++bad;
      ++rounds;
    }
  });
  std::weak_ptr<const hc::MapSnapshot> first = store.current();
  for (int i = 0; i < 60; ++i) {
    // A new snapshot is built off to the side (the expensive part) and swapped in.
    store.publish(hc::MapSnapshot::create(i % 2 ? tree_a : tree_b));
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  while (rounds.load() < 20) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  stop = true;
  reader.join();
  EXPECT_EQ(bad.load(), 0);
  EXPECT_EQ(store.version(), 60u);
  EXPECT_TRUE(first.expired());  // nobody holds the first snapshot any more
}

TEST(MapSnapshot, CopyIsIsolatedFromLaterChanges) {
  auto tree = std::make_shared<octomap::OcTree>(0.05);
  tree->updateNode(1.0, 0.0, 1.2, true);
  auto snap = hc::MapSnapshot::copyOf(*tree);
  const hm::BodyState s{1.0, 0.0, 0.0, robot()->halfSittingWaistHeight(), {}};
  hc::WholeBodyChecker c(robot(), snap);
  EXPECT_FALSE(c.isFree(s));
  tree->clear();  // the mapper moves on; the snapshot does not
  EXPECT_FALSE(c.isFree(s));
  EXPECT_EQ(snap->occupiedVoxels(), 1u);
  EXPECT_EQ(snap->octree().getNumLeafNodes(), 1u);
  c.setMap(hc::MapSnapshot::copyOf(*tree));
  EXPECT_TRUE(c.isFree(s));
}

TEST(BadInput, ErrorsNameTheProblem) {
  auto expect_error = [](auto&& f, const std::string& needle) {
    try {
      f();
      ADD_FAILURE() << "no error, expected one mentioning '" << needle << "'";
    } catch (const hc::CollisionError& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
  };
  auto map = hc::MapSnapshot::create(std::make_shared<octomap::OcTree>(0.05));
  expect_error([] { hc::MapSnapshot::create(nullptr); }, "null");
  expect_error([&] { hc::WholeBodyChecker(nullptr, map); }, "robot model is null");
  expect_error([&] { hc::WholeBodyChecker(robot(), nullptr); }, "map snapshot is null");
  hc::CheckerOptions o;
  o.preview_distance = -0.1;
  expect_error([&] { hc::WholeBodyChecker(robot(), map, o); }, "preview_distance");
  o.preview_distance = std::nan("");
  expect_error([&] { hc::WholeBodyChecker(robot(), map, o); }, "preview_distance");
  o = hc::CheckerOptions();
  o.step_limits.max_forward = -1;
  expect_error([&] { hc::WholeBodyChecker(robot(), map, o); }, "max_forward");
  expect_error([] { hc::bodyPartFromName("foot"); }, "unknown body part 'foot'");
  EXPECT_EQ(hc::bodyPartFromName("left_hand"), hc::BodyPart::LeftHand);
  EXPECT_EQ(hc::toString(hc::BodyPart::RightHand), "right_hand");

  hc::WholeBodyChecker c(robot(), map);
  expect_error([&] { c.isFree({std::nan(""), 0, 0, 0.6, {}}); }, "non-finite");
  expect_error([&] { c.isFree({0, 0, 0, 1.5, {}}); }, "waist height 1.5");
  expect_error([&] { c.previewFires({0, 0, 0, 0.05, {}}, hc::BodyPart::Head); }, "waist height");
  expect_error([&] { c.isFree({0, 0, 0, 0.6, {{30, 0.0}}}); }, "joint override (index 30");
  expect_error([&] { c.isFree({0, 0, 0, 0.6, {{3, INFINITY}}}); }, "joint override");
  expect_error([&] { c.firstCollidingLink(Eigen::Isometry3d::Identity(), hm::JointVector(3)); },
               "3 entries");
  hm::JointVector q = robot()->halfSitting();
  q[0] = std::nan("");
  expect_error([&] { c.firstCollidingLink(Eigen::Isometry3d::Identity(), q); }, "non-finite");
  expect_error([&] { c.setMap(nullptr); }, "null");
}
