// walking_node: the pattern generator. Walk plans in, joint states at 200 Hz out.
//
// Subscribes  walk_plan     (humanoid_mldof/WalkPlan: absolute start, relative commands)
// Action      ~execute      (humanoid_mldof/ExecuteWalk: a WalkPlan; feedback step and time)
// Publishes   joint_states  (sensor_msgs/JointState, every tick: the 30 joints by URDF name)
//             tf odom -> base_link (the generated base pose, every tick)
//             walk_state    (humanoid_mldof/WalkState, latched, 10 Hz and on changes; with the
//                              upper-body posture the next walk starts with)
//             footsteps     (humanoid_mldof/Footsteps, latched: the running walk's)
//             ~footstep_markers (visualization_msgs/MarkerArray, latched: one CUBE per sole)
//             com, zmp_reference, zmp (geometry_msgs/PointStamped, 10 Hz: the whole-body CoM,
//                              the preview controller's ZMP reference, the multibody ZMP)
// Parameters  ~walking_config  walking YAML (the package's config/walking.yaml)
//             ~rate            ticks per second (200 = the generator's 5 ms period)
//             ~odom_frame      (odom)
//             ~start_x, ~start_y, ~start_theta, ~start_waist_height: the standing pose at start
//                              when ~standing_pose is not set [m, m, rad, m]
//             ~standing_pose   [x, y, theta, waist]: written at the end of every walk, read at
//                              start, so a restarted walker stands where the robot stopped
//             ~start_tolerance, ~start_tolerance_yaw, ~start_tolerance_waist [m, rad, m]
//                              (0.02, 0.035, 0.01): how far a plan's start may be from the pose
//                              it must start at
// Robot model: robot_description when set, else the packaged URDF.
//
// Safety rules for plans (topic or action):
//  - a plan on the topic must be stamped at or after this walker's start: a latched plan from an
//    earlier run (or one without a stamp) is rejected, so a restart never replays an old walk
//    (rostopic pub users: `header: auto`);
//  - a plan must start where the robot will stand when what it is doing ends: the current pose
//    when standing, else the stop pose of the running (and queued) walks; otherwise rejected with
//    the reason logged and on walk_state.last_error;
//  - a plan that arrives while walking is queued and starts when the running walk ends (standing,
//    feet together, at that start pose): the stream stays continuous. The planner plans new goals
//    from that stop pose (walk_state.stop_pose).
//  - the upper body persists: a walk starts with the posture the last one left (JOINTS commands
//    set named joints to absolute targets; the rest keep theirs). A restarted walker stands at
//    half-sitting (~standing_pose stores the base and the waist only).
// The 200 Hz loop runs on its own thread on a steady clock with absolute deadlines, and copies
// each frame into preallocated messages (no allocation in our code per tick).
#include <pthread.h>
#include <sched.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <deque>
#include <limits>
#include <memory>
#include <mutex>
#include <thread>

#include <actionlib/server/simple_action_server.h>
#include <geometry_msgs/PointStamped.h>
#include <ros/ros.h>
#include <sensor_msgs/JointState.h>
#include <tf2_msgs/TFMessage.h>
#include <visualization_msgs/MarkerArray.h>

#include "humanoid_mldof/ExecuteWalkAction.h"
#include "humanoid_mldof/Footsteps.h"
#include "humanoid_mldof/WalkPlan.h"
#include "humanoid_mldof/WalkState.h"
#include "humanoid_mldof/ros/conversions.h"
#include "humanoid_mldof/ros/markers.h"
#include "humanoid_mldof/ros/robot_description.h"
#include "humanoid_mldof/walking/multibody_zmp.h"
#include "humanoid_mldof/walking/pattern_generator.h"

using namespace humanoid_mldof;

