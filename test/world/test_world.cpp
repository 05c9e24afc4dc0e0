// Tests of the world module: scenario YAML, box filling, OctoMap files and messages, bad input.
#include <gtest/gtest.h>

#include <unistd.h>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <queue>
#include <random>
#include <sstream>

#include <octomap/ColorOcTree.h>
#include <octomap/OcTree.h>

#include "humanoid_mldof/common/share_directory.h"
#include "humanoid_mldof/world/octomap_io.h"
#include "humanoid_mldof/world/scenario.h"

namespace fs = std::filesystem;
using namespace humanoid_mldof::world;

namespace {

const std::string kScenarioDir = humanoid_mldof::common::shareDirectory() + "/config/scenarios";

// A fresh directory per test process.
fs::path tempDir() {
  static const fs::path dir = [] {
    fs::path d = fs::temp_directory_path() / ("test_world_" + std::to_string(::getpid()));
    fs::create_directories(d);
    return d;
  }();
  return dir;
}

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

void spit(const fs::path& path, const std::string& bytes) {
  std::ofstream out(path, std::ios::binary);
  out << bytes;
}

// Runs `f`, expects a WorldError whose message contains every one of `parts`.
void expectWorldError(const std::function<void()>& f, const std::vector<std::string>& parts) {
  try {
    f();
    ADD_FAILURE() << "no WorldError thrown; expected one mentioning '" << parts.front() << "'";
  } catch (const WorldError& e) {
    for (const auto& p : parts) {
      EXPECT_NE(std::string(e.what()).find(p), std::string::npos)
          << "message '" << e.what() << "' lacks '" << p << "'";
    }
  }
}

// Every leaf as (key, depth, log-odds), for exact tree comparison.
struct Leaf {
  octomap::OcTreeKey key;
  unsigned depth;
  float value;
};
std::vector<Leaf> leaves(const octomap::OcTree& t) {
  std::vector<Leaf> out;
  for (auto it = t.begin_leafs(), end = t.end_leafs(); it != end; ++it) {
    out.push_back({it.getKey(), it.getDepth(), it->getLogOdds()});
  }
  return out;
}

// A tree as a sensor builds it: free rays and occupied end points with probabilistic values,
// not pruned to max-likelihood.
octomap::OcTree sensorTree(double res) {
  octomap::OcTree t(res);
  octomap::Pointcloud cloud;
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  for (int i = 0; i < 300; ++i) cloud.push_back(2.0f + 0.3f * u(rng), u(rng), 0.8f + 0.5f * u(rng));
  t.insertPointCloud(cloud, octomap::point3d(0, 0, 1.0));
  // A second, partial scan so values differ between voxels.
  octomap::Pointcloud half(cloud);
  half.crop(octomap::point3d(0, -2, -2), octomap::point3d(5, 0, 3));
  t.insertPointCloud(half, octomap::point3d(0, 0, 1.0));
  return t;
}

std::string binaryDataOf(const octomap::OcTree& t) {
  std::stringstream s;
  t.writeBinaryData(s);
  return s.str();
}

OctomapMessage messageOf(const std::string& bytes, bool binary, double res) {
  OctomapMessage m;
  m.binary = binary;
  m.resolution = res;
  m.data.assign(bytes.begin(), bytes.end());
  return m;
}

const char* kValidYaml = R"(name: t
bounds: {x: [-5.0, 5.0], y: [-3.0, 3.0]}
resolution: 0.02
start: {x: 0.0, y: 0.0, theta_deg: 0.0}
goal: {x: 3.5, y: 1.0, theta_deg: -90.0}
obstacles:
  - {size: [0.2, 1.0, 0.6], center: [1.0, 0.0, 0.3]}
  - {size: [0.2, 6.0, 0.2], center: [2.0, 0.0, 1.5], yaw_deg: 0.0}
)";

Scenario parse(const std::string& text) { return parseScenario(text, "test.yaml", "/tmp"); }

