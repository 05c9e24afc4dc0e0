#include "humanoid_mldof/walking/pattern_generator.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <new>

#ifdef __linux__
#include <sys/mman.h>
#endif

#include <kdl/segment.hpp>
#include <kdl/tree.hpp>

#include "humanoid_mldof/model/leg_ik.h"
#include "humanoid_mldof/walking/swing_trajectory.h"
#include "humanoid_mldof/walking/walking_error.h"

namespace humanoid_mldof {
namespace walking {
namespace {

Eigen::Isometry3d toEigen(const KDL::Frame& f) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) t.linear()(r, c) = f.M(r, c);
    t.translation()[r] = f.p[r];
  }
  return t;
}

bool isLegJoint(const model::RobotModel& m, int joint) {
  for (model::Side s : {model::Side::Left, model::Side::Right})
    for (int j : m.legJoints(s))
      if (j == joint) return true;
  return false;
}

}  // namespace

void* allocateLargeBuffer(std::size_t bytes, std::size_t alignment) {
  constexpr std::size_t kHuge = std::size_t{2} << 20;
  const bool large = bytes >= kHuge / 8;
  alignment = std::max({alignment, alignof(std::max_align_t), large ? kHuge : std::size_t{1}});
  const std::size_t size =
      std::max<std::size_t>(1, (bytes + alignment - 1) / alignment) * alignment;
  void* p = std::aligned_alloc(alignment, size);
  if (!p) throw std::bad_alloc();
#ifdef __linux__
  if (large) madvise(p, size, MADV_HUGEPAGE);  // advice only: failure just means 4 KiB pages
#endif
  return p;
}

void freeLargeBuffer(void* p) { std::free(p); }

// One leg: its IK and the links whose pose depends on its joints (the hip-yaw link's subtree),
// parents before children, each with the KDL segment joining it to its parent.
struct PatternGenerator::Legs {
  struct Link {
    int parent_local = -1;  // index into links of this leg, -1: parent is base_link
    int joint = -1;         // joint index, -1 for fixed
    // KDL's Segment::pose(q) = Joint::pose(q) * f_tip with Joint::pose(q) = (Rot(axis, q),
    // origin) for a revolute joint; kept as Eigen values to compose without conversions.
    Eigen::Vector3d origin{0, 0, 0}, axis{0, 0, 1};
    Eigen::Isometry3d tip = Eigen::Isometry3d::Identity();
    double mass = 0.0;
    Eigen::Vector3d com{0, 0, 0};
  };
  struct Leg {
    std::unique_ptr<model::LegIk> ik;
    std::vector<Link> links;
    mutable std::vector<Eigen::Isometry3d> poses;  // scratch, in base_link
  };
  Leg leg[2];                             // indexed by model::Side
  Eigen::Vector3d upper_moment{0, 0, 0};  // sum m_i c_i of the other links at nominal_ (base_link)
  std::vector<int> upper_links;           // the other links (upper body, rigid on base_link)
  double total_mass = 0.0;
  // Inverse of d(CoM xy)/d(base xy) with the soles fixed, at the nominal stance: the base update
  // base += J^-1 (com_ref - com) then converges in one or two iterations.
  Eigen::Matrix2d inv_jacobian = Eigen::Matrix2d::Identity();

  // sum m_i c_i (base_link) of one leg at joint positions q.
  Eigen::Vector3d legMoment(int side, const model::JointVector& q) const {
    const Leg& l = leg[side];
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    for (std::size_t i = 0; i < l.links.size(); ++i) {
      const Link& k = l.links[i];
      Eigen::Isometry3d rel = k.tip;
      if (k.joint >= 0) {
        rel = Eigen::Translation3d(k.origin) * Eigen::AngleAxisd(q[k.joint], k.axis) * k.tip;
      } else {
        rel.translation() += k.origin;
      }
      l.poses[i] = k.parent_local < 0 ? rel : l.poses[k.parent_local] * rel;
      if (k.mass > 0.0) sum += k.mass * (l.poses[i] * k.com);
    }
    return sum;
  }

  // sum m_i c_i (base_link) of the upper-body links at joint positions q (legs ignored).
  Eigen::Vector3d upperMoment(const model::RobotModel& m, const model::JointVector& q) const {
    const model::LinkPoses poses = m.forwardKinematics(q);
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    for (int i : upper_links) sum += m.links()[i].mass * (poses[i] * m.links()[i].com);
    return sum;
  }

