#include "humanoid_mldof/ros/conversions.h"

#include <stdexcept>

#include <ros/serialization.h>

namespace humanoid_mldof {
namespace ros_conversions {

walking::WalkCommands fromMsg(const std::vector<humanoid_mldof::WalkCommand>& msgs) {
  using Msg = humanoid_mldof::WalkCommand;
  walking::WalkCommands out;
  out.reserve(msgs.size());
  for (std::size_t i = 0; i < msgs.size(); ++i) {
    const Msg& m = msgs[i];
    const std::string where = "command " + std::to_string(i);
    if (m.type != Msg::JOINTS && (!m.joint_names.empty() || !m.joint_positions.empty()))
      throw std::invalid_argument(where + ": joint_names/joint_positions are for JOINTS only");
    switch (m.type) {
      case Msg::MOVE:
        out.push_back(walking::WalkCommand::move(m.dx, m.dy, m.dtheta, m.dz));
        break;
      case Msg::WAIST_HEIGHT:
        out.push_back(walking::WalkCommand::waist(m.dz));
        break;
      case Msg::JOINTS: {
        if (m.joint_names.size() != m.joint_positions.size())
          throw std::invalid_argument(
              where + ": " + std::to_string(m.joint_names.size()) + " joint_names but " +
              std::to_string(m.joint_positions.size()) + " joint_positions");
        std::vector<std::pair<std::string, double>> targets;
        for (std::size_t k = 0; k < m.joint_names.size(); ++k)
          targets.emplace_back(m.joint_names[k], m.joint_positions[k]);
        walking::WalkCommand c = walking::WalkCommand::jointTargets(std::move(targets));
        c.dx = m.dx, c.dy = m.dy, c.dtheta = m.dtheta, c.dz = m.dz;  // the walker rejects != 0
        out.push_back(std::move(c));
        break;
      }
      default:
        throw std::invalid_argument(where + ": unknown type " + std::to_string(m.type) +
                                    " (MOVE=0, WAIST_HEIGHT=1, JOINTS=2)");
    }
  }
  return out;
}

std::vector<humanoid_mldof::WalkCommand> toMsg(const walking::WalkCommands& commands) {
  std::vector<humanoid_mldof::WalkCommand> out(commands.size());
  for (std::size_t i = 0; i < commands.size(); ++i) {
    const auto& c = commands[i];
    auto& m = out[i];
    switch (c.type) {
      case walking::WalkCommand::Type::WaistHeight:
        m.type = humanoid_mldof::WalkCommand::WAIST_HEIGHT;
        break;
      case walking::WalkCommand::Type::Joints:
        m.type = humanoid_mldof::WalkCommand::JOINTS;
        break;
      default:
        m.type = humanoid_mldof::WalkCommand::MOVE;
    }
    m.dx = c.dx, m.dy = c.dy, m.dtheta = c.dtheta, m.dz = c.dz;
    for (const auto& [name, value] : c.joints) {
      m.joint_names.push_back(name);
      m.joint_positions.push_back(value);
    }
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
