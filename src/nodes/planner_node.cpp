// planner_node: OctoMap in, goal service call in, multi-level RRT, walk plan and rviz markers out.
//
// Subscribes  octomap_binary  (octomap_msgs/Octomap as octomap_server publishes it, or
//                              humanoid_mldof/Octomap: same fields, same MD5)
// Service     ~plan_to_goal   (humanoid_mldof/PlanToGoal)
// Publishes   walk_plan       (humanoid_mldof/WalkPlan, latched)
//             ~markers        (visualization_msgs/MarkerArray, latched: tree, path, footsteps, map)
// Parameters  ~scenario       scenario YAML: planning bounds, start pose and an initial map ("")
//             ~planner_config planner YAML (the package's config/planner.yaml)
//             ~walking_config walking YAML, for the footstep markers (config/walking.yaml)
//             ~planner        default planner (multilevel-connect)
//             ~time_limit     default time limit [s] (1.0)
//             ~frame_id       frame of maps, goals and plans (odom)
//             ~bounds         [x_min, x_max, y_min, y_max] [m] when no scenario (±5, ±3)
//             ~start_x, ~start_y, ~start_theta [m, m, rad]: the robot's pose before the first plan
// The robot's pose for the next plan is the goal of the last solved plan (the walk ends there).
#include <ros/ros.h>
#include <topic_tools/shape_shifter.h>

#include "humanoid_mldof/PlanToGoal.h"
#include "humanoid_mldof/collision/map_snapshot.h"
#include "humanoid_mldof/ros/conversions.h"
#include "humanoid_mldof/ros/markers.h"
#include "humanoid_mldof/walking/footsteps.h"
#include "humanoid_mldof/walking/walking_config.h"
#include "humanoid_mldof/world/scenario.h"

using namespace humanoid_mldof;

namespace {

class PlannerNode {
 public:
  PlannerNode() : pnh_("~") {
    robot_ = model::RobotModel::loadDefault();
    config_ = planning::loadPlannerConfig(
        pnh_.param<std::string>("planner_config", planning::defaultPlannerConfigPath()));
    walking_ = walking::WalkingConfig::load(
        pnh_.param<std::string>("walking_config", walking::WalkingConfig::defaultPath()));
    planner_ = pnh_.param<std::string>("planner", "multilevel-connect");
    time_limit_ = pnh_.param("time_limit", 1.0);
    frame_ = pnh_.param<std::string>("frame_id", "odom");
    loadScene();

    plan_pub_ = nh_.advertise<humanoid_mldof::WalkPlan>("walk_plan", 1, true);
    marker_pub_ = pnh_.advertise<visualization_msgs::MarkerArray>("markers", 1, true);
    map_sub_ = nh_.subscribe("octomap_binary", 1, &PlannerNode::onMap, this);
    service_ = pnh_.advertiseService("plan_to_goal", &PlannerNode::onPlan, this);
    if (auto map = maps_.current()) publishMap(*map);
    ROS_INFO("planner_node: ready (%s map), planner %s, start (%.2f, %.2f, %.1f deg)",
             maps_.current() ? "scenario" : "waiting for a", planner_.c_str(), scenario_.start.x,
             scenario_.start.y, scenario_.start.theta * 180 / M_PI);
  }

 private:
  void loadScene() {
    const std::string path = pnh_.param<std::string>("scenario", "");
    if (!path.empty()) {
      scenario_ = world::loadScenario(path);
      maps_.publish(collision::MapSnapshot::create(world::buildOctree(scenario_)));
    } else {
      std::vector<double> b{-5.0, 5.0, -3.0, 3.0};
      pnh_.getParam("bounds", b);
      if (b.size() != 4 || !(b[0] < b[1]) || !(b[2] < b[3]))
        throw std::runtime_error("~bounds must be [x_min, x_max, y_min, y_max] with min < max");
      scenario_.name = "ros";
      scenario_.bounds = {b[0], b[1], b[2], b[3]};
    }
    pnh_.param("start_x", scenario_.start.x, scenario_.start.x);
    pnh_.param("start_y", scenario_.start.y, scenario_.start.y);
    pnh_.param("start_theta", scenario_.start.theta, scenario_.start.theta);
    waist_ = robot_->halfSittingWaistHeight();
  }

  void onMap(const topic_tools::ShapeShifter::ConstPtr& msg) {
    humanoid_mldof::Octomap octomap;
    std::string error;
    if (!ros_conversions::octomapFromShapeShifter(*msg, octomap, error)) {
      ROS_ERROR("planner_node: map ignored: %s", error.c_str());
      return;
    }
    try {
      maps_.publish(collision::MapSnapshot::create(
          world::decodeOctomap(ros_conversions::fromMsg(octomap))));
    } catch (const std::exception& e) {
      ROS_ERROR("planner_node: map ignored: %s", e.what());
      return;
    }
    ROS_INFO("planner_node: new map, resolution %.3f m", octomap.resolution);
    publishMap(*maps_.current());
  }

