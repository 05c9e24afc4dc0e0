// The 200 Hz walking pattern: footstep plan + preview-control CoM -> whole-body motion.
//
// Per tick t_i = i * dt:
//  - soles: the support sole stays where it landed; the swing sole follows swingFoot()
//    (quintic in x, y, yaw, a smooth bump in z) over the single-support phase;
//  - base_link orientation: yaw = the feet's mean yaw (roll = pitch = 0); height = the phase's
//    waist height (CoMTrajectory::waist_height);
//  - base_link x, y: chosen so that the WHOLE-BODY CoM (link masses of the URDF, legs by the IK
//    below) equals the preview-control CoM: iterations base += J^-1 (com_ref - com(q)), J the
//    CoM-to-base Jacobian with the soles fixed (computed once at the nominal stance), warm-started
//    from the previous tick's base-CoM offset (com_iterations, default 1: residual ~2e-6 m);
//  - legs: closed-form LegIk for both soles; the upper body starts at the plan's start posture
//    (walk(): nominalPosture() unless a start posture is given) and moves only in the plan's
//    joint-motion phases (Joints commands: walking stopped, quintic, within the velocity
//    limits), holding every posture through the walking after it; the base fixed point above
//    uses the upper body's CoM at its posture of the tick, so the whole-body CoM stays on the
//    preview-control CoM with the arms and chest off nominal.
// Cost per tick: the upper body's CoM contribution is rigid in base_link and recomputed (one FK)
// only on ticks where upper-body joints move; per iteration only the leg links are composed from
// their KDL segments' joint origin, axis and tip frame (no full FK, no allocation). Joint
// velocities are central differences of the joint positions.
#pragma once

#include <cstddef>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "humanoid_mldof/model/robot_model.h"
#include "humanoid_mldof/walking/com_trajectory.h"
#include "humanoid_mldof/walking/footsteps.h"
#include "humanoid_mldof/walking/walk_command.h"
#include "humanoid_mldof/walking/walking_config.h"

namespace humanoid_mldof {
namespace walking {

/// Storage of bytes for large per-tick buffers (defined in pattern_generator.cpp): blocks of
/// >= 256 KiB are 2 MiB aligned and advised as transparent huge pages on Linux, so a long walk
/// costs a few page faults instead of one per 4 KiB page (the first touch of fresh pages is
/// otherwise the biggest cost of generation). Throws std::bad_alloc.
void* allocateLargeBuffer(std::size_t bytes, std::size_t alignment);
void freeLargeBuffer(void* p);

template <typename T>
struct LargeBufferAllocator {
  using value_type = T;
  LargeBufferAllocator() = default;
  template <typename U>
  LargeBufferAllocator(const LargeBufferAllocator<U>&) {}  // NOLINT: allocator rebinding
  T* allocate(std::size_t n) {
    return static_cast<T*>(allocateLargeBuffer(n * sizeof(T), alignof(T)));
  }
  void deallocate(T* p, std::size_t) { freeLargeBuffer(p); }
  template <typename U>
  bool operator==(const LargeBufferAllocator<U>&) const {
    return true;
  }
  template <typename U>
  bool operator!=(const LargeBufferAllocator<U>&) const {
    return false;
  }
};

/// Joint values over a motion: rows = joints (RobotModel::jointNames() order), one column per
/// frame, in a LargeBufferAllocator buffer (Eigen matrices cannot take an allocator). col(k),
/// operator()(j, k) and matrix() view it as Eigen.
class JointTrajectory {
 public:
  using Column = Eigen::Map<Eigen::VectorXd>;
  using ConstColumn = Eigen::Map<const Eigen::VectorXd>;
  void resize(Eigen::Index rows, Eigen::Index cols) {
    rows_ = rows;
    cols_ = cols;
    data_.resize(static_cast<std::size_t>(rows * cols));
  }
  Eigen::Index rows() const { return rows_; }
  Eigen::Index cols() const { return cols_; }
  Column col(Eigen::Index k) { return Column(data_.data() + k * rows_, rows_); }
  ConstColumn col(Eigen::Index k) const { return ConstColumn(data_.data() + k * rows_, rows_); }
  double& operator()(Eigen::Index j, Eigen::Index k) { return data_[k * rows_ + j]; }
  double operator()(Eigen::Index j, Eigen::Index k) const { return data_[k * rows_ + j]; }
  Eigen::Map<const Eigen::MatrixXd> matrix() const {
    return Eigen::Map<const Eigen::MatrixXd>(data_.data(), rows_, cols_);
  }
  bool operator==(const JointTrajectory& o) const {
    return rows_ == o.rows_ && cols_ == o.cols_ && data_ == o.data_;
  }
  bool operator!=(const JointTrajectory& o) const { return !(*this == o); }