// Replaces the first occurrence of `from` in kValidYaml.
std::string validWith(const std::string& from, const std::string& to) {
  std::string s = kValidYaml;
  const auto pos = s.find(from);
  EXPECT_NE(pos, std::string::npos) << from;
  return s.replace(pos, from.size(), to);
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// Scenario files

TEST(Scenario, PaperTable1IsTableI) {
  const Scenario s = loadScenario(kScenarioDir + "/paper_table1.yaml");
  EXPECT_EQ(s.name, "paper_table1");
  EXPECT_TRUE(fs::path(s.source_path).is_absolute());
  EXPECT_DOUBLE_EQ(s.bounds.x_min, -5.0);
  EXPECT_DOUBLE_EQ(s.bounds.x_max, 5.0);
  EXPECT_DOUBLE_EQ(s.bounds.y_min, -3.0);
  EXPECT_DOUBLE_EQ(s.bounds.y_max, 3.0);
  EXPECT_DOUBLE_EQ(s.resolution, 0.02);
  EXPECT_DOUBLE_EQ(s.start.x, 0.0);
  EXPECT_DOUBLE_EQ(s.start.theta, 0.0);
  EXPECT_DOUBLE_EQ(s.goal.x, 3.5);
  EXPECT_DOUBLE_EQ(s.goal.y, 1.0);
  EXPECT_NEAR(s.goal.theta, -M_PI / 2, 1e-12);  // degrees in the file, radians inside
  ASSERT_EQ(s.obstacles.size(), 2u);
  EXPECT_TRUE(s.obstacles[0].size.isApprox(Eigen::Vector3d(0.2, 1.0, 0.6)));
  EXPECT_TRUE(s.obstacles[0].center.isApprox(Eigen::Vector3d(1.0, 0.0, 0.3)));
  EXPECT_TRUE(s.obstacles[1].size.isApprox(Eigen::Vector3d(0.2, 6.0, 0.2)));
  EXPECT_TRUE(s.obstacles[1].center.isApprox(Eigen::Vector3d(2.0, 0.0, 1.5)));
  EXPECT_TRUE(s.map_path.empty());
}

TEST(Scenario, BoundsContainsIsClosed) {
  Bounds b{-1, 2, -3, 4};
  EXPECT_TRUE(b.contains(-1, -3));
  EXPECT_TRUE(b.contains(2, 4));
  EXPECT_TRUE(b.contains(0.5, 0));
  EXPECT_FALSE(b.contains(2.0001, 0));
  EXPECT_FALSE(b.contains(0, -3.0001));
}

TEST(Scenario, YawIsConvertedToRadians) {
  const Scenario s = parse(validWith("yaw_deg: 0.0", "yaw_deg: 30.0"));
  EXPECT_NEAR(s.obstacles[1].yaw, M_PI / 6, 1e-12);
  EXPECT_DOUBLE_EQ(s.obstacles[0].yaw, 0.0);  // optional, absent
}

namespace {

// 2D solvability check for the shipped scenarios: is there a 4-connected path on a 0.05 m grid
// for a disk of `radius` (the robot's footprint) from start to goal, avoiding every obstacle that
// reaches below `head_top` (those the robot can neither pass under nor step over)?
bool footprintPathExists(const Scenario& s, double radius, double head_top) {
  const double step = 0.05;
  const int nx = static_cast<int>(std::floor((s.bounds.x_max - s.bounds.x_min) / step)) + 1;
  const int ny = static_cast<int>(std::floor((s.bounds.y_max - s.bounds.y_min) / step)) + 1;
  auto freeAt = [&](double x, double y) {
    for (const Box& b : s.obstacles) {
      if (b.center.z() - 0.5 * b.size.z() >= head_top) continue;
      const double dx = x - b.center.x(), dy = y - b.center.y();
      const double c = std::cos(b.yaw), sn = std::sin(b.yaw);
      const double lx = std::max(0.0, std::abs(c * dx + sn * dy) - 0.5 * b.size.x());
      const double ly = std::max(0.0, std::abs(-sn * dx + c * dy) - 0.5 * b.size.y());
      if (std::hypot(lx, ly) <= radius) return false;
    }
    return true;
  };
  auto cell = [&](double v, double lo) { return static_cast<int>(std::lround((v - lo) / step)); };
  const int sx = cell(s.start.x, s.bounds.x_min), sy = cell(s.start.y, s.bounds.y_min);
  const int gx = cell(s.goal.x, s.bounds.x_min), gy = cell(s.goal.y, s.bounds.y_min);
  std::vector<char> seen(nx * ny, 0);
  std::queue<std::pair<int, int>> open;
  auto push = [&](int i, int j) {
    if (i < 0 || j < 0 || i >= nx || j >= ny || seen[i * ny + j]) return;
    seen[i * ny + j] = 1;
    if (freeAt(s.bounds.x_min + i * step, s.bounds.y_min + j * step)) open.push({i, j});
  };
  push(sx, sy);
  while (!open.empty()) {
    const auto [i, j] = open.front();
    open.pop();
    if (i == gx && j == gy) return true;
    push(i + 1, j);
    push(i - 1, j);
    push(i, j + 1);
    push(i, j - 1);
  }
  return false;
}

// The robot model's figures these scenarios are designed around (urdf/hrp2_class.urdf): about
// 0.67 m wide at the hands in half-sitting, head top = waist + 0.89 m.
constexpr double kFootprintRadius = 0.40;
// Scenes passed sideways: the robot's half depth with the soles (about 0.18 m) plus margin.
constexpr double kSidewaysFootprintRadius = 0.25;
constexpr double kHeadTopLowestWaist = 1.25;  // waist 0.36 m
constexpr double kHeadTopHalfSitting = 1.54;  // waist 0.649 m

}  // namespace

TEST(Scenario, ShippedScenariosLoadAndAreSolvable) {
  std::vector<std::string> names;
  for (const auto& entry : fs::directory_iterator(kScenarioDir)) {
    if (entry.path().extension() != ".yaml") continue;
    SCOPED_TRACE(entry.path().string());
    const Scenario s = loadScenario(entry.path().string());
    names.push_back(s.name);
    EXPECT_EQ(s.name, entry.path().stem().string());
    const bool sideways = s.name == "narrow_opening";
    EXPECT_TRUE(footprintPathExists(s, sideways ? kSidewaysFootprintRadius : kFootprintRadius,
                                    kHeadTopLowestWaist));
    const auto tree = buildOctree(s);
    // Start and goal stand clear of every voxel by the footprint radius, floor to head.
    for (const Pose2D& p : {s.start, s.goal}) {
      for (auto it = tree->begin_leafs_bbx(octomap::point3d(p.x - 0.3, p.y - 0.3, 0.0),
                                           octomap::point3d(p.x + 0.3, p.y + 0.3, 1.2));
           it != tree->end_leafs_bbx(); ++it) {
        EXPECT_FALSE(tree->isNodeOccupied(*it)) << "occupied near " << p.x << ", " << p.y;
      }
    }
  }
  std::sort(names.begin(), names.end());
  const std::vector<std::string> required{"cluttered_room", "corridor_beams", "low_beam",
                                          "narrow_gap", "paper_table1"};
  for (const auto& r : required) {
    EXPECT_TRUE(std::binary_search(names.begin(), names.end(), r)) << r;
  }
}

TEST(Scenario, BeamScenariosNeedALoweredWaist) {
  for (const char* name : {"paper_table1", "low_beam", "corridor_beams"}) {
    SCOPED_TRACE(name);
    const Scenario s = loadScenario(kScenarioDir + "/" + name + ".yaml");
    const bool sideways = s.name == "narrow_opening";
    EXPECT_TRUE(footprintPathExists(s, sideways ? kSidewaysFootprintRadius : kFootprintRadius,
                                    kHeadTopLowestWaist));
    EXPECT_FALSE(footprintPathExists(s, kFootprintRadius, kHeadTopHalfSitting));
  }
}

TEST(Scenario, NarrowGapIsNarrow) {
  const Scenario s = loadScenario(kScenarioDir + "/narrow_gap.yaml");
  EXPECT_TRUE(footprintPathExists(s, kFootprintRadius, kHeadTopLowestWaist));
  // Less than 0.1 m more footprint radius and the gap closes.
  EXPECT_FALSE(footprintPathExists(s, kFootprintRadius + 0.1, kHeadTopLowestWaist));
}

// ---------------------------------------------------------------------------------------------
// Box filling

TEST(BoxFill, AxisAlignedBoxCountsAtBothResolutions) {
  Box b;
  b.size = {0.2, 1.0, 0.6};
  b.center = {1.0, 0.0, 0.3};
  for (const auto& [res, expected] : {std::pair<double, std::size_t>{0.02, 10 * 50 * 30},
                                      {0.05, 4 * 20 * 12},
                                      {0.1, 2 * 10 * 6}}) {
    octomap::OcTree t(res);
    EXPECT_EQ(fillBox(t, b), expected) << res;
    EXPECT_EQ(countOccupiedVoxels(t), expected) << res;
  }
}

TEST(BoxFill, VoxelCentreRuleAndFaces) {
  octomap::OcTree t(0.1);
  Box b;
  // x in [0.05, 0.25]: the centres 0.05 (on the face), 0.15 and 0.25 (on the face) are inside.
  b.size = {0.2, 0.1, 0.1};
  b.center = {0.15, 0.05, 0.05};
  EXPECT_EQ(fillBox(t, b), 3u);  // y and z in [0, 0.1]: one centre each
  EXPECT_TRUE(t.isNodeOccupied(t.search(0.25, 0.05, 0.05)));
  EXPECT_EQ(t.search(0.35, 0.05, 0.05), nullptr);
  EXPECT_EQ(t.search(-0.05, 0.05, 0.05), nullptr);
}

TEST(BoxFill, FloorIsNotInTheMap) {
  octomap::OcTree t(0.1);
  Box b;
  b.size = {0.2, 0.2, 0.4};
  b.center = {0.0, 0.0, 0.0};  // z in [-0.2, 0.2]: only the upper half is above the floor
  EXPECT_EQ(fillBox(t, b), 2u * 2u * 2u);
  for (auto it = t.begin_leafs(); it != t.end_leafs(); ++it) EXPECT_GT(it.getZ(), 0.0);
}

TEST(BoxFill, YawedBoxMatchesPointInBoxReference) {
  const double res = 0.02;
  for (double yaw_deg : {30.0, 45.0, -70.0}) {
    SCOPED_TRACE(yaw_deg);
    octomap::OcTree t(res);
    Box b;
    b.size = {0.8, 0.2, 0.3};
    b.center = {0.313, -0.477, 0.41};  // off the voxel grid: no rounding ties on the faces
    b.yaw = yaw_deg * M_PI / 180.0;
    const std::size_t n = fillBox(t, b);
    // Reference: every voxel centre of a generous region, tested in the box frame.
    std::size_t expected = 0;
    const double c = std::cos(b.yaw), s = std::sin(b.yaw);
    for (int i = -100; i < 100; ++i) {
      for (int j = -100; j < 100; ++j) {
        for (int k = 0; k < 60; ++k) {
          const double x = (i + 0.5) * res, y = (j + 0.5) * res, z = (k + 0.5) * res;
          const double dx = x - b.center.x(), dy = y - b.center.y(), dz = z - b.center.z();
          const bool inside = std::abs(c * dx + s * dy) <= 0.4 &&
                              std::abs(-s * dx + c * dy) <= 0.1 && std::abs(dz) <= 0.15;
          const octomap::OcTreeNode* node = t.search(x, y, z);
          const bool occupied = node != nullptr && t.isNodeOccupied(node);
          if (inside) ++expected;
          ASSERT_EQ(occupied, inside) << x << " " << y << " " << z;
        }
      }
    }
    EXPECT_EQ(n, expected);
    // About the box volume (boundary voxels make up the difference).
    EXPECT_NEAR(n * res * res * res, 0.8 * 0.2 * 0.3, 0.15 * 0.8 * 0.2 * 0.3);
  }
}

TEST(BoxFill, PositiveYawTurnsCounterClockwise) {
  octomap::OcTree t(0.02);
  Box b;
  b.size = {0.8, 0.1, 0.1};
  b.center = {0, 0, 0.5};
  b.yaw = M_PI / 6;  // REP-103: positive about +z
  fillBox(t, b);
  const double r = 0.35;
  const auto* on_axis = t.search(r * std::cos(M_PI / 6), r * std::sin(M_PI / 6), 0.5);
  ASSERT_NE(on_axis, nullptr);
  EXPECT_TRUE(t.isNodeOccupied(on_axis));
  EXPECT_EQ(t.search(r * std::cos(M_PI / 6), -r * std::sin(M_PI / 6), 0.5), nullptr);
}

TEST(BoxFill, BuildOctreeUnionOfBoxesAndResolutionOverride) {
  const Scenario s = loadScenario(kScenarioDir + "/paper_table1.yaml");
  const auto t02 = buildOctree(s);
  EXPECT_DOUBLE_EQ(t02->getResolution(), 0.02);
  EXPECT_EQ(countOccupiedVoxels(*t02), 10u * 50u * 30u + 10u * 300u * 10u);
  const auto t05 = buildOctree(s, 0.05);
  EXPECT_DOUBLE_EQ(t05->getResolution(), 0.05);
  EXPECT_EQ(countOccupiedVoxels(*t05), 4u * 20u * 12u + 4u * 120u * 4u);
  // The beam's underside is at 1.4 m: free just below, occupied just above.
  EXPECT_EQ(t02->search(2.0, 2.5, 1.39), nullptr);
  EXPECT_TRUE(t02->isNodeOccupied(t02->search(2.0, 2.5, 1.41)));
  expectWorldError([&] { buildOctree(s, std::nan("")); }, {"paper_table1.yaml", "resolution"});
}

TEST(BoxFill, OccupiedVoxelKeysExpandPrunedLeaves) {
  const Scenario s = loadScenario(kScenarioDir + "/low_beam.yaml");
  const auto t = buildOctree(s);
  EXPECT_LT(t->getNumLeafNodes(), countOccupiedVoxels(*t));  // pruning merged some voxels
  const auto keys = occupiedVoxelKeys(*t);
  ASSERT_EQ(keys.size(), countOccupiedVoxels(*t));
  EXPECT_EQ(keys.size(), 20u * 250u * 10u);
  for (std::size_t i = 0; i < keys.size(); i += 97) {
    const octomap::point3d p = t->keyToCoord(keys[i]);
    EXPECT_GE(p.x(), 1.4f);
    EXPECT_LE(p.x(), 1.8f);
    EXPECT_GE(p.z(), 1.3f);
    EXPECT_LE(p.z(), 1.5f);
    EXPECT_TRUE(t->isNodeOccupied(t->search(keys[i])));
  }
}

// ---------------------------------------------------------------------------------------------
// Files and messages: round trips

TEST(OctomapIo, ScenarioToBtAndOtRoundTrip) {
  for (const char* name : {"paper_table1", "cluttered_room"}) {
    SCOPED_TRACE(name);
    const auto tree = buildOctree(loadScenario(kScenarioDir + "/" + name + ".yaml"));
    const auto expected = occupiedVoxelKeys(*tree);
    ASSERT_FALSE(expected.empty());
    for (const char* ext : {".bt", ".ot"}) {
      const std::string path = (tempDir() / (std::string(name) + ext)).string();
      writeOctreeFile(*tree, path);
      const std::string head = slurp(path).substr(0, 24);
      EXPECT_EQ(head.rfind("# Octomap OcTree", 0), 0u) << head;
      const auto back = readOctreeFile(path);
      EXPECT_DOUBLE_EQ(back->getResolution(), tree->getResolution());
      EXPECT_EQ(occupiedVoxelKeys(*back), expected) << ext;
    }
  }
}

TEST(OctomapIo, ReadsFilesWrittenByOctomapItself) {
  octomap::OcTree t = sensorTree(0.05);
  const std::string bt = (tempDir() / "sensor.bt").string();
  const std::string ot = (tempDir() / "sensor.ot").string();
  ASSERT_TRUE(t.write(ot));  // full: keeps the probabilities
  const auto full = readOctreeFile(ot);
  const auto a = leaves(t), b = leaves(*full);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].key, b[i].key);
    EXPECT_EQ(a[i].depth, b[i].depth);
    EXPECT_EQ(a[i].value, b[i].value);
  }
  ASSERT_TRUE(t.writeBinary(bt));  // max-likelihood, pruned
  const auto binary = readOctreeFile(bt);
  EXPECT_EQ(occupiedVoxelKeys(*binary), occupiedVoxelKeys(t));
  EXPECT_GT(countOccupiedVoxels(t), 100u);
}

