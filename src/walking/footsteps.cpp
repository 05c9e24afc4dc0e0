#include "humanoid_mldof/walking/footsteps.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <memory>
#include <sstream>

#include "humanoid_mldof/model/leg_ik.h"
#include "humanoid_mldof/walking/swing_trajectory.h"

namespace humanoid_mldof {
namespace walking {

using model::Side;

// ---------------------------------------------------------------------------------------------
// SE(2) helpers

double wrapAngle(double a) {
  a = std::remainder(a, 2.0 * M_PI);
  return a <= -M_PI ? a + 2.0 * M_PI : a;
}

SolePose SolePose::compose(const SolePose& r) const {
  const double c = std::cos(yaw), s = std::sin(yaw);
  return {x + c * r.x - s * r.y, y + s * r.x + c * r.y, wrapAngle(yaw + r.yaw)};
}

SolePose SolePose::inverse() const {
  const double c = std::cos(yaw), s = std::sin(yaw);
  return {-c * x - s * y, s * x - c * y, wrapAngle(-yaw)};
}

SolePose SolePose::relative(const SolePose& other) const { return inverse().compose(other); }

SolePose midPose(const SolePose& a, const SolePose& b) {
  return {0.5 * (a.x + b.x), 0.5 * (a.y + b.y), wrapAngle(a.yaw + 0.5 * wrapAngle(b.yaw - a.yaw))};
}

char supportLetter(Support s) {
  switch (s) {
    case Support::Left:
      return 'L';
    case Support::Right:
      return 'R';
    default:
      return 'D';
  }
}

Quintic quinticProfile(double s) {
  s = std::clamp(s, 0.0, 1.0);
  const double s2 = s * s, s3 = s2 * s;
  return {s3 * (10.0 - 15.0 * s + 6.0 * s2), 30.0 * s2 * (1.0 - 2.0 * s + s2),
          60.0 * s * (1.0 - 3.0 * s + 2.0 * s2)};
}

SolePose nominalFootOffset(const model::RobotModel& model, Side side) {
  const Eigen::Vector3d& hip = model.legGeometry(side).hip;
  return {hip.x(), hip.y(), 0.0};
}

SolePose landingRelativeToSupport(const SolePose& support, const SolePose& swing, Side swing_side) {
  SolePose rel = support.relative(swing);
  if (swing_side == Side::Right) {
    rel.y = -rel.y;
    rel.yaw = -rel.yaw;
  }
  return rel;
}

bool solesClear(const SolePose& a, const SolePose& b, double length, double width,
                double clearance) {
  // Separating-axis test on the two rectangles: clear if along one of the four edge normals the
  // projections are at least `clearance` apart (a lower bound on the true distance).
  const std::array<const SolePose*, 2> p = {&a, &b};
  auto project = [&](const SolePose& r, const Eigen::Vector2d& axis, double* lo, double* hi) {
    const Eigen::Vector2d ex(std::cos(r.yaw), std::sin(r.yaw)), ey(-ex.y(), ex.x());
    const double c = axis.dot(r.position());
    const double h = 0.5 * length * std::abs(axis.dot(ex)) + 0.5 * width * std::abs(axis.dot(ey));
    *lo = c - h;
    *hi = c + h;
  };
  for (const SolePose* r : p) {
    const Eigen::Vector2d ex(std::cos(r->yaw), std::sin(r->yaw)), ey(-ex.y(), ex.x());
    for (const Eigen::Vector2d& axis : {ex, ey}) {
      double alo, ahi, blo, bhi;
      project(a, axis, &alo, &ahi);
      project(b, axis, &blo, &bhi);
      if (blo - ahi >= clearance || alo - bhi >= clearance) return true;
    }
  }
  return false;
}

// ---------------------------------------------------------------------------------------------
// FootstepPlan queries

int FootstepPlan::phaseIndexAtTick(int tick) const {
  if (tick >= num_ticks) return static_cast<int>(phases.size()) - 1;
  if (tick <= 0) return 0;
  // Phases are sorted and contiguous: binary search on tick_end.
  auto it = std::upper_bound(phases.begin(), phases.end(), tick,
                             [](int t, const Phase& ph) { return t < ph.tick_end; });
  return static_cast<int>(it - phases.begin());
}

double FootstepPlan::waistHeightAtTick(int tick, double* velocity, double* acceleration) const {
  const Phase& ph = phases[phaseIndexAtTick(tick)];
  double h = ph.waist_begin, v = 0.0, a = 0.0;
  if (ph.waistChange()) {
    const double T = ph.duration();
    const double s =
        static_cast<double>(std::clamp(tick, ph.tick_begin, ph.tick_end) - ph.tick_begin) /
        (ph.tick_end - ph.tick_begin);
    const Quintic q = quinticProfile(s);
    const double dz = ph.waist_end - ph.waist_begin;
    h = ph.waist_begin + dz * q.p;
    v = dz * q.dp / T;
    a = dz * q.ddp / (T * T);
  }
  if (velocity) *velocity = v;
  if (acceleration) *acceleration = a;
  return h;
}

Eigen::Vector2d FootstepPlan::zmpReferenceAtTick(int tick) const {
  const Phase& ph = phases[phaseIndexAtTick(tick)];
  if (ph.tick_end == ph.tick_begin || tick >= ph.tick_end) return ph.zmp_end;
  const double s = static_cast<double>(std::max(tick, ph.tick_begin) - ph.tick_begin) /
                   (ph.tick_end - ph.tick_begin);
  return ph.zmp_begin + s * (ph.zmp_end - ph.zmp_begin);
}

Support FootstepPlan::supportAtTick(int tick) const {
  return phases[phaseIndexAtTick(tick)].support;
}

// ---------------------------------------------------------------------------------------------
// Planning

namespace {

std::string fmt(double v) {
  std::ostringstream os;
  os.precision(4);
  os << v;
  return os.str();
}

std::string describe(const WalkCommands& commands, int i) {
  const WalkCommand& c = commands[i];
  std::ostringstream os;
  os.precision(4);
  os << "command " << i;
  if (c.type == WalkCommand::Type::Move)
    os << " (move dx=" << c.dx << " dy=" << c.dy << " dtheta=" << c.dtheta << ")";
  else
    os << " (waist dz=" << c.dz << ")";
  return os.str();
}

Side other(Side s) { return s == Side::Left ? Side::Right : Side::Left; }

// SE(2) exponential coordinates: g = exp([v, theta]), a constant-curvature arc.
Eigen::Matrix2d arcMatrix(double theta) {
  double a = 1.0, b = 0.0;
  if (std::abs(theta) > 1e-9) {
    a = std::sin(theta) / theta;
    b = (1.0 - std::cos(theta)) / theta;
  } else {
    b = 0.5 * theta;
  }
  Eigen::Matrix2d V;
  V << a, -b, b, a;
  return V;
}

// The n-th root of g in SE(2): delta with delta^n = g along the arc.
SolePose rootOf(double dx, double dy, double dtheta, int n) {
  const Eigen::Vector2d v = arcMatrix(dtheta).inverse() * Eigen::Vector2d(dx, dy);
  const double th = dtheta / n;
  const Eigen::Vector2d t = arcMatrix(th) * (v / n);
  return {t.x(), t.y(), th};
}

struct StepItem {
  Side swing;
  SolePose from, to;
  int command;
  bool squaring;
};
struct WaistItem {
  double from, to;
  int command;
};
struct Item {  // a walking segment's step, or a waist change (ends the segment)
  bool is_step;
  StepItem step;
  WaistItem waist;
};

// A step of a trial split leaves the joint limits (caught by the split search, never escapes).
struct LimitFailure {
  std::string reason;
};

class Planner {
 public:
  Planner(const WalkCommands& commands, const model::RobotModel& model, const WalkingConfig& cfg)
      : commands_(commands), model_(model), cfg_(cfg) {
    offset_[0] = nominalFootOffset(model, Side::Right);
    offset_[1] = nominalFootOffset(model, Side::Left);
    const model::LegGeometry& g = model.legGeometry(Side::Left);
    sole_length_ = g.sole_length;
    sole_width_ = g.sole_width;
    nominal_separation_ = offset_[1].y - offset_[0].y;
    mid_offset_inverse_ = midPose(offset_[1], offset_[0]).inverse();
    for (Side s : {Side::Right, Side::Left})
      ik_[static_cast<int>(s)] = std::make_unique<model::LegIk>(model, s);
    t_ds_ = cfg.doubleSupportTime();
    t_ss_ = cfg.singleSupportTime();
  }

