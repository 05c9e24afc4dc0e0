#include "humanoid_mldof/ros/robot_description.h"

namespace humanoid_mldof {
namespace ros_conversions {

model::RobotModelConstPtr loadRobotModel(const ros::NodeHandle& nh, std::string* source,
                                         const std::string& param) {
  std::string xml;
  if (nh.getParam(param, xml) && !xml.empty()) {
    const std::string name = nh.resolveName(param);
    if (source) *source = "parameter " + name;
    return model::RobotModel::loadString(xml, name);
  }
  if (source) *source = model::RobotModel::defaultUrdfPath();
  return model::RobotModel::loadDefault();
}

}  // namespace ros_conversions
}  // namespace humanoid_mldof