namespace {

/// One generated walk and what the node reports about it.
struct Walk {
  std::uint64_t id = 0;
  walking::WalkCommands commands;  // what it was generated from
  walking::SolePose start;
  double start_waist = 0.0;
  model::JointVector start_posture;  // the upper body it starts with (the last walk's)
  walking::WalkResult result;
  std::vector<int> touchdown_tick;   // per footstep, for the step counter
  std::vector<Eigen::Vector2d> zmp;  // multibody ZMP per frame
  double min_zmp_margin = 0.0;       // min over frames of the ZMP's margin in the support polygon
  const walking::WalkMotion& motion() const { return result.motion; }
  /// Footsteps completed (landed) by frame `tick`.
  int stepAt(std::size_t tick) const {
    int k = 0;
    while (k < static_cast<int>(touchdown_tick.size()) &&
           touchdown_tick[static_cast<std::size_t>(k)] <= static_cast<int>(tick))
      ++k;
    return k;
  }
};
using WalkPtr = std::shared_ptr<const Walk>;

struct Pose {
  walking::SolePose base;
  double waist = 0.0;
  // All joints (jointNames() order); the upper body persists from walk to walk, the legs'
  // entries are not used.
  model::JointVector posture;
};

class WalkingNode {
 public:
  WalkingNode() : pnh_("~"), server_(pnh_, "execute", false) {
    std::string urdf_source;
    robot_ = ros_conversions::loadRobotModel(nh_, &urdf_source);
    const auto config = walking::WalkingConfig::load(
        pnh_.param<std::string>("walking_config", walking::WalkingConfig::defaultPath()));
    generator_ = std::make_unique<walking::PatternGenerator>(robot_, config);
    rate_ = pnh_.param("rate", 1.0 / config.dt);
    odom_ = pnh_.param<std::string>("odom_frame", "odom");
    tol_xy_ = pnh_.param("start_tolerance", 0.02);
    tol_yaw_ = pnh_.param("start_tolerance_yaw", 0.035);
    tol_waist_ = pnh_.param("start_tolerance_waist", 0.01);
    start_time_ = ros::Time::now();

    Pose initial{{0.0, 0.0, 0.0}, robot_->halfSittingWaistHeight(), generator_->nominalPosture()};
    for (int j = 0; j < static_cast<int>(robot_->numJoints()); ++j)
      if (!isLegJoint(j)) upper_joints_.push_back(j);
    std::vector<double> saved;
    if (pnh_.getParam("standing_pose", saved) && saved.size() == 4) {
      initial.base = {saved[0], saved[1], saved[2]};
      initial.waist = saved[3];
      ROS_INFO(
          "walking_node: standing where the last walk ended, ~standing_pose (%.3f, %.3f, "
          "%.1f deg)",
          saved[0], saved[1], saved[2] * 180 / M_PI);
    } else {
      pnh_.param("start_x", initial.base.x, initial.base.x);
      pnh_.param("start_y", initial.base.y, initial.base.y);
      pnh_.param("start_theta", initial.base.yaw, initial.base.yaw);
      pnh_.param("start_waist_height", initial.waist, initial.waist);
    }
    current_ = standing(initial);
    done_pose_ = initial;

    joint_pub_ = nh_.advertise<sensor_msgs::JointState>("joint_states", 10);
    tf_pub_ = nh_.advertise<tf2_msgs::TFMessage>("/tf", 100);
    state_pub_ = nh_.advertise<humanoid_mldof::WalkState>("walk_state", 1, true);
    steps_pub_ = nh_.advertise<humanoid_mldof::Footsteps>("footsteps", 1, true);
    step_marker_pub_ = pnh_.advertise<visualization_msgs::MarkerArray>("footstep_markers", 1, true);
    com_pub_ = nh_.advertise<geometry_msgs::PointStamped>("com", 1);
    zmp_ref_pub_ = nh_.advertise<geometry_msgs::PointStamped>("zmp_reference", 1);
    zmp_pub_ = nh_.advertise<geometry_msgs::PointStamped>("zmp", 1);
    plan_sub_ = nh_.subscribe("walk_plan", 1, &WalkingNode::onPlan, this);
    server_.registerGoalCallback([this] { onGoal(); });
    server_.registerPreemptCallback([this] { onPreempt(); });
    server_.start();
    monitor_ = nh_.createWallTimer(ros::WallDuration(0.1),
                                   [this](const ros::WallTimerEvent&) { monitor(); });
    ROS_INFO("walking_node: ready (model from %s), streaming joint states at %.0f Hz",
             urdf_source.c_str(), rate_);
  }

  ~WalkingNode() {
    stop_ = true;
    if (loop_.joinable()) loop_.join();
  }

  void start() {
    loop_ = std::thread([this] { run(); });
  }

