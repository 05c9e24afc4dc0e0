// rostest: the node suite as a robot runs it: the walk_to action end to end, error codes,
// cancel while planning, a new goal while walking (continuity), a restarted walker (no replay),
// upper-body JOINTS commands (executed, persisting into the next walk, bad joints rejected).
// The cases run in order in one launch (the robot's pose carries over).
#include <gtest/gtest.h>

#include <actionlib/client/simple_action_client.h>
#include <ros/ros.h>
#include <sensor_msgs/JointState.h>
#include <tf2_msgs/TFMessage.h>
#include <tf2_ros/transform_listener.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <mutex>

#include "humanoid_mldof/ExecuteWalkAction.h"
#include "humanoid_mldof/Octomap.h"
#include "humanoid_mldof/PlanToGoal.h"
#include "humanoid_mldof/WalkState.h"
#include "humanoid_mldof/WalkToAction.h"
#include "humanoid_mldof/model/robot_model.h"
#include "humanoid_mldof/world/octomap_io.h"
#include "humanoid_mldof/world/scenario.h"

using namespace humanoid_mldof;
using Client = actionlib::SimpleActionClient<WalkToAction>;

namespace {

double yawOf(const geometry_msgs::Quaternion& q) {
  return std::atan2(2.0 * (q.w * q.z + q.x * q.y), 1.0 - 2.0 * (q.y * q.y + q.z * q.z));
}

double wrap(double a) { return std::atan2(std::sin(a), std::cos(a)); }

/// Watches joint_states and base_link for jumps: consecutive messages may differ by at most
/// what the URDF velocity limits (base: 1 m/s, 2 rad/s) allow over their stamp difference.
class ContinuityMonitor {
 public:
  explicit ContinuityMonitor(ros::NodeHandle& nh) {
    const auto model = model::RobotModel::loadDefault();
    for (const auto& j : model->joints()) limits_.push_back(j.velocity);
    js_sub_ = nh.subscribe<sensor_msgs::JointState>(
        "joint_states", 2000, [this](const sensor_msgs::JointState::ConstPtr& m) { onJoints(*m); });
    tf_sub_ = nh.subscribe<tf2_msgs::TFMessage>(
        "/tf", 2000, [this](const tf2_msgs::TFMessage::ConstPtr& m) { onTf(*m); });
  }
  void reset() {
    std::lock_guard<std::mutex> lock(mutex_);
    last_js_.reset();
    have_base_ = false;
    violations_ = 0;
    worst_.clear();
    checked_ = 0;
  }
  int violations() {
    std::lock_guard<std::mutex> lock(mutex_);
    return violations_;
  }
  std::string worst() {
    std::lock_guard<std::mutex> lock(mutex_);
    return worst_;
  }
  long checked() {
    std::lock_guard<std::mutex> lock(mutex_);
    return checked_;
  }

 private:
  void onJoints(const sensor_msgs::JointState& m) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (last_js_ && m.position.size() == last_js_->position.size() &&
        m.position.size() == limits_.size()) {
      // A repeated frame at a walk switch has dt ~5 ms; never allow less than one tick.
      const double dt = std::max(0.005, (m.header.stamp - last_js_->header.stamp).toSec());
      for (std::size_t j = 0; j < m.position.size(); ++j) {
        const double step = std::fabs(m.position[j] - last_js_->position[j]);
        if (step > limits_[j] * dt * 1.05 + 1e-6) {
          ++violations_;
          worst_ =
              m.name[j] + " moved " + std::to_string(step) + " rad in " + std::to_string(dt) + " s";
        }
      }
      ++checked_;
    }
    last_js_ = m;
  }
  void onTf(const tf2_msgs::TFMessage& m) {
    std::lock_guard<std::mutex> lock(mutex_);
    for (const auto& t : m.transforms) {
      if (t.child_frame_id != "base_link") continue;
      const double yaw = yawOf(t.transform.rotation);
      if (have_base_) {
        const double dt = std::max(0.005, (t.header.stamp - base_.header.stamp).toSec());
        const double d = std::hypot(t.transform.translation.x - base_.transform.translation.x,
                                    t.transform.translation.y - base_.transform.translation.y);
        const double dyaw = std::fabs(wrap(yaw - yawOf(base_.transform.rotation)));
        if (d > 1.0 * dt + 1e-4 || dyaw > 2.0 * dt + 1e-4) {
          ++violations_;
          worst_ = "base_link jumped " + std::to_string(d) + " m, " + std::to_string(dyaw) +
                   " rad in " + std::to_string(dt) + " s";
        }
      }
      base_ = t;
      have_base_ = true;
    }
  }
  std::mutex mutex_;
  std::vector<double> limits_;
  ros::Subscriber js_sub_, tf_sub_;
  boost::optional<sensor_msgs::JointState> last_js_;
  geometry_msgs::TransformStamped base_;
  bool have_base_ = false;
  int violations_ = 0;
  long checked_ = 0;
  std::string worst_;
};

