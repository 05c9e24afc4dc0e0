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
//             ~standing_joints {name: rad} of the upper body, written and read with it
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
//    when standing, else the stop pose of the running walk; otherwise rejected with
//    the reason logged and on walk_state.last_error;
//  - a plan that arrives while walking starts where the running walk stops (its stop pose) and
//    continues it without standing still (PatternGenerator::continueWalk): its footsteps begin
//    once the running walk's last footstep has landed;
//  - cancelling ~execute while walking stops the walk at the first double support from which it
//    can stop balanced (PatternGenerator::stopWalk: the foot in the air lands, at most one more
//    step, a closing step brings the feet side by side); the stop pose becomes the new stop pose.
//    A new walk_to goal thus takes over a running walk there: planner_node cancels the running
//    goal, plans from the new stop pose, and the new walk continues the cut one.
// Every change keeps the frames streamed so far and the preview controller's state, so the
// stream stays continuous.
//  - the upper body persists: a walk starts with the posture the last one left (JOINTS commands
//    set named joints to absolute targets; the rest keep theirs), a continued walk with the
//    posture where the running one stops, and a restarted walker takes it from
//    ~standing_joints. A cancel during a standing joint motion lets the motion finish (it is
//    not cut), then the robot stands with those joints at their targets.
// The 200 Hz loop runs on its own thread on a steady clock with absolute deadlines, and copies
// each frame into preallocated messages (no allocation in our code per tick).
#include <pthread.h>
#include <sched.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <limits>
#include <map>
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

struct Pose {
  walking::SolePose base;
  double waist = 0.0;
  // All joints (jointNames() order); the upper body persists from walk to walk, the legs'
  // entries are not used.
  model::JointVector posture;
};

/// The frames of one accepted plan within a (possibly spliced) walk.
struct Segment {
  std::uint64_t plan = 0;  // the accepted plan's id
  std::size_t begin = 0;   // its first frame
  std::size_t end = 0;     // its last frame (where it stands, or where the next plan begins)
  Pose stop;               // where it stops
};