 private:
  // ---- the 200 Hz loop ---------------------------------------------------------------------
  void run() {
    sched_param sp{};
    sp.sched_priority = sched_get_priority_min(SCHED_FIFO);
    if (pthread_setschedparam(pthread_self(), SCHED_FIFO, &sp) != 0)
      ROS_DEBUG("walking_node: no real-time priority for the loop (not permitted)");

    sensor_msgs::JointState js;
    js.name = robot_->jointNames();
    js.position.resize(js.name.size());
    js.velocity.resize(js.name.size());
    tf2_msgs::TFMessage tf;
    tf.transforms.resize(1);
    tf.transforms[0].header.frame_id = odom_;
    tf.transforms[0].child_frame_id = "base_link";

    using Clock = std::chrono::steady_clock;
    const auto period =
        std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(1.0 / rate_));
    auto deadline = Clock::now();
    WalkPtr walk;
    while (!stop_ && ros::ok()) {
      std::size_t i = 0;
      {
        std::lock_guard<std::mutex> lock(mutex_);
        // The next walk starts once this one's last frame is out.
        if (published_ + 1 >= current_->motion().size() && !queue_.empty()) {
          retired_ = std::move(current_);  // freed by the monitor, off this thread
          current_ = std::move(queue_.front());
          queue_.pop_front();
          tick_ = published_ = 0;
        }
        if (walk != current_) walk = current_;
        i = published_ = tick_;
        if (tick_ + 1 < current_->motion().size()) ++tick_;
      }
      const walking::WalkMotion& m = walk->motion();
      const ros::Time now = ros::Time::now();
      js.header.stamp = now;
      const auto q = m.q.col(static_cast<Eigen::Index>(i));
      const auto qdot = m.qdot.col(static_cast<Eigen::Index>(i));
      std::copy(q.data(), q.data() + q.size(), js.position.begin());
      std::copy(qdot.data(), qdot.data() + qdot.size(), js.velocity.begin());
      joint_pub_.publish(js);
      const Eigen::Isometry3d& base = m.frames[i].base;
      const Eigen::Quaterniond r(base.linear());
      auto& t = tf.transforms[0];
      t.header.stamp = now;
      t.transform.translation.x = base.translation().x();
      t.transform.translation.y = base.translation().y();
      t.transform.translation.z = base.translation().z();
      t.transform.rotation.x = r.x(), t.transform.rotation.y = r.y();
      t.transform.rotation.z = r.z(), t.transform.rotation.w = r.w();
      tf_pub_.publish(tf);
      // Absolute deadlines: a late tick does not shift the ones after it; after a long stall
      // (> 10 periods) the schedule restarts from now instead of bursting.
      deadline += period;
      const auto late = Clock::now() - deadline;
      if (late > 10 * period) deadline = Clock::now();
      std::this_thread::sleep_until(deadline);
    }
  }

  // ---- plans in -----------------------------------------------------------------------------
  std::shared_ptr<Walk> makeWalk(const walking::WalkCommands& commands, const Pose& start) {
    auto walk = generateWalk(commands, start);
    addZmp(*walk);
    return walk;
  }

  std::shared_ptr<Walk> generateWalk(const walking::WalkCommands& commands, const Pose& start) {
    auto walk = std::make_shared<Walk>();
    walk->id = next_id_++;
    walk->commands = commands;
    walk->start = start.base;
    walk->start_waist = start.waist;
    walk->start_posture = start.posture;
    walk->result = generator_->walk(commands, start.base, start.waist, start.posture);
    const double dt = walk->result.motion.dt;
    for (const auto& f : walk->result.plan.footsteps)
      walk->touchdown_tick.push_back(static_cast<int>(std::lround(f.t_touchdown / dt)));
    return walk;
  }