  const SolePose& offset(Side s) const { return offset_[static_cast<int>(s)]; }

  void checkStance() const {
    if (nominal_separation_ < cfg_.min_foot_separation)
      throw WalkingError("walking config: min_foot_separation " + fmt(cfg_.min_foot_separation) +
                         " m exceeds the model's nominal stance " + fmt(nominal_separation_) +
                         " m");
    if (!solesClear(offset(Side::Left), offset(Side::Right), sole_length_, sole_width_,
                    cfg_.sole_clearance))
      throw WalkingError("walking config: sole_clearance " + fmt(cfg_.sole_clearance) +
                         " m is not met even by the nominal stance");
  }

  // Whether the swing foot may land at `to` given the support sole (step limits, no crossing).
  bool landingOk(const SolePose& support, const SolePose& to, Side swing) const {
    const SolePose r = landingRelativeToSupport(support, to, swing);
    const double eps = 1e-9;
    return r.x <= cfg_.max_forward + eps && r.x >= -cfg_.max_backward - eps &&
           r.y >= cfg_.min_foot_separation - eps &&
           r.y <= nominal_separation_ + cfg_.max_lateral + eps && r.yaw <= cfg_.max_turn + eps &&
           r.yaw >= -cfg_.max_turn_inward - eps &&
           solesClear(support, to, sole_length_, sole_width_, cfg_.sole_clearance - eps);
  }