  // Legs by IK for the soles at `base`, then the whole-body CoM in the soles' frame, the upper
  // body contributing `upper` (its sum m_i c_i in base_link). Throws for a sole out of reach;
  // writes the leg joints into q.
  Eigen::Vector3d com(const Eigen::Isometry3d& base, const Eigen::Isometry3d& l_sole,
                      const Eigen::Isometry3d& r_sole, const Eigen::Vector3d& upper,
                      model::JointVector* q, int tick, double t) const {
    Eigen::Vector3d moment = upper;
    for (int s = 0; s < 2; ++s) {
      const model::LegIkResult r = leg[s].ik->solveSole(base, s == 1 ? l_sole : r_sole);
      if (r.status == model::LegIkResult::Status::OutOfReach) {
        char buf[64];
        std::snprintf(buf, sizeof(buf), "tick %d (t = %.3f s): ", tick, t);
        throw WalkingError(std::string("PatternGenerator: ") + buf + r.reason);
      }
      const auto& idx = leg[s].ik->jointIndices();
      for (int j = 0; j < 6; ++j) (*q)[idx[j]] = r.q[j];
      moment += legMoment(s, *q);
    }
    return base * (moment / total_mass);
  }
};

PatternGenerator::PatternGenerator(model::RobotModelConstPtr model, const WalkingConfig& config,
                                   PatternGeneratorOptions options)
    : model_(std::move(model)), config_(config), options_(std::move(options)) {
  if (!model_) throw WalkingError("PatternGenerator: no robot model");
  config_.validate();
  if (options_.com_iterations < 1)
    throw WalkingError("PatternGenerator: com_iterations must be >= 1, got " +
                       std::to_string(options_.com_iterations));
  const model::RobotModel& m = *model_;
  singleSupportZmp(SolePose(), model::Side::Left, m, config_);  // throws for an offset off the sole
  nominal_ = m.halfSitting();
  for (const auto& [joint, value] : options_.joint_overrides) {
    if (joint < 0 || joint >= static_cast<int>(m.numJoints()))
      throw WalkingError("PatternGenerator: joint override index " + std::to_string(joint) +
                         " out of range");
    const model::JointInfo& j = m.joints()[joint];
    if (isLegJoint(m, joint))
      throw WalkingError("PatternGenerator: joint override of leg joint '" + j.name +
                         "' (the legs walk)");
    if (!std::isfinite(value) || value < j.lower || value > j.upper)
      throw WalkingError("PatternGenerator: joint override '" + j.name +
                         "' = " + std::to_string(value) + " outside its limits");
    nominal_[joint] = value;
  }

  legs_ = std::make_unique<Legs>();
  const auto& links = m.links();
  std::vector<int> leg_of(links.size(), -1);  // which leg a link belongs to, -1: upper body
  std::vector<int> local(links.size(), -1);
  for (model::Side side : {model::Side::Left, model::Side::Right}) {
    const int s = static_cast<int>(side);
    auto& leg = legs_->leg[s];
    leg.ik = std::make_unique<model::LegIk>(m, side);
    const int hip_link = m.linkIndex(m.joints()[m.legJoints(side)[0]].child_link);
    if (hip_link < 0) throw WalkingError("PatternGenerator: hip yaw link not found in the model");
    for (std::size_t i = 1; i < links.size(); ++i) {  // parents precede children
      const bool in_leg =
          static_cast<int>(i) == hip_link || (links[i].parent >= 0 && leg_of[links[i].parent] == s);
      if (!in_leg) continue;
      leg_of[i] = s;
      auto it = m.kdlTree().getSegment(links[i].name);
      if (it == m.kdlTree().getSegments().end())
        throw WalkingError("PatternGenerator: no KDL segment for link '" + links[i].name + "'");
      Legs::Link l;
      const KDL::Segment& seg = GetTreeElementSegment(it->second);
      const KDL::Joint& joint = seg.getJoint();
      l.joint = joint.getType() == KDL::Joint::None ? -1 : m.jointIndex(joint.getName());
      if (joint.getType() != KDL::Joint::None &&
          (l.joint < 0 || joint.getType() != KDL::Joint::RotAxis))
        throw WalkingError("PatternGenerator: leg joint '" + joint.getName() +
                           "' is not a revolute joint of the model");
      l.origin = Eigen::Vector3d(joint.JointOrigin().x(), joint.JointOrigin().y(),
                                 joint.JointOrigin().z());
      if (l.joint >= 0)
        l.axis =
            Eigen::Vector3d(joint.JointAxis().x(), joint.JointAxis().y(), joint.JointAxis().z());
      l.tip = toEigen(joint.pose(0.0).Inverse() * seg.getFrameToTip());
      // The Eigen composition must be KDL's Segment::pose (e.g. no joint scale/offset).
      for (double qt : {0.0, 0.7, -1.3}) {
        Eigen::Isometry3d mine = l.tip;
        if (l.joint >= 0)
          mine = Eigen::Translation3d(l.origin) * Eigen::AngleAxisd(qt, l.axis) * l.tip;
        else
          mine.translation() += l.origin;
        if (!mine.isApprox(toEigen(seg.pose(qt)), 1e-12))
          throw WalkingError("PatternGenerator: unsupported KDL segment '" + seg.getName() + "'");
      }
      l.parent_local = static_cast<int>(i) == hip_link ? -1 : local[links[i].parent];
      l.mass = links[i].mass;
      l.com = links[i].com;
      // A massless leaf (the sole frame) contributes nothing to the CoM: skip it.
      bool has_children = false;
      for (std::size_t c = i + 1; c < links.size(); ++c) has_children |= links[c].parent == int(i);
      if (l.mass <= 0.0 && !has_children) continue;
      local[i] = static_cast<int>(leg.links.size());
      leg.links.push_back(l);
    }
    leg.poses.assign(leg.links.size(), Eigen::Isometry3d::Identity());
  }
  const model::LinkPoses poses = m.forwardKinematics(nominal_);
  for (std::size_t i = 0; i < links.size(); ++i) {
    legs_->total_mass += links[i].mass;
    if (leg_of[i] < 0 && links[i].mass > 0.0) {
      legs_->upper_links.push_back(static_cast<int>(i));
      legs_->upper_moment += links[i].mass * (poses[i] * links[i].com);
    }
  }
  // d(CoM xy)/d(base xy) by central differences at the half-sitting stance, soles fixed.
  {
    const Eigen::Isometry3d l_sole = poses[m.linkIndex("l_sole")];
    const Eigen::Isometry3d r_sole = poses[m.linkIndex("r_sole")];
    model::JointVector q = nominal_;
    Eigen::Matrix2d jac;
    const double h = 1e-4;
    for (int a = 0; a < 2; ++a) {
      Eigen::Isometry3d plus = Eigen::Isometry3d::Identity(), minus = plus;
      plus.translation()[a] = h;
      minus.translation()[a] = -h;
      jac.col(a) = (legs_->com(plus, l_sole, r_sole, legs_->upper_moment, &q, 0, 0.0) -
                    legs_->com(minus, l_sole, r_sole, legs_->upper_moment, &q, 0, 0.0))
                       .head<2>() /
                   (2 * h);
    }
    legs_->inv_jacobian = jac.inverse();
  }
  gains_ = std::make_unique<PreviewGainCache>(config_);
}

