// walking_node: the pattern generator. Walk plans in, joint states at 200 Hz out.
//
// Subscribes  walk_plan     (humanoid_mldof/WalkPlan: absolute start, relative commands)
// Publishes   joint_states  (sensor_msgs/JointState, every tick: the 30 joints by URDF name)
//             tf odom -> base_link (the generated base pose)
// Parameters  ~walking_config  walking YAML (the package's config/walking.yaml)
//             ~rate            ticks per second (200 = the generator's 5 ms period)
//             ~odom_frame      (odom)
// Between plans the robot stands: the last frame is repeated. A plan that arrives while walking
// replaces the current walk at its start pose (plans are absolute in odom).
#include <memory>

#include <ros/ros.h>
#include <sensor_msgs/JointState.h>
#include <tf2_ros/transform_broadcaster.h>

#include "humanoid_mldof/WalkPlan.h"
#include "humanoid_mldof/ros/conversions.h"
#include "humanoid_mldof/walking/pattern_generator.h"

using namespace humanoid_mldof;

namespace {

class WalkingNode {
 public:
  WalkingNode() : pnh_("~") {
    robot_ = model::RobotModel::loadDefault();
    const auto config = walking::WalkingConfig::load(
        pnh_.param<std::string>("walking_config", walking::WalkingConfig::defaultPath()));
    generator_ = std::make_unique<walking::PatternGenerator>(robot_, config);
    rate_ = pnh_.param("rate", 1.0 / config.dt);
    odom_ = pnh_.param<std::string>("odom_frame", "odom");
    // Standing at the origin until the first plan.
    setMotion(generator_->walk({}, {0.0, 0.0, 0.0}, robot_->halfSittingWaistHeight()).motion);
    joint_pub_ = nh_.advertise<sensor_msgs::JointState>("joint_states", 10);
    plan_sub_ = nh_.subscribe("walk_plan", 1, &WalkingNode::onPlan, this);
    ROS_INFO("walking_node: ready, streaming joint states at %.0f Hz", rate_);
  }

  void run() {
    ros::Rate rate(rate_);
    sensor_msgs::JointState js;
    geometry_msgs::TransformStamped tf;
    tf.header.frame_id = odom_;
    tf.child_frame_id = "base_link";
    std::shared_ptr<const walking::WalkMotion> motion;
    std::size_t tick = 0;
    while (ros::ok()) {
      auto latest = std::atomic_load(&motion_);
      if (latest != motion) motion = std::move(latest), tick = 0;  // a new walk starts
      const std::size_t i = std::min(tick++, motion->size() - 1);
      const ros::Time now = ros::Time::now();
      js.header.stamp = now;
      js.name = motion->joint_names;
      const auto q = motion->q.col(i), qdot = motion->qdot.col(i);
      js.position.assign(q.data(), q.data() + q.size());
      js.velocity.assign(qdot.data(), qdot.data() + qdot.size());
      joint_pub_.publish(js);
      const Eigen::Isometry3d& base = motion->frames[i].base;
      const Eigen::Quaterniond r(base.linear());
      tf.header.stamp = now;
      tf.transform.translation.x = base.translation().x();
      tf.transform.translation.y = base.translation().y();
      tf.transform.translation.z = base.translation().z();
      tf.transform.rotation.x = r.x(), tf.transform.rotation.y = r.y();
      tf.transform.rotation.z = r.z(), tf.transform.rotation.w = r.w();
      tf_.sendTransform(tf);
      rate.sleep();
    }
  }

 private:
  void onPlan(const humanoid_mldof::WalkPlan::ConstPtr& plan) {
    try {
      const ros::WallTime t0 = ros::WallTime::now();
      auto result = generator_->walk(ros_conversions::fromMsg(plan->commands),
                                     {plan->start.x, plan->start.y, plan->start.theta},
                                     plan->start_waist_height);
      ROS_INFO("walking_node: %zu commands -> %zu steps, %.2f s of walking (generated in %.1f ms)",
               plan->commands.size(), result.plan.footsteps.size(), result.motion.duration(),
               (ros::WallTime::now() - t0).toSec() * 1e3);
      setMotion(std::move(result.motion));
    } catch (const std::exception& e) {
      ROS_ERROR("walking_node: plan rejected, still standing: %s", e.what());
    }
  }

  void setMotion(walking::WalkMotion motion) {
    std::atomic_store(&motion_, std::make_shared<const walking::WalkMotion>(std::move(motion)));
  }

  ros::NodeHandle nh_, pnh_;
  ros::Publisher joint_pub_;
  ros::Subscriber plan_sub_;
  tf2_ros::TransformBroadcaster tf_;
  model::RobotModelConstPtr robot_;
  std::unique_ptr<walking::PatternGenerator> generator_;
  std::shared_ptr<const walking::WalkMotion> motion_;
  double rate_ = 200.0;
  std::string odom_;
};

}  // namespace

int main(int argc, char** argv) {
  ros::init(argc, argv, "walking_node");
  try {
    WalkingNode node;
    ros::AsyncSpinner spinner(1);  // plans are generated off the 200 Hz loop
    spinner.start();
    node.run();
  } catch (const std::exception& e) {
    ROS_FATAL("walking_node: %s", e.what());
    return 1;
  }
  return 0;
}