  // Feet order for a sub-move from a side-by-side stance: the outer foot of a lateral move or a
  // turn first, else alternate.
  std::array<Side, 2> preferredOrder(const SolePose& delta, Side alternate) const {
    Side first = alternate;
    if (std::abs(delta.y) > 1e-9)
      first = delta.y > 0 ? Side::Left : Side::Right;
    else if (std::abs(delta.yaw) > 1e-9)
      first = delta.yaw > 0 ? Side::Left : Side::Right;
    return {first, other(first)};
  }

  // Maximal hip-ankle distance of both legs in double support, base midway between the soles.
  double reachNeeded(const SolePose& left, const SolePose& right, double waist) const {
    const SolePose base =
        midPose(left, right).compose(midPose(offset(Side::Left), offset(Side::Right)).inverse());
    double worst = 0.0;
    for (Side s : {Side::Left, Side::Right}) {
      const model::LegGeometry& g = model_.legGeometry(s);
      const SolePose hip_xy = base.compose({g.hip.x(), g.hip.y(), 0.0});
      const SolePose& sole = s == Side::Left ? left : right;
      const Eigen::Vector3d hip(hip_xy.x, hip_xy.y, waist + g.hip.z());
      const Eigen::Vector3d ankle(sole.x, sole.y, g.ankle_height);
      worst = std::max(worst, (hip - ankle).norm());
    }
    return worst;
  }

  double reachLimit() const {
    const model::LegGeometry& g = model_.legGeometry(Side::Left);
    return g.thigh + g.shank - cfg_.reach_margin;
  }

  // CoM of the standing posture at this waist in base_link (x, y): the pattern generator puts
  // the whole-body CoM on the ZMP path, so base_link sits this far behind the CoM.
  Eigen::Vector2d comOffset(double waist) const {
    auto it = com_offset_.find(waist);
    if (it == com_offset_.end())
      it = com_offset_
               .emplace(waist, model_
                                   .centerOfMass(model_.standingPosture(std::clamp(
                                       waist, model_.minWaistHeight(), model_.maxWaistHeight())))
                                   .head<2>())
               .first;
    return it->second;
  }

  // Estimated base_link (x, y, yaw) on the ground when the soles stand at l and r and the CoM is
  // midway between them (double support).
  SolePose stanceBase(const SolePose& l, const SolePose& r, double waist) const {
    const Eigen::Vector2d c = comOffset(waist);
    return midPose(l, r).compose(mid_offset_inverse_).compose({-c.x(), -c.y(), 0.0});
  }