TEST(OctomapIo, MessageRoundTripBothEncodings) {
  const auto tree = buildOctree(loadScenario(kScenarioDir + "/corridor_beams.yaml"));
  for (bool binary : {true, false}) {
    SCOPED_TRACE(binary);
    const OctomapMessage m = encodeOctomap(*tree, binary);
    EXPECT_EQ(m.binary, binary);
    EXPECT_EQ(m.id, "OcTree");
    EXPECT_DOUBLE_EQ(m.resolution, 0.02);
    const auto back = decodeOctomap(m);
    EXPECT_EQ(back->size(), tree->size());
    const auto a = leaves(*tree), b = leaves(*back);
    ASSERT_EQ(a.size(), b.size());
    for (std::size_t i = 0; i < a.size(); ++i) {
      ASSERT_EQ(a[i].key, b[i].key);
      ASSERT_EQ(a[i].depth, b[i].depth);
      ASSERT_EQ(a[i].value, b[i].value);  // boxes are at the clamping maximum either way
    }
  }
}

TEST(OctomapIo, DecodesBytesFromOctomapsOwnWriter) {
  // What octomap_server publishes: octomap_msgs::binaryMapToMsg / fullMapToMsg write exactly
  // writeBinaryData / writeData of the tree into the data field.
  const octomap::OcTree t = sensorTree(0.05);
  ASSERT_GT(t.getNumLeafNodes(), 100u);

  const auto binary = decodeOctomap(messageOf(binaryDataOf(t), true, 0.05));
  std::size_t leaves_checked = 0, free_leaves = 0;
  for (auto it = t.begin_leafs(); it != t.end_leafs(); ++it) {
    const auto* node = binary->search(it.getKey(), it.getDepth());
    ASSERT_NE(node, nullptr);
    EXPECT_EQ(binary->isNodeOccupied(node), t.isNodeOccupied(*it));
    if (!t.isNodeOccupied(*it)) ++free_leaves;
    ++leaves_checked;
  }
  EXPECT_EQ(binary->getNumLeafNodes(), t.getNumLeafNodes());
  EXPECT_GT(free_leaves, 0u);

  std::stringstream full_stream;
  t.writeData(full_stream);
  const auto full = decodeOctomap(messageOf(full_stream.str(), false, 0.05));
  const auto a = leaves(t), b = leaves(*full);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].key, b[i].key);
    EXPECT_EQ(a[i].value, b[i].value);  // probabilities survive the full encoding
  }
  EXPECT_EQ(leaves_checked, a.size());
}