class Nodes : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    nh_ = new ros::NodeHandle;
    client_ = new Client(*nh_, "planner_node/walk_to", true);
    buffer_ = new tf2_ros::Buffer;
    listener_ = new tf2_ros::TransformListener(*buffer_);
    monitor_ = new ContinuityMonitor(*nh_);
    state_sub_ = new ros::Subscriber(nh_->subscribe<WalkState>(
        "walk_state", 10,
        boost::function<void(const WalkState::ConstPtr&)>([](const WalkState::ConstPtr& s) {
          std::lock_guard<std::mutex> lock(state_mutex_);
          state_ = s;
        })));
  }
  void SetUp() override {
    ASSERT_TRUE(client_->waitForServer(ros::Duration(30.0)));
    ASSERT_TRUE(buffer_->canTransform("odom", "base_link", ros::Time(0), ros::Duration(10.0)));
  }

  static WalkToGoal goal(double x, double y, double theta, bool execute = true) {
    WalkToGoal g;
    g.target_pose.header.frame_id = "odom";
    g.target_pose.pose.position.x = x;
    g.target_pose.pose.position.y = y;
    g.target_pose.pose.orientation.z = std::sin(theta / 2);
    g.target_pose.pose.orientation.w = std::cos(theta / 2);
    g.seed = 3;
    g.time_limit = 5.0;
    g.execute = execute;
    return g;
  }

  static WalkToResult run(const WalkToGoal& g, double timeout = 60.0) {
    client_->sendGoal(g);
    EXPECT_TRUE(client_->waitForResult(ros::Duration(timeout)));
    const auto r = client_->getResult();
    return r ? *r : WalkToResult();
  }

  static void publishMap(const world::Scenario& sc) {
    const auto m = world::encodeOctomap(*world::buildOctree(sc), true);
    humanoid_mldof::Octomap map;
    map.header.frame_id = "odom";
    map.binary = m.binary, map.id = m.id, map.resolution = m.resolution, map.data = m.data;
    static ros::Publisher pub = nh_->advertise<humanoid_mldof::Octomap>("octomap_binary", 1, true);
    pub.publish(map);
    ros::Duration(1.5).sleep();
  }

  static geometry_msgs::TransformStamped base() {
    return buffer_->lookupTransform("odom", "base_link", ros::Time(0));
  }

  static WalkState::ConstPtr state() {
    std::lock_guard<std::mutex> lock(state_mutex_);
    return state_;
  }

  static void expectAt(double x, double y, double theta) {
    ros::Duration(0.1).sleep();
    const auto b = base();
    EXPECT_NEAR(b.transform.translation.x, x, 0.02);
    EXPECT_NEAR(b.transform.translation.y, y, 0.02);
    EXPECT_NEAR(wrap(yawOf(b.transform.rotation) - theta), 0.0, 2.0 * M_PI / 180);
  }

  static ros::NodeHandle* nh_;
  static Client* client_;
  static tf2_ros::Buffer* buffer_;
  static tf2_ros::TransformListener* listener_;
  static ContinuityMonitor* monitor_;
  static ros::Subscriber* state_sub_;
  static std::mutex state_mutex_;
  static WalkState::ConstPtr state_;
};
ros::NodeHandle* Nodes::nh_;
Client* Nodes::client_;
tf2_ros::Buffer* Nodes::buffer_;
tf2_ros::TransformListener* Nodes::listener_;
ContinuityMonitor* Nodes::monitor_;
ros::Subscriber* Nodes::state_sub_;
std::mutex Nodes::state_mutex_;
WalkState::ConstPtr Nodes::state_;