PatternGenerator::~PatternGenerator() = default;

WalkMotion PatternGenerator::generate(const FootstepPlan& plan, const CoMTrajectory& com) const {
  return generateFrom(plan, com, nullptr, 0);
}

WalkMotion PatternGenerator::generateFrom(const FootstepPlan& plan, const CoMTrajectory& com,
                                          const WalkMotion* prefix, std::size_t from) const {
  const model::RobotModel& m = *model_;
  const std::size_t n = com.size();
  if (n != static_cast<std::size_t>(plan.num_ticks) + 1 || com.waist_height.size() != n ||
      com.zmp_ref.size() != n || com.zmp_cart.size() != n || com.support.size() != n)
    throw WalkingError("PatternGenerator::generate: CoM trajectory has " + std::to_string(n) +
                       " samples, the plan needs " + std::to_string(plan.num_ticks + 1));
  if (prefix && (from < 1 || from > prefix->size() || from > n))
    throw WalkingError("PatternGenerator: cannot continue a motion of " +
                       std::to_string(prefix->size()) + " frames from frame " +
                       std::to_string(from));
  WalkMotion out;
  out.dt = plan.dt;
  out.joint_names = m.jointNames();
  out.frames.reserve(n);
  out.q.resize(m.numJoints(), n);
  out.qdot.resize(m.numJoints(), n);

  // The upper body: the plan's start posture, moved by its joint motions (legs: IK per tick).
  model::JointVector q = nominal_;
  if (plan.start_posture.size() > 0) {
    if (plan.start_posture.size() != q.size())
      throw WalkingError("PatternGenerator::generate: the plan's start posture has " +
                         std::to_string(plan.start_posture.size()) + " joints, the model " +
                         std::to_string(q.size()));
    q = plan.start_posture;
  }
  const auto& joints = m.joints();
  const Legs& legs = *legs_;
  Eigen::Vector3d upper = legs.upperMoment(m, q);
  // Moves the joints of joint-motion phase `p` to where its quintic is at `tick`.
  auto applyMotion = [&](const Phase& p, int tick) {
    const JointMotion& jm = plan.joint_motions.at(static_cast<std::size_t>(p.joint_motion));
    const int len = p.tick_end - p.tick_begin;
    const double s =
        len > 0 ? std::clamp(static_cast<double>(tick - p.tick_begin) / len, 0.0, 1.0) : 1.0;
    const double prof = quinticProfile(s).p;
    for (std::size_t j = 0; j < jm.joints.size(); ++j)
      q[jm.joints[j]] = jm.from[j] + (jm.to[j] - jm.from[j]) * prof;
    upper = legs.upperMoment(m, q);
  };
  const double inv_mass = 1.0 / legs.total_mass;  // first tick's guess only
  Eigen::Vector2d offset(0, 0);  // base xy - com xy of the previous tick (warm start)
  bool have_offset = false;
  if (prefix) {
    // The frames so far, and the warm start and posture of the last one: the same tick as
    // an unbroken generation would make.
    out.frames.assign(prefix->frames.begin(), prefix->frames.begin() + from);
    for (std::size_t k = 0; k < from; ++k) {
      const auto c = static_cast<Eigen::Index>(k);
      out.q.col(c) = prefix->q.col(c);
      out.qdot.col(c) = prefix->qdot.col(c);
    }
    const WalkFrame& last = prefix->frames[from - 1];
    offset = last.base.translation().head<2>() - last.com.head<2>();
    have_offset = true;
    q = prefix->q.col(static_cast<Eigen::Index>(from - 1));
    upper = legs.upperMoment(m, q);  // the upper body at the prefix's posture
  }
  int phase_index = 0;
  const int num_phases = static_cast<int>(plan.phases.size());

  for (std::size_t k = from; k < n; ++k) {
    const int tick = static_cast<int>(k);
    while (phase_index + 1 < num_phases && tick >= plan.phases[phase_index].tick_end) ++phase_index;
    const Phase& ph = plan.phases[phase_index];
    if (ph.jointMotion())
      applyMotion(ph, tick);
    else if (phase_index > 0 && plan.phases[phase_index - 1].jointMotion() &&
             tick == plan.phases[phase_index - 1].tick_end)
      applyMotion(plan.phases[phase_index - 1], tick);  // the motion's last sample: at its target
    WalkFrame& f = out.frames.emplace_back();
    f.t = tick * plan.dt;
    f.support = com.support[k];
    f.com_ref = com.com[k];
    f.zmp = com.zmp_cart[k];
    f.zmp_ref = com.zmp_ref[k];

    // Soles: only the swing foot of a single-support phase moves.
    f.left = ph.left_begin;
    f.right = ph.right_begin;
    f.l_sole = solePoseOnGround(f.left);
    f.r_sole = solePoseOnGround(f.right);
    if (ph.support != Support::Double && ph.tick_end > ph.tick_begin) {
      const bool left_swings = ph.support == Support::Right;
      const SwingSample s = left_swings ? swingFoot(ph.left_begin, ph.left_end, ph.t_begin,
                                                    ph.t_end, config_.swing_height, f.t)
                                        : swingFoot(ph.right_begin, ph.right_end, ph.t_begin,
                                                    ph.t_end, config_.swing_height, f.t);
      SolePose& p = left_swings ? f.left : f.right;
      p.x = s.pose.translation().x();
      p.y = s.pose.translation().y();
      p.yaw = s.yaw;
      (left_swings ? f.l_sole : f.r_sole) = s.pose;
    }

    // Base: mean yaw of the feet, the phase's waist height, x/y matched to the CoM.
    const double yaw = midPose(f.left, f.right).yaw;
    f.base.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).matrix();
    if (!have_offset) {
      // First tick: start from the nominal CoM offset of the upper body alone.
      const Eigen::Vector3d c = f.base.linear() * (upper * inv_mass);
      offset = -c.head<2>();
      have_offset = true;
    }
    f.base.translation() = Eigen::Vector3d(f.com_ref.x() + offset.x(), f.com_ref.y() + offset.y(),
                                           com.waist_height[k]);

    // The first tick has no warm start: iterate longer.
    const int iterations = k == 0 ? std::max(10, options_.com_iterations) : options_.com_iterations;
    const Eigen::Matrix2d yaw2 = f.base.linear().topLeftCorner<2, 2>();
    const Eigen::Matrix2d inv_jacobian = yaw2 * legs.inv_jacobian * yaw2.transpose();
    Eigen::Vector3d c_world = legs.com(f.base, f.l_sole, f.r_sole, upper, &q, tick, f.t);
    for (int it = 0; it < iterations; ++it) {
      const Eigen::Vector2d e = f.com_ref.head<2>() - c_world.head<2>();
      f.base.translation().head<2>() += inv_jacobian * e;
      c_world = legs.com(f.base, f.l_sole, f.r_sole, upper, &q, tick, f.t);
    }
    f.com = c_world;
    offset = f.base.translation().head<2>() - c_world.head<2>();
    out.q.col(k) = q;
  }
  // Limits and the CoM residual over every frame (a continued motion's prefix included).
  for (std::size_t k = 0; k < n; ++k) {
    const WalkFrame& f = out.frames[k];
    out.max_com_residual =
        std::max(out.max_com_residual, (f.com_ref.head<2>() - f.com.head<2>()).norm());
    const auto qk = out.q.col(static_cast<Eigen::Index>(k));
    for (std::size_t j = 0; j < m.numJoints(); ++j) {
      if (qk[j] < joints[j].lower || qk[j] > joints[j].upper) {
        if (out.joint_limit_violations == 0) {
          char buf[200];
          std::snprintf(buf, sizeof(buf), "t = %.3f s: %s = %.4f rad outside [%.4f, %.4f]", f.t,
                        joints[j].name.c_str(), qk[j], joints[j].lower, joints[j].upper);
          out.first_limit_violation = buf;
        }
        ++out.joint_limit_violations;
      }
    }
  }
  // Joint velocities: central differences (one-sided at the ends); a continued motion from the
  // frame before the first new one.
  if (n == 1) out.qdot.col(0).setZero();
  if (n >= 2) {
    const double dt = plan.dt;
    if (from == 0) out.qdot.col(0) = (out.q.col(1) - out.q.col(0)) / dt;
    out.qdot.col(n - 1) = (out.q.col(n - 1) - out.q.col(n - 2)) / dt;
    for (std::size_t k = std::max<std::size_t>(1, from == 0 ? 1 : from - 1); k + 1 < n; ++k)
      out.qdot.col(k) = (out.q.col(k + 1) - out.q.col(k - 1)) / (2.0 * dt);
  }
  return out;
}

WalkResult PatternGenerator::walk(const WalkCommands& commands, const SolePose& start_base,
                                  double start_waist) const {
  return walk(commands, start_base, start_waist, nominal_);
}

WalkResult PatternGenerator::walk(const WalkCommands& commands, const SolePose& start_base,
                                  double start_waist,
                                  const model::JointVector& start_posture) const {
  WalkResult r;
  r.plan = planFootsteps(commands, start_base, start_waist, *model_, config_, &start_posture);
  r.com = generateCoM(r.plan, *model_, config_, gains_.get());
  r.motion = generate(r.plan, r.com);
  return r;
}

double WalkMotion::maxJointVelocityRatio(const model::RobotModel& model) const {
  double worst = 0.0;
  if (qdot.cols() == 0) return worst;
  const auto& joints = model.joints();
  for (Eigen::Index j = 0; j < qdot.rows(); ++j) {
    if (!(joints[j].velocity > 0.0)) continue;
    worst = std::max(worst, qdot.matrix().row(j).cwiseAbs().maxCoeff() / joints[j].velocity);
  }
  return worst;
}

}  // namespace walking
}  // namespace humanoid_mldof