  // Both legs by model::LegIk with the base at `base` (ground pose, height waist): every joint at least
  // joint_limit_margin inside its limits. Else false and *why names the joint.
  bool legsWithinLimits(const SolePose& base, double yaw, double waist,
                        const Eigen::Isometry3d& l_sole, const Eigen::Isometry3d& r_sole,
                        std::string* why) const {
    Eigen::Isometry3d b = Eigen::Isometry3d::Identity();
    b.translation() = Eigen::Vector3d(base.x, base.y, waist);
    b.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).matrix();
    const double m = cfg_.joint_limit_margin;
    for (Side s : {Side::Left, Side::Right}) {
      const model::LegIk& ik = *ik_[static_cast<int>(s)];
      const model::LegIkResult r = ik.solveSole(b, s == Side::Left ? l_sole : r_sole);
      if (r.status == model::LegIkResult::Status::OutOfReach) {
        *why = r.reason;
        return false;
      }
      for (int j = 0; j < 6; ++j) {
        const double lo = ik.lowerLimits()[j], hi = ik.upperLimits()[j];
        if (r.q[j] < lo + m || r.q[j] > hi - m) {
          std::ostringstream os;
          os.precision(4);
          os << ik.jointNames()[j] << " = " << r.q[j] << " rad, not within its limits [" << lo
             << ", " << hi << "] rad with joint_limit_margin " << m << " rad";
          *why = os.str();
          return false;
        }
      }
    }
    return true;
  }

  // The leg IK along one step: the double-support stances before and after (base at the
  // stance's CoM-centred pose) and samples of the swing (the swing trajectory's pose, lifted),
  // with the base interpolated between the stances in time. The CoM advances roughly uniformly
  // and passes mid-stance in the middle of each double support; a segment's first step starts
  // from rest. The lateral sway towards the support foot is left out: it only lengthens the
  // legs' hip-ankle lines (less knee and ankle-pitch bend), which joint_limit_margin covers for
  // the rolls.
  bool stepWithinLimits(Side swing, const SolePose& from, const SolePose& to,
                        const SolePose& support, double waist, bool first, bool squaring,
                        std::string* why) const {
    const bool left = swing == Side::Left;
    const SolePose b0 = stanceBase(left ? from : support, left ? support : from, waist);
    const SolePose b1 = stanceBase(left ? to : support, left ? support : to, waist);
    const Eigen::Isometry3d sup = solePoseOnGround(support);
    const double t_pass0 = first ? 0.0 : 0.5 * t_ds_;  // base at b0 this long before lift-off
    const double span = t_pass0 + t_ss_ + 0.5 * t_ds_;
    // Lateral sway: the CoM leans towards the support sole by this share of the way (measured
    // on the generator's walks: 0.6-0.71 in steady walking, 0.88-0.94 in a segment's first and
    // last steps, whose ZMP transfers are long). Checked with and without it (it bends the hip
    // and ankle rolls, its absence the knee and ankle pitch).
    const double sway = first || squaring ? 0.95 : 0.75;
    const Eigen::Vector2d c = comOffset(waist);
    auto check = [&](const SolePose& base, const Eigen::Isometry3d& sw, double yaw) {
      const Eigen::Vector2d ey(-std::sin(yaw), std::cos(yaw));
      const Eigen::Vector2d com = base.position() + Eigen::Rotation2Dd(yaw) * c;
      const Eigen::Vector2d lean = sway * ey.dot(support.position() - com) * ey;
      const SolePose leaning{base.x + lean.x(), base.y + lean.y(), 0.0};
      return legsWithinLimits(base, yaw, waist, left ? sw : sup, left ? sup : sw, why) &&
             legsWithinLimits(leaning, yaw, waist, left ? sw : sup, left ? sup : sw, why);
    };
    if (!check(b0, solePoseOnGround(from), midPose(from, support).yaw)) return false;
    if (!check(b1, solePoseOnGround(to), midPose(to, support).yaw)) return false;
    const int samples = 10;
    for (int k = 0; k <= samples; ++k) {
      const double tau = static_cast<double>(k) / samples;
      const SwingSample sw = swingFoot(from, to, 0.0, 1.0, cfg_.swing_height, tau);
      const SolePose ground{sw.pose.translation().x(), sw.pose.translation().y(), sw.yaw};
      // The CoM leads or lags the uniform estimate (e.g. walking backwards): also a tenth of
      // the span earlier and later.
      for (double lead : {0.0, -0.1, 0.1}) {
        const double s = std::clamp((t_pass0 + tau * t_ss_) / span + lead, 0.0, 1.0);
        const SolePose base{b0.x + s * (b1.x - b0.x), b0.y + s * (b1.y - b0.y), 0.0};
        if (!check(base, sw.pose, midPose(ground, support).yaw)) {
          *why = "at " + fmt(tau * 100) + "% of the swing: " + *why;
          return false;
        }
      }
    }
    return true;
  }

