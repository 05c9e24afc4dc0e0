#include "humanoid_mldof/ros/conversions.h"

#include <ros/serialization.h>

namespace humanoid_mldof {
namespace ros_conversions {

walking::WalkCommands fromMsg(const std::vector<humanoid_mldof::WalkCommand>& msgs) {
  walking::WalkCommands out;
  out.reserve(msgs.size());
  for (const auto& m : msgs)
    out.push_back(m.type == humanoid_mldof::WalkCommand::WAIST_HEIGHT
                      ? walking::WalkCommand::waist(m.dz)
                      : walking::WalkCommand::move(m.dx, m.dy, m.dtheta));
  return out;
}

std::vector<humanoid_mldof::WalkCommand> toMsg(const walking::WalkCommands& commands) {
  std::vector<humanoid_mldof::WalkCommand> out(commands.size());
  for (std::size_t i = 0; i < commands.size(); ++i) {
    const auto& c = commands[i];
    auto& m = out[i];
    m.type = c.type == walking::WalkCommand::Type::WaistHeight
                 ? humanoid_mldof::WalkCommand::WAIST_HEIGHT
                 : humanoid_mldof::WalkCommand::MOVE;
    m.dx = c.dx, m.dy = c.dy, m.dtheta = c.dtheta, m.dz = c.dz;
  }
  return out;
}

world::OctomapMessage fromMsg(const humanoid_mldof::Octomap& msg) {
  world::OctomapMessage out;
  out.binary = msg.binary;
  out.id = msg.id;
  out.resolution = msg.resolution;
  out.data = msg.data;
  return out;
}

bool octomapFromShapeShifter(const topic_tools::ShapeShifter& msg, humanoid_mldof::Octomap& out,
                             std::string& error) {
  const std::string& type = msg.getDataType();
  const std::string expected_md5 = ros::message_traits::MD5Sum<humanoid_mldof::Octomap>::value();
  if (type != "octomap_msgs/Octomap" && type != "humanoid_mldof/Octomap") {
    error = "map topic carries '" + type + "', expected octomap_msgs/Octomap";
    return false;
  }
  if (msg.getMD5Sum() != expected_md5) {
    error = "map message '" + type + "' has MD5 " + msg.getMD5Sum() + ", expected " + expected_md5;
    return false;
  }
  try {
    std::vector<uint8_t> buffer(msg.size());
    ros::serialization::OStream ostream(buffer.data(), buffer.size());
    msg.write(ostream);
    ros::serialization::IStream istream(buffer.data(), buffer.size());
    ros::serialization::deserialize(istream, out);
  } catch (const std::exception& e) {
    error = std::string("map message could not be deserialized: ") + e.what();
    return false;
  }
  return true;
}

}  // namespace ros_conversions
}  // namespace humanoid_mldof