TEST_F(Nodes, BadRequestsGetTheirErrorCodes) {
  struct Case {
    WalkToGoal goal;
    int code;
  };
  std::vector<Case> cases;
  cases.push_back({goal(std::nan(""), 0.0, 0.0, false), WalkToResult::INVALID_GOAL});
  cases.push_back({goal(9.0, 0.0, 0.0, false), WalkToResult::INVALID_GOAL});
  cases.push_back({goal(1.0, 0.0, 0.0, false), WalkToResult::GOAL_IN_COLLISION});  // obstacle 1
  auto g = goal(0.5, 0.0, 0.0, false);
  g.planner = "no-such-planner";
  cases.push_back({g, WalkToResult::INVALID_REQUEST});
  g = goal(0.5, 0.0, 0.0, false);
  g.target_pose.header.frame_id = "nowhere";
  cases.push_back({g, WalkToResult::INVALID_GOAL});
  g = goal(0.5, 0.0, 0.0, false);
  g.time_limit = -0.0 - 1.0;  // <= 0: the node's default, a valid request
  cases.push_back({g, WalkToResult::SUCCESS});
  for (const auto& c : cases) {
    const WalkToResult r = run(c.goal);
    EXPECT_EQ(r.error_code, c.code) << r.message;
    EXPECT_FALSE(r.message.empty());
  }
  // The service answers with the same codes.
  ros::ServiceClient srv = nh_->serviceClient<PlanToGoal>("planner_node/plan_to_goal");
  PlanToGoal call;
  call.request.goal.x = 1.0;
  call.request.time_limit = 5.0;
  ASSERT_TRUE(srv.call(call));
  EXPECT_EQ(call.response.error_code, WalkToResult::GOAL_IN_COLLISION) << call.response.error;
  // Nothing of this moved the robot.
  expectAt(0.0, 0.0, 0.0);

  // The walks below run in an open map (one box far away): short, direct plans.
  world::Scenario open;
  open.bounds = {-5, 5, -3, 3};
  world::Box box;
  box.size = {0.2, 0.2, 0.2};
  box.center = {4.5, 2.5, 0.1};
  open.obstacles.push_back(box);
  publishMap(open);
}

TEST_F(Nodes, WalkToGoalWithFeedback) {
  monitor_->reset();
  std::atomic<int> planning{0}, walking{0};
  std::atomic<double> first_step{-1.0};
  const auto t0 = std::chrono::steady_clock::now();
  client_->sendGoal(goal(0.4, -0.2, -0.3), {}, {}, [&](const WalkToFeedbackConstPtr& f) {
    if (f->phase == f->PLANNING) ++planning;
    if (f->phase == f->WALKING) {
      ++walking;
      if (f->step > 0 && first_step < 0)
        first_step = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    }
  });
  ASSERT_TRUE(client_->waitForResult(ros::Duration(60.0)));
  const auto r = client_->getResult();
  EXPECT_EQ(r->error_code, WalkToResult::SUCCESS) << r->message;
  EXPECT_GT(walking.load(), 0);
  EXPECT_GT(r->steps, 0);
  EXPECT_GT(r->walk_duration, 0.0);
  EXPECT_GT(r->nodes, 0);
  EXPECT_NEAR(r->final_pose.x, 0.4, 0.02);
  expectAt(0.4, -0.2, -0.3);
  EXPECT_EQ(monitor_->violations(), 0) << monitor_->worst();
  EXPECT_GT(monitor_->checked(), 100);
  ROS_INFO("nodes_tester: goal -> first step %.2f s, planning feedback %d, walking feedback %d",
           first_step.load(), planning.load(), walking.load());
}

