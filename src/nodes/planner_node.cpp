// planner_node: OctoMap in, goals in (action or service), multi-level RRT, walk plan and rviz
// markers out.
//
// Subscribes  octomap_binary  (octomap_msgs/Octomap as octomap_server publishes it, or
//                              humanoid_mldof/Octomap: same fields, same MD5)
//             walk_state      (humanoid_mldof/WalkState, walking_node's)
// Action      ~walk_to        (humanoid_mldof/WalkTo: plan, and walk with `execute` through
//                              walking_node's ~execute action)
// Service     ~plan_to_goal   (humanoid_mldof/PlanToGoal: plan, and publish on walk_plan with
//                              `execute`)
// Publishes   walk_plan       (humanoid_mldof/WalkPlan, latched: the service's executed plans)
//             ~markers        (visualization_msgs/MarkerArray, latched: tree, path, footsteps, map)
// Parameters  ~scenario       scenario YAML: planning bounds, start pose and an initial map ("")
//             ~planner_config planner YAML (the package's config/planner.yaml)
//             ~walking_config walking YAML: footstep markers and the leg envelope's step limits
//             ~floor_band    [m] occupied voxels whose top is this close to the floor are the floor
//                            (the scenario's floor_band, else one voxel)
//             ~planner        default planner (multilevel-connect)
//             ~time_limit     default time limit [s] (1.0)
//             ~frame_id       frame of maps, plans and the robot's pose (odom)
//             ~bounds         [x_min, x_max, y_min, y_max] [m] when no scenario (±5, ±3)
//             ~start_x, ~start_y, ~start_theta [m, m, rad]: the robot's pose when no walker runs
// Robot model: robot_description when set, else the packaged URDF.
//
// Where a plan starts (the robot's pose):
//  - walking_node standing (walk_state STANDING): walk_state.stop_pose, the stance the walker
//    stands in (its tf base_link, the body, sits about 1 cm off it where the whole-body CoM
//    balances; the walker starts every walk exactly at its stance);
//  - walking_node walking: walk_state.stop_pose, where the running walk stops. A new walk_to
//    goal first cancels the running walk_to goal: walking_node stops that walk at its next
//    double support it can stop balanced at (the foot in the air lands, at most one more step,
//    a closing step brings the feet side by side) and publishes that stance as stop_pose before
//    it answers; the new plan starts there, and the walker continues the cut walk with it
//    without standing still. So the plan always starts where the robot will stand, and the
//    takeover comes a step or two after the goal. (plan_to_goal with execute while walking plans
//    from the end of the running walk, and its walk continues that one there.);
//  - no walk_state: tf frame_id -> base_link if some node publishes it, else ~start_* and then the
//    goal of the last plan (planning without a walker).
// The plan starts in the posture the robot has there (walk_state.stop_waist_height and
// stop_joint_*; the last plan's waist or half-sitting without a walker): when it is not the
// nominal one, the plan begins standing with the Waist/Joints commands that bring it back.
// Concurrency: one plan at a time. A new action goal preempts a planning or walking one
// (actionlib's simple-server policy: the old goal ends PREEMPTED, planning stops within a few
// ms); a service call while a plan runs is answered BUSY. Maps arriving meanwhile replace the map
// for the next plan; the running plan keeps its snapshot.
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <mutex>
#include <string>
#include <utility>
#include <vector>

#include <actionlib/client/simple_action_client.h>
#include <actionlib/server/simple_action_server.h>
#include <ros/ros.h>
#include <tf2_ros/transform_listener.h>
#include <topic_tools/shape_shifter.h>

#include "humanoid_mldof/ExecuteWalkAction.h"
#include "humanoid_mldof/PlanToGoal.h"
#include "humanoid_mldof/WalkState.h"
#include "humanoid_mldof/WalkToAction.h"
#include "humanoid_mldof/collision/map_snapshot.h"
#include "humanoid_mldof/ros/conversions.h"
#include "humanoid_mldof/ros/markers.h"
#include "humanoid_mldof/ros/robot_description.h"
#include "humanoid_mldof/walking/footsteps.h"
#include "humanoid_mldof/walking/walking_config.h"
#include "humanoid_mldof/world/scenario.h"