TEST(OctomapIo, ScenarioWithMapFileAddsBoxes) {
  // The map: one box written by OctoMap's own writer; the scenario adds another.
  octomap::OcTree base(0.05);
  Box wall;
  wall.size = {0.1, 1.0, 1.0};
  wall.center = {-1.0, 0.0, 0.5};
  fillBox(base, wall);
  base.updateInnerOccupancy();
  const fs::path dir = tempDir() / "with_map";
  fs::create_directories(dir / "maps");
  ASSERT_TRUE(base.writeBinary((dir / "maps" / "base.bt").string()));
  spit(dir / "s.yaml", validWith("resolution: 0.02", "resolution: 0.05") + "map: maps/base.bt\n");
  const Scenario s = loadScenario((dir / "s.yaml").string());
  EXPECT_EQ(s.map_path, fs::absolute(dir / "maps" / "base.bt").lexically_normal().string());
  const auto t = buildOctree(s);
  EXPECT_EQ(countOccupiedVoxels(*t), 2u * 20u * 20u + 4u * 20u * 12u + 4u * 120u * 4u);
  EXPECT_TRUE(t->isNodeOccupied(t->search(-1.0, 0.0, 0.5)));  // from the map
  EXPECT_TRUE(t->isNodeOccupied(t->search(1.0, 0.0, 0.3)));   // from the boxes
  // The map's resolution is its own: asking for another cannot be honoured.
  expectWorldError([&] { buildOctree(s, 0.02); }, {"base.bt", "resolution 0.05", "0.02"});
}

