// The floor in sensor maps: maps written by OctoMap's own ray insertion (insertPointCloud from a
// simulated depth sensor, seeded) with the floor in them plan as well as the same maps without
// it, and low obstacles standing on that floor still block.
#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include <gtest/gtest.h>
#include <octomap/OcTree.h>

#include "humanoid_mldof/collision/collision_error.h"
#include "humanoid_mldof/collision/whole_body_checker.h"
#include "humanoid_mldof/model/robot_model.h"
#include "humanoid_mldof/planning/plan.h"
#include "humanoid_mldof/planning/planner_config.h"
#include "humanoid_mldof/world/scenario.h"

namespace hc = humanoid_mldof::collision;
namespace hm = humanoid_mldof::model;
namespace hp = humanoid_mldof::planning;
namespace hw = humanoid_mldof::world;

namespace {

hm::RobotModelConstPtr robot() {
  static const hm::RobotModelConstPtr r = hm::RobotModel::loadDefault();
  return r;
}

struct Aabb {
  Eigen::Vector3d lo, hi;
};

// A scene for the simulated sensor: boxes and the floor plane z ≈ 0. The floor's height varies
// in 0.7 m patches by ±0.3 voxel plus noise (σ 0.1 voxel, clipped to ±0.45), so its points fall
// in the layer [0, r) in some places and one voxel lower, [-r, 0), in others.
struct SensorScene {
  std::vector<Aabb> boxes;
  bool floor = true;
  double res = 0.05;
};

// First hit of the ray o + t·d (|d| = 1, t in (0, max_range]) with the boxes (slab test).
double hitBoxes(const SensorScene& s, const Eigen::Vector3d& o, const Eigen::Vector3d& d,
                double max_range) {
  double best = max_range;
  for (const Aabb& b : s.boxes) {
    double t0 = 0.0, t1 = best;
    bool miss = false;
    for (int a = 0; a < 3 && !miss; ++a) {
      if (std::abs(d[a]) < 1e-12) {
        if (o[a] < b.lo[a] || o[a] > b.hi[a]) miss = true;
        continue;
      }
      double ta = (b.lo[a] - o[a]) / d[a], tb = (b.hi[a] - o[a]) / d[a];
      if (ta > tb) std::swap(ta, tb);
      t0 = std::max(t0, ta);
      t1 = std::min(t1, tb);
      if (t0 > t1) miss = true;
    }
    if (!miss && t0 > 1e-9) best = std::min(best, t0);
  }
  return best;
}

// Scans the scene from each sensor position (a spherical fan, 1° steps, elevation from el_lo to
// el_hi degrees, 8 m range) into a new tree with OcTree::insertPointCloud.
std::shared_ptr<octomap::OcTree> scan(const SensorScene& s,
                                      const std::vector<Eigen::Vector3d>& sensors, unsigned seed,
                                      int el_lo = -75, int el_hi = 30) {
  auto tree = std::make_shared<octomap::OcTree>(s.res);
  std::mt19937 rng(seed);
  std::normal_distribution<double> noise(0.0, 0.1 * s.res);
  const double kMaxRange = 8.0;
  for (const Eigen::Vector3d& o : sensors) {
    octomap::Pointcloud cloud;
    for (int el = el_lo; el <= el_hi; ++el)
      for (int az = 0; az < 360; ++az) {
        const double e = el * M_PI / 180.0, a = az * M_PI / 180.0 + 0.3 * el;
        const Eigen::Vector3d d(std::cos(e) * std::cos(a), std::cos(e) * std::sin(a), std::sin(e));
        double t = hitBoxes(s, o, d, kMaxRange);
        bool on_floor = false;
        if (d.z() < 0.0) {
          const double tf = -o.z() / d.z();
          if (tf < t) {
            t = tf;
            on_floor = true;
          }
        }
        if (t >= kMaxRange) continue;  // no return
        Eigen::Vector3d p = o + t * d;
        if (on_floor) {
          if (!s.floor) continue;
          const int patch = static_cast<int>(std::floor(p.x() / 0.7) + std::floor(p.y() / 0.7));
          const double z = (patch % 2 == 0 ? 0.3 : -0.3) * s.res + noise(rng);
          p.z() = std::clamp(z, -0.45 * s.res, 0.45 * s.res);
        }
        cloud.push_back(static_cast<float>(p.x()), static_cast<float>(p.y()),
                        static_cast<float>(p.z()));
      }
    tree->insertPointCloud(cloud, octomap::point3d(o.x(), o.y(), o.z()), kMaxRange);
  }
  tree->updateInnerOccupancy();
  return tree;
}

Aabb aabb(double x0, double y0, double z0, double x1, double y1, double z1) {
  return {Eigen::Vector3d(x0, y0, z0), Eigen::Vector3d(x1, y1, z1)};
}

// Two 5 × 4 m rooms, 2.5 m walls, a 1.2 m wide doorway (lintel at 2.0 m) in the wall between
// them, a table and a crate.
SensorScene twoRooms(double res, bool floor) {
  SensorScene s;
  s.res = res;
  s.floor = floor;
  s.boxes = {aabb(-5.1, -2.1, 0, 5.1, -2.0, 2.5),    aabb(-5.1, 2.0, 0, 5.1, 2.1, 2.5),
             aabb(-5.1, -2.1, 0, -5.0, 2.1, 2.5),    aabb(5.0, -2.1, 0, 5.1, 2.1, 2.5),
             aabb(-0.05, -2.0, 0, 0.05, -0.6, 2.5),  aabb(-0.05, 0.6, 0, 0.05, 2.0, 2.5),
             aabb(-0.05, -0.6, 2.0, 0.05, 0.6, 2.5), aabb(-4.2, 0.9, 0, -2.8, 1.7, 0.75),
             aabb(2.9, -1.8, 0, 3.6, -0.9, 0.5)};
  return s;
}

const std::vector<Eigen::Vector3d>& roomSensors() {
  static const std::vector<Eigen::Vector3d> p = {
      {-3.5, -1.0, 1.3}, {-1.0, 1.2, 1.3}, {1.0, -1.2, 1.3}, {3.8, 1.0, 1.3}};
  return p;
}

hp::PlanRequest request(const hc::MapSnapshotConstPtr& map, std::uint32_t seed) {
  static const hp::PlannerConfig config = hp::loadPlannerConfig(hp::defaultPlannerConfigPath());
  hp::PlanRequest req;
  req.scenario.name = "two_rooms";
  req.scenario.bounds = {-4.6, 4.6, -1.6, 1.6};
  req.scenario.resolution = map->resolution();
  req.scenario.start = {-2.5, 0.0, 0.0};
  req.scenario.goal = {2.5, 0.0, 0.0};
  req.map = map;
  req.robot = robot();
  req.config = config;
  req.seed = seed;
  req.time_limit_s = 5.0;
  return req;
}

std::size_t occupiedBelow(const octomap::OcTree& t, double z) {
  std::size_t n = 0;
  for (auto it = t.begin_leafs(); it != t.end_leafs(); ++it)
    if (t.isNodeOccupied(*it) && it.getZ() < z) ++n;
  return n;
}

}  // namespace