using namespace humanoid_mldof;
using humanoid_mldof::WalkToResult;

namespace {

double yawOf(const geometry_msgs::Quaternion& q) {
  return std::atan2(2.0 * (q.w * q.z + q.x * q.y), 1.0 - 2.0 * (q.y * q.y + q.z * q.z));
}

/// The error code of a planning failure, from the core's message (plan() names the reason).
int errorCode(const planning::PlanResult& r) {
  const std::string& e = r.error;
  auto has = [&](const char* s) { return e.find(s) != std::string::npos; };
  if (r.cancelled) return WalkToResult::PREEMPTED;
  if (has("start state is in collision")) return WalkToResult::START_IN_COLLISION;
  // The robot cannot stand back up to nominal where it is; a posture from walk_state that the
  // model rejects is no usable start.
  if (has("start posture:") && has("collides with the map"))
    return WalkToResult::START_IN_COLLISION;
  if (has("start posture:")) return WalkToResult::NO_START;
  if (has("goal state is in collision")) return WalkToResult::GOAL_IN_COLLISION;
  if (has("goal pose is not finite") || has("goal (")) return WalkToResult::INVALID_GOAL;
  if (has("start pose is not finite") || has("start (")) return WalkToResult::NO_START;
  if (has("unknown planner") || has("time limit must") || has("input set"))
    return WalkToResult::INVALID_REQUEST;
  if (has("within the time limit") || has("Timeout")) return WalkToResult::TIMEOUT;
  return WalkToResult::NO_PATH;
}

struct Start {
  world::Pose2D pose;
  double waist = 0.0;
  std::string source;
  /// Upper-body joints (URDF name, rad) the robot stands with; empty: half-sitting.
  std::vector<std::pair<std::string, double>> joints;
};

/// What one plan produced, for both interfaces.
struct Outcome {
  int code = WalkToResult::SUCCESS;
  std::string message;
  planning::PlanResult result;
  humanoid_mldof::WalkPlan plan;
  int steps = 0;
};

class PlannerNode {
 public:
  PlannerNode()
      : pnh_("~"),
        listener_(tf_),
        server_(
            pnh_, "walk_to",
            [this](const humanoid_mldof::WalkToGoalConstPtr& goal) { onWalkTo(goal); }, false),
        walker_(nh_, "walking_node/execute", true) {
    std::string urdf_source;
    robot_ = ros_conversions::loadRobotModel(nh_, &urdf_source);
    config_ = planning::loadPlannerConfig(
        pnh_.param<std::string>("planner_config", planning::defaultPlannerConfigPath()));
    walking_ = walking::WalkingConfig::load(
        pnh_.param<std::string>("walking_config", walking::WalkingConfig::defaultPath()));
    config_.step_limits = walking_;  // the leg envelope follows the walker's own limits
    planner_ = pnh_.param<std::string>("planner", "multilevel-connect");
    time_limit_ = pnh_.param("time_limit", 1.0);
    frame_ = pnh_.param<std::string>("frame_id", "odom");
    loadScene();

    plan_pub_ = nh_.advertise<humanoid_mldof::WalkPlan>("walk_plan", 1, true);
    marker_pub_ = pnh_.advertise<visualization_msgs::MarkerArray>("markers", 1, true);
    map_sub_ = nh_.subscribe("octomap_binary", 1, &PlannerNode::onMap, this);
    state_sub_ = nh_.subscribe("walk_state", 1, &PlannerNode::onWalkState, this);
    service_ = pnh_.advertiseService("plan_to_goal", &PlannerNode::onPlan, this);
    server_.registerPreemptCallback([this] { cancel_ = true; });
    server_.start();
    if (auto map = maps_.current()) publishMap(*map);
    ROS_INFO("planner_node: ready (%s map, model from %s), planner %s",
             maps_.current() ? "scenario" : "waiting for a", urdf_source.c_str(), planner_.c_str());
  }

