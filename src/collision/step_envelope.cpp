#include "humanoid_mldof/collision/step_envelope.h"

#include <cmath>
#include <mutex>
#include <sstream>

#include <kdl/chain.hpp>
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainiksolverpos_lma.hpp>
#include <kdl/tree.hpp>

#include "humanoid_mldof/collision/collision_error.h"
#include "humanoid_mldof/collision/whole_body_checker.h"

namespace humanoid_mldof {
namespace collision {
namespace {

constexpr double kSoleClearance = 1e-6;  // envelope bottom: just above the floor plane

void checkLimits(const StepLimits& l) {
  const std::pair<const char*, double> fields[] = {{"max_forward", l.max_forward},
                                                   {"max_backward", l.max_backward},
                                                   {"max_lateral", l.max_lateral},
                                                   {"max_turn", l.max_turn},
                                                   {"swing_height", l.swing_height},
                                                   {"sway", l.sway},
                                                   {"margin", l.margin}};
  for (const auto& f : fields) {
    if (!std::isfinite(f.second) || f.second < 0.0) {
      std::ostringstream os;
      os << "StepLimits." << f.first << " = " << f.second << ": must be finite and >= 0";
      throw CollisionError(os.str());
    }
  }
  if (!(l.z_step > 0.0) || !std::isfinite(l.z_step))
    throw CollisionError("StepLimits.z_step must be a positive number");
}

void grow(EnvelopeBox* b, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) {
  b->min = b->min.cwiseMin(lo);
  b->max = b->max.cwiseMax(hi);
}

}  // namespace

// KDL chains base_link → sole with the LMA solver, one per leg.
struct StepEnvelope::Ik {
  struct Leg {
    KDL::Chain chain;
    std::unique_ptr<KDL::ChainIkSolverPos_LMA> ik;
    std::unique_ptr<KDL::ChainFkSolverPos_recursive> fk;
    std::vector<int> joint;  // chain joint → model joint index
  };
  std::array<Leg, 2> legs;
  std::mutex mutex;  // the KDL solvers keep internal state
};

StepEnvelope::StepEnvelope(model::RobotModelConstPtr robot, const StepLimits& limits)
    : robot_(std::move(robot)), limits_(limits), ik_(std::make_shared<Ik>()) {
  if (!robot_) throw CollisionError("StepEnvelope: the robot model is null");
  checkLimits(limits_);
  const auto& links = robot_->links();
  leg_link_.assign(links.size(), false);
  std::vector<int> leg_side(links.size(), -1);
  for (model::Side side : {model::Side::Right, model::Side::Left}) {
    const int hip_yaw = robot_->legJoints(side)[0];
    const int root = robot_->linkIndex(robot_->joints()[hip_yaw].child_link);
    if (root < 0) throw CollisionError("StepEnvelope: hip yaw link not found in the model");
    leg_side[root] = static_cast<int>(side);
  }
  for (std::size_t i = 0; i < links.size(); ++i) {
    if (leg_side[i] < 0 && links[i].parent >= 0) leg_side[i] = leg_side[links[i].parent];
    leg_link_[i] = leg_side[i] >= 0;
  }

  for (model::Side side : {model::Side::Right, model::Side::Left}) {
    Ik::Leg& leg = ik_->legs[static_cast<int>(side)];
    const std::string sole = side == model::Side::Left ? "l_sole" : "r_sole";
    if (!robot_->kdlTree().getChain("base_link", sole, leg.chain))
      throw CollisionError("StepEnvelope: no KDL chain base_link → " + sole);
    for (unsigned s = 0; s < leg.chain.getNrOfSegments(); ++s) {
      const KDL::Joint& j = leg.chain.getSegment(s).getJoint();
      if (j.getType() == KDL::Joint::None) continue;
      const int idx = robot_->jointIndex(j.getName());
      if (idx < 0) throw CollisionError("StepEnvelope: unknown chain joint " + j.getName());
      leg.joint.push_back(idx);
    }
    leg.ik = std::make_unique<KDL::ChainIkSolverPos_LMA>(leg.chain, 1e-10, 200);
    leg.fk = std::make_unique<KDL::ChainFkSolverPos_recursive>(leg.chain);
  }

  // Waist-height grid.
  const double zmin = robot_->minWaistHeight(), zmax = robot_->maxWaistHeight();
  const int steps = std::max(1, static_cast<int>(std::ceil((zmax - zmin) / limits_.z_step)));
  z0_ = zmin;
  dz_ = (zmax - zmin) / steps;
  grid_.resize(steps + 1);

  const auto& shapes = robot_->collisionShapes();
  const double half_stance = 0.5 * std::abs(robot_->legGeometry(model::Side::Left).hip.y() -
                                            robot_->legGeometry(model::Side::Right).hip.y());
  const double x_hi = 0.5 * limits_.max_forward + limits_.sway;
  const double x_lo = -(0.5 * std::max(limits_.max_forward, limits_.max_backward) + limits_.sway);
  const double y_in = half_stance - limits_.sway;
  const double y_out = half_stance + limits_.max_lateral + limits_.sway;
  const double t = limits_.max_turn;
  constexpr int kNx = 5, kNy = 3;

  for (std::size_t g = 0; g < grid_.size(); ++g) {
    const double z = z0_ + dz_ * g;
    for (model::Side side : {model::Side::Right, model::Side::Left}) {
      const int si = static_cast<int>(side);
      const double sgn = side == model::Side::Left ? 1.0 : -1.0;
      EnvelopeBox box;
      box.min = Eigen::Vector3d::Constant(1e9);
      box.max = Eigen::Vector3d::Constant(-1e9);
      auto add_posture = [&](const model::JointVector& q) {
        const model::LinkPoses poses = robot_->forwardKinematics(q);
        for (const model::CollisionShape& cs : shapes) {
          if (leg_side[cs.link] != si) continue;
          PlacedShape ps;
          ps.type = cs.type;
          ps.half = cs.type == model::CollisionShape::Type::Box ? Eigen::Vector3d(0.5 * cs.size)
                    : cs.type == model::CollisionShape::Type::Cylinder
                        ? Eigen::Vector3d(cs.size.x(), cs.size.x(), 0.5 * cs.size.z())
                        : Eigen::Vector3d::Constant(cs.size.x());
          ps.pose = poses[cs.link] * cs.origin;
          ps.pose.translation().z() += z;  // base_link → frame B
          Eigen::Vector3d lo, hi;
          shapeAabb(ps, &lo, &hi);
          grow(&box, lo, hi);
        }
      };
      add_posture(robot_->standingPosture(z));
      for (int ix = 0; ix < kNx; ++ix)
        for (int iy = 0; iy < kNy; ++iy)
          for (double yaw : {-t, 0.0, t})
            for (double lift : {0.0, limits_.swing_height})
              for (double psi : {-0.5 * t, 0.0, 0.5 * t}) {
                const double x = x_lo + (x_hi - x_lo) * ix / (kNx - 1);
                const double y = sgn * (y_in + (y_out - y_in) * iy / (kNy - 1));
                const double c = std::cos(psi), s = std::sin(psi);
                model::JointVector q;
                if (legPosture(side, z, c * x - s * y, s * x + c * y, yaw + psi, lift, &q))
                  add_posture(q);
              }
      box.min -= Eigen::Vector3d::Constant(limits_.margin);
      box.max += Eigen::Vector3d::Constant(limits_.margin);
      box.min.z() = std::max(box.min.z(), kSoleClearance);
      grid_[g][si] = box;
    }
  }
}

bool StepEnvelope::legPosture(model::Side side, double waist_height, double x, double y, double yaw,
                              double lift, model::JointVector* q) const {
  *q = robot_->standingPosture(waist_height);
  Ik::Leg& leg = ik_->legs[static_cast<int>(side)];
  const unsigned n = leg.chain.getNrOfJoints();
  KDL::JntArray init(n), out(n);
  for (unsigned i = 0; i < n; ++i) init(i) = (*q)[leg.joint[i]];
  const KDL::Frame goal(KDL::Rotation::RotZ(yaw), KDL::Vector(x, y, lift - waist_height));
  KDL::Frame reached;
  {
    std::lock_guard<std::mutex> lock(ik_->mutex);
    leg.ik->CartToJnt(init, goal, out);
    leg.fk->JntToCart(out, reached);
  }
  const KDL::Twist err = KDL::diff(reached, goal);
  if (err.vel.Norm() > 1e-3 || err.rot.Norm() > 1e-3) return false;
  for (unsigned i = 0; i < n; ++i) (*q)[leg.joint[i]] = out(i);
  // Postures beyond the joint limits never occur in a generated step.
  for (unsigned i = 0; i < n; ++i) {
    const model::JointInfo& j = robot_->joints()[leg.joint[i]];
    if (out(i) < j.lower - 1e-9 || out(i) > j.upper + 1e-9) return false;
  }
  return true;
}

std::array<EnvelopeBox, 2> StepEnvelope::boxes(double z) const {
  if (!std::isfinite(z) || z < minWaist() - 1e-9 || z > maxWaist() + 1e-9) {
    std::ostringstream os;
    os << "StepEnvelope: waist height " << z << " m is outside [" << minWaist() << ", "
       << maxWaist() << "] m";
    throw CollisionError(os.str());
  }
  const int last = static_cast<int>(grid_.size()) - 1;
  if (last == 0) return grid_[0];
  int i = static_cast<int>(std::floor((z - z0_) / dz_));
  i = std::max(0, std::min(i, last - 1));
  std::array<EnvelopeBox, 2> b = grid_[i];
  for (int s = 0; s < 2; ++s) grow(&b[s], grid_[i + 1][s].min, grid_[i + 1][s].max);
  return b;
}

std::shared_ptr<const StepEnvelope> StepEnvelope::get(model::RobotModelConstPtr robot,
                                                      const StepLimits& limits) {
  static std::mutex mutex;
  static std::vector<std::shared_ptr<const StepEnvelope>> cache;
  std::lock_guard<std::mutex> lock(mutex);
  for (const auto& e : cache) {
    const StepLimits& l = e->limits();
    if (e->robot_ == robot && l.max_forward == limits.max_forward &&
        l.max_backward == limits.max_backward && l.max_lateral == limits.max_lateral &&
        l.max_turn == limits.max_turn && l.swing_height == limits.swing_height &&
        l.sway == limits.sway && l.margin == limits.margin && l.z_step == limits.z_step)
      return e;
  }
  auto e = std::make_shared<const StepEnvelope>(robot, limits);
  cache.push_back(e);
  return e;
}

}  // namespace collision
}  // namespace humanoid_mldof