TEST_F(Nodes, NewGoalWhileWalkingTakesOverContinuously) {
  monitor_->reset();
  client_->sendGoal(goal(2.2, -0.6, 0.0));  // a long walk
  // Wait until the first walk is under way, then send the next goal (preempts the first goal).
  for (int i = 0; i < 300; ++i) {
    const auto s = state();
    if (s && s->state == s->WALKING && s->step > 0) break;
    ros::Duration(0.05).sleep();
  }
  const auto s = state();
  ASSERT_TRUE(s && s->state == s->WALKING);
  const double x_then = base().transform.translation.x;
  // Track how far the robot goes meanwhile and when the new walk's first footstep lands.
  std::atomic<double> max_x{x_then};
  std::atomic<double> first_step{-1.0};
  const auto t0 = std::chrono::steady_clock::now();
  // A goal beside the robot: the furthest it gets forward is where it took over.
  client_->sendGoal(goal(0.6, 0.3, 0.3), {}, {}, [&](const WalkToFeedbackConstPtr& f) {
    if (f->phase == f->WALKING && f->step > 0 && first_step < 0)
      first_step = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const double x = base().transform.translation.x;
    if (x > max_x) max_x = x;
  });
  ASSERT_TRUE(client_->waitForResult(ros::Duration(90.0)));
  const auto r = client_->getResult();
  EXPECT_EQ(r->error_code, WalkToResult::SUCCESS) << r->message;
  expectAt(0.6, 0.3, 0.3);
  // It took over within a few steps (the first walk would have gone on to x = 2.2): the foot in
  // the air, at most one more step and a closing step, about 0.15 m each.
  EXPECT_LT(max_x.load(), x_then + 0.5);
  EXPECT_GT(first_step.load(), 0.0);
  EXPECT_LT(first_step.load(), 6.0);
  EXPECT_EQ(monitor_->violations(), 0) << monitor_->worst();
  EXPECT_GT(monitor_->checked(), 100);
  ROS_INFO(
      "nodes_tester: new goal while walking -> its first step %.2f s later, %ld frames "
      "checked for jumps",
      first_step.load(), monitor_->checked());
}

TEST_F(Nodes, CancelWhileWalkingStopsAtTheNextDoubleSupport) {
  monitor_->reset();
  client_->sendGoal(goal(3.0, -0.5, 0.0));  // a long walk
  WalkState::ConstPtr s;
  for (int i = 0; i < 300; ++i) {
    s = state();
    if (s && s->state == s->WALKING && s->step > 1) break;
    ros::Duration(0.05).sleep();
  }
  ASSERT_TRUE(s && s->state == s->WALKING);
  const int planned = s->steps;
  const int landed = s->step;
  const auto t0 = ros::WallTime::now();
  client_->cancelGoal();
  ASSERT_TRUE(client_->waitForResult(ros::Duration(10.0)));
  const double answered = (ros::WallTime::now() - t0).toSec();
  const auto r = client_->getResult();
  EXPECT_EQ(r->error_code, WalkToResult::PREEMPTED) << r->message;
  // It stops (standing, both feet down) at the next double support it can stop balanced at:
  // the foot in the air lands, at most one more step, then a closing step.
  bool standing = false;
  for (int i = 0; i < 200 && !standing; ++i) {
    ros::Duration(0.05).sleep();
    s = state();
    standing = s && s->state == s->STANDING;
  }
  const double stopped = (ros::WallTime::now() - t0).toSec();
  ASSERT_TRUE(standing);
  EXPECT_LT(s->steps, planned) << r->message;
  EXPECT_LE(s->steps - landed, 3) << r->message;
  EXPECT_EQ(s->support, 0);
  // Standing within the steps above, the ZMP centring and the final standing (~5.7 s).
  EXPECT_LT(stopped, 7.0);
  expectAt(r->final_pose.x, r->final_pose.y, r->final_pose.theta);
  EXPECT_EQ(monitor_->violations(), 0) << monitor_->worst();
  ROS_INFO(
      "nodes_tester: cancelled walk: %s (%d of %d steps, %d after the cancel; answered in "
      "%.0f ms, standing %.1f s after it)",
      r->message.c_str(), s->steps, planned, s->steps - landed, answered * 1e3, stopped);
}