// ---------------------------------------------------------------------------------------------
// Bad input: files

TEST(OctomapIoBadInput, MissingFile) {
  expectWorldError([] { readOctreeFile("/nonexistent/dir/map.bt"); },
                   {"/nonexistent/dir/map.bt", "not found"});
  expectWorldError([] { readOctreeFile(tempDir().string()); }, {"not a regular file"});
}

TEST(OctomapIoBadInput, NotAnOctree) {
  const fs::path p = tempDir() / "not_a_map.bt";
  spit(p, "name: hello\nthis is YAML, not an octree\n");
  expectWorldError([&] { readOctreeFile(p.string()); }, {"not_a_map.bt", "not an OctoMap file"});
  spit(p, "");
  expectWorldError([&] { readOctreeFile(p.string()); }, {"not an OctoMap file"});
}

TEST(OctomapIoBadInput, WrongTreeId) {
  octomap::ColorOcTree color(0.05);
  color.updateNode(octomap::point3d(1, 0, 0.5), true);
  const fs::path p = tempDir() / "color.ot";
  ASSERT_TRUE(color.write(p.string()));
  expectWorldError([&] { readOctreeFile(p.string()); }, {"color.ot", "'ColorOcTree'", "OcTree"});
}

TEST(OctomapIoBadInput, BadResolutionInHeader) {
  const auto tree = buildOctree(loadScenario(kScenarioDir + "/paper_table1.yaml"), 0.05);
  const fs::path good = tempDir() / "good.bt";
  writeOctreeFile(*tree, good.string());
  const std::string bytes = slurp(good.string());
  const auto pos = bytes.find("res 0.05\n");
  ASSERT_NE(pos, std::string::npos);
  for (const char* res : {"res 0\n", "res -0.05\n", "res nan\n", "res abc\n"}) {
    SCOPED_TRACE(res);
    std::string bad = bytes;
    bad.replace(pos, 9, res);
    const fs::path p = tempDir() / "bad_res.bt";
    spit(p, bad);
    expectWorldError([&] { readOctreeFile(p.string()); }, {"bad_res.bt", "res"});
  }
}