// The same two rooms scanned with and without the floor: the same success over 20 seeds, and
// the floor map needs the band (with floor_band 0 the start stands in the floor).
TEST(Floor, RayInsertedFloorPlansLikeNoFloor) {
  const double res = 0.05;
  const auto with_floor = scan(twoRooms(res, true), roomSensors(), 1);
  const auto without = scan(twoRooms(res, false), roomSensors(), 1);
  // The scan really left floor voxels in both layers around z = 0, and none in the other map.
  std::size_t upper = 0, lower = 0;
  for (auto it = with_floor->begin_leafs(); it != with_floor->end_leafs(); ++it) {
    if (!with_floor->isNodeOccupied(*it) || it.getZ() > res) continue;
    upper += it.getZ() > 0.0;
    lower += it.getZ() < 0.0;
  }
  EXPECT_GT(upper, 1000u);
  EXPECT_GT(lower, 1000u);
  EXPECT_LT(occupiedBelow(*without, res), (upper + lower) / 10);  // the feet of walls only

  const auto map_floor = hc::MapSnapshot::create(with_floor);
  const auto map_none = hc::MapSnapshot::create(without);
  int solved_floor = 0, solved_none = 0;
  for (std::uint32_t seed = 1; seed <= 20; ++seed) {
    const hp::PlanResult a = hp::plan(request(map_floor, seed));
    const hp::PlanResult b = hp::plan(request(map_none, seed));
    solved_floor += a.solved;
    solved_none += b.solved;
    if (!a.solved) ADD_FAILURE() << "floor map, seed " << seed << ": " << a.error;
  }
  EXPECT_EQ(solved_floor, solved_none);
  EXPECT_GE(solved_floor, 19);

  hc::MapOptions no_band;
  no_band.floor_band = 0.0;
  const hp::PlanResult stuck = hp::plan(request(hc::MapSnapshot::create(with_floor, no_band), 1));
  EXPECT_FALSE(stuck.solved);
  EXPECT_NE(stuck.error.find("start state is in collision"), std::string::npos) << stuck.error;
}