 private:
  void loadScene() {
    const std::string path = pnh_.param<std::string>("scenario", "");
    if (!path.empty()) {
      scenario_ = world::loadScenario(path);
      if (scenario_.floor_band >= 0.0) floor_band_ = scenario_.floor_band;
      pnh_.param("floor_band", floor_band_, floor_band_);
      maps_.publish(collision::MapSnapshot::create(world::buildOctree(scenario_), {floor_band_}));
    } else {
      pnh_.param("floor_band", floor_band_, floor_band_);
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
    fallback_ = {scenario_.start, robot_->halfSittingWaistHeight(), "~start", {}};
  }

  void onMap(const topic_tools::ShapeShifter::ConstPtr& msg) {
    humanoid_mldof::Octomap octomap;
    std::string error;
    if (!ros_conversions::octomapFromShapeShifter(*msg, octomap, error)) {
      ROS_ERROR("planner_node: map ignored: %s", error.c_str());
      return;
    }
    try {
      maps_.publish(
          collision::MapSnapshot::create(world::decodeOctomap(ros_conversions::fromMsg(octomap)),
                                         {floor_band_}));
    } catch (const std::exception& e) {
      ROS_ERROR("planner_node: map ignored: %s", e.what());
      return;
    }
    ROS_INFO("planner_node: new map, resolution %.3f m", octomap.resolution);
    publishMap(*maps_.current());
  }

  void onWalkState(const humanoid_mldof::WalkState::ConstPtr& s) {
    std::lock_guard<std::mutex> lock(mutex_);
    walk_state_ = s;
  }

  /// The robot's pose for the next plan (see the rule at the top).
  Start robotStart() {
    humanoid_mldof::WalkState::ConstPtr s;
    Start fallback;
    // Right after a walk goal ended (e.g. cut short), wait for the walker's next state (10 Hz).
    for (int i = 0;; ++i) {
      {
        std::lock_guard<std::mutex> lock(mutex_);
        s = walk_state_;
        fallback = fallback_;
        if (!s || s->header.stamp >= fresh_after_ || i >= 50) break;
      }
      ros::WallDuration(0.01).sleep();
    }
    // The walker's stance pose, standing or where it will stop. (Its tf base_link is the body,
    // a centimetre off the stance where the whole-body CoM balances: tf only without a walker.)
    if (s) {
      Start st{{s->stop_pose.x, s->stop_pose.y, s->stop_pose.theta},
               s->stop_waist_height,
               s->state == s->WALKING ? "where the current walk stops" : "walk_state",
               {}};
      // The posture the walker starts the next walk in: the plan brings it back to nominal.
      for (std::size_t i = 0; i < s->stop_joint_names.size() && i < s->stop_joint_positions.size();
           ++i)
        st.joints.emplace_back(s->stop_joint_names[i], s->stop_joint_positions[i]);
      return st;
    }
    try {
      const auto t = tf_.lookupTransform(frame_, "base_link", ros::Time(0), ros::Duration(0.2));
      const auto& p = t.transform.translation;
      return {{p.x, p.y, yawOf(t.transform.rotation)},
              fallback.waist,
              "tf " + frame_ + " -> base_link",
              fallback.joints};
    } catch (const tf2::TransformException&) {
    }
    return fallback;
  }

  /// The upper-body joints off half-sitting, for the log ("upper body nominal" when none).
  std::string postureText(const std::vector<std::pair<std::string, double>>& joints) const {
    const model::JointVector half = robot_->halfSitting();
    std::string out;
    for (const auto& [name, value] : joints) {
      const int j = robot_->jointIndex(name);
      if (j >= 0 && std::fabs(value - half[j]) <= 1e-6) continue;
      char buf[96];
      std::snprintf(buf, sizeof buf, "%s %.1f deg", name.c_str(), value * 180 / M_PI);
      out += (out.empty() ? "" : ", ") + std::string(buf);
    }
    return out.empty() ? "upper body nominal" : out;
  }

  /// Plans from the robot's pose to `goal` (frame_). `cancel` is polled by the planner.
  Outcome planTo(const world::Pose2D& goal, const std::string& planner, int seed, double time_limit,
                 std::function<bool(std::uint64_t)> cancel) {
    Outcome out;
    planning::PlanRequest request;
    request.map = maps_.current();  // the snapshot this plan reads, whatever arrives meanwhile
    if (!request.map) {
      out.code = WalkToResult::NO_MAP;
      out.message = "no map yet: publish one on octomap_binary or set ~scenario";
      return out;
    }
    const Start start = robotStart();
    {
      std::lock_guard<std::mutex> lock(mutex_);
      request.scenario = scenario_;
    }
    request.scenario.start = start.pose;
    request.scenario.goal = goal;
    request.start_posture = planning::StartPosture{start.waist, start.joints};
    request.robot = robot_;
    request.config = config_;
    request.planner = planner.empty() ? planner_ : planner;
    request.seed = static_cast<std::uint32_t>(seed);
    request.time_limit_s = time_limit > 0 ? time_limit : time_limit_;
    request.keep_trees = true;
    request.cancel = std::move(cancel);
    ROS_INFO(
        "planner_node: planning from (%.2f, %.2f, %.1f deg; waist %.3f m, %s; %s) to (%.2f, "
        "%.2f, %.1f deg) with %s, %.2f s",
        start.pose.x, start.pose.y, start.pose.theta * 180 / M_PI, start.waist,
        postureText(start.joints).c_str(), start.source.c_str(), goal.x, goal.y,
        goal.theta * 180 / M_PI, request.planner.c_str(), request.time_limit_s);
    out.result = planning::plan(request);
    const planning::PlanResult& r = out.result;
    out.plan.header.stamp = ros::Time::now();
    out.plan.header.frame_id = frame_;
    out.plan.start.x = start.pose.x;
    out.plan.start.y = start.pose.y;
    out.plan.start.theta = start.pose.theta;
    out.plan.start_waist_height = start.waist;
    out.plan.commands = ros_conversions::toMsg(r.commands);
    if (!r.solved) {
      out.code = errorCode(r);
      out.message = r.error;
      ROS_WARN("planner_node: not solved: %s", r.error.c_str());
      return out;
    }
    ROS_INFO("planner_node: solved in %.3f s, %lu nodes, %lu collision checks, %zu commands",
             r.time_s, static_cast<unsigned long>(r.nodes),
             static_cast<unsigned long>(r.collision_checks), r.commands.size());
    out.steps = publishPlanMarkers(r, *request.map, start);
    std::lock_guard<std::mutex> lock(mutex_);
    fallback_ = {goal, r.path.empty() ? start.waist : r.path.back().z, "the last plan's goal", {}};
    return out;
  }

  // ---- service -----------------------------------------------------------------------------
  bool onPlan(humanoid_mldof::PlanToGoal::Request& req, humanoid_mldof::PlanToGoal::Response& res) {
    bool expected = false;
    if (!busy_.compare_exchange_strong(expected, true)) {
      res.solved = false;
      res.error_code = WalkToResult::BUSY;
      res.error = "busy: another plan is running";
      ROS_WARN("planner_node: %s", res.error.c_str());
      return true;
    }
    const Outcome out = planTo({req.goal.x, req.goal.y, req.goal.theta}, req.planner, req.seed,
                               req.time_limit, nullptr);
    busy_ = false;
    res.solved = out.code == WalkToResult::SUCCESS;
    res.error_code = out.code;
    res.error = out.message;
    if (!res.solved && out.code == WalkToResult::NO_MAP)
      ROS_WARN("planner_node: %s", res.error.c_str());
    res.plan = out.plan;
    res.planning_time = out.result.time_s;
    res.nodes = static_cast<int>(out.result.nodes);
    res.collision_checks = static_cast<int>(out.result.collision_checks);
    if (res.solved && req.execute) plan_pub_.publish(res.plan);
    return true;
  }

  // ---- action ------------------------------------------------------------------------------
  void onWalkTo(const humanoid_mldof::WalkToGoalConstPtr& goal) {
    cancel_ = false;
    WalkToResult result;
    auto finish = [&](int code, const std::string& message) {
      result.error_code = code;
      result.message = message;
      if (code == WalkToResult::SUCCESS) {
        server_.setSucceeded(result);
      } else {
        ROS_WARN("planner_node: walk_to: %s", message.c_str());
        if (code == WalkToResult::PREEMPTED)
          server_.setPreempted(result, message);
        else
          server_.setAborted(result, message);
      }
    };
    const Start here = robotStart();
    result.final_pose.x = here.pose.x, result.final_pose.y = here.pose.y;
    result.final_pose.theta = here.pose.theta;

    // The goal in frame_ (yaw only).
    world::Pose2D target;
    {
      const auto& p = goal->target_pose;
      const std::string frame = p.header.frame_id.empty() ? frame_ : p.header.frame_id;
      double x = p.pose.position.x, y = p.pose.position.y, yaw = yawOf(p.pose.orientation);
      if (frame != frame_) {
        try {
          const auto t = tf_.lookupTransform(frame_, frame, ros::Time(0), ros::Duration(0.5));
          const double ty = yawOf(t.transform.rotation);
          const double c = std::cos(ty), s = std::sin(ty);
          const double gx = t.transform.translation.x + c * x - s * y;
          const double gy = t.transform.translation.y + s * x + c * y;
          x = gx, y = gy, yaw += ty;
        } catch (const tf2::TransformException& e) {
          return finish(WalkToResult::INVALID_GOAL, "no transform from the goal's frame '" + frame +
                                                        "' to " + frame_ + ": " + e.what());
        }
      }
      target = {x, y, walking::wrapAngle(yaw)};
    }

    bool expected = false;
    if (!busy_.compare_exchange_strong(expected, true))
      return finish(WalkToResult::BUSY, "busy: a plan_to_goal call is planning");
    const auto t0 = std::chrono::steady_clock::now();
    auto last = t0;
    Outcome out =
        planTo(target, goal->planner, goal->seed, goal->time_limit, [&](std::uint64_t nodes) {
          if (cancel_.load(std::memory_order_relaxed)) return true;
          const auto now = std::chrono::steady_clock::now();
          if (now - last > std::chrono::milliseconds(100)) {
            last = now;
            humanoid_mldof::WalkToFeedback fb;
            fb.phase = fb.PLANNING;
            fb.nodes = static_cast<int>(nodes);
            fb.elapsed = std::chrono::duration<double>(now - t0).count();
            server_.publishFeedback(fb);
          }
          return false;
        });
    busy_ = false;
    result.plan = out.plan;
    result.planning_time = out.result.time_s;
    result.nodes = static_cast<int>(out.result.nodes);
    result.collision_checks = static_cast<int>(out.result.collision_checks);
    result.level_switches = static_cast<int>(out.result.level_switches);
    result.steps = out.steps;
    if (out.code != WalkToResult::SUCCESS) return finish(out.code, out.message);
    if (cancel_) return finish(WalkToResult::PREEMPTED, "cancelled after planning");
    if (!goal->execute) return finish(WalkToResult::SUCCESS, "planned (not executed)");

    // Walk it through the walker's action.
    if (!walker_.waitForServer(ros::Duration(2.0)))
      return finish(WalkToResult::WALK_FAILED, "walking_node/execute is not available");
    humanoid_mldof::ExecuteWalkGoal walk;
    walk.plan = out.plan;
    const auto w0 = std::chrono::steady_clock::now();
    walker_.sendGoal(walk, {}, {}, [&](const humanoid_mldof::ExecuteWalkFeedbackConstPtr& f) {
      humanoid_mldof::WalkToFeedback fb;
      fb.phase = fb.WALKING;
      fb.step = f->step;
      fb.steps = f->steps;
      fb.elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - w0).count();
      humanoid_mldof::WalkState::ConstPtr s;
      {
        std::lock_guard<std::mutex> lock(mutex_);
        s = walk_state_;
      }
      if (s)  // from the body now (walk_state.pose), not from the stop pose
        fb.distance_remaining = std::hypot(target.x - s->pose.x, target.y - s->pose.y);
      server_.publishFeedback(fb);
    });
    bool cancelled = false;
    while (ros::ok() && !walker_.waitForResult(ros::Duration(0.05)))
      if (cancel_ && !cancelled) {
        walker_.cancelGoal();  // the walker stops the walk as early as it can
        cancelled = true;
      }
    const auto walked = walker_.getResult();
    walker_.stopTrackingGoal();  // no more callbacks into this frame
    {
      std::lock_guard<std::mutex> lock(mutex_);
      fresh_after_ = ros::Time::now();
    }
    if (!walked) return finish(WalkToResult::WALK_FAILED, "no result from the walker");
    result.final_pose = walked->final_pose;
    result.walk_duration = walked->duration;
    result.steps = walked->steps;
    if (walked->error_code == walked->SUCCESS) return finish(WalkToResult::SUCCESS, "walked");
    if (walked->error_code == walked->PREEMPTED)
      return finish(WalkToResult::PREEMPTED, "walk cancelled: " + walked->message);
    return finish(WalkToResult::WALK_FAILED, "the walker rejected the plan: " + walked->message);
  }