TEST(OctomapIoBadInput, EmptyMap) {
  octomap::OcTree empty(0.05);
  const fs::path p = tempDir() / "empty.bt";
  ASSERT_TRUE(empty.writeBinary(p.string()));  // OctoMap writes "size 0" and no data
  expectWorldError([&] { readOctreeFile(p.string()); }, {"empty.bt", "empty map"});
  expectWorldError([&] { writeOctreeFile(empty, (tempDir() / "e.bt").string()); }, {"empty map"});
}

TEST(OctomapIoBadInput, TruncatedAndCorruptedFiles) {
  const auto tree = buildOctree(loadScenario(kScenarioDir + "/low_beam.yaml"), 0.05);
  for (const char* ext : {".bt", ".ot"}) {
    SCOPED_TRACE(ext);
    const fs::path good = tempDir() / (std::string("good") + ext);
    writeOctreeFile(*tree, good.string());
    const std::string bytes = slurp(good.string());
    const fs::path p = tempDir() / (std::string("bad") + ext);
    spit(p, bytes.substr(0, bytes.size() - 3));
    expectWorldError([&] { readOctreeFile(p.string()); }, {"truncated"});
    spit(p, bytes.substr(0, bytes.find("data\n")));
    expectWorldError([&] { readOctreeFile(p.string()); }, {"truncated", "header"});
    spit(p, bytes + "xyz");
    expectWorldError([&] { readOctreeFile(p.string()); }, {"3 trailing bytes"});
    std::string wrong_size = bytes;
    const auto pos = wrong_size.find("size ");
    wrong_size.insert(pos + 5, "1");  // "size 1NNN"
    spit(p, wrong_size);
    expectWorldError([&] { readOctreeFile(p.string()); }, {"header says"});
  }
}

TEST(OctomapIoBadInput, UnknownExtensionOnWrite) {
  octomap::OcTree t(0.1);
  t.updateNode(octomap::point3d(0, 0, 0.5), true);
  expectWorldError([&] { writeOctreeFile(t, (tempDir() / "map.txt").string()); },
                   {"map.txt", "extension"});
  expectWorldError([&] { writeOctreeFile(t, "/nonexistent/dir/map.bt"); },
                   {"/nonexistent/dir/map.bt", "cannot open"});
}

// ---------------------------------------------------------------------------------------------
// Bad input: messages

TEST(OctomapMessageBadInput, WrongIdResolutionAndEmpty) {
  const auto tree = buildOctree(loadScenario(kScenarioDir + "/paper_table1.yaml"), 0.05);
  OctomapMessage m = encodeOctomap(*tree, true);
  m.id = "ColorOcTree";
  expectWorldError([&] { decodeOctomap(m); }, {"id 'ColorOcTree'"});
  m.id = "";
  expectWorldError([&] { decodeOctomap(m); }, {"id ''"});
  m.id = "OcTree";
  for (double res : {0.0, -0.05, std::nan(""), HUGE_VAL}) {
    m.resolution = res;
    expectWorldError([&] { decodeOctomap(m); }, {"resolution"});
  }
  m.resolution = 0.05;
  m.data.clear();
  expectWorldError([&] { decodeOctomap(m); }, {"empty map"});
  m.binary = false;
  expectWorldError([&] { decodeOctomap(m); }, {"full", "empty map"});
}

TEST(OctomapMessageBadInput, TruncatedAndTrailingBytes) {
  const auto tree = buildOctree(loadScenario(kScenarioDir + "/narrow_gap.yaml"), 0.05);
  for (bool binary : {true, false}) {
    SCOPED_TRACE(binary);
    const OctomapMessage good = encodeOctomap(*tree, binary);
    for (std::size_t cut : {std::size_t(1), good.data.size() / 2, good.data.size() - 1}) {
      OctomapMessage m = good;
      m.data.resize(good.data.size() - cut);
      expectWorldError([&] { decodeOctomap(m); }, {"truncated"});
    }
    OctomapMessage m = good;
    m.data.push_back(0);
    expectWorldError([&] { decodeOctomap(m); }, {"1 trailing bytes"});
  }
}

