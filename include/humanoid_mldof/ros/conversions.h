// ROS message <-> core type conversions (the only place the two meet, with markers.h).
#pragma once

#include <string>
#include <vector>

#include <topic_tools/shape_shifter.h>

#include "humanoid_mldof/Octomap.h"
#include "humanoid_mldof/WalkCommand.h"
#include "humanoid_mldof/WalkPlan.h"
#include "humanoid_mldof/walking/walk_command.h"
#include "humanoid_mldof/world/octomap_io.h"

namespace humanoid_mldof {
namespace ros_conversions {

/// Throws std::invalid_argument naming the command for an unknown type, a JOINTS command whose
/// joint_names and joint_positions differ in length, or joints on another type. Joint names and
/// values are checked by the walker (planFootsteps).
walking::WalkCommands fromMsg(const std::vector<humanoid_mldof::WalkCommand>& msgs);
std::vector<humanoid_mldof::WalkCommand> toMsg(const walking::WalkCommands& commands);
world::OctomapMessage fromMsg(const humanoid_mldof::Octomap& msg);

/// Accepts a message typed octomap_msgs/Octomap (octomap_server's) or humanoid_mldof/Octomap:
/// both have the same fields, so the same MD5 sum and wire format. Returns false and says why in
/// `error` for any other type or MD5.
bool octomapFromShapeShifter(const topic_tools::ShapeShifter& msg, humanoid_mldof::Octomap& out,
                             std::string& error);

}  // namespace ros_conversions
}  // namespace humanoid_mldof
