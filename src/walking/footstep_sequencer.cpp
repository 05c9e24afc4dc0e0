#include "humanoid_mldof/walking/footstep_sequencer.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "humanoid_mldof/common/uneven_split.h"
#include "humanoid_mldof/walking/swing_trajectory.h"
#include "humanoid_mldof/walking/walk_bound.h"

namespace humanoid_mldof {
namespace walking {

using model::Side;

namespace {

// Upper bound of a move's split (a step of a few millimetres: the move is unwalkable).
constexpr int kMaxSplit = 10000;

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
    os << " (move dx=" << c.dx << " dy=" << c.dy << " dtheta=" << c.dtheta
       << (c.dz != 0.0 ? " dz=" + fmt(c.dz) : std::string()) << ")";
  else if (c.type == WalkCommand::Type::WaistHeight)
    os << " (waist dz=" << c.dz << ")";
  else
    os << " (joints, " << c.joints.size() << " named)";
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

// Share f of g along the arc: exp(f log g) in SE(2).
SolePose shareOf(double dx, double dy, double dtheta, double f) {
  const Eigen::Vector2d v = arcMatrix(dtheta).inverse() * Eigen::Vector2d(dx, dy);
  const double th = dtheta * f;
  const Eigen::Vector2d t = arcMatrix(th) * (v * f);
  return {t.x(), t.y(), th};
}

SequenceFailure failure(SequenceFailure::Reason reason, int command, std::string message,
                        std::string joint = {}) {
  SequenceFailure f;
  f.reason = reason;
  f.command = command;
  f.joint = std::move(joint);
  f.message = std::move(message);
  return f;
}

}  // namespace

// The state of one sequence() call: where the feet stand and what was sequenced so far.
struct FootstepSequencer::Walk {
  struct Stance {
    SolePose base, left, right;
    bool square = true, has_swung = false;
    Side last_swing = Side::Right;
    int steps = 0;            // footsteps so far (error messages count them from 0)
    bool after_step = false;  // the last item is a step (else a segment starts)
  };
  const WalkCommands* commands = nullptr;
  Stance stance;
  std::vector<SequenceItem> items;
  bool check_joints = false;   // addStep checks the joint limits (a trial split)
  int last_command = -1;       // the last Move walked
  model::JointVector posture;  // the upper body in force (all joints, jointNames() order)
  // The waist ramp of the Move being walked (a Move with dz): its steps' heights follow one
  // quintic in time over the move's `count` steps.
  struct Ramp {
    bool active = false;
    bool counting = false;  // only counting the move's steps: no reach or joint checks
    int index = -1;         // into FootstepSequence::ramps
    double from = 0.0, to = 0.0;
    int first_step = 0;          // Stance::steps at the move's first step
    int count = 0;               // the move's steps
    bool segment_start = false;  // the move's first step starts a walking segment
  } ramp;