  // ---- markers -----------------------------------------------------------------------------
  void publishMap(const collision::MapSnapshot& map) {
    visualization_msgs::MarkerArray markers;
    markers.markers.push_back(ros_markers::mapMarker(map.octree(), frame_));
    marker_pub_.publish(markers);
  }

  /// Returns the number of footsteps (0 when they cannot be planned).
  int publishPlanMarkers(const planning::PlanResult& result, const collision::MapSnapshot& map,
                         const Start& start) {
    visualization_msgs::MarkerArray markers;
    markers.markers.push_back(ros_markers::deleteAll(frame_));
    markers.markers.push_back(ros_markers::mapMarker(map.octree(), frame_));
    for (auto& m : ros_markers::treeMarkers(result, frame_).markers) markers.markers.push_back(m);
    markers.markers.push_back(ros_markers::pathMarker(result, frame_));
    int steps = 0;
    try {
      const auto plan =
          walking::planFootsteps(result.commands, {start.pose.x, start.pose.y, start.pose.theta},
                                 start.waist, *robot_, walking_);
      steps = static_cast<int>(plan.footsteps.size());
      const auto& leg = robot_->legGeometry(model::Side::Left);
      for (auto& m :
           ros_markers::footstepMarkers(plan, leg.sole_length, leg.sole_width, frame_).markers)
        markers.markers.push_back(m);
    } catch (const std::exception& e) {
      ROS_WARN("planner_node: no footstep markers: %s", e.what());
    }
    marker_pub_.publish(markers);
    return steps;
  }

