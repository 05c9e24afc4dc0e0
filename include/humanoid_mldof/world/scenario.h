#pragma once

#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "humanoid_mldof/common/planar_pose.h"
#include "humanoid_mldof/world/world_error.h"

namespace octomap {
class OcTree;
}

namespace humanoid_mldof {
namespace world {

// An obstacle box: full edge lengths, centre in the map frame, rotation about z.
struct Box {
  Eigen::Vector3d size{0, 0, 0};
  Eigen::Vector3d center{0, 0, 0};
  double yaw = 0.0;  // rad
};

// A planar robot pose in the map frame (REP-105 map, z up).
using Pose2D = common::PlanarPose;

// The planning area in the map frame.
struct Bounds {
  double x_min = 0, x_max = 0, y_min = 0, y_max = 0;
  // Closed interval on both axes.
  bool contains(double x, double y) const;
};

// One scenario file (schema in the README, "Scenario files"). Angles are converted from the
// file's degrees to radians at load.
struct Scenario {
  std::string name;
  std::string source_path;  // the YAML it came from
  Bounds bounds;
  double resolution = 0.02;  // m, OctoMap voxel size
  Pose2D start, goal;
  std::vector<Box> obstacles;
  std::string map_path;  // absolute path, empty if none
};

// Reads and validates a scenario YAML (common/yaml_reader.h's policy; every key is required
// except obstacles[i].yaw_deg, default 0, and map, default none). Throws WorldError naming the
// file and key.
Scenario loadScenario(const std::string& yaml_path);
// Same from text: `source_name` appears in error messages, `base_dir` resolves `map`.
Scenario parseScenario(const std::string& yaml_text, const std::string& source_name,
                       const std::string& base_dir);

// The scenario's map: its `map` file (if any) plus its boxes, at `resolution` (<= 0: the
// scenario's own). Boxes are filled solid (every voxel whose centre is inside is occupied).
// A `map` file at a different resolution than requested throws WorldError.
std::shared_ptr<octomap::OcTree> buildOctree(const Scenario& s, double resolution = 0.0);

// Marks every voxel whose centre lies inside `box` (inclusive of the faces) occupied in `tree`.
// Voxels with centre z < 0 are skipped: the floor is not part of the map. Returns the number of
// voxels set.
std::size_t fillBox(octomap::OcTree& tree, const Box& box);

}  // namespace world
}  // namespace humanoid_mldof