  // A trial continuation of this walk: same stance, its own items, joint limits checked.
  Walk trial() const {
    Walk t;
    t.commands = commands;
    t.stance = stance;
    t.check_joints = true;
    t.last_command = last_command;
    t.posture = posture;
    t.ramp = ramp;
    return t;
  }
};

FootstepSequencer::FootstepSequencer(const model::RobotModel& model, const WalkingConfig& cfg)
    : model_(model), cfg_(cfg) {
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
  half_sitting_ = model.halfSitting();
  balance_ = std::make_unique<model::StandingBalance>(model);
  leg_joint_.assign(model.numJoints(), false);
  for (Side s : {Side::Right, Side::Left})
    for (int j : model.legJoints(s)) leg_joint_[static_cast<std::size_t>(j)] = true;
}

FootstepSequencer::~FootstepSequencer() = default;

// --- checks -------------------------------------------------------------------------------------

FootstepSequencer::Failure FootstepSequencer::checkStance() const {
  using R = SequenceFailure::Reason;
  if (nominal_separation_ < cfg_.min_foot_separation)
    return failure(R::Input, -1,
                   "walking config: min_foot_separation " + fmt(cfg_.min_foot_separation) +
                       " m exceeds the model's nominal stance " + fmt(nominal_separation_) + " m");
  if (!solesClear(footOffset(Side::Left), footOffset(Side::Right), sole_length_, sole_width_,
                  cfg_.sole_clearance))
    return failure(R::Input, -1,
                   "walking config: sole_clearance " + fmt(cfg_.sole_clearance) +
                       " m is not met even by the nominal stance");
  return std::nullopt;
}

FootstepSequencer::Failure FootstepSequencer::checkStart(const SolePose& start_base,
                                                         double start_waist) const {
  using R = SequenceFailure::Reason;
  const double hmin = model_.minWaistHeight(), hmax = model_.maxWaistHeight();
  if (!std::isfinite(start_base.x) || !std::isfinite(start_base.y) ||
      !std::isfinite(start_base.yaw))
    return failure(R::Input, -1, "start pose: x, y, yaw must be finite");
  if (!std::isfinite(start_waist) || start_waist < hmin - 1e-9 || start_waist > hmax + 1e-9)
    return failure(R::Input, -1,
                   "start waist height " + fmt(start_waist) + " m is outside the model's range [" +
                       fmt(hmin) + ", " + fmt(hmax) + "] m");
  return checkStance();
}

FootstepSequencer::Failure FootstepSequencer::checkCommand(const Walk& walk, int i,
                                                           double waist) const {
  using R = SequenceFailure::Reason;
  const WalkCommands& commands = *walk.commands;
  const WalkCommand& c = commands[i];
  if (!std::isfinite(c.dx) || !std::isfinite(c.dy) || !std::isfinite(c.dtheta) ||
      !std::isfinite(c.dz))
    return failure(R::Input, i,
                   describe(commands, i) + ": values must be finite (NaN or inf given)");
  if (c.type == WalkCommand::Type::Joints) return checkJoints(walk, i);
  if (!c.joints.empty())
    return failure(R::Input, i,
                   describe(commands, i) + ": only a joints command names joints (" +
                       std::to_string(c.joints.size()) + " given)");
  if (c.type == WalkCommand::Type::WaistHeight) {
    const double hmin = model_.minWaistHeight(), hmax = model_.maxWaistHeight();
    if (c.dx != 0.0 || c.dy != 0.0 || c.dtheta != 0.0)
      return failure(
          R::Input, i,
          describe(commands, i) + ": a waist command must have dx = dy = " + "dtheta = 0");
    const double h = waist + c.dz;
    if (h < hmin - 1e-9 || h > hmax + 1e-9)
      return failure(R::Input, i,
                     describe(commands, i) + ": waist height " + fmt(h) +
                         " m is outside the model's range [" + fmt(hmin) + ", " + fmt(hmax) +
                         "] m");
    return std::nullopt;
  }
  if (c.dz != 0.0) {
    const double hmin = model_.minWaistHeight(), hmax = model_.maxWaistHeight();
    const double h = waist + c.dz;
    if (h < hmin - 1e-9 || h > hmax + 1e-9)
      return failure(R::Input, i,
                     describe(commands, i) + ": waist height " + fmt(h) +
                         " m at the move's end is outside the model's range [" + fmt(hmin) + ", " +
                         fmt(hmax) + "] m");
    if (c.dx == 0.0 && c.dy == 0.0 && c.dtheta == 0.0)
      return failure(R::Input, i,
                     describe(commands, i) +
                         ": a move with dz must move (dx, dy or dtheta != 0); a waist change "
                         "in place is a waist command");
  }
  if (std::abs(c.dtheta) >= 2.0 * M_PI)
    return failure(R::Input, i, describe(commands, i) + ": |dtheta| must be below 360 deg");
  return std::nullopt;
}

FootstepSequencer::Failure FootstepSequencer::checkJoints(const Walk& walk, int i) const {
  using R = SequenceFailure::Reason;
  const WalkCommands& commands = *walk.commands;
  const WalkCommand& c = commands[i];
  const std::string what = describe(commands, i);
  if (c.dx != 0.0 || c.dy != 0.0 || c.dtheta != 0.0 || c.dz != 0.0)
    return failure(R::Input, i, what + ": a joints command must have dx = dy = dtheta = dz = 0");
  if (c.joints.empty()) return failure(R::Input, i, what + ": names no joint");
  std::vector<bool> seen(model_.numJoints(), false);
  for (const auto& [name, target] : c.joints) {
    const int j = model_.jointIndex(name);
    if (j < 0)
      return failure(R::Input, i, what + ": unknown joint '" + name + "' (not in the URDF)", name);
    const std::size_t u = static_cast<std::size_t>(j);
    if (leg_joint_[u])
      return failure(R::Input, i,
                     what + ": joint '" + name +
                         "' is a leg joint (the legs walk; only upper-body joints can be "
                         "commanded)",
                     name);
    if (seen[u]) return failure(R::Input, i, what + ": joint '" + name + "' named twice", name);
    seen[u] = true;
    const model::JointInfo& info = model_.joints()[u];
    if (!std::isfinite(target))
      return failure(R::Input, i, what + ": joint '" + name + "': target must be finite", name);
    if (target < info.lower - 1e-9 || target > info.upper + 1e-9)
      return failure(R::Input, i,
                     what + ": joint '" + name + "': target " + fmt(target) +
                         " rad is outside its URDF limits [" + fmt(info.lower) + ", " +
                         fmt(info.upper) + "] rad",
                     name);
  }
  return std::nullopt;
}

// How far base_link sits further ahead of the CoM (base_link x, y) at an upper-body posture
// than at half-sitting: minus model::StandingBalance's shift of base_link (the same shift the
// planner places the body with).
Eigen::Vector2d FootstepSequencer::upperShift(const model::JointVector& posture) const {
  bool nominal = true;
  for (std::size_t j = 0; j < leg_joint_.size(); ++j) {
    const auto i = static_cast<Eigen::Index>(j);
    nominal = nominal && (leg_joint_[j] || posture[i] == half_sitting_[i]);
  }
  if (nominal) return {0.0, 0.0};
  return -balance_->at(model_.halfSittingWaistHeight(), posture).shift;
}

// Whether the swing foot may land at `to` given the support sole (step limits, no crossing).
bool FootstepSequencer::landingOk(const SolePose& support, const SolePose& to, Side swing) const {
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
std::array<Side, 2> FootstepSequencer::preferredOrder(const SolePose& delta, Side alternate) const {
  Side first = alternate;
  if (std::abs(delta.y) > 1e-9)
    first = delta.y > 0 ? Side::Left : Side::Right;
  else if (std::abs(delta.yaw) > 1e-9)
    first = delta.yaw > 0 ? Side::Left : Side::Right;
  return {first, other(first)};
}

// Maximal hip-ankle distance of both legs in double support, base midway between the soles.
double FootstepSequencer::reachNeeded(const SolePose& left, const SolePose& right,
                                      double waist) const {
  const SolePose base =
      midPose(left, right)
          .compose(midPose(footOffset(Side::Left), footOffset(Side::Right)).inverse());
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

double FootstepSequencer::reachLimit() const {
  const model::LegGeometry& g = model_.legGeometry(Side::Left);
  return g.thigh + g.shank - cfg_.reach_margin;
}

// CoM of the standing posture at this waist in base_link (x, y): the pattern generator puts
// the whole-body CoM on the ZMP path, so base_link sits this far behind the CoM.
Eigen::Vector2d FootstepSequencer::comOffset(double waist) const {
  auto it = com_offset_.find(waist);
  if (it == com_offset_.end()) {
    const double w = std::clamp(waist, model_.minWaistHeight(), model_.maxWaistHeight());
    it = com_offset_.emplace(waist, model_.centerOfMass(model_.standingPosture(w)).head<2>()).first;
  }
  return it->second + upper_shift_;
}

// Estimated base_link (x, y, yaw) on the ground when the soles stand at l and r and the CoM is
// midway between them (double support).
SolePose FootstepSequencer::stanceBase(const SolePose& l, const SolePose& r, double waist) const {
  const Eigen::Vector2d c = comOffset(waist);
  return midPose(l, r).compose(mid_offset_inverse_).compose({-c.x(), -c.y(), 0.0});
}

// Both legs by model::LegIk with the base at `base` (ground pose, height waist): every joint at
// least joint_limit_margin inside its limits, else the joint that is not.
std::optional<FootstepSequencer::LimitViolation> FootstepSequencer::legsOutsideLimits(
    const SolePose& base, double yaw, double waist, const Eigen::Isometry3d& l_sole,
    const Eigen::Isometry3d& r_sole) const {
  Eigen::Isometry3d b = Eigen::Isometry3d::Identity();
  b.translation() = Eigen::Vector3d(base.x, base.y, waist);
  b.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).matrix();
  const double m = cfg_.joint_limit_margin;
  for (Side s : {Side::Left, Side::Right}) {
    const model::LegIk& ik = *ik_[static_cast<int>(s)];
    const model::LegIkResult r = ik.solveSole(b, s == Side::Left ? l_sole : r_sole);
    if (r.status == model::LegIkResult::Status::OutOfReach) return LimitViolation{{}, r.reason};
    for (int j = 0; j < 6; ++j) {
      const double lo = ik.lowerLimits()[j], hi = ik.upperLimits()[j];
      if (r.q[j] < lo + m || r.q[j] > hi - m) {
        std::ostringstream os;
        os.precision(4);
        os << ik.jointNames()[j] << " = " << r.q[j] << " rad, not within its limits [" << lo << ", "
           << hi << "] rad with joint_limit_margin " << m << " rad";
        return LimitViolation{ik.jointNames()[j], os.str()};
      }
    }
  }
  return std::nullopt;
}

// The leg IK along one step: the double-support stances before and after (base at the
// stance's CoM-centred pose) and samples of the swing (the swing trajectory's pose, lifted),
// with the base interpolated between the stances in time. The CoM advances roughly uniformly
// and passes mid-stance in the middle of each double support; a segment's first step starts
// from rest.
std::optional<FootstepSequencer::LimitViolation> FootstepSequencer::stepOutsideLimits(
    Side swing, const SolePose& from, const SolePose& to, const SolePose& support, double waist,
    bool first, bool squaring) const {
  const bool left = swing == Side::Left;
  const SolePose b0 = stanceBase(left ? from : support, left ? support : from, waist);
  const SolePose b1 = stanceBase(left ? to : support, left ? support : to, waist);
  const Eigen::Isometry3d sup = solePoseOnGround(support);
  const double t_pass0 = first ? 0.0 : 0.5 * t_ds_;  // base at b0 this long before lift-off
  const double span = t_pass0 + t_ss_ + 0.5 * t_ds_;
  // Lateral sway: the CoM leans towards the support sole by this share of the way (measured
  // on the generator's walks with the single-support ZMP reference at the sole's centre:
  // 0.6-0.71 in steady walking, 0.88-0.94 in a segment's first and last steps, whose ZMP
  // transfers are long; with it zmp_inward_offset inside, the lean is about half as far, and
  // these shares are kept as a bound). Checked with and without it (it bends the hip and ankle
  // rolls, its absence the knee and ankle pitch).
  const double sway = first || squaring ? 0.95 : 0.75;
  const Eigen::Vector2d c = comOffset(waist);
  auto check = [&](const SolePose& base, const Eigen::Isometry3d& sw,
                   double yaw) -> std::optional<LimitViolation> {
    const Eigen::Vector2d ey(-std::sin(yaw), std::cos(yaw));
    const Eigen::Vector2d com = base.position() + Eigen::Rotation2Dd(yaw) * c;
    const Eigen::Vector2d lean = sway * ey.dot(support.position() - com) * ey;
    const SolePose leaning{base.x + lean.x(), base.y + lean.y(), 0.0};
    if (auto v = legsOutsideLimits(base, yaw, waist, left ? sw : sup, left ? sup : sw)) return v;
    return legsOutsideLimits(leaning, yaw, waist, left ? sw : sup, left ? sup : sw);
  };
  if (auto v = check(b0, solePoseOnGround(from), midPose(from, support).yaw)) return v;
  if (auto v = check(b1, solePoseOnGround(to), midPose(to, support).yaw)) return v;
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
      if (auto v = check(base, sw.pose, midPose(ground, support).yaw)) {
        v->why = "at " + fmt(tau * 100) + "% of the swing: " + v->why;
        return v;
      }
    }
  }
  return std::nullopt;
}

std::optional<FootstepSequencer::LimitViolation> FootstepSequencer::stepInPlaceOutsideLimits(
    const SolePose& base, double waist) const {
  for (Side s : {Side::Left, Side::Right}) {
    const SolePose foot = base.compose(footOffset(s)), sup = base.compose(footOffset(other(s)));
    if (auto v = stepOutsideLimits(s, foot, foot, sup, waist, true, true)) return v;
  }
  return std::nullopt;
}

bool FootstepSequencer::stepInPlaceOk(const SolePose& base, double waist, std::string* why) const {
  const auto v = stepInPlaceOutsideLimits(base, waist);
  if (v) *why = v->why;
  return !v;
}

// --- sequencing ---------------------------------------------------------------------------------

FootstepSequencer::Failure FootstepSequencer::addStep(Walk& walk, Side swing, const SolePose& to,
                                                      int command, bool squaring,
                                                      double waist) const {
  using R = SequenceFailure::Reason;
  Walk::Stance& st = walk.stance;
  SolePose& foot = swing == Side::Left ? st.left : st.right;
  const SolePose& support = swing == Side::Left ? st.right : st.left;
  const WalkCommands& commands = *walk.commands;
  if (!squaring && !landingOk(support, to, swing))
    return failure(R::StepLimits, command,
                   describe(commands, command) + ": internal error, step outside limits");
  const SolePose l = swing == Side::Left ? to : st.left;
  const SolePose r = swing == Side::Right ? to : st.right;
  // In a waist ramp the step is checked at the heights where it starts and where it lands (the
  // height is monotone in between).
  double heights[2] = {waist, waist};
  const bool ramp = walk.ramp.active;
  if (ramp) rampHeights(walk, &heights[0], &heights[1]);
  const int num_heights = heights[1] != heights[0] ? 2 : 1;
  for (int k = 0; k < num_heights && !(ramp && walk.ramp.counting); ++k) {
    const double h = heights[k];
    const double need = reachNeeded(l, r, h);
    if (need > reachLimit())
      return failure(R::Reach, command,
                     describe(commands, command) + ": footstep " + std::to_string(st.steps) +
                         " exceeds the leg's reach at waist height " + fmt(h) +
                         " m: hip-ankle distance " + fmt(need) +
                         " m > thigh + shank - reach_margin = " + fmt(reachLimit()) + " m");
    if (walk.check_joints) {
      if (auto v = stepOutsideLimits(swing, foot, to, support, h, !st.after_step, squaring))
        return failure(R::JointLimits, command,
                       "footstep " + std::to_string(st.steps) + ": " + v->why +
                           (ramp ? " (waist " + fmt(h) + " m in the ramp)" : std::string()),
                       v->joint);
    }
  }
  SequenceItem it;
  it.is_step = true;
  it.step = {swing, foot, to, command, squaring, ramp ? walk.ramp.index : -1};
  walk.items.push_back(it);
  st.after_step = true;
  ++st.steps;
  foot = to;
  return std::nullopt;
}

void FootstepSequencer::rampHeights(const Walk& walk, double* h0, double* h1) const {
  const Walk::Ramp& r = walk.ramp;
  // planFootsteps' timeline: step j is a double support (a segment's first one the longer ZMP
  // transfer) then a single support; the ramp runs from step 0's double support to the last
  // touchdown.
  const double lead = r.segment_start ? cfg_.start_stop_transfer_time : t_ds_;
  const double period = t_ds_ + t_ss_;
  const int j = walk.stance.steps - r.first_step;
  const int count = std::max(r.count, j + 1);  // counting: the step count is not known yet
  const double T = lead + t_ss_ + (count - 1) * period;
  const double t0 = j == 0 ? 0.0 : lead + t_ss_ + (j - 1) * period;
  const double t1 = lead + t_ss_ + j * period;
  *h0 = r.from + (r.to - r.from) * quinticProfile(t0 / T).p;
  *h1 = r.from + (r.to - r.from) * quinticProfile(t1 / T).p;
}

FootstepSequencer::Failure FootstepSequencer::squareUp(Walk& walk, int command,
                                                       double waist) const {
  Walk::Stance& st = walk.stance;
  if (st.square) return std::nullopt;
  const Side s = other(st.last_swing);
  if (auto f = addStep(walk, s, st.base.compose(footOffset(s)), command, true, waist)) return f;
  st.last_swing = s;
  st.square = true;
  return std::nullopt;
}

// The steps of Move command i by its split (the last sub-move lands exactly on
// start * command).
FootstepSequencer::Failure FootstepSequencer::walkMove(Walk& walk, int i, const Split& split,
                                                       double waist) const {
  const WalkCommand& c = (*walk.commands)[i];
  Walk::Stance& st = walk.stance;
  const SolePose cmd_start = st.base;
  const int n = split.n;
  const SolePose& delta = split.delta;
  if (split.uneven) {
    // The feet alternate, the outer one first: foot s lands at B_k F(s), the support stands at
    // B_k-1 F(other), so each landing is its share's sub-move from a square stance.
    const SolePose d_outer = shareOf(c.dx, c.dy, c.dtheta, split.outer_share);
    const SolePose d_inner = shareOf(c.dx, c.dy, c.dtheta, split.inner_share);
    for (int k = 1; k <= n; ++k) {
      const bool outer = k % 2 == 1;
      const Side s = outer ? split.outer : other(split.outer);
      const SolePose next = k == n ? cmd_start.compose({c.dx, c.dy, c.dtheta})
                                   : st.base.compose(outer ? d_outer : d_inner);
      // A previous move ended on the outer foot: the inner one closes up first.
      if (!st.square && st.last_swing == s)
        if (auto f = squareUp(walk, i, waist)) return f;
      const SolePose to = next.compose(footOffset(s));
      if (!landingOk(s == Side::Left ? st.right : st.left, to, s))
        return failure(
            SequenceFailure::Reason::StepLimits, i,
            describe(*walk.commands, i) + ": the uneven alternation leaves the " + "step limits");
      if (auto f = addStep(walk, s, to, i, false, waist)) return f;
      st.last_swing = s;
      st.square = false;
      st.has_swung = true;
      st.base = next;
    }
    return std::nullopt;
  }
  for (int k = 1; k <= n; ++k) {
    const SolePose next =
        k == n ? cmd_start.compose({c.dx, c.dy, c.dtheta}) : st.base.compose(delta);
    // The foot that would step next in the alternating gait, if its landing is allowed;
    // otherwise (inner foot of a lateral move or turn) it first steps beside the support.
    bool done = false;
    if (!st.square) {
      const Side s = other(st.last_swing);
      const SolePose to = next.compose(footOffset(s));
      if (landingOk(s == Side::Left ? st.right : st.left, to, s)) {
        if (auto f = addStep(walk, s, to, i, false, waist)) return f;
        st.last_swing = s;
        done = true;
      } else if (auto f = squareUp(walk, i, waist)) {
        return f;
      }
    }
    if (!done) {
      const Side alternate = st.has_swung ? other(st.last_swing) : Side::Left;
      bool placed = false;
      for (Side s : preferredOrder(delta, alternate)) {
        const SolePose to = next.compose(footOffset(s));
        if (landingOk(s == Side::Left ? st.right : st.left, to, s)) {
          if (auto f = addStep(walk, s, to, i, false, waist)) return f;
          st.last_swing = s;
          placed = true;
          break;
        }
      }
      if (!placed)
        return failure(SequenceFailure::Reason::StepLimits, i,
                       describe(*walk.commands, i) + ": no foot can take the step within " +
                           "the step limits");
      st.square = false;
    }
    st.has_swung = true;
    st.base = next;
  }
  return std::nullopt;
}

FootstepSequencer::Failure FootstepSequencer::stepLimitSplit(const Walk& walk, int i,
                                                             Split* split) const {
  const WalkCommand& c = (*walk.commands)[i];
  // A sub-move's landing from a square stance is also the landing of every step of the
  // alternating gait (foot s at B_k+1 F(s), the support at B_k F(other)): if both feet may take
  // it, the feet alternate (n + 1 steps, the inner foot toeing in on a turn), else the leading
  // foot steps and the other closes up (2 n).
  auto ok = [&](const SolePose& d, Side s) {
    return landingOk(footOffset(other(s)), d.compose(footOffset(s)), s);
  };
  int lead = 0;
  for (lead = 1;; ++lead) {
    if (lead > kMaxSplit)
      return failure(SequenceFailure::Reason::StepLimits, i,
                     describe(*walk.commands, i) + ": cannot be divided into steps within " +
                         "the step limits");
    const SolePose d = rootOf(c.dx, c.dy, c.dtheta, lead);
    if (ok(d, Side::Left) || ok(d, Side::Right)) break;
  }
  *split = Split{};
  split->n = lead;
  split->equal_steps = 2 * lead;
  // Alternating with m sub-moves beats closing up only while m + 1 < 2 lead.
  for (int m = lead; m + 1 < 2 * lead; ++m) {
    const SolePose d = rootOf(c.dx, c.dy, c.dtheta, m);
    if (ok(d, Side::Left) && ok(d, Side::Right)) {
      split->n = m;
      split->equal_steps = m + 1;
      break;
    }
  }
  split->delta = rootOf(c.dx, c.dy, c.dtheta, split->n);
  split->equal_n = split->n;
  // The uneven alternation can beat only a split that does not alternate at lead (its shares
  // fit no foot's below 1 / lead either), and has an outer foot (a lateral or turning move).
  const SolePose d_lead = rootOf(c.dx, c.dy, c.dtheta, lead);
  if (split->equal_steps <= lead + 1 ||
      (std::abs(d_lead.y) <= 1e-9 && std::abs(d_lead.yaw) <= 1e-9))
    return std::nullopt;
  const Side outer = preferredOrder(d_lead, Side::Left)[0];
  // Each sub-move moves the base at most walkDurationLowerBound's stride and turns it at most
  // max_turn, so the bound stays one.
  const double stride = std::hypot(cfg_.max_forward, stepLateralLimit(model_, cfg_));
  // The inner foot lands at least uneven_min_separation from the support.
  auto share_ok = [&](Side s, double f) {
    const SolePose d = shareOf(c.dx, c.dy, c.dtheta, f);
    if (std::hypot(d.x, d.y) > stride + 1e-9 || std::abs(d.yaw) > cfg_.max_turn + 1e-9 || !ok(d, s))
      return false;
    return s == outer ||
           landingRelativeToSupport(footOffset(other(s)), d.compose(footOffset(s)), s).y >=
               cfg_.uneven_min_separation - 1e-9;
  };
  const common::UnevenSplit u =
      common::unevenSplit([&](double f) { return share_ok(outer, f); },
                          [&](double f) { return share_ok(other(outer), f); }, split->equal_steps,
                          lead > 1 ? 1.0 / (lead - 1) : 1.0);
  if (u.n == 0 || !share_ok(outer, u.outer) || !share_ok(other(outer), u.inner))
    return std::nullopt;
  split->n = u.n;
  split->uneven = true;
  split->outer = outer;
  split->outer_share = u.outer;
  split->inner_share = u.inner;
  split->outer_max = u.outer_max;
  split->inner_max = u.inner_max;
  return std::nullopt;
}

FootstepSequencer::Failure FootstepSequencer::walkWithinJointLimits(Walk& walk, int i, Split split,
                                                                    double waist) const {
  using R = SequenceFailure::Reason;
  const WalkCommand& c = (*walk.commands)[i];
  const WalkCommands& commands = *walk.commands;
  const int n_min = split.equal_n;
  const bool ramp = walk.ramp.active;
  const double waist_after = ramp ? walk.ramp.to : waist;
  bool in_place_checked = false;
  for (;;) {
    const int n = split.n;
    const SolePose delta = split.delta;
    const bool uneven = split.uneven;
    // A trial on a copy of the walk: the move, then the stop after it (on a further copy, as
    // the next command may continue walking).
    Walk moved = walk.trial();
    Failure f;
    if (ramp) {
      // The split's steps first (the geometry does not depend on the height), so that each
      // step's heights on the ramp are known.
      Walk counted = walk.trial();
      counted.check_joints = false;
      counted.ramp.counting = true;
      f = walkMove(counted, i, split, waist);
      if (f && !uneven) return f;
      moved.ramp.count = counted.stance.steps - walk.stance.steps;
    }
    if (!f) f = walkMove(moved, i, split, waist);
    if (!f) {
      Walk stopped = moved.trial();
      stopped.ramp.active = false;
      f = squareUp(stopped, i, waist_after);
    }
    if (!f && ramp && !uneven) {
      // The ramp's time: the move's steps as planFootsteps times them.
      const double lead = walk.ramp.segment_start ? cfg_.start_stop_transfer_time : t_ds_;
      const int count = moved.ramp.count;
      const double T = lead + t_ss_ + (count - 1) * (t_ds_ + t_ss_);
      const double need = waistChangeTime(c.dz, cfg_);
      if (T < need - 1e-9)
        return failure(R::WaistRamp, i,
                       describe(commands, i) + ": its " + std::to_string(count) + " steps take " +
                           fmt(T) + " s, too short for the waist change of " + fmt(c.dz) +
                           " m while walking, which needs " + fmt(need) +
                           " s (waist_change_speed " + fmt(cfg_.waist_change_speed) +
                           " m/s, min_waist_change_time " + fmt(cfg_.min_waist_change_time) +
                           " s): a longer move, or a waist command (standing)");
    }
    if (!f && ramp && uneven) {
      const double lead = walk.ramp.segment_start ? cfg_.start_stop_transfer_time : t_ds_;
      const double T = lead + t_ss_ + (moved.ramp.count - 1) * (t_ds_ + t_ss_);
      if (T < waistChangeTime(c.dz, cfg_) - 1e-9)
        f = failure(R::WaistRamp, i, "the uneven alternation is too short for the ramp");
    }
    if (!f) {
      moved.ramp.active = false;
      walk.stance = moved.stance;
      walk.items.insert(walk.items.end(), moved.items.begin(), moved.items.end());
      walk.last_command = i;
      return std::nullopt;
    }
    if (uneven) {
      // More uneven sub-moves while they take fewer steps than the equal split, else the equal
      // split (also when the uneven one's steps are too short for a waist ramp, or a rounded
      // landing leaves the step limits).
      const int m = n + 1;
      const double total = ((m + 1) / 2) * split.outer_max + (m / 2) * split.inner_max;
      if (f->reason == R::JointLimits && m + 1 < split.equal_steps) {
        split.n = m;
        split.outer_share = split.outer_max / total;
        split.inner_share = split.inner_max / total;
      } else {
        split.uneven = false;
        split.n = split.equal_n;
        split.delta = rootOf(c.dx, c.dy, c.dtheta, split.n);
      }
      if (f->reason != R::JointLimits) continue;
    } else {
      if (f->reason != R::JointLimits) return f;
      split.n = n + 1;
      split.delta = rootOf(c.dx, c.dy, c.dtheta, split.n);
    }
    // No split does better than stepping in place.
    if (!in_place_checked) {
      in_place_checked = true;
      for (double h : {waist, waist_after}) {
        if (auto v = stepInPlaceOutsideLimits(walk.stance.base, h))
          return failure(R::JointLimits, i,
                         describe(commands, i) + ": cannot be walked within the joint " +
                             "limits at waist height " + fmt(h) +
                             " m, not even a step in place: " + v->why,
                         v->joint);
        if (waist_after == waist) break;
      }
    }
    // Shorter steps stop helping once they are this small (the leg cannot go lower).
    if (n >= kMaxSplit || (n > n_min && !uneven && std::hypot(delta.x, delta.y) < 0.002 &&
                           std::abs(delta.yaw) < 0.2 * M_PI / 180.0))
      return failure(R::JointLimits, i,
                     describe(commands, i) + ": cannot be divided into steps within " +
                         "the joint limits at waist height " + fmt(waist) + " m (" +
                         std::to_string(n) + " steps tried): " + f->message,
                     f->joint);
  }
}

FootstepSequence FootstepSequencer::sequence(const WalkCommands& commands,
                                             const SolePose& start_base, double start_waist,
                                             const model::JointVector* start_posture) const {
  FootstepSequence out;
  // upper_shift_ follows the posture while this call runs, and is zero outside it.
  struct ShiftReset {
    Eigen::Vector2d& shift;
    ~ShiftReset() { shift.setZero(); }
  } reset{upper_shift_};
  auto fail = [&out](SequenceFailure f) {
    out.failure = std::move(f);
    return out;
  };
  model::JointVector posture = half_sitting_;
  if (start_posture && start_posture->size() > 0) {
    if (start_posture->size() != half_sitting_.size())
      return fail(failure(SequenceFailure::Reason::Input, -1,
                          "start posture: " + std::to_string(start_posture->size()) +
                              " joint positions, the model has " +
                              std::to_string(half_sitting_.size())));
    for (std::size_t j = 0; j < leg_joint_.size(); ++j) {
      const auto k = static_cast<Eigen::Index>(j);
      const model::JointInfo& info = model_.joints()[j];
      if (leg_joint_[j]) continue;
      const double v = (*start_posture)[k];
      if (!std::isfinite(v) || v < info.lower - 1e-9 || v > info.upper + 1e-9)
        return fail(failure(SequenceFailure::Reason::Input, -1,
                            "start posture: joint '" + info.name + "' = " + fmt(v) +
                                " rad is outside its URDF limits [" + fmt(info.lower) + ", " +
                                fmt(info.upper) + "] rad",
                            info.name));
      posture[k] = v;
    }
  }
  upper_shift_ = upperShift(posture);
  if (auto f = checkStart(start_base, start_waist)) return fail(*f);
  Walk walk;
  walk.posture = posture;
  walk.commands = &commands;
  walk.stance.base = start_base;
  walk.stance.left = start_base.compose(footOffset(Side::Left));
  walk.stance.right = start_base.compose(footOffset(Side::Right));
  double waist = start_waist;
  for (int i = 0; i < static_cast<int>(commands.size()); ++i) {
    if (auto f = checkCommand(walk, i, waist)) return fail(*f);
    const WalkCommand& c = commands[i];
    if (c.type == WalkCommand::Type::WaistHeight) {
      if (c.dz == 0.0) continue;
      if (auto f = squareUp(walk, walk.last_command, waist)) return fail(*f);
      SequenceItem it;
      it.is_step = false;
      it.waist = {waist, waist + c.dz, i};
      walk.items.push_back(it);
      walk.stance.after_step = false;
      waist += c.dz;
      continue;
    }
    if (c.type == WalkCommand::Type::Joints) {
      SequenceItem it;
      it.is_step = false;
      it.is_joint_motion = true;
      it.joints.command = i;
      for (const auto& [name, target] : c.joints) {
        const int j = model_.jointIndex(name);
        if (walk.posture[j] == target) continue;
        it.joints.joints.push_back(j);
        it.joints.from.push_back(walk.posture[j]);
        it.joints.to.push_back(target);
      }
      if (it.joints.joints.empty()) continue;  // already there: no stop
      if (auto f = squareUp(walk, walk.last_command, waist)) return fail(*f);
      for (std::size_t k = 0; k < it.joints.joints.size(); ++k)
        walk.posture[it.joints.joints[k]] = it.joints.to[k];
      upper_shift_ = upperShift(walk.posture);
      walk.items.push_back(it);
      walk.stance.after_step = false;
      continue;
    }
    if (c.dx == 0.0 && c.dy == 0.0 && c.dtheta == 0.0) continue;
    Split split;
    if (auto f = stepLimitSplit(walk, i, &split)) return fail(*f);
    if (c.dz != 0.0) {
      Walk::Ramp& r = walk.ramp;
      r = Walk::Ramp{};
      r.active = true;
      r.index = static_cast<int>(out.ramps.size());
      r.from = waist;
      r.to = waist + c.dz;
      r.first_step = walk.stance.steps;
      r.segment_start = !walk.stance.after_step;
      out.ramps.push_back({waist, waist + c.dz, i});
    }
    if (auto f = walkWithinJointLimits(walk, i, split, waist)) return fail(*f);
    walk.ramp.active = false;
    waist += c.dz;
  }
  if (auto f = squareUp(walk, walk.last_command, waist)) return fail(*f);
  out.items = std::move(walk.items);
  out.final_base = walk.stance.base;
  out.final_left = walk.stance.left;
  out.final_right = walk.stance.right;
  out.final_waist = waist;
  out.final_posture = walk.posture;
  return out;
}

}  // namespace walking
}  // namespace humanoid_mldof