  // Whether the legs can take a step in place (lift a foot and set it down) from a square
  // stance at base_ at this waist height; no split of a move can do better.
  bool stepInPlaceOk(double waist, std::string* why) const {
    for (Side s : {Side::Left, Side::Right}) {
      const SolePose foot = base_.compose(offset(s)), sup = base_.compose(offset(other(s)));
      if (!stepWithinLimits(s, foot, foot, sup, waist, true, true, why)) return false;
    }
    return true;
  }

  struct Saved {
    SolePose base, left, right;
    bool square, has_swung;
    Side last_swing;
    int steps;
    std::size_t items;
  };
  Saved save() const {
    return {base_, left_, right_, square_, has_swung_, last_swing_, steps_, items_.size()};
  }
  void restore(const Saved& s) {
    base_ = s.base;
    left_ = s.left;
    right_ = s.right;
    square_ = s.square;
    has_swung_ = s.has_swung;
    last_swing_ = s.last_swing;
    steps_ = s.steps;
    items_.resize(s.items);
  }

  void addStep(Side swing, const SolePose& to, int command, bool squaring, double waist) {
    SolePose& foot = swing == Side::Left ? left_ : right_;
    const SolePose& support = swing == Side::Left ? right_ : left_;
    if (!squaring && !landingOk(support, to, swing))
      throw WalkingError(describe(commands_, command) + ": internal error, step outside limits",
                         command);
    const SolePose l = swing == Side::Left ? to : left_;
    const SolePose r = swing == Side::Right ? to : right_;
    const double need = reachNeeded(l, r, waist);
    if (need > reachLimit())
      throw WalkingError(describe(commands_, command) + ": footstep " + std::to_string(steps_) +
                             " exceeds the leg's reach at waist height " + fmt(waist) +
                             " m: hip-ankle distance " + fmt(need) +
                             " m > thigh + shank - reach_margin = " + fmt(reachLimit()) + " m",
                         command);
    if (checking_) {
      const bool first = items_.empty() || !items_.back().is_step;
      std::string why;
      if (!stepWithinLimits(swing, foot, to, support, waist, first, squaring, &why))
        throw LimitFailure{"footstep " + std::to_string(steps_) + ": " + why};
    }
    Item it{true, {swing, foot, to, command, squaring}, {}};
    items_.push_back(it);
    ++steps_;
    foot = to;
  }

  void squareUp(int command, double waist) {
    if (square_) return;
    const Side s = other(last_swing_);
    addStep(s, base_.compose(offset(s)), command, true, waist);
    last_swing_ = s;
    square_ = true;
  }

  // The steps of Move command i split into n sub-moves delta (the last one lands exactly on
  // start * command).
  void walkMove(int i, const WalkCommand& c, int n, const SolePose& delta, double waist) {
    const SolePose cmd_start = base_;
    for (int k = 1; k <= n; ++k) {
      const SolePose next =
          k == n ? cmd_start.compose({c.dx, c.dy, c.dtheta}) : base_.compose(delta);
      // The foot that would step next in the alternating gait, if its landing is allowed;
      // otherwise (inner foot of a lateral move or turn) it first steps beside the support.
      bool done = false;
      if (!square_) {
        const Side s = other(last_swing_);
        const SolePose to = next.compose(offset(s));
        if (landingOk(s == Side::Left ? right_ : left_, to, s)) {
          addStep(s, to, i, false, waist);
          last_swing_ = s;
          done = true;
        } else {
          squareUp(i, waist);
        }
      }
      if (!done) {
        const Side alternate = has_swung_ ? other(last_swing_) : Side::Left;
        bool placed = false;
        for (Side s : preferredOrder(delta, alternate)) {
          const SolePose to = next.compose(offset(s));
          if (landingOk(s == Side::Left ? right_ : left_, to, s)) {
            addStep(s, to, i, false, waist);
            last_swing_ = s;
            placed = true;
            break;
          }
        }
        if (!placed)
          throw WalkingError(
              describe(commands_, i) + ": no foot can take the step within " + "the step limits",
              i);
        square_ = false;
      }
      has_swung_ = true;
      base_ = next;
    }
  }

