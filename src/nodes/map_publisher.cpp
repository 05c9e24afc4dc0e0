// map_publisher: a map file as a latched OctoMap message, as octomap_server publishes one.
//
// Publishes   octomap_binary (humanoid_mldof/Octomap = octomap_msgs/Octomap's fields and MD5,
//                             latched)
// Parameters  ~map       a .bt / .ot file, or a scenario YAML (its boxes and `map` file)
//             ~frame_id  (map)
//             ~binary    publish the binary occupancy stream (true) or the full one
//             ~map_to_odom [x, y, yaw] [m, m, rad]: published as the static tf frame_id -> odom
//                        (Debian packages no static_transform_publisher); [] for none ([0, 0, 0])
#include <cmath>

#include <ros/ros.h>

#include <octomap/OcTree.h>
#include <tf2_ros/static_transform_broadcaster.h>

#include "humanoid_mldof/Octomap.h"
#include "humanoid_mldof/world/octomap_io.h"
#include "humanoid_mldof/world/scenario.h"

using namespace humanoid_mldof;

namespace {

bool endsWith(const std::string& s, const std::string& tail) {
  return s.size() >= tail.size() && s.compare(s.size() - tail.size(), tail.size(), tail) == 0;
}

}  // namespace

int main(int argc, char** argv) {
  ros::init(argc, argv, "map_publisher");
  ros::NodeHandle nh, pnh("~");
  try {
    const std::string path = pnh.param<std::string>("map", "");
    if (path.empty()) throw std::runtime_error("set ~map (a .bt/.ot file or a scenario YAML)");
    const auto tree = endsWith(path, ".bt") || endsWith(path, ".ot")
                          ? world::readOctreeFile(path)
                          : world::buildOctree(world::loadScenario(path));
    const auto m = world::encodeOctomap(*tree, pnh.param("binary", true));
    humanoid_mldof::Octomap msg;
    msg.header.stamp = ros::Time::now();
    msg.header.frame_id = pnh.param<std::string>("frame_id", "map");
    msg.binary = m.binary;
    msg.id = m.id;
    msg.resolution = m.resolution;
    msg.data = m.data;
    ros::Publisher pub = nh.advertise<humanoid_mldof::Octomap>("octomap_binary", 1, true);
    pub.publish(msg);
    tf2_ros::StaticTransformBroadcaster static_tf;
    std::vector<double> odom{0.0, 0.0, 0.0};
    pnh.getParam("map_to_odom", odom);
    if (odom.size() == 3) {
      geometry_msgs::TransformStamped t;
      t.header.stamp = msg.header.stamp;
      t.header.frame_id = msg.header.frame_id;
      t.child_frame_id = "odom";
      t.transform.translation.x = odom[0];
      t.transform.translation.y = odom[1];
      t.transform.rotation.z = std::sin(odom[2] / 2);
      t.transform.rotation.w = std::cos(odom[2] / 2);
      static_tf.sendTransform(t);
    } else if (!odom.empty()) {
      throw std::runtime_error("~map_to_odom must be [x, y, yaw] or []");
    }
    ROS_INFO("map_publisher: %s: %lu occupied voxels at %.3f m, %zu bytes, frame %s", path.c_str(),
             static_cast<unsigned long>(world::countOccupiedVoxels(*tree)), m.resolution,
             m.data.size(), msg.header.frame_id.c_str());
    ros::spin();
  } catch (const std::exception& e) {
    ROS_FATAL("map_publisher: %s", e.what());
    return 1;
  }
  return 0;
}