 private:
  Eigen::Index rows_ = 0, cols_ = 0;
  std::vector<double, LargeBufferAllocator<double>> data_;
};

/// One 5 ms tick of the motion, odom frame.
struct WalkFrame {
  double t = 0.0;  // [s]
  Support support = Support::Double;
  Eigen::Isometry3d base = Eigen::Isometry3d::Identity();  // base_link in odom
  Eigen::Vector3d com{0, 0, 0};      // whole-body CoM of the generated posture (model masses)
  Eigen::Vector3d com_ref{0, 0, 0};  // preview-control CoM it was made to match
  Eigen::Vector2d zmp{0, 0};         // ZMP of the cart-table model
  Eigen::Vector2d zmp_ref{0, 0};     // ZMP reference
  Eigen::Isometry3d l_sole = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d r_sole = Eigen::Isometry3d::Identity();
  SolePose left, right;  // the soles' ground projections (x, y, yaw)
};

struct WalkMotion {
  double dt = 0.005;
  std::vector<std::string> joint_names;  // RobotModel::jointNames() (URDF names), rows of q
  std::vector<WalkFrame, LargeBufferAllocator<WalkFrame>> frames;
  JointTrajectory q;     // joint positions [rad], one column per frame
  JointTrajectory qdot;  // joint velocities [rad/s], one column per frame
  /// (frame, joint) samples outside the URDF limits (the IK never clips), and the first one.
  int joint_limit_violations = 0;
  std::string first_limit_violation;
  /// max over frames of |com - com_ref| in x, y [m] (the base fixed-point residual).
  double max_com_residual = 0.0;

  std::size_t size() const { return frames.size(); }
  double duration() const { return frames.empty() ? 0.0 : frames.back().t; }
  model::JointVector jointPositions(std::size_t frame) const { return q.col(frame); }
  model::JointVector jointVelocities(std::size_t frame) const { return qdot.col(frame); }
  /// max over frames and joints of |qdot| / URDF velocity limit.
  double maxJointVelocityRatio(const model::RobotModel& model) const;
};

struct PatternGeneratorOptions {
  /// Planned joint-group positions (joint index in RobotModel::jointNames() order, [rad]) held
  /// over the walk instead of half-sitting. Leg joints are rejected (the legs walk).
  std::vector<std::pair<int, double>> joint_overrides;
  int com_iterations = 1;  // base-position corrections per tick (>= 1)
};

/// Everything one walk produces.
struct WalkResult {
  FootstepPlan plan;
  CoMTrajectory com;
  WalkMotion motion;
};

class PatternGenerator {
 public:
  /// Throws WalkingError for a bad config or options (naming the field / joint).
  PatternGenerator(model::RobotModelConstPtr model, const WalkingConfig& config,
                   PatternGeneratorOptions options = {});
  ~PatternGenerator();
  PatternGenerator(const PatternGenerator&) = delete;
  PatternGenerator& operator=(const PatternGenerator&) = delete;

  /// Whole-body motion of a plan and its CoM trajectory (generateCoM(plan, ...)); the upper body
  /// follows the plan (start_posture and joint motions; a plan without a start posture starts
  /// at nominalPosture()). Throws
  /// WalkingError naming the tick when a sole is out of the leg's reach (the plan's checks make
  /// that a bug, not an input error).
  WalkMotion generate(const FootstepPlan& plan, const CoMTrajectory& com) const;

  /// Commands -> planFootsteps -> generateCoM -> generate. Every command is validated before any
  /// motion is produced (WalkingError naming the command index and the reason); an empty list
  /// gives a one-frame standing motion. start_base: base_link on the ground in odom;
  /// start_waist: its height above the soles [m].
  WalkResult walk(const WalkCommands& commands, const SolePose& start_base,
                  double start_waist) const;
  /// Same from an upper-body posture (all joints, jointNames() order; leg entries ignored): a
  /// walk that continues another starts where that one's plan.final_posture left the arms.
  WalkResult walk(const WalkCommands& commands, const SolePose& start_base, double start_waist,
                  const model::JointVector& start_posture) const;

  const model::RobotModel& model() const { return *model_; }
  const WalkingConfig& config() const { return config_; }
  /// Joint positions of the upper body (half-sitting + overrides), walk()'s default start
  /// posture; legs are overwritten per tick.
  const model::JointVector& nominalPosture() const { return nominal_; }

 private:
  struct Legs;  // per-leg IK and the leg links' KDL segments
  model::RobotModelConstPtr model_;
  WalkingConfig config_;
  PatternGeneratorOptions options_;
  model::JointVector nominal_;
  std::unique_ptr<Legs> legs_;
  std::unique_ptr<PreviewGainCache> gains_;  // reused across walk() calls (mutable cache)
};

}  // namespace walking
}  // namespace humanoid_mldof