TEST(OctomapMessageBadInput, CorruptedStructures) {
  // Every child "has children" forever: OctoMap alone would recurse past the 16 levels.
  OctomapMessage deep = messageOf(std::string(4096, '\xff'), true, 0.05);
  expectWorldError([&] { decodeOctomap(deep); }, {"deeper than 16 levels"});
  // A child marked "has children" that has none: OctoMap's writer never produces it.
  OctomapMessage hollow = messageOf(std::string("\x03\x00\x00\x00", 4), true, 0.05);
  expectWorldError([&] { decodeOctomap(hollow); }, {"inner node without children"});
  // Full encoding: a chain of 17 single-child nodes is one level too deep.
  std::string chain;
  const float v = 0.5f;
  for (int i = 0; i < 18; ++i) {
    chain.append(reinterpret_cast<const char*>(&v), sizeof v);
    chain.push_back(i < 17 ? '\x01' : '\x00');
  }
  expectWorldError([&] { decodeOctomap(messageOf(chain, false, 0.05)); }, {"deeper than 16"});
  std::string nan_value;
  const float nan = std::nanf("");
  nan_value.append(reinterpret_cast<const char*>(&nan), sizeof nan);
  nan_value.push_back('\x00');
  expectWorldError([&] { decodeOctomap(messageOf(nan_value, false, 0.05)); }, {"non-finite"});
  // A binary stream sent as full and vice versa.
  const auto tree = buildOctree(loadScenario(kScenarioDir + "/paper_table1.yaml"), 0.05);
  OctomapMessage swapped = encodeOctomap(*tree, true);
  swapped.binary = false;
  expectWorldError([&] { decodeOctomap(swapped); }, {"Octomap message (full)"});
}

TEST(OctomapMessageBadInput, RandomCorruptionNeverCrashes) {
  const octomap::OcTree t = sensorTree(0.05);
  std::stringstream full;
  t.writeData(full);
  std::mt19937 rng(42);
  std::size_t rejected = 0, trials = 0;
  for (bool binary : {true, false}) {
    const std::string good = binary ? binaryDataOf(t) : full.str();
    std::uniform_int_distribution<std::size_t> at(0, good.size() - 1);
    std::uniform_int_distribution<int> byte(0, 255);
    for (int trial = 0; trial < 300; ++trial) {
      std::string bad = good;
      const int flips = 1 + trial % 4;
      for (int f = 0; f < flips; ++f) bad[at(rng)] = static_cast<char>(byte(rng));
      if (trial % 3 == 0) bad.resize(at(rng));  // and truncated
      if (bad == good) continue;
      ++trials;
      try {
        const auto tree = decodeOctomap(messageOf(bad, binary, 0.05));
        // Accepted only if it is a well-formed tree that reads back to the same bytes.
        std::stringstream again;
        if (binary) {
          tree->writeBinaryData(again);
        } else {
          tree->writeData(again);
        }
        EXPECT_EQ(again.str(), bad);
      } catch (const WorldError& e) {
        ++rejected;
        EXPECT_NE(std::string(e.what()).find("Octomap message"), std::string::npos);
      }
    }
  }
  // Almost every structural corruption is caught (some flips only swap free/occupied bits or
  // change a probability, which no format check can see).
  EXPECT_GT(rejected, trials / 2);
}

// ---------------------------------------------------------------------------------------------
// Bad input: scenario YAML

TEST(ScenarioBadInput, ValidBaseParses) { EXPECT_NO_THROW(parse(kValidYaml)); }

// `obstacles` is optional (a scenario may be just a `map`); `floor_band` is optional, in metres.
TEST(ScenarioBadInput, OptionalObstaclesAndFloorBand) {
  const std::string text =
      std::string(kValidYaml).substr(0, std::string(kValidYaml).find("obstacles:"));
  const Scenario s = parse(text);
  EXPECT_TRUE(s.obstacles.empty());
  EXPECT_LT(s.floor_band, 0.0);  // default: one voxel of the map
  EXPECT_DOUBLE_EQ(parse(text + "floor_band: 0.03\n").floor_band, 0.03);
  expectWorldError([&] { parse(text + "floor_band: -0.01\n"); }, {"floor_band", "[0, 0.5]"});
  expectWorldError([&] { parse(text + "floor_band: 1.0\n"); }, {"floor_band", "[0, 0.5]"});
  expectWorldError([&] { parse(text + "floor_band: low\n"); }, {"floor_band", "number"});
}

TEST(ScenarioBadInput, MissingKeys) {
  for (const char* key : {"name", "bounds", "resolution", "start", "goal"}) {
    SCOPED_TRACE(key);
    std::string text;
    std::istringstream in(kValidYaml);
    std::string line;
    bool skipping = false;
    while (std::getline(in, line)) {
      if (line.rfind(std::string(key) + ":", 0) == 0) {
        skipping = true;
        continue;
      }
      if (skipping && line.rfind("  ", 0) == 0) continue;
      skipping = false;
      text += line + "\n";
    }
    expectWorldError([&] { parse(text); }, {"test.yaml", std::string(key) + ": missing"});
  }
  expectWorldError([] { parse(validWith(", theta_deg: -90.0", "")); },
                   {"test.yaml", "goal.theta_deg: missing"});
  expectWorldError([] { parse(validWith("bounds: {x: [-5.0, 5.0], ", "bounds: {")); },
                   {"bounds.x: missing"});
  expectWorldError([] { parse(validWith(", center: [1.0, 0.0, 0.3]", "")); },
                   {"obstacles[0].center: missing"});
}