  ros::NodeHandle nh_, pnh_;
  tf2_ros::Buffer tf_;
  tf2_ros::TransformListener listener_;
  actionlib::SimpleActionServer<humanoid_mldof::WalkToAction> server_;
  actionlib::SimpleActionClient<humanoid_mldof::ExecuteWalkAction> walker_;
  ros::Publisher plan_pub_, marker_pub_;
  ros::Subscriber map_sub_, state_sub_;
  ros::ServiceServer service_;
  // Set once in the constructor, read-only after.
  model::RobotModelConstPtr robot_;
  planning::PlannerConfig config_;
  walking::WalkingConfig walking_;
  std::string planner_, frame_;
  double time_limit_ = 1.0;
  // Occupied voxels this close to the floor are the floor (collision::MapOptions); < 0: one voxel.
  double floor_band_ = -1.0;
  collision::MapStore maps_;  // maps arrive while a plan reads its snapshot (own lock)
  std::atomic<bool> busy_{false}, cancel_{false};

  std::mutex mutex_;  // guards the members below
  world::Scenario scenario_;
  Start fallback_;
  humanoid_mldof::WalkState::ConstPtr walk_state_;
  ros::Time fresh_after_;  // the next plan needs a walk_state stamped after this
};

}  // namespace

int main(int argc, char** argv) {
  ros::init(argc, argv, "planner_node");
  try {
    PlannerNode node;
    // Maps, walk states and service calls on two threads, so a long plan blocks none of them
    // (the action runs on its own thread).
    ros::AsyncSpinner spinner(2);
    spinner.start();
    ros::waitForShutdown();
  } catch (const std::exception& e) {
    ROS_FATAL("planner_node: %s", e.what());
    return 1;
  }
  return 0;
}