/// One generated walk and what the node reports about it.
struct Walk {
  std::uint64_t serial = 0;  // distinct for every walk object the node makes
  walking::WalkResult result;
  std::vector<Segment> segments;            // in order, contiguous
  std::vector<std::size_t> touchdown_tick;  // per footstep, for the step counter
  std::vector<Eigen::Vector2d> zmp;         // multibody ZMP per frame
  double min_zmp_margin = 0.0;  // min over frames of the ZMP's margin in the support polygon
  double generation_s = 0.0;    // how long making it took (the next change's latency)
  const walking::WalkMotion& motion() const { return result.motion; }
  /// Footsteps landed in (begin, tick].
  int landed(std::size_t begin, std::size_t tick) const {
    int k = 0;
    for (std::size_t t : touchdown_tick) k += t > begin && t <= tick;
    return k;
  }
  const Segment* segment(std::uint64_t plan) const {
    for (const Segment& s : segments)
      if (s.plan == plan) return &s;
    return nullptr;
  }
  /// The segment under way at `tick`.
  const Segment& segmentAt(std::size_t tick) const {
    for (const Segment& s : segments)
      if (tick <= s.end) return s;
    return segments.back();
  }
};
using WalkPtr = std::shared_ptr<const Walk>;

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
    readStandingJoints(&initial.posture);
    current_ = standing(initial);
    saved_walk_ = current_->serial;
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
        // A replaced walk stays referenced in retired_ until the monitor frees it, off this
        // thread; a spliced walk has the same frames up to here, so the tick carries on.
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
  /// A walk from standing, with its ZMP and one segment.
  std::shared_ptr<Walk> makeWalk(const walking::WalkCommands& commands, const Pose& start,
                                 std::uint64_t plan) {
    const auto t0 = std::chrono::steady_clock::now();
    auto walk = std::make_shared<Walk>();
    walk->result = generator_->walk(commands, start.base, start.waist, start.posture);
    walk->zmp = zmpOf(walk->motion(), 0);
    finish(*walk, t0);
    walk->segments.push_back({plan, 0, walk->motion().size() - 1, stopPose(*walk)});
    return walk;
  }

  /// The multibody ZMP of frames `from` on.
  std::vector<Eigen::Vector2d> zmpOf(const walking::WalkMotion& m, std::size_t from) const {
    if (m.size() >= 8) return walking::multibodyZmpFrom(*robot_, m, from);
    // standing (too short for the ZMP's finite differences): the ZMP is under the CoM
    std::vector<Eigen::Vector2d> z;
    for (std::size_t i = from; i < m.size(); ++i) z.push_back(m.frames[i].com.head<2>());
    return z;
  }

  /// Serial, step counter, least ZMP margin, generation time.
  void finish(Walk& w, std::chrono::steady_clock::time_point t0) {
    w.serial = next_serial_++;
    const walking::WalkMotion& m = w.motion();
    const double dt = m.dt;
    for (const auto& f : w.result.plan.footsteps)
      w.touchdown_tick.push_back(static_cast<std::size_t>(std::lround(f.t_touchdown / dt)));
    w.min_zmp_margin = std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i < m.size(); ++i)
      w.min_zmp_margin = std::min(w.min_zmp_margin,
                                  walking::supportPolygon(m.frames[i].support, m.frames[i].l_sole,
                                                          m.frames[i].r_sole, *robot_)
                                      .signedMargin(w.zmp[i]));
    w.generation_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  }

  /// The walk of a splice of `old`: its ZMP (the old one's before the change) and segments.
  std::shared_ptr<Walk> fromSplice(const Walk& old, walking::WalkSplice& s,
                                   std::chrono::steady_clock::time_point t0) {
    auto walk = std::make_shared<Walk>();
    walk->result = std::move(s.walk);
    const auto from = static_cast<std::size_t>(s.from_tick);
    walk->zmp.assign(old.zmp.begin(), old.zmp.begin() + static_cast<std::ptrdiff_t>(from));
    for (const auto& z : zmpOf(walk->motion(), from)) walk->zmp.push_back(z);
    finish(*walk, t0);
    return walk;
  }

  /// Standing at `p`: one frame, the first frame of any walk from there (so that a walk starts
  /// without a jump: the base is where the whole-body CoM is balanced, not the stance pose).
  std::shared_ptr<Walk> standing(const Pose& p) {
    auto w = makeWalk({}, p, 0);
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

  /// ~standing_joints {name: rad}: the upper body where the robot stands, beside
  /// ~standing_pose, so a restarted walker keeps the arms and chest where they were.
  void saveStandingJoints(const model::JointVector& q) {
    std::map<std::string, double> joints;
    for (int j : upper_joints_) joints[robot_->joints()[static_cast<std::size_t>(j)].name] = q[j];
    pnh_.setParam("standing_joints", joints);
  }

  void readStandingJoints(model::JointVector* posture) const {
    std::map<std::string, double> joints;
    if (!pnh_.getParam("standing_joints", joints)) return;
    for (const auto& [name, value] : joints) {
      const int j = robot_->jointIndex(name);
      if (j < 0 || isLegJoint(j) || !std::isfinite(value) ||
          value < robot_->joints()[static_cast<std::size_t>(j)].lower ||
          value > robot_->joints()[static_cast<std::size_t>(j)].upper) {
        ROS_WARN(
            "walking_node: ~standing_joints: ignoring '%s' = %g (not an upper-body joint "
            "within its limits)",
            name.c_str(), value);
        continue;
      }
      (*posture)[j] = value;
    }
    ROS_INFO("walking_node: upper body from ~standing_joints (%zu joints)", joints.size());
  }

  bool isLegJoint(int j) const {
    for (model::Side side : {model::Side::Left, model::Side::Right})
      for (int k : robot_->legJoints(side))
        if (k == j) return true;
    return false;
  }

  /// Frames that may still change: the loop's next one plus 0.1 s and three times what the
  /// change is expected to take (`expected`, measured before), doubled on every retry.
  static std::size_t latencyTicks(const Walk& w, double expected, int attempt) {
    const double s = (0.1 + 3.0 * std::max(0.01, expected)) * (1 << attempt);
    return static_cast<std::size_t>(std::ceil(s / w.motion().dt));
  }

  /// Replaces the walk while the stream has not passed `from`: false when it has (or another
  /// change came first).
  bool swapIn(const WalkPtr& old, std::shared_ptr<Walk> walk, std::size_t from) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (current_ != old || published_ > from) return false;
    retired_.push_back(current_);
    current_ = std::move(walk);
    return true;
  }

  /// Validates a plan and starts it (standing) or splices it into the running walk (walking);
  /// returns its id, or 0 with `why`. `nothing` is set for a plan without motion.
  std::uint64_t accept(const humanoid_mldof::WalkPlan& plan, bool from_topic, std::string& why,
                       bool* nothing = nullptr) {
    if (from_topic && plan.header.stamp < start_time_) {
      why = plan.header.stamp.isZero()
                ? "the plan has no stamp (set header.stamp; rostopic pub: header: auto)"
                : "the plan is stamped before this walker started (a latched plan of an "
                  "earlier run?)";
      return 0;
    }
    if (!plan.header.frame_id.empty() && plan.header.frame_id != odom_) {
      why = "the plan is in frame '" + plan.header.frame_id + "', not " + odom_;
      return 0;
    }
    // The plan carries no upper body: the walk starts with the robot's (the stop pose's).
    const Pose planned{{plan.start.x, plan.start.y, plan.start.theta}, plan.start_waist_height, {}};
    const walking::WalkCommands commands = ros_conversions::fromMsg(plan.commands);
    const std::uint64_t id = next_id_++;
    for (int attempt = 0; attempt < 4; ++attempt) {
      WalkPtr old;
      std::size_t tick = 0;
      Pose start;  // where the robot will stand: the walk starts exactly there (no jump)
      {
        std::lock_guard<std::mutex> lock(mutex_);
        if (!startMatchesLocked(planned, why, start)) return 0;
        old = current_;
        tick = tick_;
      }
      const auto t0 = std::chrono::steady_clock::now();
      std::shared_ptr<Walk> walk;
      std::size_t from = 0;
      try {
        if (tick + 1 >= old->motion().size()) {  // standing: a walk from standing
          walk = makeWalk(commands, start, id);
          if (walk->result.plan.empty() && nothing) *nothing = true;
          if (walk->result.plan.empty()) return id;
        } else {
          // Continuing costs about what the running walk cost (the new part is generated,
          // the old part copied).
          from = std::min(tick + latencyTicks(*old, old->generation_s, attempt),
                          old->motion().size() - 1);
          walking::WalkSplice sp =
              generator_->continueWalk(old->result, static_cast<int>(from), commands);
          if (!sp.changed) {
            if (nothing) *nothing = true;
            return id;
          }
          if (sp.min_zmp_margin < 0.01)
            ROS_WARN(
                "walking_node: the new walk continues the running one with a ZMP margin "
                "of only %.1f mm",
                sp.min_zmp_margin * 1e3);
          walk = fromSplice(*old, sp, t0);
          walk->segments = old->segments;
          const auto anchor = static_cast<std::size_t>(sp.anchor_tick);
          walk->segments.back().end = anchor;
          walk->segments.push_back({id, anchor, walk->motion().size() - 1, stopPose(*walk)});
        }
      } catch (const std::exception& e) {
        why = std::string("the walk cannot be generated: ") + e.what();
        return 0;
      }
      if (from == 0) {  // from standing: the loop starts the new walk at its first frame
        std::lock_guard<std::mutex> lock(mutex_);
        if (current_ != old || tick_ + 1 < old->motion().size()) continue;
        retired_.push_back(current_);
        current_ = walk;
        tick_ = published_ = 0;
        return id;
      }
      if (swapIn(old, walk, from)) return id;
    }
    why = "the robot's stop pose kept changing while the walk was generated";
    return 0;
  }

  /// Whether `start` is within the tolerances of the pose the next walk starts at (`stop`).
  bool startMatchesLocked(const Pose& start, std::string& why, Pose& stop) const {
    stop = stopPose(*current_);
    const double dxy = std::hypot(start.base.x - stop.base.x, start.base.y - stop.base.y);
    const double dyaw = std::fabs(walking::wrapAngle(start.base.yaw - stop.base.yaw));
    const double dz = std::fabs(start.waist - stop.waist);
    if (std::isfinite(dxy) && std::isfinite(dyaw) && std::isfinite(dz) && dxy <= tol_xy_ &&
        dyaw <= tol_yaw_ && dz <= tol_waist_)
      return true;
    char buf[320];
    std::snprintf(buf, sizeof buf,
                  "the plan starts at (%.3f, %.3f, %.1f deg, waist %.3f) but the robot %s at "
                  "(%.3f, %.3f, %.1f deg, waist %.3f)",
                  start.base.x, start.base.y, start.base.yaw * 180 / M_PI, start.waist,
                  tick_ + 1 >= current_->motion().size() ? "stands" : "will stop", stop.base.x,
                  stop.base.y, stop.base.yaw * 180 / M_PI, stop.waist);
    why = buf;
    return false;
  }

  void logAccepted(std::uint64_t id, const char* via) {
    WalkPtr w;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      w = current_;
    }
    const Segment* s = w->segment(id);
    if (!s) return;
    ROS_INFO("walking_node: walk %lu (%s): %d steps, %.2f s%s (generated in %.1f ms)",
             static_cast<unsigned long>(id), via, w->landed(s->begin, s->end),
             static_cast<double>(s->end - s->begin) * w->motion().dt,
             s->begin > 0 ? ", continuing the running walk" : "", w->generation_s * 1e3);
  }

  void reject(const std::string& why, const char* via) {
    ROS_ERROR("walking_node: plan (%s) rejected, nothing moves: %s", via, why.c_str());
    std::lock_guard<std::mutex> lock(mutex_);
    last_error_ = why;
  }

  void onPlan(const humanoid_mldof::WalkPlan::ConstPtr& plan) {
    std::string why;
    if (const std::uint64_t id = accept(*plan, true, why))
      logAccepted(id, "walk_plan");
    else
      reject(why, "walk_plan");
  }

  // ---- stopping early ------------------------------------------------------------------------
  /// Stops the running walk at the first double support from which it can stop balanced
  /// (PatternGenerator::stopWalk); plans that had not begun by then are dropped. Returns false
  /// when the walk stops no earlier that way (it runs to its end).
  bool stopEarly(std::string& how) {
    for (int attempt = 0; attempt < 4; ++attempt) {
      WalkPtr old;
      std::size_t tick = 0;
      {
        std::lock_guard<std::mutex> lock(mutex_);
        old = current_;
        tick = tick_;
      }
      const walking::WalkMotion& m = old->motion();
      if (old->result.plan.empty() || tick + 1 >= m.size()) {
        how = "not walking";
        return false;
      }
      // A stop generates a few seconds of frames: its cost is that of the last stop.
      const std::size_t from = std::min(tick + latencyTicks(*old, stop_s_, attempt), m.size() - 1);
      const auto t0 = std::chrono::steady_clock::now();
      walking::WalkSplice sp;
      try {
        sp = generator_->stopWalk(old->result, static_cast<int>(from));
      } catch (const std::exception& e) {
        how = std::string("no early stop: ") + e.what();
        return false;
      }
      if (!sp.changed) {
        how = "no earlier stop than the walk's end";
        return false;
      }
      auto walk = fromSplice(*old, sp, t0);
      stop_s_ = walk->generation_s;
      const auto anchor = static_cast<std::size_t>(sp.anchor_tick);
      for (const Segment& s : old->segments)
        if (s.begin < anchor || walk->segments.empty()) walk->segments.push_back(s);
      walk->segments.back().end = walk->motion().size() - 1;
      walk->segments.back().stop = stopPose(*walk);
      if (!swapIn(old, walk, from)) continue;
      char buf[200];
      std::snprintf(
          buf, sizeof buf,
          "stops at the next balanced double support: %d more steps%s, standing "
          "%.2f s from now (min ZMP margin %.1f mm)",
          walk->landed(tick, walk->motion().size()), sp.closing_step ? " (one closing)" : "",
          static_cast<double>(walk->motion().size() - 1 - tick) * m.dt, sp.min_zmp_margin * 1e3);
      how = buf;
      return true;
    }
    how = "the walk moved on meanwhile";
    return false;
  }

  // ---- the action ----------------------------------------------------------------------------
  // SimpleActionServer: a new goal replaces the active one, which ends PREEMPTED; its walk goes
  // on (the new goal's plan starts where it stops and continues it). Cancelling the active goal
  // stops its walk early (stopEarly) and answers at once with the pose where it will stop.
  void onGoal() {
    const auto goal = server_.acceptNewGoal();
    std::string why;
    bool nothing = false;
    const std::uint64_t id = accept(goal->plan, false, why, &nothing);
    humanoid_mldof::ExecuteWalkResult result;
    if (!id || nothing) {
      if (!id) reject(why, "execute");
      result.error_code = id ? result.SUCCESS : result.REJECTED;
      result.message = id ? "the plan has no motion" : why;
      fillPose(result);
      if (id)
        server_.setSucceeded(result, result.message);
      else
        server_.setAborted(result, why);
      return;
    }
    logAccepted(id, "execute");
    std::lock_guard<std::mutex> lock(mutex_);
    action_walk_ = id;
    action_preempted_ = false;
  }

  void onPreempt() {
    // Replaced by a new goal: that goal starts where this walk stops, so this one goes on.
    if (server_.isNewGoalAvailable()) return;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      action_preempted_ = true;
      if (!current_->segment(action_walk_)) return;  // done already: the monitor answers
    }
    // Under way or about to begin: stop early and answer now, with the pose where it will
    // stop (the next goal starts there; the planner reads walk_state.stop_pose, published
    // first).
    std::string how;
    const bool cut = stopEarly(how);
    ROS_INFO("walking_node: walk cancelled: %s", how.c_str());
    humanoid_mldof::ExecuteWalkResult result;
    WalkPtr w;
    std::size_t tick = 0;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      w = current_;
      tick = published_;
      action_walk_ = 0;
      action_preempted_ = false;
    }
    monitor();
    const Pose stop = stopPose(*w);
    result.error_code = result.PREEMPTED;
    result.message = cut ? how : "the walk runs to its end (" + how + ")";
    result.final_pose.x = stop.base.x, result.final_pose.y = stop.base.y;
    result.final_pose.theta = stop.base.yaw;
    result.waist_height = stop.waist;
    const Segment& seg = w->segmentAt(tick);
    result.steps = w->landed(seg.begin, seg.end);
    result.duration = static_cast<double>(seg.end - seg.begin) * w->motion().dt;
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
    std::vector<WalkPtr> retired;
    WalkPtr current;
    std::size_t tick = 0;
    std::string last_error;
    bool preempted = false;
    std::uint64_t action_walk = 0;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      retired.swap(retired_);  // freed here, off the 200 Hz loop
      current = current_;
      tick = std::min(published_, current_->motion().size() - 1);
      last_error = last_error_;
      preempted = action_preempted_;
      action_walk = action_walk_;
    }
    retired.clear();
    const walking::WalkMotion& m = current->motion();
    const bool finished = tick + 1 >= m.size();
    if (current->serial != shown_walk_) {
      shown_walk_ = current->serial;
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
      saveStandingJoints(m.q.col(static_cast<Eigen::Index>(tick)));
    }
    if (finished && current->serial != saved_walk_) {
      saved_walk_ = current->serial;
      const Pose p = stopPose(*current);
      {
        std::lock_guard<std::mutex> lock(mutex_);
        done_pose_ = p;
        if (!current->result.plan.empty()) walks_done_ += current->segments.size();
      }
      pnh_.setParam("standing_pose", std::vector<double>{p.base.x, p.base.y, p.base.yaw, p.waist});
      saveStandingJoints(p.posture);
    }

    humanoid_mldof::WalkState s;
    s.header.stamp = ros::Time::now();
    s.header.frame_id = odom_;
    s.state = finished ? s.STANDING : s.WALKING;
    const walking::WalkFrame& f = m.frames[tick];
    s.pose.x = f.base.translation().x();
    s.pose.y = f.base.translation().y();
    s.pose.theta = std::atan2(f.base.linear()(1, 0), f.base.linear()(0, 0));
    s.waist_height = current->result.plan.waistHeightAtTick(static_cast<int>(tick));
    const Pose stop = stopPose(*current);
    s.stop_pose.x = stop.base.x;
    s.stop_pose.y = stop.base.y;
    s.stop_pose.theta = stop.base.yaw;
    s.stop_waist_height = stop.waist;
    s.stop_joint_names.reserve(upper_joints_.size());
    s.stop_joint_positions.reserve(upper_joints_.size());
    for (int j : upper_joints_) {
      s.stop_joint_names.push_back(robot_->joints()[static_cast<std::size_t>(j)].name);
      s.stop_joint_positions.push_back(stop.posture[j]);
    }
    const Segment& seg = current->segmentAt(tick);
    s.step = current->landed(seg.begin, tick);
    s.steps = current->landed(seg.begin, seg.end);
    s.time = static_cast<double>(tick - std::min(tick, seg.begin)) * m.dt;
    s.duration = static_cast<double>(seg.end - seg.begin) * m.dt;
    s.queued = 0;
    for (const Segment& g : current->segments) s.queued += g.begin > tick;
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
    const Segment* mine = current->segment(action_walk);
    if (!mine) {  // dropped by an early stop before it began
      result.error_code = result.PREEMPTED;
      result.message = "cancelled before the walk started";
      fillPose(result);
    } else {
      humanoid_mldof::ExecuteWalkFeedback fb;
      fb.started = tick >= mine->begin;
      fb.step = current->landed(mine->begin, std::min(tick, mine->end));
      fb.steps = current->landed(mine->begin, mine->end);
      fb.time = static_cast<double>(std::min(tick, mine->end) - std::min(tick, mine->begin)) * m.dt;
      fb.duration = static_cast<double>(mine->end - mine->begin) * m.dt;
      server_.publishFeedback(fb);
      if (tick < mine->end) return;
      result.error_code = preempted ? result.PREEMPTED : result.SUCCESS;
      result.message = preempted ? "cancelled while walking: the walk ran to its end" : "";
      result.steps = fb.steps;
      result.duration = fb.duration;
      result.final_pose.x = mine->stop.base.x;
      result.final_pose.y = mine->stop.base.y;
      result.final_pose.theta = mine->stop.base.yaw;
      result.waist_height = mine->stop.waist;
    }
    {
      std::lock_guard<std::mutex> lock(mutex_);
      action_walk_ = 0;
      action_preempted_ = false;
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
  std::atomic<std::uint64_t> next_id_{1}, next_serial_{1};
  std::atomic<double> stop_s_{0.05};  // [s] what the last early stop took to make
  std::thread loop_;
  std::atomic<bool> stop_{false};

  std::mutex mutex_;  // guards everything below
  WalkPtr current_;
  std::vector<WalkPtr> retired_;  // replaced walks, freed by the monitor
  std::size_t tick_ = 0;          // next frame of current_ to publish
  std::size_t published_ = 0;     // the frame published last
  Pose done_pose_;                // where the last finished walk stopped
  std::uint64_t walks_done_ = 0;
  std::string last_error_;
  std::uint64_t action_walk_ = 0;  // the active ~execute goal's plan id
  bool action_preempted_ = false;

  // monitor-thread only
  std::mutex monitor_mutex_;
  std::uint64_t shown_walk_ = 0, saved_walk_ = 0;  // Walk::serial
  std::uint64_t walk_saves_ = 0;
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