  void build(const SolePose& start_base, double start_waist) {
    const double hmin = model_.minWaistHeight(), hmax = model_.maxWaistHeight();
    if (!std::isfinite(start_base.x) || !std::isfinite(start_base.y) ||
        !std::isfinite(start_base.yaw))
      throw WalkingError("start pose: x, y, yaw must be finite");
    if (!std::isfinite(start_waist) || start_waist < hmin - 1e-9 || start_waist > hmax + 1e-9)
      throw WalkingError("start waist height " + fmt(start_waist) +
                         " m is outside the model's range [" + fmt(hmin) + ", " + fmt(hmax) +
                         "] m");
    checkStance();
    base_ = start_base;
    left_ = base_.compose(offset(Side::Left));
    right_ = base_.compose(offset(Side::Right));
    double waist = start_waist;
    const int max_split = 10000;
    for (int i = 0; i < static_cast<int>(commands_.size()); ++i) {
      const WalkCommand& c = commands_[i];
      if (!std::isfinite(c.dx) || !std::isfinite(c.dy) || !std::isfinite(c.dtheta) ||
          !std::isfinite(c.dz))
        throw WalkingError(describe(commands_, i) + ": values must be finite (NaN or inf given)",
                           i);
      if (c.type == WalkCommand::Type::WaistHeight) {
        if (c.dx != 0.0 || c.dy != 0.0 || c.dtheta != 0.0)
          throw WalkingError(
              describe(commands_, i) + ": a waist command must have dx = dy = " + "dtheta = 0", i);
        const double h = waist + c.dz;
        if (h < hmin - 1e-9 || h > hmax + 1e-9)
          throw WalkingError(describe(commands_, i) + ": waist height " + fmt(h) +
                                 " m is outside the model's range [" + fmt(hmin) + ", " +
                                 fmt(hmax) + "] m",
                             i);
        if (c.dz == 0.0) continue;
        squareUp(last_command_, waist);
        Item it{false, {}, {waist, h, i}};
        items_.push_back(it);
        waist = h;
        continue;
      }
      if (c.dz != 0.0)
        throw WalkingError(
            describe(commands_, i) + ": a move must have dz = 0 (use a waist " + "command)", i);
      if (std::abs(c.dtheta) >= 2.0 * M_PI)
        throw WalkingError(describe(commands_, i) + ": |dtheta| must be below 360 deg", i);
      if (c.dx == 0.0 && c.dy == 0.0 && c.dtheta == 0.0) continue;
      // Smallest split whose sub-move one foot can take from a side-by-side stance.
      int n = 1;
      SolePose delta;
      for (;; ++n) {
        if (n > max_split)
          throw WalkingError(
              describe(commands_, i) + ": cannot be divided into steps within " + "the step limits",
              i);
        delta = rootOf(c.dx, c.dy, c.dtheta, n);
        bool ok = false;
        for (Side s : {Side::Left, Side::Right})
          ok = ok || landingOk(offset(other(s)), delta.compose(offset(s)), s);
        if (ok) break;
      }
      // Joint limits: split further until every step of the command (and the stop after it)
      // keeps the legs inside their limits at this waist height (a trial run, rolled back).
      std::string why;
      const int n_min = n;
      for (;; ++n) {
        delta = rootOf(c.dx, c.dy, c.dtheta, n);
        const Saved saved = save();
        checking_ = true;
        bool ok = true;
        try {
          walkMove(i, c, n, delta, waist);
          if (!square_) squareUp(i, waist);
        } catch (const LimitFailure& f) {
          ok = false;
          why = f.reason;
        }
        checking_ = false;
        restore(saved);
        if (ok) break;
        // No split does better than stepping in place.
        if (n == n_min && !stepInPlaceOk(waist, &why))
          throw WalkingError(describe(commands_, i) + ": cannot be walked within the joint " +
                                 "limits at waist height " + fmt(waist) +
                                 " m, not even a step in place: " + why,
                             i);
        // Shorter steps stop helping once they are this small (the leg cannot go lower).
        if (n >= max_split || (n > n_min && std::hypot(delta.x, delta.y) < 0.002 &&
                               std::abs(delta.yaw) < 0.2 * M_PI / 180.0))
          throw WalkingError(describe(commands_, i) + ": cannot be divided into steps within " +
                                 "the joint limits at waist height " + fmt(waist) + " m (" +
                                 std::to_string(n) + " steps tried): " + why,
                             i);
      }
      walkMove(i, c, n, delta, waist);
      last_command_ = i;
    }
    if (!square_) squareUp(last_command_, waist);
    final_waist_ = waist;
  }