  /// The multibody ZMP of every frame and its least margin in the support polygon.
  void addZmp(Walk& w) const {
    const walking::WalkMotion& m = w.result.motion;
    if (m.size() >= 8) {
      w.zmp = walking::multibodyZmp(*robot_, m);
    } else {  // standing (too short for the ZMP's finite differences): the ZMP is under the CoM
      for (const auto& f : m.frames) w.zmp.push_back(f.com.head<2>());
    }
    w.min_zmp_margin = std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i < m.size(); ++i)
      w.min_zmp_margin = std::min(w.min_zmp_margin,
                                  walking::supportPolygon(m.frames[i].support, m.frames[i].l_sole,
                                                          m.frames[i].r_sole, *robot_)
                                      .signedMargin(w.zmp[i]));
  }

  /// Standing at `p`: one frame, the first frame of any walk from there (so that a walk starts
  /// without a jump: the base is where the whole-body CoM is balanced, not the stance pose).
  std::shared_ptr<Walk> standing(const Pose& p) {
    auto w = makeWalk({}, p);
    try {
      const auto first =
          generator_->walk({walking::WalkCommand::move(0.01, 0.0, 0.0)}, p.base, p.waist, p.posture)
              .motion;
      walking::WalkMotion& m = w->result.motion;
      m.frames[0] = first.frames[0];
      m.q.col(0) = first.q.col(0);
      m.qdot.col(0).setZero();
      w->zmp[0] = m.frames[0].com.head<2>();
    } catch (const std::exception& e) {
      ROS_WARN("walking_node: standing without a walk's balance: %s", e.what());
    }
    return w;
  }

  static Pose stopPose(const Walk& w) {
    return {w.result.plan.final_base, w.result.plan.final_waist, w.result.plan.final_posture};
  }

  bool isLegJoint(int j) const {
    for (model::Side side : {model::Side::Left, model::Side::Right})
      for (int k : robot_->legJoints(side))
        if (k == j) return true;
    return false;
  }

  /// Validates and queues a plan; returns the walk, or null with `why`. Generation runs outside
  /// the lock; the start pose is checked again under it (nothing was queued meanwhile).
  WalkPtr accept(const humanoid_mldof::WalkPlan& plan, bool from_topic, std::string& why) {
    if (from_topic && plan.header.stamp < start_time_) {
      why = plan.header.stamp.isZero()
                ? "the plan has no stamp (set header.stamp; rostopic pub: header: auto)"
                : "the plan is stamped before this walker started (a latched plan of an "
                  "earlier run?)";
      return nullptr;
    }
    if (!plan.header.frame_id.empty() && plan.header.frame_id != odom_) {
      why = "the plan is in frame '" + plan.header.frame_id + "', not " + odom_;
      return nullptr;
    }
    const Pose planned{{plan.start.x, plan.start.y, plan.start.theta}, plan.start_waist_height};
    Pose start;  // where the robot will stand: the walk starts exactly there (no jump)
    if (!startMatches(planned, why, start)) return nullptr;
    WalkPtr walk;
    try {
      walk = makeWalk(ros_conversions::fromMsg(plan.commands), start);
    } catch (const std::exception& e) {
      why = std::string("the walk cannot be generated: ") + e.what();
      return nullptr;
    }
    std::lock_guard<std::mutex> lock(mutex_);
    Pose again;
    if (!startMatchesLocked(planned, why, again)) return nullptr;
    if (again.base.x != start.base.x || again.base.y != start.base.y ||
        again.base.yaw != start.base.yaw || again.waist != start.waist ||
        again.posture != start.posture) {
      why = "the robot's stop pose changed while the walk was generated";
      return nullptr;
    }
    queue_.push_back(walk);
    return walk;
  }

  bool startMatches(const Pose& start, std::string& why, Pose& stop) {
    std::lock_guard<std::mutex> lock(mutex_);
    return startMatchesLocked(start, why, stop);
  }

  /// Whether `start` is within the tolerances of the pose the next walk starts at (`stop`).
  bool startMatchesLocked(const Pose& start, std::string& why, Pose& stop) const {
    stop = stopPose(queue_.empty() ? *current_ : *queue_.back());
    const double dxy = std::hypot(start.base.x - stop.base.x, start.base.y - stop.base.y);
    const double dyaw = std::fabs(walking::wrapAngle(start.base.yaw - stop.base.yaw));
    const double dz = std::fabs(start.waist - stop.waist);
    if (std::isfinite(dxy) && std::isfinite(dyaw) && std::isfinite(dz) && dxy <= tol_xy_ &&
        dyaw <= tol_yaw_ && dz <= tol_waist_)
      return true;
    char buf[320];
    std::snprintf(
        buf, sizeof buf,
        "the plan starts at (%.3f, %.3f, %.1f deg, waist %.3f) but the robot %s at "
        "(%.3f, %.3f, %.1f deg, waist %.3f)",
        start.base.x, start.base.y, start.base.yaw * 180 / M_PI, start.waist,
        (queue_.empty() && tick_ + 1 >= current_->motion().size()) ? "stands" : "will stop",
        stop.base.x, stop.base.y, stop.base.yaw * 180 / M_PI, stop.waist);
    why = buf;
    return false;
  }

  void logAccepted(const Walk& w, const char* via, double gen_ms) {
    ROS_INFO("walking_node: walk %lu (%s): %zu steps, %.2f s of walking (generated in %.1f ms)",
             static_cast<unsigned long>(w.id), via, w.result.plan.footsteps.size(),
             w.motion().duration(), gen_ms);
  }

  void reject(const std::string& why, const char* via) {
    ROS_ERROR("walking_node: plan (%s) rejected, nothing moves: %s", via, why.c_str());
    std::lock_guard<std::mutex> lock(mutex_);
    last_error_ = why;
  }

  void onPlan(const humanoid_mldof::WalkPlan::ConstPtr& plan) {
    const ros::WallTime t0 = ros::WallTime::now();
    std::string why;
    if (WalkPtr w = accept(*plan, true, why))
      logAccepted(*w, "walk_plan", (ros::WallTime::now() - t0).toSec() * 1e3);
    else
      reject(why, "walk_plan");
  }

  // ---- stopping early ------------------------------------------------------------------------
  /// The first `t` (0..1) of a move along its constant-curvature arc (the split planFootsteps
  /// walks: delta^n = g).
  static walking::WalkCommand movePrefix(const walking::WalkCommand& g, double t) {
    if (std::fabs(g.dtheta) < 1e-12) return walking::WalkCommand::move(t * g.dx, t * g.dy, 0.0);
    // g = exp(xi), xi = (v, w): translation V(w) v with V(a) = [sin a, cos a - 1; 1 - cos a,
    // sin a] / w; the prefix is exp(t xi).
    const double w = g.dtheta;
    auto V = [w](double a) {
      Eigen::Matrix2d m;
      m << std::sin(a), std::cos(a) - 1.0, 1.0 - std::cos(a), std::sin(a);
      return Eigen::Matrix2d(m / w);
    };
    const Eigen::Vector2d v = V(w).inverse() * Eigen::Vector2d(g.dx, g.dy);
    const Eigen::Vector2d p = V(t * w) * v;
    return walking::WalkCommand::move(p.x(), p.y(), t * w);
  }

  /// First frame where two motions differ (joint positions or base), or the shorter's size.
  static std::size_t firstDifference(const walking::WalkMotion& a, const walking::WalkMotion& b) {
    const std::size_t n = std::min(a.size(), b.size());
    for (std::size_t i = 0; i < n; ++i) {
      const auto k = static_cast<Eigen::Index>(i);
      if ((a.q.col(k) - b.q.col(k)).cwiseAbs().maxCoeff() > 1e-9 ||
          (a.frames[i].base.translation() - b.frames[i].base.translation()).norm() > 1e-9)
        return i;
    }
    return n;
  }

  /// Replaces the running walk by one that stops as early as the stream allows: the same start
  /// and commands cut at the earliest footstep whose walk is identical to the running one up to
  /// past the current frame (preview control sees the stop only preview_time ahead, so the frames
  /// so far do not change and the switch has no jump: in practice the stop comes about two steps
  /// later). Queued walks are dropped (they start where the old walk stopped). Returns false
  /// when no earlier stop exists (the walk runs to its end).
  bool stopEarly(std::string& how) {
    WalkPtr w;
    std::size_t tick = 0;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      w = current_;
      tick = tick_;
    }
    if (w->result.plan.empty() || tick + 1 >= w->motion().size()) {
      how = "not walking";
      return false;
    }
    // Candidate stops, earliest first: within each command from the one under way, fractions of
    // the move by its number of footsteps, then the whole command.
    const auto& steps = w->result.plan.footsteps;
    const double t_now = static_cast<double>(tick) * w->motion().dt;
    int k0 = 0;
    for (const auto& f : steps)
      if (f.t_liftoff <= t_now && f.command >= 0) k0 = f.command;
    const double dt = w->motion().dt;
    double took = 0.0;  // the last candidate's generation time [s]
    for (int k = k0; k < static_cast<int>(w->commands.size()); ++k) {
      const walking::WalkCommand& c = w->commands[static_cast<std::size_t>(k)];
      int n = 0;
      for (const auto& f : steps) n += f.command == k && !f.squaring;
      std::vector<double> fractions;
      if (c.type == walking::WalkCommand::Type::Move)
        for (int m = 1; m < n; ++m) fractions.push_back(static_cast<double>(m) / n);
      fractions.push_back(1.0);
      for (double t : fractions) {
        walking::WalkCommands cut(w->commands.begin(), w->commands.begin() + k);
        cut.push_back(t < 1.0 ? movePrefix(c, t) : c);
        if (k + 1 == static_cast<int>(w->commands.size()) && t == 1.0) {
          how = "no earlier stop than the walk's end";
          return false;
        }
        std::shared_ptr<Walk> early;
        const auto t0 = std::chrono::steady_clock::now();
        try {
          early = generateWalk(cut, {w->start, w->start_waist, w->start_posture});
          early->id = w->id;  // the same walk, cut short
        } catch (const std::exception&) {
          continue;  // a prefix the footstep planner rejects
        }
        took = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        const std::size_t same = firstDifference(w->motion(), early->motion());
        {
          std::lock_guard<std::mutex> lock(mutex_);
          tick = tick_;
        }
        // Frames keep streaming meanwhile: the cut must leave room for finishing it.
        if (same <= tick + static_cast<std::size_t>((0.1 + 3.0 * took) / dt)) continue;
        addZmp(*early);
        std::lock_guard<std::mutex> lock(mutex_);
        if (current_ != w || tick_ + 2 >= same) {
          how = "the walk moved on meanwhile";
          return false;
        }
        current_ = early;  // same frames up to `same`: the loop continues at tick_
        retired_ = w;
        queue_.clear();
        char buf[160];
        std::snprintf(buf, sizeof buf, "stops after %zu of %zu steps, %.2f s from now",
                      early->result.plan.footsteps.size(), steps.size(),
                      early->motion().duration() - static_cast<double>(tick_) * dt);
        how = buf;
        return true;
      }
    }
    how = "no earlier stop";
    return false;
  }

  // ---- the action ----------------------------------------------------------------------------
  // SimpleActionServer: a new goal replaces the active one. A replaced or cancelled goal whose
  // walk is still queued is removed from the queue (if nothing queued after it depends on its
  // stop pose); a walk that runs, runs to its end (both feet down, standing) and the goal ends
  // PREEMPTED then.
  void onGoal() {
    const auto goal = server_.acceptNewGoal();
    const ros::WallTime t0 = ros::WallTime::now();
    std::string why;
    WalkPtr w = accept(goal->plan, false, why);
    humanoid_mldof::ExecuteWalkResult result;
    if (!w) {
      reject(why, "execute");
      result.error_code = result.REJECTED;
      result.message = why;
      fillPose(result);
      server_.setAborted(result, why);
      return;
    }
    logAccepted(*w, "execute", (ros::WallTime::now() - t0).toSec() * 1e3);
    std::lock_guard<std::mutex> lock(mutex_);
    action_walk_ = w->id;
    action_preempted_ = action_cancelled_before_start_ = false;
  }

  void onPreempt() {
    // Replaced by a new goal: that goal may start where this walk stops, so this one stays.
    if (server_.isNewGoalAvailable()) return;
    bool running = false;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (!queue_.empty() && queue_.back()->id == action_walk_) {
        queue_.pop_back();  // not started: dropped
        action_cancelled_before_start_ = true;
      } else {
        running = current_->id == action_walk_;
      }
      action_preempted_ = true;
    }
    if (!running) return;
    // Running: cut it short and answer now, with the pose where it will stop (the next goal
    // starts there; the planner reads walk_state.stop_pose, published first).
    std::string how;
    const bool cut = stopEarly(how);
    ROS_INFO("walking_node: walk cancelled: %s", how.c_str());
    humanoid_mldof::ExecuteWalkResult result;
    WalkPtr w;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      w = current_;
      action_walk_ = 0;
      action_preempted_ = action_cancelled_before_start_ = false;
    }
    monitor();
    const Pose stop = stopPose(*w);
    result.error_code = result.PREEMPTED;
    result.message = cut ? how : "the walk runs to its end (" + how + ")";
    result.final_pose.x = stop.base.x, result.final_pose.y = stop.base.y;
    result.final_pose.theta = stop.base.yaw;
    result.waist_height = stop.waist;
    result.steps = static_cast<int>(w->result.plan.footsteps.size());
    result.duration = w->motion().duration();
    server_.setPreempted(result, result.message);
  }

  template <typename R>
  void fillPose(R& r) {
    std::lock_guard<std::mutex> lock(mutex_);
    r.final_pose.x = done_pose_.base.x;
    r.final_pose.y = done_pose_.base.y;
    r.final_pose.theta = done_pose_.base.yaw;
    r.waist_height = done_pose_.waist;
  }

  // ---- 10 Hz: walk state, feedback, results, the saved pose ----------------------------------
  void monitor() {
    std::lock_guard<std::mutex> serial(monitor_mutex_);  // the timer and onPreempt
    WalkPtr retired, current;
    std::size_t tick = 0, queued = 0;
    Pose stop;
    std::string last_error;
    bool preempted = false, dropped = false;
    std::uint64_t action_walk = 0;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      retired = std::move(retired_);
      current = current_;
      tick = std::min(published_, current_->motion().size() - 1);
      queued = queue_.size();
      stop = stopPose(queue_.empty() ? *current_ : *queue_.back());
      last_error = last_error_;
      preempted = action_preempted_;
      dropped = action_cancelled_before_start_;
      action_walk = action_walk_;
    }
    const walking::WalkMotion& m = current->motion();
    const bool finished = tick + 1 >= m.size();
    if (current.get() != shown_walk_) {  // identity only (a cut-short walk keeps its id)
      shown_walk_ = current.get();
      publishFootsteps(*current);
    }
    // While walking, the stance under the robot once a second: a walker killed mid-walk
    // restarts standing there rather than where the last walk ended.
    if (!finished && (walk_saves_++ % 10) == 0) {
      const walking::WalkFrame& now = m.frames[tick];
      const walking::SolePose mid = walking::midPose(now.left, now.right);
      pnh_.setParam(
          "standing_pose",
          std::vector<double>{mid.x, mid.y, mid.yaw,
                              current->result.plan.waistHeightAtTick(static_cast<int>(tick))});
    }
    if (finished && current->id != saved_walk_) {
      saved_walk_ = current->id;
      const Pose p = stopPose(*current);
      {
        std::lock_guard<std::mutex> lock(mutex_);
        done_pose_ = p;
        if (!current->result.plan.empty()) ++walks_done_;
      }
      pnh_.setParam("standing_pose", std::vector<double>{p.base.x, p.base.y, p.base.yaw, p.waist});
    }

    humanoid_mldof::WalkState s;
    s.header.stamp = ros::Time::now();
    s.header.frame_id = odom_;
    s.state = finished && queued == 0 ? s.STANDING : s.WALKING;
    const walking::WalkFrame& f = m.frames[tick];
    s.pose.x = f.base.translation().x();
    s.pose.y = f.base.translation().y();
    s.pose.theta = std::atan2(f.base.linear()(1, 0), f.base.linear()(0, 0));
    s.waist_height = current->result.plan.waistHeightAtTick(static_cast<int>(tick));
    s.stop_pose.x = stop.base.x;
    s.stop_pose.y = stop.base.y;
    s.stop_pose.theta = stop.base.yaw;
    s.stop_waist_height = stop.waist;
    s.stop_joint_names.reserve(upper_joints_.size());
    for (int j : upper_joints_) {
      s.stop_joint_names.push_back(robot_->joints()[static_cast<std::size_t>(j)].name);
      s.stop_joint_positions.push_back(stop.posture[j]);
    }
    s.step = current->stepAt(tick);
    s.steps = static_cast<int>(current->result.plan.footsteps.size());
    s.time = f.t;
    s.duration = m.duration();
    s.queued = static_cast<int>(queued);
    s.support = static_cast<std::uint8_t>(f.support);
    {
      std::lock_guard<std::mutex> lock(mutex_);
      s.walks_done = walks_done_;
    }
    s.last_error = last_error;
    s.min_zmp_margin = current->min_zmp_margin;
    state_pub_.publish(s);
    publishPoint(com_pub_, f.com.x(), f.com.y(), f.com.z(), s.header.stamp);
    publishPoint(zmp_ref_pub_, f.zmp_ref.x(), f.zmp_ref.y(), 0.0, s.header.stamp);
    publishPoint(zmp_pub_, current->zmp[tick].x(), current->zmp[tick].y(), 0.0, s.header.stamp);

    if (!server_.isActive() || action_walk == 0) return;
    humanoid_mldof::ExecuteWalkResult result;
    if (dropped) {
      result.error_code = result.PREEMPTED;
      result.message = "cancelled before the walk started";
    } else if (current->id == action_walk) {
      humanoid_mldof::ExecuteWalkFeedback fb;
      fb.started = true;
      fb.step = s.step;
      fb.steps = s.steps;
      fb.time = s.time;
      fb.duration = s.duration;
      server_.publishFeedback(fb);
      if (!finished) return;
      result.error_code = preempted ? result.PREEMPTED : result.SUCCESS;
      result.message = preempted ? "cancelled while walking: the walk ran to its end" : "";
      result.steps = s.steps;
      result.duration = s.duration;
    } else if (current->id < action_walk) {
      humanoid_mldof::ExecuteWalkFeedback fb;
      fb.started = false;
      server_.publishFeedback(fb);
      return;
    } else {  // already past it (a short walk between two monitor ticks)
      result.error_code = preempted ? result.PREEMPTED : result.SUCCESS;
    }
    fillPose(result);
    {
      std::lock_guard<std::mutex> lock(mutex_);
      action_walk_ = 0;
      action_preempted_ = action_cancelled_before_start_ = false;
    }
    if (result.error_code == result.SUCCESS)
      server_.setSucceeded(result);
    else
      server_.setPreempted(result, result.message);
  }

  void publishPoint(ros::Publisher& pub, double x, double y, double z, const ros::Time& stamp) {
    geometry_msgs::PointStamped p;
    p.header.stamp = stamp;
    p.header.frame_id = odom_;
    p.point.x = x, p.point.y = y, p.point.z = z;
    pub.publish(p);
  }

  void publishFootsteps(const Walk& w) {
    humanoid_mldof::Footsteps msg;
    msg.header.stamp = ros::Time::now();
    msg.header.frame_id = odom_;
    for (const auto& f : w.result.plan.footsteps) {
      geometry_msgs::Pose2D p;
      p.x = f.to.x, p.y = f.to.y, p.theta = f.to.yaw;
      msg.poses.push_back(p);
      msg.sides.push_back(f.swing == model::Side::Left ? msg.LEFT : msg.RIGHT);
      msg.touchdown.push_back(f.t_touchdown);
    }
    steps_pub_.publish(msg);
    visualization_msgs::MarkerArray markers;
    markers.markers.push_back(ros_markers::deleteAll(odom_));
    const auto& leg = robot_->legGeometry(model::Side::Left);
    for (auto& mk :
         ros_markers::footstepMarkers(w.result.plan, leg.sole_length, leg.sole_width, odom_)
             .markers)
      markers.markers.push_back(mk);
    step_marker_pub_.publish(markers);
  }

  ros::NodeHandle nh_, pnh_;
  actionlib::SimpleActionServer<humanoid_mldof::ExecuteWalkAction> server_;
  ros::Publisher joint_pub_, tf_pub_, state_pub_, steps_pub_, step_marker_pub_;
  ros::Publisher com_pub_, zmp_ref_pub_, zmp_pub_;
  ros::Subscriber plan_sub_;
  ros::WallTimer monitor_;
  model::RobotModelConstPtr robot_;
  std::unique_ptr<walking::PatternGenerator> generator_;  // const use only: thread-safe
  std::vector<int> upper_joints_;                         // the joints walk_state reports
  double rate_ = 200.0;
  std::string odom_;
  double tol_xy_ = 0.02, tol_yaw_ = 0.035, tol_waist_ = 0.01;
  ros::Time start_time_;
  std::atomic<std::uint64_t> next_id_{1};
  std::thread loop_;
  std::atomic<bool> stop_{false};

  std::mutex mutex_;  // guards everything below
  WalkPtr current_, retired_;
  std::deque<WalkPtr> queue_;
  std::size_t tick_ = 0;       // next frame of current_ to publish
  std::size_t published_ = 0;  // the frame published last
  Pose done_pose_;             // where the last finished walk stopped
  std::uint64_t walks_done_ = 0;
  std::string last_error_;
  std::uint64_t action_walk_ = 0;
  bool action_preempted_ = false, action_cancelled_before_start_ = false;

  // monitor-thread only
  std::mutex monitor_mutex_;
  const Walk* shown_walk_ = nullptr;  // compared, never dereferenced
  std::uint64_t saved_walk_ = 0, walk_saves_ = 0;
};

}  // namespace

int main(int argc, char** argv) {
  ros::init(argc, argv, "walking_node");
  try {
    WalkingNode node;
    ros::AsyncSpinner spinner(2);  // plans are generated off the 200 Hz loop
    spinner.start();
    node.start();
    ros::waitForShutdown();
  } catch (const std::exception& e) {
    ROS_FATAL("walking_node: %s", e.what());
    return 1;
  }
  return 0;
}