  bool onPlan(humanoid_mldof::PlanToGoal::Request& req, humanoid_mldof::PlanToGoal::Response& res) {
    planning::PlanRequest request;
    request.map = maps_.current();  // the snapshot this plan reads, whatever arrives meanwhile
    if (!request.map) {
      res.solved = false;
      res.error = "no map yet: publish one on octomap_binary or set ~scenario";
      ROS_WARN("planner_node: %s", res.error.c_str());
      return true;
    }
    request.scenario = scenario_;
    request.scenario.goal = {req.goal.x, req.goal.y, req.goal.theta};
    request.robot = robot_;
    request.config = config_;
    request.planner = req.planner.empty() ? planner_ : req.planner;
    request.seed = static_cast<std::uint32_t>(req.seed);
    request.time_limit_s = req.time_limit > 0 ? req.time_limit : time_limit_;
    request.keep_trees = true;
    ROS_INFO("planner_node: planning to (%.2f, %.2f, %.1f deg) with %s, %.2f s",
             req.goal.x, req.goal.y, req.goal.theta * 180 / M_PI, request.planner.c_str(),
             request.time_limit_s);
    const planning::PlanResult result = planning::plan(request);

    res.solved = result.solved;
    res.error = result.error;
    res.planning_time = result.time_s;
    res.nodes = static_cast<int>(result.nodes);
    res.collision_checks = static_cast<int>(result.collision_checks);
    res.plan.header.stamp = ros::Time::now();
    res.plan.header.frame_id = frame_;
    res.plan.start.x = scenario_.start.x;
    res.plan.start.y = scenario_.start.y;
    res.plan.start.theta = scenario_.start.theta;
    res.plan.start_waist_height = waist_;
    res.plan.commands = ros_conversions::toMsg(result.commands);
    if (!result.solved) {
      ROS_WARN("planner_node: not solved: %s", result.error.c_str());
      return true;
    }
    ROS_INFO("planner_node: solved in %.3f s, %lu nodes, %lu collision checks, %zu commands",
             result.time_s, static_cast<unsigned long>(result.nodes),
             static_cast<unsigned long>(result.collision_checks), result.commands.size());
    plan_pub_.publish(res.plan);
    publishPlanMarkers(result, *request.map);
    scenario_.start = request.scenario.goal;
    if (!result.path.empty()) waist_ = result.path.back().z;
    return true;
  }

  void publishMap(const collision::MapSnapshot& map) {
    visualization_msgs::MarkerArray markers;
    markers.markers.push_back(ros_markers::mapMarker(map.octree(), frame_));
    marker_pub_.publish(markers);
  }

  void publishPlanMarkers(const planning::PlanResult& result, const collision::MapSnapshot& map) {
    visualization_msgs::MarkerArray markers;
    markers.markers.push_back(ros_markers::deleteAll(frame_));
    markers.markers.push_back(ros_markers::mapMarker(map.octree(), frame_));
    for (auto& m : ros_markers::treeMarkers(result, frame_).markers) markers.markers.push_back(m);
    markers.markers.push_back(ros_markers::pathMarker(result, frame_));
    try {
      const auto& start = scenario_.start;
      const auto steps = walking::planFootsteps(result.commands, {start.x, start.y, start.theta},
                                                waist_, *robot_, walking_);
      const auto& leg = robot_->legGeometry(model::Side::Left);
      for (auto& m : ros_markers::footstepMarkers(steps, leg.sole_length, leg.sole_width, frame_)
                         .markers)
        markers.markers.push_back(m);
    } catch (const std::exception& e) {
      ROS_WARN("planner_node: no footstep markers: %s", e.what());
    }
    marker_pub_.publish(markers);
  }

  ros::NodeHandle nh_, pnh_;
  ros::Publisher plan_pub_, marker_pub_;
  ros::Subscriber map_sub_;
  ros::ServiceServer service_;
  model::RobotModelConstPtr robot_;
  planning::PlannerConfig config_;
  walking::WalkingConfig walking_;
  std::string planner_, frame_;
  double time_limit_ = 1.0;
  world::Scenario scenario_;
  double waist_ = 0.0;
  collision::MapStore maps_;  // maps arrive while a plan reads its snapshot
};

}  // namespace

int main(int argc, char** argv) {
  ros::init(argc, argv, "planner_node");
  try {
    PlannerNode node;
    // Maps arrive on a second thread, so a long plan does not block a new map (snapshots).
    ros::AsyncSpinner spinner(2);
    spinner.start();
    ros::waitForShutdown();
  } catch (const std::exception& e) {
    ROS_FATAL("planner_node: %s", e.what());
    return 1;
  }
  return 0;
}