  const WalkCommands& commands_;
  const model::RobotModel& model_;
  const WalkingConfig& cfg_;
  std::array<SolePose, 2> offset_;
  double sole_length_ = 0, sole_width_ = 0, nominal_separation_ = 0;
  SolePose base_, left_, right_;
  bool square_ = true, has_swung_ = false;
  Side last_swing_ = Side::Right;
  int last_command_ = -1;
  int steps_ = 0;  // footsteps so far (error messages count them from 0)
  double final_waist_ = 0.0;
  std::vector<Item> items_;
  SolePose mid_offset_inverse_;
  std::array<std::unique_ptr<model::LegIk>, 2> ik_;  // by model::Side
  double t_ds_ = 0.0, t_ss_ = 0.0;
  bool checking_ = false;  // addStep checks the joint limits (trial run of a split)
  mutable std::map<double, Eigen::Vector2d> com_offset_;
};

class Timeline {
 public:
  Timeline(FootstepPlan* plan, const WalkingConfig& cfg) : plan_(plan), cfg_(cfg) {}

  static int ticksOf(double t, double dt) { return static_cast<int>(std::lround(t / dt)); }

  void add(int ticks, Support support, const SolePose& l1, const SolePose& r1, double w0, double w1,
           const Eigen::Vector2d& zmp1, int footstep, int command) {
    if (ticks <= 0) return;
    Phase ph;
    ph.tick_begin = tick_;
    ph.tick_end = tick_ + ticks;
    ph.t_begin = ph.tick_begin * cfg_.dt;
    ph.t_end = ph.tick_end * cfg_.dt;
    ph.support = support;
    ph.left_begin = left_;
    ph.right_begin = right_;
    ph.left_end = l1;
    ph.right_end = r1;
    ph.waist_begin = w0;
    ph.waist_end = w1;
    ph.zmp_begin = zmp_;
    ph.zmp_end = zmp1;
    ph.footstep = footstep;
    ph.command = command;
    plan_->phases.push_back(ph);
    tick_ += ticks;
    left_ = l1;
    right_ = r1;
    zmp_ = zmp1;
  }

  void stand(double time, double waist) {
    add(ticksOf(time, cfg_.dt), Support::Double, left_, right_, waist, waist, midZmp(), -1, -1);
  }
  Eigen::Vector2d midZmp() const { return 0.5 * (left_.position() + right_.position()); }