// Low obstacles standing on a scanned floor: a 3 cm box at 0.02 m and, at 0.05 m, a box that
// reaches one voxel above the floor layer, block a robot standing over them; the same scan
// without them is free there.
TEST(Floor, LowObstaclesOnAScannedFloorBlock) {
  struct Case {
    double res, height;
  };
  for (const Case c : {Case{0.02, 0.03}, Case{0.05, 0.06}}) {
    SCOPED_TRACE("resolution " + std::to_string(c.res) + ", box " + std::to_string(c.height));
    SensorScene room;
    room.res = c.res;
    room.boxes = {aabb(-1.6, -1.6, 0, 1.6, -1.5, 2.5), aabb(-1.6, 1.5, 0, 1.6, 1.6, 2.5),
                  aabb(-1.6, -1.6, 0, -1.5, 1.6, 2.5), aabb(1.5, -1.6, 0, 1.6, 1.6, 2.5)};
    SensorScene with_box = room;
    with_box.boxes.push_back(aabb(0.35, -0.15, 0.0, 0.65, 0.15, c.height));
    const std::vector<Eigen::Vector3d> sensors = {{-0.5, -0.8, 1.2}, {-0.5, 0.8, 1.2}};
    // Looking down only (the box and the floor around it are what matters here).
    const auto map_box = hc::MapSnapshot::create(scan(with_box, sensors, 2, -75, -15));
    const auto map_room = hc::MapSnapshot::create(scan(room, sensors, 2, -75, -15));
    hc::WholeBodyChecker on_box(robot(), map_box), on_room(robot(), map_room);
    const double z = robot()->halfSittingWaistHeight();
    const hm::BodyState over{0.5, 0.0, 0.0, z, {}}, away{-1.0, 0.0, 0.0, z, {}};
    EXPECT_FALSE(on_box.isFree(over));
    EXPECT_TRUE(on_room.isFree(over));
    EXPECT_TRUE(on_box.isFree(away));
    EXPECT_TRUE(on_room.isFree(away));
  }
}

// The same rule for boxes of a scenario: a 3 cm box at 0.02 m blocks, a 1 cm one is floor.
TEST(Floor, ScenarioBoxesOnTheFloor) {
  for (const double h : {0.03, 0.01}) {
    hw::Scenario sc;
    sc.resolution = 0.02;
    hw::Box b;
    b.size = {0.3, 0.3, h};
    b.center = {0.5, 0.0, h / 2};
    sc.obstacles.push_back(b);
    hc::WholeBodyChecker c(robot(), hc::MapSnapshot::create(hw::buildOctree(sc)));
    EXPECT_EQ(c.isFree({0.5, 0.0, 0.0, robot()->halfSittingWaistHeight(), {}}), h < 0.02) << h;
  }
}

TEST(Floor, BandIsValidated) {
  auto tree = std::make_shared<octomap::OcTree>(0.05);
  hc::MapOptions o;
  o.floor_band = std::nan("");
  EXPECT_THROW(hc::MapSnapshot::create(tree, o), hc::CollisionError);
  o.floor_band = 0.8;
  EXPECT_THROW(hc::MapSnapshot::create(tree, o), hc::CollisionError);
  o.floor_band = 0.1;
  EXPECT_DOUBLE_EQ(hc::MapSnapshot::create(tree, o)->floorBand(), 0.1);
  EXPECT_DOUBLE_EQ(hc::MapSnapshot::create(tree)->floorBand(), 0.05);
}
