#include "humanoid_mldof/ros/markers.h"

#include <algorithm>
#include <map>

#include <octomap/OcTree.h>
#include <ompl/base/PlannerData.h>

#include "humanoid_mldof/planning/multilevel_planner.h"
#include "humanoid_mldof/planning/state_space.h"

namespace humanoid_mldof {
namespace ros_markers {

namespace {

std_msgs::ColorRGBA color(float r, float g, float b, float a = 1.0f) {
  std_msgs::ColorRGBA c;
  c.r = r, c.g = g, c.b = b, c.a = a;
  return c;
}

// Level 0 green (walking only), level 1 orange (waist height too), further levels purple.
std_msgs::ColorRGBA levelColor(int level) {
  static const std_msgs::ColorRGBA colors[] = {color(0.1f, 0.6f, 0.2f), color(1.0f, 0.5f, 0.0f),
                                               color(0.5f, 0.2f, 0.8f), color(0.2f, 0.4f, 0.9f)};
  return colors[std::min(level, 3)];
}

visualization_msgs::Marker base(const std::string& frame, const std::string& ns, int type) {
  visualization_msgs::Marker m;
  m.header.frame_id = frame;
  m.ns = ns;
  m.type = type;
  m.action = visualization_msgs::Marker::ADD;
  m.pose.orientation.w = 1.0;
  m.scale.x = m.scale.y = m.scale.z = 1.0;
  m.color = color(1, 1, 1);
  return m;
}

geometry_msgs::Point point(double x, double y, double z) {
  geometry_msgs::Point p;
  p.x = x, p.y = y, p.z = z;
  return p;
}

}  // namespace

visualization_msgs::MarkerArray treeMarkers(const planning::PlanResult& result,
                                            const std::string& frame) {
  visualization_msgs::MarkerArray out;
  if (!result.planner_object) return out;
  ompl::base::PlannerData data(result.planner_object->getSpaceInformation());
  result.planner_object->getPlannerData(data);
  const auto& space = result.planner_object->context().space;
  const planning::LevelSet& levels = *result.planner_object->context().levels;
  std::map<int, visualization_msgs::Marker> by_level;
  std::vector<unsigned int> edges;
  for (unsigned int i = 0; i < data.numVertices(); ++i) {
    const auto& from = data.getVertex(i);
    const planning::GlobalState a = space->toGlobal(from.getState());
    data.getEdges(i, edges);
    for (unsigned int j : edges) {
      const auto& to = data.getVertex(j);
      const planning::GlobalState b = space->toGlobal(to.getState());
      const int level = to.getTag();
      auto it = by_level.find(level);
      if (it == by_level.end()) {
        const std::string name = level < levels.size() ? levels.level(level).name
                                                       : "level" + std::to_string(level);
        it = by_level.emplace(level, base(frame, "tree/" + name,
                                          visualization_msgs::Marker::LINE_LIST)).first;
        it->second.scale.x = 0.01;
        it->second.color = levelColor(level);
      }
      it->second.points.push_back(point(a[0], a[1], a[3]));
      it->second.points.push_back(point(b[0], b[1], b[3]));
    }
  }
  for (auto& [level, m] : by_level) out.markers.push_back(std::move(m));
  return out;
}

visualization_msgs::Marker pathMarker(const planning::PlanResult& result,
                                      const std::string& frame) {
  auto m = base(frame, "path", visualization_msgs::Marker::LINE_STRIP);
  m.scale.x = 0.03;
  m.color = color(0.1f, 0.1f, 0.9f);
  for (const auto& s : result.path) {
    m.points.push_back(point(s.x, s.y, s.z));
    m.colors.push_back(levelColor(s.level));
  }
  return m;
}

visualization_msgs::MarkerArray footstepMarkers(const walking::FootstepPlan& plan,
                                                double sole_length, double sole_width,
                                                const std::string& frame) {
  visualization_msgs::MarkerArray out;
  int id = 0;
  for (const auto& f : plan.footsteps) {
    auto m = base(frame, "footsteps", visualization_msgs::Marker::CUBE);
    m.id = id++;
    m.pose.position = point(f.to.x, f.to.y, 0.005);
    m.pose.orientation.z = std::sin(0.5 * f.to.yaw);
    m.pose.orientation.w = std::cos(0.5 * f.to.yaw);
    m.scale.x = sole_length, m.scale.y = sole_width, m.scale.z = 0.01;
    m.color = f.swing == model::Side::Left ? color(0.2f, 0.3f, 1.0f, 0.7f)
                                           : color(1.0f, 0.2f, 0.2f, 0.7f);
    out.markers.push_back(m);
  }
  return out;
}

visualization_msgs::Marker mapMarker(const octomap::OcTree& tree, const std::string& frame) {
  auto m = base(frame, "map", visualization_msgs::Marker::CUBE_LIST);
  m.scale.x = m.scale.y = m.scale.z = tree.getResolution();
  double z_max = 0.0;
  for (auto it = tree.begin_leafs(); it != tree.end_leafs(); ++it)
    if (tree.isNodeOccupied(*it)) z_max = std::max(z_max, it.getZ());
  for (auto it = tree.begin_leafs(); it != tree.end_leafs(); ++it) {
    if (!tree.isNodeOccupied(*it)) continue;
    // Leaves coarser than the resolution stand for several voxels: one cube per voxel.
    const double size = it.getSize(), res = tree.getResolution();
    const int n = std::max(1, static_cast<int>(std::lround(size / res)));
    const float shade = static_cast<float>(z_max > 0 ? it.getZ() / z_max : 0.0);
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j)
        for (int k = 0; k < n; ++k) {
          m.points.push_back(point(it.getX() - 0.5 * size + (i + 0.5) * res,
                                   it.getY() - 0.5 * size + (j + 0.5) * res,
                                   it.getZ() - 0.5 * size + (k + 0.5) * res));
          m.colors.push_back(color(0.4f + 0.5f * shade, 0.4f, 0.9f - 0.5f * shade, 0.8f));
        }
  }
  return m;
}

visualization_msgs::Marker deleteAll(const std::string& frame) {
  auto m = base(frame, "", visualization_msgs::Marker::CUBE);
  m.action = visualization_msgs::Marker::DELETEALL;
  return m;
}

}  // namespace ros_markers
}  // namespace humanoid_mldof