  FootstepPlan* plan_;
  const WalkingConfig& cfg_;
  int tick_ = 0;
  SolePose left_, right_;
  Eigen::Vector2d zmp_{0, 0};
};

}  // namespace

double lowestWalkingWaistHeight(const model::RobotModel& model, const WalkingConfig& config) {
  config.validate("walking config");
  const WalkCommands none;
  Planner planner(none, model, config);
  std::string why;
  double lo = model.minWaistHeight(), hi = model.halfSittingWaistHeight();
  if (planner.stepInPlaceOk(lo, &why)) return lo;
  if (!planner.stepInPlaceOk(hi, &why))
    throw WalkingError("the legs cannot step in place within their joint limits at the " +
                       std::string("half-sitting waist height: ") + why);
  // Lower waists bend the knees and ankles further: bisect the feasibility boundary.
  while (hi - lo > 1e-5) {
    const double mid = 0.5 * (lo + hi);
    (planner.stepInPlaceOk(mid, &why) ? hi : lo) = mid;
  }
  return hi;
}

FootstepPlan planFootsteps(const WalkCommands& commands, const SolePose& start_base,
                           double start_waist, const model::RobotModel& model,
                           const WalkingConfig& config) {
  config.validate("walking config");
  Planner planner(commands, model, config);
  planner.build(start_base, start_waist);

  FootstepPlan plan;
  plan.dt = config.dt;
  plan.start_base = start_base;
  plan.final_base = planner.base_;
  plan.start_left = start_base.compose(planner.offset(Side::Left));
  plan.start_right = start_base.compose(planner.offset(Side::Right));
  plan.final_left = planner.left_;
  plan.final_right = planner.right_;
  plan.start_waist = start_waist;
  plan.final_waist = planner.final_waist_;

  Timeline tl(&plan, config);
  tl.left_ = plan.start_left;
  tl.right_ = plan.start_right;
  tl.zmp_ = tl.midZmp();
  const auto& items = planner.items_;
  if (items.empty()) {
    Phase ph;
    ph.left_begin = ph.left_end = plan.start_left;
    ph.right_begin = ph.right_end = plan.start_right;
    ph.waist_begin = ph.waist_end = start_waist;
    ph.zmp_begin = ph.zmp_end = tl.zmp_;
    plan.phases.push_back(ph);
    return plan;
  }
  const double dt = config.dt;
  const int t_ds = Timeline::ticksOf(config.doubleSupportTime(), dt);
  const int t_ss = Timeline::ticksOf(config.singleSupportTime(), dt);
  const int t_ss_transfer = Timeline::ticksOf(config.start_stop_transfer_time, dt);
  double waist = start_waist;
  tl.stand(config.initial_standing_time, waist);
  for (std::size_t k = 0; k < items.size(); ++k) {
    const Item& it = items[k];
    if (!it.is_step) {
      const double T = std::max(config.min_waist_change_time,
                                1.875 * std::abs(it.waist.to - it.waist.from) /
                                    config.waist_change_speed);  // quintic peak speed
      tl.stand(config.stop_standing_time, waist);
      tl.add(static_cast<int>(std::ceil(T / dt - 1e-9)), Support::Double, tl.left_, tl.right_,
             waist, it.waist.to, tl.midZmp(), -1, it.waist.command);
      waist = it.waist.to;
      tl.stand(config.stop_standing_time, waist);
      continue;
    }
    const StepItem& s = it.step;
    const bool first = k == 0 || !items[k - 1].is_step;
    const bool last = k + 1 == items.size() || !items[k + 1].is_step;
    const SolePose& support = s.swing == Side::Left ? tl.right_ : tl.left_;
    const Eigen::Vector2d sup = support.position();
    tl.add(first ? t_ss_transfer : t_ds, Support::Double, tl.left_, tl.right_, waist, waist, sup,
           -1, s.command);
    Footstep fs;
    fs.swing = s.swing;
    fs.from = s.from;
    fs.to = s.to;
    fs.command = s.command;
    fs.squaring = s.squaring;
    fs.t_liftoff = tl.tick_ * dt;
    fs.t_touchdown = (tl.tick_ + t_ss) * dt;
    plan.footsteps.push_back(fs);
    const int idx = static_cast<int>(plan.footsteps.size()) - 1;
    if (s.swing == Side::Left)
      tl.add(t_ss, Support::Right, s.to, tl.right_, waist, waist, sup, idx, s.command);
    else
      tl.add(t_ss, Support::Left, tl.left_, s.to, waist, waist, sup, idx, s.command);
    if (last)
      tl.add(t_ss_transfer, Support::Double, tl.left_, tl.right_, waist, waist, tl.midZmp(), -1,
             s.command);
  }
  tl.stand(config.final_standing_time, waist);
  plan.num_ticks = tl.tick_;
  plan.duration = plan.num_ticks * dt;
  return plan;
}

}  // namespace walking
}  // namespace humanoid_mldof
