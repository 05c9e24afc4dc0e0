#include "humanoid_mldof/collision/step_envelope.h"

#include <cmath>
#include <mutex>
#include <sstream>

#include <Eigen/Geometry>

#include "humanoid_mldof/collision/collision_error.h"
#include "humanoid_mldof/collision/whole_body_checker.h"
#include "humanoid_mldof/model/leg_ik.h"

namespace humanoid_mldof {
namespace collision {
namespace {

constexpr double kSoleClearance = 1e-6;  // envelope bottom: just above the floor plane

void checkLimits(const EnvelopeLimits& l) {
  const std::pair<const char*, double> fields[] = {{"max_forward", l.max_forward},
                                                   {"max_backward", l.max_backward},
                                                   {"max_lateral", l.max_lateral},
                                                   {"max_turn", l.max_turn},
                                                   {"swing_height", l.swing_height},
                                                   {"margin", l.margin}};
  for (const auto& f : fields) {
    if (!std::isfinite(f.second) || f.second < 0.0) {
      std::ostringstream os;
      os << "EnvelopeLimits." << f.first << " = " << f.second << ": must be finite and >= 0";
      throw CollisionError(os.str());
    }
  }
  for (MotionKind k : kAllMotionKinds) {
    const Sway& w = l.sway[k];
    for (double v : {w.lateral, w.fore_aft, w.yaw}) {
      if (!std::isfinite(v) || v < 0.0)
        throw CollisionError("EnvelopeLimits.sway (" + toString(k) +
                             "): every margin must be finite and >= 0");
    }
  }
  if (!(l.z_step > 0.0) || !std::isfinite(l.z_step))
    throw CollisionError("EnvelopeLimits.z_step must be a positive number");
}

void grow(EnvelopeBox* b, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) {
  b->min = b->min.cwiseMin(lo);
  b->max = b->max.cwiseMax(hi);
}

}  // namespace

// Leg postures by the model's closed-form leg IK; every solution is verified against the model's
// KDL forward kinematics before it is used.
struct StepEnvelope::Ik {
  std::array<int, 2> sole_link{-1, -1};
  std::vector<model::LegIk> legs;  // by model::Side
};

bool StepEnvelope::solveLeg(model::Side side, const model::JointVector& standing,
                            double waist_height, double x, double y, double yaw, double lift,
                            model::JointVector* q, model::LinkPoses* poses) const {
  Eigen::Isometry3d sole = Eigen::Isometry3d::Identity();
  sole.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).matrix();
  sole.translation() = Eigen::Vector3d(x, y, lift - waist_height);
  const model::LegIk& ik = ik_->legs[static_cast<int>(side)];
  // Postures beyond the joint limits never occur in a generated step.
  const model::LegIkResult r = ik.solveSole(Eigen::Isometry3d::Identity(), sole);
  if (!r.ok) return false;
  *q = standing;
  for (int i = 0; i < 6; ++i) (*q)[ik.jointIndices()[i]] = r.q[i];
  *poses = robot_->forwardKinematics(*q);
  const Eigen::Isometry3d& got = (*poses)[ik_->sole_link[static_cast<int>(side)]];
  return (got.translation() - sole.translation()).norm() < 1e-6 &&
         (got.linear() - sole.linear()).norm() < 1e-6;
}

bool StepEnvelope::legPosture(model::Side side, double waist_height, double x, double y, double yaw,
                              double lift, model::JointVector* q) const {
  model::LinkPoses poses;
  return solveLeg(side, robot_->standingPosture(waist_height), waist_height, x, y, yaw, lift, q,
                  &poses);
}

StepEnvelope::StepEnvelope(model::RobotModelConstPtr robot, const EnvelopeLimits& limits)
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
    const char* sole = side == model::Side::Left ? "l_sole" : "r_sole";
    ik_->sole_link[static_cast<int>(side)] = robot_->linkIndex(sole);
    ik_->legs.emplace_back(*robot_, side);
    if (ik_->sole_link[static_cast<int>(side)] < 0)
      throw CollisionError(std::string("StepEnvelope: the model has no link ") + sole);
  }
  for (std::size_t i = 0; i < links.size(); ++i) {
    if (leg_side[i] < 0 && links[i].parent >= 0) leg_side[i] = leg_side[links[i].parent];
    leg_link_[i] = leg_side[i] >= 0;
  }

  // Waist-height grid.
  const double zmin = robot_->minWaistHeight(), zmax = robot_->maxWaistHeight();
  const int steps = std::max(1, static_cast<int>(std::ceil((zmax - zmin) / limits_.z_step)));
  z0_ = zmin;
  dz_ = (zmax - zmin) / steps;

  const auto& shapes = robot_->collisionShapes();
  const double half_stance = 0.5 * std::abs(robot_->legGeometry(model::Side::Left).hip.y() -
                                            robot_->legGeometry(model::Side::Right).hip.y());
  constexpr int kNx = 5, kNy = 3;

  // The step set of each kind (see the header): x range, lateral range of the sole relative
  // to the half stance, largest sole yaw and rotation ψ of the whole set, largest lift.
  struct StepSet {
    double x_lo, x_hi, y_in, y_out, yaw, psi, lift;
  };
  auto stepSet = [&](MotionKind k) {
    const Sway& w = limits_.sway[k];
    const double f = w.fore_aft, l = w.lateral, t = limits_.max_turn;
    const double fwd = 0.5 * limits_.max_forward, bwd = 0.5 * limits_.max_backward;
    const double h = half_stance, sh = limits_.swing_height;
    switch (k) {
      case MotionKind::Any:
        return StepSet{-(std::max(fwd, bwd) + f), fwd + f, h - l, h + limits_.max_lateral + l,
                       t, 0.5 * t, sh};
      case MotionKind::Forward:
        return StepSet{-(fwd + f), fwd + f, h - l, h + l, 0.0, 0.0, sh};
      case MotionKind::Backward:
        return StepSet{-(bwd + f), bwd + f, h - l, h + l, 0.0, 0.0, sh};
      case MotionKind::Sideways:
        return StepSet{-f, f, h - l, h + limits_.max_lateral + l, 0.0, 0.0, sh};
      case MotionKind::Turn:
        return StepSet{-f, f, h - l, h + l, t, 0.5 * t, sh};
      case MotionKind::Waist:
        return StepSet{-f, f, h - l, h + l, 0.0, 0.0, 0.0};
    }
    return StepSet{};
  };

  for (MotionKind kind : kAllMotionKinds) {
    const StepSet set = stepSet(kind);
    auto& grid = grid_[static_cast<int>(kind)];
    grid.resize(steps + 1);
    const std::vector<double> yaws =
        set.yaw > 0.0 ? std::vector<double>{-set.yaw, 0.0, set.yaw} : std::vector<double>{0.0};
    const std::vector<double> psis = set.psi > 0.0 ? std::vector<double>{-set.psi, 0.0, set.psi}
                                                   : std::vector<double>{0.0};
    const std::vector<double> lifts =
        set.lift > 0.0 ? std::vector<double>{0.0, set.lift} : std::vector<double>{0.0};
    for (std::size_t gi = 0; gi < grid.size(); ++gi) {
      const double z = z0_ + dz_ * gi;
      const model::JointVector standing = robot_->standingPosture(z);
      for (model::Side side : {model::Side::Right, model::Side::Left}) {
        const int si = static_cast<int>(side);
        const double sgn = side == model::Side::Left ? 1.0 : -1.0;
        const Eigen::Vector3d hip = robot_->legGeometry(side).hip;
        EnvelopeBox box;
        box.min = Eigen::Vector3d::Constant(1e9);
        box.max = Eigen::Vector3d::Constant(-1e9);
        auto add_posture = [&](const model::LinkPoses& poses) {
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
        add_posture(robot_->forwardKinematics(standing));
        model::JointVector q;
        model::LinkPoses poses;
        for (int ix = 0; ix < kNx; ++ix)
          for (int iy = 0; iy < kNy; ++iy)
            for (double yaw : yaws)
              for (double lift : lifts)
                for (double psi : psis) {
                  const double x = set.x_lo + (set.x_hi - set.x_lo) * ix / (kNx - 1);
                  const double y = sgn * (set.y_in + (set.y_out - set.y_in) * iy / (kNy - 1));
                  const double c = std::cos(psi), s = std::sin(psi);
                  const Eigen::Vector4d target(c * x - s * y, s * x + c * y, yaw + psi, lift);
                  if (solveLeg(side, standing, z, target[0], target[1], target[2], target[3], &q,
                               &poses)) {
                    add_posture(poses);
                    continue;
                  }
                  // Out of reach: the farthest reachable pose on the way from the foot under the
                  // hip, so the reachable part of the step set is still covered.
                  const Eigen::Vector4d home(hip.x(), hip.y(), 0.0, 0.0);
                  double ok = 0.0, bad = 1.0;
                  model::LinkPoses best;
                  for (int it = 0; it < 10; ++it) {
                    const double mid = 0.5 * (ok + bad);
                    const Eigen::Vector4d p = home + mid * (target - home);
                    if (solveLeg(side, standing, z, p[0], p[1], p[2], p[3], &q, &poses)) {
                      ok = mid;
                      best = poses;
                    } else {
                      bad = mid;
                    }
                  }
                  if (!best.empty()) add_posture(best);
                }
        box.min -= Eigen::Vector3d::Constant(limits_.margin);
        box.max += Eigen::Vector3d::Constant(limits_.margin);
        box.min.z() = std::max(box.min.z(), kSoleClearance);
        grid[gi][si] = box;
      }
    }
  }
}