TEST(ScenarioBadInput, WrongTypes) {
  expectWorldError([] { parse(validWith("x: [-5.0, 5.0]", "x: abc")); },
                   {"test.yaml", "bounds.x: expected 2 numbers"});
  expectWorldError([] { parse(validWith("x: [-5.0, 5.0]", "x: [-5.0, five]")); },
                   {"bounds.x[1]: expected a number, got 'five'"});
  expectWorldError([] { parse(validWith("resolution: 0.02", "resolution: fine")); },
                   {"resolution: expected a number, got 'fine'"});
  expectWorldError([] { parse(validWith("resolution: 0.02", "resolution: [0.02]")); },
                   {"resolution: expected a number"});
  expectWorldError([] { parse(validWith("size: [0.2, 6.0, 0.2]", "size: [0.2, 6.0]")); },
                   {"obstacles[1].size: expected 3 numbers"});
  expectWorldError([] { parse(validWith("center: [2.0, 0.0, 1.5]", "center: 2.0")); },
                   {"obstacles[1].center: expected 3 numbers"});
  expectWorldError([] { parse(validWith("start: {x: 0.0,", "start: {x: true,")); },
                   {"start.x: expected a number"});
  expectWorldError([] { parse(validWith("yaw_deg: 0.0", "yaw_deg: .nan")); },
                   {"obstacles[1].yaw_deg: expected a finite number"});
  expectWorldError([] { parse(validWith("name: t", "name: [a, b]")); },
                   {"name: expected a non-empty string"});
  expectWorldError(
      [] {
        parse(validWith("obstacles:\n  - {size: [0.2, 1.0, 0.6], center: [1.0, 0.0, 0.3]}\n  - ",
                        "obstacles: "));
      },
      {"obstacles: expected a list"});
  expectWorldError([] { parse("- just\n- a list\n"); }, {"test.yaml", "expected a mapping"});
  expectWorldError([] { parse(validWith("name: t", "name:")); }, {"name: has no value"});
  expectWorldError([] { parse(""); }, {"test.yaml", "empty scenario file"});
  expectWorldError([] { parse("name: [unclosed\n"); }, {"test.yaml", "YAML syntax error"});
}

TEST(ScenarioBadInput, NegativeOrZeroSizes) {
  expectWorldError([] { parse(validWith("size: [0.2, 6.0, 0.2]", "size: [0.2, -6.0, 0.2]")); },
                   {"test.yaml", "obstacles[1].size", "> 0", "-6"});
  expectWorldError([] { parse(validWith("size: [0.2, 1.0, 0.6]", "size: [0.0, 1.0, 0.6]")); },
                   {"obstacles[0].size", "> 0"});
  expectWorldError([] { parse(validWith("center: [1.0, 0.0, 0.3]", "center: [1.0, 0.0, -0.4]")); },
                   {"obstacles[0]", "below the floor"});
}

TEST(ScenarioBadInput, BadResolution) {
  for (const char* res : {"0", "-0.02", ".nan", ".inf"}) {
    SCOPED_TRACE(res);
    expectWorldError(
        [&] { parse(validWith("resolution: 0.02", std::string("resolution: ") + res)); },
        {"test.yaml", "resolution"});
  }
  // 0.0001 m voxels address only +-3.3 m: the +-5 m bounds do not fit.
  expectWorldError([] { parse(validWith("resolution: 0.02", "resolution: 0.0001")); },
                   {"bounds", "addressable range"});
}

TEST(ScenarioBadInput, StartOrGoalOutsideBounds) {
  expectWorldError([] { parse(validWith("start: {x: 0.0,", "start: {x: 6.0,")); },
                   {"test.yaml", "start", "(6, 0) is outside the bounds"});
  expectWorldError([] { parse(validWith("y: 1.0", "y: -3.5")); },
                   {"goal", "(3.5, -3.5) is outside the bounds"});
  expectWorldError([] { parse(validWith("x: [-5.0, 5.0]", "x: [5.0, -5.0]")); },
                   {"bounds.x", "min < max"});
}

TEST(ScenarioBadInput, UnknownAndDuplicateKeysAreRejected) {
  expectWorldError([] { parse(validWith("obstacles:", "obstacle:")); },
                   {"test.yaml", "obstacle: unknown key"});
  expectWorldError([] { parse(validWith("theta_deg: 0.0", "theta: 0.0")); },
                   {"start.theta: unknown key"});
  expectWorldError([] { parse(validWith("yaw_deg: 0.0", "yaw: 0.0")); },
                   {"obstacles[1].yaw: unknown key", "yaw_deg"});
  expectWorldError([] { parse(validWith("bounds: {x:", "bounds: {z: [0, 1], x:")); },
                   {"bounds.z: unknown key"});
  expectWorldError([] { parse(std::string(kValidYaml) + "resolution: 0.05\n"); },
                   {"resolution: duplicate key"});
}

TEST(ScenarioBadInput, MissingFiles) {
  expectWorldError([] { loadScenario("/nonexistent/scenario.yaml"); },
                   {"/nonexistent/scenario.yaml", "not found"});
  expectWorldError([] { parse(std::string(kValidYaml) + "map: no_such_map.bt\n"); },
                   {"test.yaml", "map", "no_such_map.bt", "not found"});
  // A map that exists but is not an octree fails when the map is built, naming the file.
  const fs::path dir = tempDir() / "bad_map";
  fs::create_directories(dir);
  spit(dir / "junk.bt", "junk\n");
  spit(dir / "s.yaml", std::string(kValidYaml) + "map: junk.bt\n");
  const Scenario s = loadScenario((dir / "s.yaml").string());
  expectWorldError([&] { buildOctree(s); }, {"junk.bt", "not an OctoMap file"});
}

TEST(ScenarioBadInput, ErrorsNameTheLine) {
  expectWorldError([] { parse(validWith("size: [0.2, 6.0, 0.2]", "size: [0.2, 6.0]")); },
                   {"(line 8)"});
}