TEST_F(Nodes, RestartedWalkerDoesNotReplay) {
  // A latched plan on walk_plan (the service with execute), walked to its end.
  ros::ServiceClient srv = nh_->serviceClient<PlanToGoal>("planner_node/plan_to_goal");
  const auto here = state();
  ASSERT_TRUE(here);
  const double x = here->stop_pose.x + 0.3, y = here->stop_pose.y;
  PlanToGoal call;
  call.request.goal.x = x;
  call.request.goal.y = y;
  call.request.goal.theta = 0.0;
  call.request.time_limit = 5.0;
  call.request.execute = true;
  ASSERT_TRUE(srv.call(call));
  ASSERT_TRUE(call.response.solved) << call.response.error;
  for (int i = 0; i < 20; ++i) {  // let the walk begin
    const auto s = state();
    if (s && s->state == s->WALKING) break;
    ros::Duration(0.1).sleep();
  }
  for (int i = 0; i < 600; ++i) {
    const auto s = state();
    if (s && s->state == s->STANDING && s->walks_done > 0) break;
    ros::Duration(0.1).sleep();
  }
  expectAt(x, y, 0.0);
  ros::Duration(0.3).sleep();

  // Kill the walker; the launch file respawns it.
  monitor_->reset();
  ASSERT_EQ(std::system("rosnode kill /walking_node > /dev/null"), 0);
  bool restarted = false;
  for (int i = 0; i < 300 && !restarted; ++i) {
    ros::Duration(0.1).sleep();
    const auto s = state();
    restarted = s && s->walks_done == 0;
  }
  ASSERT_TRUE(restarted);
  ros::Duration(2.0).sleep();
  const auto s = state();
  EXPECT_EQ(s->state, s->STANDING);
  EXPECT_NE(s->last_error.find("stamped before"), std::string::npos) << s->last_error;
  expectAt(x, y, 0.0);  // it stands where the robot stopped and did not replay
  EXPECT_EQ(monitor_->violations(), 0) << monitor_->worst();

  // The next goal walks.
  const WalkToResult r = run(goal(x, y - 0.25, 0.0));
  EXPECT_EQ(r.error_code, WalkToResult::SUCCESS) << r.message;
  expectAt(x, y - 0.25, 0.0);
}

TEST_F(Nodes, CancelWhilePlanningAndMapUpdates) {
  // A map that encloses the goal: the planner searches until its time limit.
  world::Scenario sc;
  sc.bounds = {-5, 5, -3, 3};
  sc.resolution = 0.02;
  auto wall = [&](double cx, double cy, double sx, double sy) {
    world::Box b;
    b.size = {sx, sy, 2.0};
    b.center = {cx, cy, 1.0};
    sc.obstacles.push_back(b);
  };
  // 1.5 m inside: the robot's per-kind envelope and sway margins fit at the goal.
  wall(3.5, -2.8, 1.7, 0.1), wall(3.5, -1.2, 1.7, 0.1);
  wall(2.7, -2.0, 0.1, 1.7), wall(4.3, -2.0, 0.1, 1.7);
  publishMap(sc);

  auto g = goal(3.5, -2.0, 0.0, false);
  g.time_limit = 30.0;
  client_->sendGoal(g);
  ros::Duration(0.5).sleep();
  // A service call meanwhile is answered BUSY; a map update does not disturb the running plan.
  ros::ServiceClient srv = nh_->serviceClient<PlanToGoal>("planner_node/plan_to_goal");
  PlanToGoal call;
  call.request.goal.x = 0.5;
  call.request.time_limit = 1.0;
  ASSERT_TRUE(srv.call(call));
  EXPECT_EQ(call.response.error_code, WalkToResult::BUSY) << call.response.error;
  publishMap(sc);  // a map update while planning
  EXPECT_EQ(client_->getState(), actionlib::SimpleClientGoalState::ACTIVE);
  const auto t0 = ros::WallTime::now();
  client_->cancelGoal();
  ASSERT_TRUE(client_->waitForResult(ros::Duration(5.0)));
  const double latency = (ros::WallTime::now() - t0).toSec();
  const auto r = client_->getResult();
  EXPECT_EQ(r->error_code, WalkToResult::PREEMPTED) << r->message;
  EXPECT_LT(latency, 1.0);  // planning stopped, not the 30 s limit (the latency is logged)
  ROS_INFO("nodes_tester: cancel -> PREEMPTED in %.1f ms", latency * 1e3);
  // Still serving: a short timeout now gives TIMEOUT.
  g.time_limit = 0.3;
  const WalkToResult t = run(g);
  EXPECT_EQ(t.error_code, WalkToResult::TIMEOUT) << t.message;
}

