#include "humanoid_mldof/world/scenario.h"

#include <cmath>
#include <filesystem>
#include <sstream>

#include <octomap/OcTree.h>
#include <yaml-cpp/yaml.h>

#include "humanoid_mldof/common/angles.h"
#include "humanoid_mldof/common/yaml_reader.h"
#include "humanoid_mldof/world/octomap_io.h"

namespace humanoid_mldof {
namespace world {
namespace {

using common::kDegToRad;
using Reader = common::YamlReader;
// Above this many voxels one box is almost certainly a unit mistake (mm for m, say).
constexpr double kMaxVoxelsPerBox = 5e7;

std::string fmt(double v) {
  std::ostringstream os;
  os << v;
  return os.str();
}

Pose2D readPose(const Reader& r, const YAML::Node& root, const std::string& key) {
  const YAML::Node n = r.required(root, "", key);
  r.checkKeys(n, key, {"x", "y", "theta_deg"});
  Pose2D p;
  p.x = r.number(r.required(n, key, "x"), key + ".x");
  p.y = r.number(r.required(n, key, "y"), key + ".y");
  p.theta = r.number(r.required(n, key, "theta_deg"), key + ".theta_deg") * kDegToRad;
  return p;
}

}  // namespace

bool Bounds::contains(double x, double y) const {
  return x >= x_min && x <= x_max && y >= y_min && y <= y_max;
}

namespace {

Scenario parse(const std::string& yaml_text, const std::string& source_name,
               const std::string& base_dir) {
  const Reader r(source_name);
  const YAML::Node root = r.load(yaml_text, "scenario file");
  r.checkKeys(root, "", {"name", "bounds", "resolution", "start", "goal", "obstacles", "map"});

  Scenario s;
  s.source_path = source_name;
  s.name = r.string(r.required(root, "", "name"), "name");

  const YAML::Node bounds = r.required(root, "", "bounds");
  r.checkKeys(bounds, "bounds", {"x", "y"});
  const auto bx = r.numbers(r.required(bounds, "bounds", "x"), "bounds.x", 2);
  const auto by = r.numbers(r.required(bounds, "bounds", "y"), "bounds.y", 2);
  if (!(bx[0] < bx[1])) r.fail("bounds.x", "expected [min, max] with min < max", bounds["x"]);
  if (!(by[0] < by[1])) r.fail("bounds.y", "expected [min, max] with min < max", bounds["y"]);
  s.bounds = {bx[0], bx[1], by[0], by[1]};

  const YAML::Node res = r.required(root, "", "resolution");
  s.resolution = r.number(res, "resolution");
  if (s.resolution <= 0.0) r.fail("resolution", "must be > 0, got " + fmt(s.resolution), res);
  // OcTree keys are 16 bit per axis: the map spans +-32768 voxels around the origin.
  const double reach = 32768.0 * s.resolution;
  for (double v : {bx[0], bx[1], by[0], by[1]}) {
    if (std::abs(v) >= reach) {
      r.fail("bounds",
             "exceeds the octree's addressable range +-" + fmt(reach) + " m at resolution " +
                 fmt(s.resolution),
             bounds);
    }
  }

  s.start = readPose(r, root, "start");
  s.goal = readPose(r, root, "goal");
  for (const auto& [key, p] :
       {std::pair<std::string, Pose2D>{"start", s.start}, {"goal", s.goal}}) {
    if (!s.bounds.contains(p.x, p.y)) {
      r.fail(key,
             "(" + fmt(p.x) + ", " + fmt(p.y) + ") is outside the bounds x [" + fmt(bx[0]) + ", " +
                 fmt(bx[1]) + "], y [" + fmt(by[0]) + ", " + fmt(by[1]) + "]",
             root[key]);
    }
  }

  const YAML::Node obstacles = r.required(root, "", "obstacles");
  if (!obstacles.IsSequence()) r.fail("obstacles", "expected a list of boxes", obstacles);
  for (std::size_t i = 0; i < obstacles.size(); ++i) {
    const std::string key = "obstacles[" + std::to_string(i) + "]";
    const YAML::Node o = obstacles[i];
    r.checkKeys(o, key, {"size", "center", "yaw_deg"});
    Box b;
    const auto size = r.numbers(r.required(o, key, "size"), key + ".size", 3);
    const auto center = r.numbers(r.required(o, key, "center"), key + ".center", 3);
    for (int k = 0; k < 3; ++k) {
      if (size[k] <= 0.0) {
        r.fail(key + ".size", "every size must be > 0, got " + fmt(size[k]), o["size"]);
      }
    }
    b.size = Eigen::Vector3d(size[0], size[1], size[2]);
    b.center = Eigen::Vector3d(center[0], center[1], center[2]);
    b.yaw = r.number(o, key, "yaw_deg", 0.0) * kDegToRad;
    if (b.center.z() + 0.5 * b.size.z() <= 0.0) {
      r.fail(key, "lies entirely below the floor (z = 0)", o);
    }
    s.obstacles.push_back(b);
  }

  if (const YAML::Node map_node = r.optional(root, "", "map"); map_node.IsDefined()) {
    const std::string map = r.string(map_node, "map");
    std::filesystem::path p(map);
    if (p.is_relative()) p = std::filesystem::path(base_dir) / p;
    p = std::filesystem::absolute(p).lexically_normal();
    std::error_code ec;
    if (!std::filesystem::is_regular_file(p, ec)) {
      r.fail("map", "file '" + map + "' not found (looked for " + p.string() + ")", root["map"]);
    }
    s.map_path = p.string();
  }
  return s;
}

}  // namespace

Scenario parseScenario(const std::string& yaml_text, const std::string& source_name,
                       const std::string& base_dir) {
  return common::rethrowAs<WorldError>([&] { return parse(yaml_text, source_name, base_dir); });
}

Scenario loadScenario(const std::string& yaml_path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(yaml_path, ec)) {
    throw WorldError(yaml_path + ": scenario file not found");
  }
  const std::string text = common::rethrowAs<WorldError>(
      [&] { return common::readTextFile(yaml_path, "scenario file"); });
  const std::filesystem::path abs = std::filesystem::absolute(yaml_path).lexically_normal();
  Scenario s = parseScenario(text, yaml_path, abs.parent_path().string());
  s.source_path = abs.string();
  return s;
}

std::size_t fillBox(octomap::OcTree& tree, const Box& box) {
  const double res = tree.getResolution();
  const Eigen::Vector3d half = 0.5 * box.size;
  const double c = std::cos(box.yaw), s = std::sin(box.yaw);
  const Eigen::Vector3d extent(std::abs(c) * half.x() + std::abs(s) * half.y(),
                               std::abs(s) * half.x() + std::abs(c) * half.y(), half.z());
  // Faces exactly on a voxel centre count as inside; the tolerance absorbs rounding.
  const double eps = 1e-6 * res;
  // Voxel centres are at (i + 0.5) * res, i = key - 32768.
  int lo[3], hi[3];
  for (int k = 0; k < 3; ++k) {
    lo[k] = static_cast<int>(std::ceil((box.center[k] - extent[k] - eps) / res - 0.5));
    hi[k] = static_cast<int>(std::floor((box.center[k] + extent[k] + eps) / res - 0.5));
    if (lo[k] < -32768 || hi[k] > 32767) {
      throw WorldError("box exceeds the octree's addressable range at resolution " + fmt(res));
    }
  }
  lo[2] = std::max(lo[2], 0);  // the floor is not in the map
  const double voxels = double(std::max(0, hi[0] - lo[0] + 1)) * std::max(0, hi[1] - lo[1] + 1) *
                        std::max(0, hi[2] - lo[2] + 1);
  if (voxels > kMaxVoxelsPerBox) {
    throw WorldError("box needs " + fmt(voxels) + " voxels at resolution " + fmt(res) + " (limit " +
                     fmt(kMaxVoxelsPerBox) + ")");
  }
  const float occupied = tree.getClampingThresMaxLog();
  std::size_t count = 0;
  for (int ix = lo[0]; ix <= hi[0]; ++ix) {
    const double dx = (ix + 0.5) * res - box.center.x();
    for (int iy = lo[1]; iy <= hi[1]; ++iy) {
      const double dy = (iy + 0.5) * res - box.center.y();
      // The centre in the box frame (rotated by -yaw).
      if (std::abs(c * dx + s * dy) > half.x() + eps) continue;
      if (std::abs(-s * dx + c * dy) > half.y() + eps) continue;
      for (int iz = lo[2]; iz <= hi[2]; ++iz) {
        const double dz = (iz + 0.5) * res - box.center.z();
        if (std::abs(dz) > half.z() + eps) continue;
        const octomap::OcTreeKey key(static_cast<octomap::key_type>(ix + 32768),
                                     static_cast<octomap::key_type>(iy + 32768),
                                     static_cast<octomap::key_type>(iz + 32768));
        tree.setNodeValue(key, occupied, true);
        ++count;
      }
    }
  }
  return count;
}

std::shared_ptr<octomap::OcTree> buildOctree(const Scenario& s, double resolution) {
  if (std::isnan(resolution) || std::isinf(resolution)) {
    throw WorldError(s.source_path + ": buildOctree: invalid resolution " + fmt(resolution));
  }
  const double res = resolution > 0.0 ? resolution : s.resolution;
  if (!(res > 0.0) || !std::isfinite(res)) {
    throw WorldError(s.source_path + ": invalid resolution " + fmt(res));
  }
  std::shared_ptr<octomap::OcTree> tree;
  if (!s.map_path.empty()) {
    tree = readOctreeFile(s.map_path);
    if (std::abs(tree->getResolution() - res) > 1e-9 * res) {
      throw WorldError(s.source_path + ": map '" + s.map_path + "' has resolution " +
                       fmt(tree->getResolution()) + " m but " + fmt(res) +
                       " m was requested (OctoMap cannot resample)");
    }
  } else {
    tree = std::make_shared<octomap::OcTree>(res);
  }
  for (std::size_t i = 0; i < s.obstacles.size(); ++i) {
    try {
      fillBox(*tree, s.obstacles[i]);
    } catch (const WorldError& e) {
      throw WorldError(s.source_path + ": obstacles[" + std::to_string(i) + "]: " + e.what());
    }
  }
  tree->updateInnerOccupancy();
  tree->prune();
  return tree;
}

}  // namespace world
}  // namespace humanoid_mldof