std::array<EnvelopeBox, 2> StepEnvelope::boxes(double z, MotionKind kind) const {
  if (!std::isfinite(z) || z < minWaist() - 1e-9 || z > maxWaist() + 1e-9) {
    std::ostringstream os;
    os << "StepEnvelope: waist height " << z << " m is outside [" << minWaist() << ", "
       << maxWaist() << "] m";
    throw CollisionError(os.str());
  }
  const auto& grid = grid_[static_cast<int>(kind)];
  const int last = static_cast<int>(grid.size()) - 1;
  if (last == 0) return grid[0];
  int i = static_cast<int>(std::floor((z - z0_) / dz_));
  i = std::max(0, std::min(i, last - 1));
  std::array<EnvelopeBox, 2> b = grid[i];
  for (int s = 0; s < 2; ++s) grow(&b[s], grid[i + 1][s].min, grid[i + 1][s].max);
  return b;
}

std::shared_ptr<const StepEnvelope> StepEnvelope::get(model::RobotModelConstPtr robot,
                                                      const EnvelopeLimits& limits) {
  static std::mutex mutex;
  static std::vector<std::shared_ptr<const StepEnvelope>> cache;
  std::lock_guard<std::mutex> lock(mutex);
  for (const auto& e : cache) {
    const EnvelopeLimits& l = e->limits();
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