TEST_F(Nodes, JointCommandsMoveTheArmsAndPersistIntoTheNextWalk) {
  using Exec = actionlib::SimpleActionClient<ExecuteWalkAction>;
  Exec exec(*nh_, "walking_node/execute", true);
  ASSERT_TRUE(exec.waitForServer(ros::Duration(30.0)));
  std::mutex js_mutex;
  sensor_msgs::JointState last;
  double worst_roll = 0.0;  // |l_shoulder_roll| seen while the arms should stay tucked
  bool watch = false;
  ros::Subscriber js = nh_->subscribe<sensor_msgs::JointState>(
      "joint_states", 100, [&](const sensor_msgs::JointState::ConstPtr& m) {
        std::lock_guard<std::mutex> lock(js_mutex);
        last = *m;
        for (std::size_t j = 0; j < m->name.size(); ++j)
          if (watch && m->name[j] == "l_shoulder_roll_joint")
            worst_roll = std::max(worst_roll, std::fabs(m->position[j]));
      });
  auto position = [&](const std::string& name) {
    std::lock_guard<std::mutex> lock(js_mutex);
    for (std::size_t j = 0; j < last.name.size(); ++j)
      if (last.name[j] == name) return last.position[j];
    return std::nan("");
  };
  auto planFromHere = [&](std::vector<humanoid_mldof::WalkCommand> commands) {
    const auto s = state();
    ExecuteWalkGoal g;
    g.plan.header.frame_id = "odom";
    g.plan.header.stamp = ros::Time::now();
    g.plan.start = s->stop_pose;
    g.plan.start_waist_height = s->stop_waist_height;
    g.plan.commands = std::move(commands);
    return g;
  };
  auto joints = [](std::vector<std::string> names, std::vector<double> values) {
    humanoid_mldof::WalkCommand c;
    c.type = c.JOINTS;
    c.joint_names = std::move(names);
    c.joint_positions = std::move(values);
    return c;
  };
  auto move = [](double dx) {
    humanoid_mldof::WalkCommand c;
    c.type = c.MOVE;
    c.dx = dx;
    return c;
  };
  for (int i = 0; i < 600 && state()->state != WalkState::STANDING; ++i) ros::Duration(0.1).sleep();
  monitor_->reset();

  // Tuck the arms, walk 0.2 m: the walker streams the tucked arms and reports the posture.
  exec.sendGoal(planFromHere(
      {joints({"l_shoulder_roll_joint", "r_shoulder_roll_joint"}, {0.0, 0.0}), move(0.2)}));
  ASSERT_TRUE(exec.waitForResult(ros::Duration(60.0)));
  EXPECT_EQ(exec.getResult()->error_code, ExecuteWalkResult::SUCCESS) << exec.getResult()->message;
  ros::Duration(0.3).sleep();
  EXPECT_EQ(position("l_shoulder_roll_joint"), 0.0);
  EXPECT_EQ(position("r_shoulder_roll_joint"), 0.0);
  const auto s = state();
  bool reported = false;
  ASSERT_EQ(s->stop_joint_names.size(), s->stop_joint_positions.size());
  for (std::size_t j = 0; j < s->stop_joint_names.size(); ++j)
    if (s->stop_joint_names[j] == "l_shoulder_roll_joint") {
      EXPECT_EQ(s->stop_joint_positions[j], 0.0);
      reported = true;
    }
  EXPECT_TRUE(reported);

  // The next walk starts with the arms tucked and keeps them so.
  {
    std::lock_guard<std::mutex> lock(js_mutex);
    watch = true;
  }
  exec.sendGoal(planFromHere({move(0.2)}));
  ASSERT_TRUE(exec.waitForResult(ros::Duration(60.0)));
  EXPECT_EQ(exec.getResult()->error_code, ExecuteWalkResult::SUCCESS) << exec.getResult()->message;
  {
    std::lock_guard<std::mutex> lock(js_mutex);
    watch = false;
    EXPECT_EQ(worst_roll, 0.0);
  }

  // A leg joint, an unknown joint and a target beyond the limits are rejected, naming the joint;
  // nothing moves.
  for (const auto& [name, value] : std::vector<std::pair<std::string, double>>{
           {"l_knee_joint", 0.5}, {"left_wing_joint", 0.1}, {"chest_pitch_joint", 2.0}}) {
    exec.sendGoal(planFromHere({joints({name}, {value})}));
    ASSERT_TRUE(exec.waitForResult(ros::Duration(10.0)));
    EXPECT_EQ(exec.getResult()->error_code, ExecuteWalkResult::REJECTED);
    EXPECT_NE(exec.getResult()->message.find("'" + name + "'"), std::string::npos)
        << exec.getResult()->message;
  }
  // A restarted walker keeps the arms tucked (~standing_joints): no jump in joint_states.
  ros::Duration(0.3).sleep();
  ASSERT_EQ(std::system("rosnode kill /walking_node > /dev/null"), 0);
  bool restarted = false;
  for (int i = 0; i < 300 && !restarted; ++i) {
    ros::Duration(0.1).sleep();
    const auto st = state();
    restarted = st && st->walks_done == 0;
  }
  ASSERT_TRUE(restarted);
  ros::Duration(1.0).sleep();
  EXPECT_NEAR(position("l_shoulder_roll_joint"), 0.0, 1e-9);
  EXPECT_NEAR(position("r_shoulder_roll_joint"), 0.0, 1e-9);
  ASSERT_TRUE(exec.waitForServer(ros::Duration(30.0)));

  // A plan from here starts in the posture the robot has (planner_node reads walk_state's
  // stop_joint_*): its first command brings the tucked arms back to half-sitting, then it walks
  // (back along the way the tucked walks came). The arms end at half-sitting.
  {
    const auto st = state();
    const double th = st->stop_pose.theta;
    const WalkToResult r =
        run(goal(st->stop_pose.x - 0.2 * std::cos(th), st->stop_pose.y - 0.2 * std::sin(th), th));
    EXPECT_EQ(r.error_code, WalkToResult::SUCCESS) << r.message;
    ASSERT_FALSE(r.plan.commands.empty());
    EXPECT_EQ(r.plan.commands[0].type, humanoid_mldof::WalkCommand::JOINTS);
    EXPECT_EQ(r.plan.commands[0].joint_names.size(), 2u);
    ros::Duration(0.3).sleep();
    EXPECT_NEAR(position("l_shoulder_roll_joint"), 10 * M_PI / 180, 1e-9);
    EXPECT_NEAR(position("r_shoulder_roll_joint"), -10 * M_PI / 180, 1e-9);
  }

  EXPECT_EQ(monitor_->violations(), 0) << monitor_->worst();
}

}  // namespace

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "nodes_tester");
  ros::AsyncSpinner spinner(2);
  spinner.start();
  return RUN_ALL_TESTS();
}
