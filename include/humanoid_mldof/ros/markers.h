// rviz markers of a plan: the explored tree(s), the path, the footsteps, the map.
#pragma once

#include <string>

#include <visualization_msgs/MarkerArray.h>

#include "humanoid_mldof/planning/plan.h"
#include "humanoid_mldof/walking/footsteps.h"

namespace octomap {
class OcTree;
}

namespace humanoid_mldof {
namespace ros_markers {

/// Tree edges as one LINE_LIST per DOF level (ns "tree/<level name>"), at the nodes' waist
/// height so the z level shows as a dip; needs PlanResult::planner_object (keep_trees).
visualization_msgs::MarkerArray treeMarkers(const planning::PlanResult& result,
                                            const std::string& frame);
/// The state path as a LINE_STRIP at waist height (ns "path").
visualization_msgs::Marker pathMarker(const planning::PlanResult& result, const std::string& frame);
/// One flat CUBE per footstep landing, left blue, right red (ns "footsteps").
visualization_msgs::MarkerArray footstepMarkers(const walking::FootstepPlan& plan,
                                                double sole_length, double sole_width,
                                                const std::string& frame);
/// Occupied voxels as one CUBE_LIST coloured by height (ns "map").
visualization_msgs::Marker mapMarker(const octomap::OcTree& tree, const std::string& frame);
/// A DELETEALL marker, sent first so stale markers of an earlier plan go.
visualization_msgs::Marker deleteAll(const std::string& frame);

}  // namespace ros_markers
}  // namespace humanoid_mldof
