#include "humanoid_mldof/planning/state_space.h"

#include <algorithm>
#include <cmath>
#include <utility>
#include <vector>

#include "humanoid_mldof/collision/map_snapshot.h"
#include "humanoid_mldof/collision/whole_body_checker.h"
#include "humanoid_mldof/world/scenario.h"

namespace humanoid_mldof {
namespace planning {

namespace ob = ompl::base;

double Metric::distance(const double* a, const double* b, int n) const {
  const double dx = a[kDofX] - b[kDofX];
  const double dy = a[kDofY] - b[kDofY];
  const double dz = a[kDofZ] - b[kDofZ];
  // |q_a − (±q_b)|² for yaw quaternions (cos θ/2, 0, 0, sin θ/2) = 2 − 2|cos(Δθ/2)|.
  const double dq2 = 2.0 - 2.0 * std::fabs(std::cos(0.5 * (a[kDofTheta] - b[kDofTheta])));
  double dj2 = 0.0;
  for (int i = kNumBaseDofs; i < n; ++i) dj2 += (a[i] - b[i]) * (a[i] - b[i]);
  return std::sqrt(dx * dx + dy * dy + w_z * dz * dz + w_q * dq2 + w_joint * dj2);
}

GlobalStateSpace::GlobalStateSpace(int dimension, const Metric& metric)
    : ob::RealVectorStateSpace(dimension), metric_(metric) {
  setName("GlobalState" + getName());
}

double GlobalStateSpace::distance(const ob::State* a, const ob::State* b) const {
  return metric_.distance(a->as<StateType>()->values, b->as<StateType>()->values, dimension_);
}

void GlobalStateSpace::interpolate(const ob::State* from, const ob::State* to, double t,
                                   ob::State* state) const {
  const double* f = from->as<StateType>()->values;
  const double* g = to->as<StateType>()->values;
  double* s = state->as<StateType>()->values;
  for (unsigned int i = 0; i < dimension_; ++i) s[i] = f[i] + (g[i] - f[i]) * t;
  s[kDofTheta] = wrapAngle(f[kDofTheta] + wrapAngle(g[kDofTheta] - f[kDofTheta]) * t);
}

void GlobalStateSpace::enforceBounds(ob::State* state) const {
  double* s = state->as<StateType>()->values;
  s[kDofTheta] = wrapAngle(s[kDofTheta]);
  ob::RealVectorStateSpace::enforceBounds(state);
}

bool GlobalStateSpace::satisfiesBounds(const ob::State* state) const {
  const double* s = state->as<StateType>()->values;
  for (unsigned int i = 0; i < dimension_; ++i) {
    if (!std::isfinite(s[i])) return false;
    if (i == kDofTheta) continue;  // wraps
    if (s[i] < bounds_.low[i] - std::numeric_limits<double>::epsilon() ||
        s[i] > bounds_.high[i] + std::numeric_limits<double>::epsilon())
      return false;
  }
  return true;
}

double GlobalStateSpace::getMaximumExtent() const {
  double e2 = 0.0;
  for (unsigned int i = 0; i < dimension_; ++i) {
    const double d = bounds_.high[i] - bounds_.low[i];
    if (i == kDofX || i == kDofY)
      e2 += d * d;
    else if (i == kDofZ)
      e2 += metric_.w_z * d * d;
    else if (i == kDofTheta)
      e2 += metric_.w_q * 2.0;  // half a turn: |Δq|² = 2
    else
      e2 += metric_.w_joint * d * d;
  }
  return std::sqrt(e2);
}

GlobalState GlobalStateSpace::toGlobal(const ob::State* s) const {
  const double* v = s->as<StateType>()->values;
  return GlobalState(v, v + dimension_);
}

void GlobalStateSpace::fromGlobal(const GlobalState& g, ob::State* s) const {
  double* v = s->as<StateType>()->values;
  for (unsigned int i = 0; i < dimension_; ++i) v[i] = g[i];
}

model::BodyState PlanningContext::toBodyState(const GlobalState& g) const {
  model::BodyState b;
  b.x = g[kDofX];
  b.y = g[kDofY];
  b.theta = g[kDofTheta];
  b.waist_height = g[kDofZ];
  for (std::size_t i = 0; i < joint_model_index.size(); ++i)
    b.joint_overrides.emplace_back(joint_model_index[i], g[kNumBaseDofs + i]);
  return b;
}

GlobalState PlanningContext::nominalState(double x, double y, double theta) const {
  GlobalState g(static_cast<std::size_t>(dimension()), 0.0);
  g[kDofX] = x;
  g[kDofY] = y;
  g[kDofTheta] = wrapAngle(theta);
  g[kDofZ] = nominal_waist_height;
  const model::JointVector half = robot->halfSitting();
  for (std::size_t i = 0; i < joint_model_index.size(); ++i)
    g[kNumBaseDofs + i] = half[joint_model_index[i]];
  return g;
}

bool PlanningContext::inBounds(const GlobalState& g) const {
  const ob::RealVectorBounds& b = space->getBounds();
  for (std::size_t i = 0; i < g.size(); ++i) {
    if (!std::isfinite(g[i])) return false;
    if (i == kDofTheta) continue;
    if (g[i] < b.low[i] - 1e-9 || g[i] > b.high[i] + 1e-9) return false;
  }
  return true;
}

bool PlanningContext::isFree(const GlobalState& g, double clearance,
                             collision::MotionKind kind) const {
  if (!inBounds(g)) return false;
  return checker->isFree(toBodyState(g), clearance, kind);
}

collision::MotionKind PlanningContext::inputKind(int level, int input) const {
  if (input < 0) return collision::MotionKind::Waist;
  const DofLevel& lv = levels ? levels->level(level) : config.levels.at(level);
  const std::vector<double>& u = lv.inputs.at(input);
  double d[kNumBaseDofs] = {0.0, 0.0, 0.0, 0.0};
  bool joints = false;
  for (std::size_t k = 0; k < u.size(); ++k) {
    const int idx = lv.dof_indices[k];
    if (idx < kNumBaseDofs)
      d[idx] = u[k];
    else
      joints = joints || u[k] != 0.0;
  }
  // A joint motion alone happens standing (the walker stops for it, as for a waist change).
  if (joints)
    return d[kDofX] == 0.0 && d[kDofY] == 0.0 && d[kDofTheta] == 0.0 && d[kDofZ] == 0.0
               ? collision::MotionKind::Waist
               : collision::MotionKind::Any;
  return collision::motionKindOf(d[kDofX], d[kDofY], d[kDofTheta], d[kDofZ]);
}

namespace {
// Upper bound on the distance from a planned joint to any body point it moves (arm reach) [m].
constexpr double kMaxLeverArm = 1.0;
// Spacing [m of body displacement] of the exact probes that look for a collision before a
// motion's coverage checks, and their most per motion.
constexpr double kProbeSpacing = 0.2;
constexpr int kMaxProbes = 16;

using collision::horizontalReach;

// The k-th point of the van der Corput sequence in base 2 (k >= 1): 1/2, 1/4, 3/4, 1/8, ...
double vanDerCorput(unsigned k) {
  double t = 0.0, f = 0.5;
  for (; k; k >>= 1, f *= 0.5)
    if (k & 1u) t += f;
  return t;
}

// Number of exact probes for a motion whose body points move at most `sweep`.
int probeCount(double sweep) {
  return std::min(kMaxProbes, static_cast<int>(std::floor(sweep / kProbeSpacing)));
}
}  // namespace

double PlanningContext::sweepBound(const GlobalState& a, const GlobalState& b, double reach) {
  double joints = 0.0;
  for (std::size_t i = kNumBaseDofs; i < a.size(); ++i) joints += std::fabs(b[i] - a[i]);
  return std::hypot(b[kDofX] - a[kDofX], b[kDofY] - a[kDofY]) +
         std::fabs(wrapAngle(b[kDofTheta] - a[kDofTheta])) * reach +
         std::fabs(b[kDofZ] - a[kDofZ]) + joints * kMaxLeverArm;
}

namespace {

// The straight motion a → b (x, y, z and joints linear, θ the short way) as motionFree and
// bisectedMotionFree check it: the count of its finest pieces (one check step each), the bound
// on how far any body point moves (sweep) and its states.
class StraightMotion {
 public:
  // sweep < 0: found here from b's shapes.
  StraightMotion(const PlanningContext& ctx, const GlobalState& a, const GlobalState& b,
                 collision::MotionKind kind, double sweep = -1.0)
      : ctx_(ctx), a_(a), b_(b), kind_(kind) {
    const double trans = std::hypot(b[kDofX] - a[kDofX], b[kDofY] - a[kDofY]);
    const double rot = std::fabs(wrapAngle(b[kDofTheta] - a[kDofTheta]));
    double other = 0.0;  // z and joints, at the translation step
    for (std::size_t i = kDofZ; i < a.size(); ++i) other = std::max(other, std::fabs(b[i] - a[i]));
    rigid_ = other == 0.0;
    const PlannerConfig& c = ctx.config;
    finest_ =
        std::max({trans / c.check_step_m, rot / c.check_step_rad, other / c.check_step_m, 1.0});
    if (sweep >= 0.0) {
      sweep_ = sweep;
    } else {
      thread_local collision::PlacedShapes shapes;  // GEN_STATE's hot path: no allocation per step
      ctx.checker->worldShapes(ctx.toBodyState(b), &shapes, kind);
      sweep_ = PlanningContext::sweepBound(a, b, horizontalReach(shapes, b[kDofX], b[kDofY]));
    }
    s_.resize(a.size());
  }

  double finest() const { return finest_; }
  double sweep() const { return sweep_; }

  // The state at t in [0, 1].
  const GlobalState& at(double t) {
    for (std::size_t i = 0; i < a_.size(); ++i) s_[i] = a_[i] + (b_[i] - a_[i]) * t;
    s_[kDofTheta] = wrapAngle(a_[kDofTheta] + wrapAngle(b_[kDofTheta] - a_[kDofTheta]) * t);
    return s_;
  }

  // A rigid motion (no waist or joint change: the step envelope's boxes change with the height)
  // that collides at any instant fails the finest piece nearest to that instant (its check
  // covers it), so exact probes along it find most blocked motions for the price of plain
  // checks, and the answer is the same. False when a probe collides.
  bool probesFree() {
    for (int k = 1, m = rigid_ ? probeCount(sweep_) : 0; k <= m; ++k) {
      at(vanDerCorput(static_cast<unsigned>(k)));
      if (ctx_.inBounds(s_) && !ctx_.checker->isFree(ctx_.toBodyState(s_), 0.0, kind_))
        return false;
    }
    return true;
  }

 private:
  const PlanningContext& ctx_;
  const GlobalState& a_;
  const GlobalState& b_;
  collision::MotionKind kind_;
  bool rigid_ = true;
  double finest_ = 1.0, sweep_ = 0.0;
  static thread_local GlobalState s_;
};

thread_local GlobalState StraightMotion::s_;

}  // namespace

bool PlanningContext::motionFree(const GlobalState& a, const GlobalState& b,
                                 collision::MotionKind kind) const {
  StraightMotion motion(*this, a, b, kind);
  if (!motion.probesFree()) return false;
  // The sub-steps: every point swept between two neighbouring ones is within half their
  // displacement of one of them.
  const int n = static_cast<int>(std::ceil(motion.finest()));
  const double clearance = 0.5 * motion.sweep() / n;
  for (int k = 0; k <= n; ++k)
    if (!isFree(motion.at(static_cast<double>(k) / n), clearance, kind)) return false;
  return true;
}

bool PlanningContext::bisectedMotionFree(const GlobalState& a, const GlobalState& b,
                                         collision::MotionKind kind) const {
  return bisectedMotionFree(a, b, kind, -1.0);
}

bool PlanningContext::bisectedMotionFree(const GlobalState& a, const GlobalState& b,
                                         collision::MotionKind kind, double sweep) const {
  StraightMotion motion(*this, a, b, kind, sweep);
  if (!motion.probesFree()) return false;
  // Every body point moves at most sweep·(t1 − t0) over the piece [t0, t1] (the motion is linear
  // in t), so its midpoint free with half that clearance covers the piece. Pieces no longer than
  // one check step are not split further (motionFree's resolution).
  thread_local std::vector<std::pair<double, double>> stack;
  stack.assign(1, {0.0, 1.0});
  while (!stack.empty()) {
    const auto [t0, t1] = stack.back();
    stack.pop_back();
    if (isFree(motion.at(0.5 * (t0 + t1)), 0.5 * (t1 - t0) * motion.sweep() + 1e-9, kind)) continue;
    if ((t1 - t0) * motion.finest() <= 1.0) return false;
    const double tm = 0.5 * (t0 + t1);
    stack.emplace_back(tm, t1);
    stack.emplace_back(t0, tm);
  }
  return true;
}

namespace {
// Twist (v, ω) of the SE(2) arc from a to b: exp([v, ω]) = a⁻¹·b.
struct ArcTwist {
  double vx, vy, w;
};
// V(θ) of SE(2)'s exponential: the translation of exp([v, θ]) is V(θ)·v.
void arcMatrixApply(double th, double vx, double vy, double* x, double* y) {
  double a = 1.0, b = 0.5 * th;
  if (std::fabs(th) > 1e-9) {
    a = std::sin(th) / th;
    b = (1.0 - std::cos(th)) / th;
  }
  *x = a * vx - b * vy;
  *y = b * vx + a * vy;
}
ArcTwist arcTwist(const GlobalState& a, const GlobalState& b) {
  const double c = std::cos(a[kDofTheta]), s = std::sin(a[kDofTheta]);
  const double ex = b[kDofX] - a[kDofX], ey = b[kDofY] - a[kDofY];
  const double dx = c * ex + s * ey, dy = -s * ex + c * ey;
  const double w = wrapAngle(b[kDofTheta] - a[kDofTheta]);
  // V(w)⁻¹: V is a scaled rotation [[a, -b], [b, a]].
  double va = 1.0, vb = 0.5 * w;
  if (std::fabs(w) > 1e-9) {
    va = std::sin(w) / w;
    vb = (1.0 - std::cos(w)) / w;
  }
  const double det = va * va + vb * vb;
  return {(va * dx + vb * dy) / det, (-vb * dx + va * dy) / det, w};
}
void arcPoint(const GlobalState& a, const ArcTwist& tw, double t, GlobalState& out) {
  out = a;
  double lx, ly;
  arcMatrixApply(tw.w * t, tw.vx * t, tw.vy * t, &lx, &ly);
  const double c = std::cos(a[kDofTheta]), s = std::sin(a[kDofTheta]);
  out[kDofX] = a[kDofX] + c * lx - s * ly;
  out[kDofY] = a[kDofY] + s * lx + c * ly;
  out[kDofTheta] = wrapAngle(a[kDofTheta] + tw.w * t);
}
}  // namespace

GlobalState arcState(const GlobalState& a, const GlobalState& b, double t) {
  GlobalState out;
  arcPoint(a, arcTwist(a, b), t, out);
  return out;
}

common::PlanarPose arcStep(const GlobalState& a, const GlobalState& b, double t) {
  return ArcSteps(a, b).at(t);
}

ArcSteps::ArcSteps(const GlobalState& a, const GlobalState& b) {
  const ArcTwist tw = arcTwist(a, b);
  vx_ = tw.vx;
  vy_ = tw.vy;
  w_ = tw.w;
}

common::PlanarPose ArcSteps::at(double t) const {
  common::PlanarPose d;
  arcMatrixApply(w_ * t, vx_ * t, vy_ * t, &d.x, &d.y);
  d.theta = w_ * t;
  return d;
}

namespace {
// Every body point of `a`'s posture moves at most this far per unit of t along the arc (base
// speed plus turn × the shapes' horizontal reach from the base).
double arcBodySpeed(const PlanningContext& ctx, const GlobalState& a, const ArcTwist& tw,
                    collision::MotionKind kind) {
  thread_local collision::PlacedShapes shapes;
  ctx.checker->worldShapes(ctx.toBodyState(a), &shapes, kind);
  return std::hypot(tw.vx, tw.vy) + std::fabs(tw.w) * horizontalReach(shapes, a[kDofX], a[kDofY]);
}

// The arc's exact probes: b, then along the arc (van der Corput), as many as its sweep needs.
bool arcProbes(const PlanningContext& ctx, const GlobalState& a, const ArcTwist& tw, double speed,
               collision::MotionKind kind) {
  GlobalState s;
  for (int k = 0, n = std::max(1, probeCount(speed)); k < n; ++k) {
    arcPoint(a, tw, k == 0 ? 1.0 : vanDerCorput(static_cast<unsigned>(k)), s);
    if (ctx.inBounds(s) && !ctx.checker->isFree(ctx.toBodyState(s), 0.0, kind)) return false;
  }
  return true;
}
}  // namespace

bool PlanningContext::arcProbesFree(const GlobalState& a, const GlobalState& b,
                                    collision::MotionKind kind) const {
  const ArcTwist tw = arcTwist(a, b);
  return arcProbes(*this, a, tw, arcBodySpeed(*this, a, tw, kind), kind);
}

bool PlanningContext::arcMotionFree(const GlobalState& a, const GlobalState& b,
                                    collision::MotionKind kind, double clearance,
                                    bool probed) const {
  const ArcTwist tw = arcTwist(a, b);
  const double speed = arcBodySpeed(*this, a, tw, kind);
  // Pieces shorter than the check step are not split further (motionFree's resolution).
  const double finest = std::max(std::hypot(tw.vx, tw.vy) / config.check_step_m,
                                 std::fabs(tw.w) / config.check_step_rad);
  // Exact probes first (b, then along the arc): a collision at any instant fails the finest
  // piece that holds it below, so they only find the blocked arcs sooner.
  if (!probed && !arcProbes(*this, a, tw, speed, kind)) return false;
  GlobalState s;
  // Explicit stack of pieces [t0, t1] (no recursion); the nearer-to-a piece first.
  std::vector<std::pair<double, double>> stack = {{0.0, 1.0}};
  while (!stack.empty()) {
    const auto [t0, t1] = stack.back();
    stack.pop_back();
    arcPoint(a, tw, 0.5 * (t0 + t1), s);
    if (isFree(s, 0.5 * (t1 - t0) * speed + 1e-6 + clearance, kind)) continue;
    if ((t1 - t0) * finest <= 1.0) return false;
    const double tm = 0.5 * (t0 + t1);
    stack.emplace_back(tm, t1);
    stack.emplace_back(t0, tm);
  }
  return inBounds(b);
}

bool PlanningContext::arcMotionFreeOverHeights(const GlobalState& a, const GlobalState& b,
                                               collision::MotionKind kind, double z0, double gap,
                                               int count) const {
  if (count <= 0) return true;
  const ArcTwist tw = arcTwist(a, b);
  const double finest = std::max(std::hypot(tw.vx, tw.vy) / config.check_step_m,
                                 std::fabs(tw.w) / config.check_step_rad);
  // Each height's body speed along the arc, as arcMotionFree finds it there.
  std::vector<double> speed(static_cast<std::size_t>(count));
  GlobalState s = a;
  for (int k = 0; k < count; ++k) {
    s[kDofZ] = z0 + k * gap;
    speed[static_cast<std::size_t>(k)] = arcBodySpeed(*this, s, tw, kind);
  }
  struct Piece {
    double t0, t1;
    int k0, k1;  // the heights z0 + k·gap, k0..k1
  };
  std::vector<Piece> stack = {{0.0, 1.0, 0, count - 1}};
  while (!stack.empty()) {
    const Piece p = stack.back();
    stack.pop_back();
    const double v = *std::max_element(speed.begin() + p.k0, speed.begin() + p.k1 + 1);
    const double along = 0.5 * (p.t1 - p.t0) * v, across = 0.5 * (p.k1 - p.k0) * gap;
    arcPoint(a, tw, 0.5 * (p.t0 + p.t1), s);
    s[kDofZ] = z0 + 0.5 * (p.k0 + p.k1) * gap;
    if (isFree(s, along + 1e-6 + 0.5 * gap + across, kind)) continue;
    const bool t_finest = (p.t1 - p.t0) * finest <= 1.0;
    if (t_finest && p.k0 == p.k1) return false;
    if (p.k0 != p.k1 && (t_finest || across >= along)) {
      const int km = (p.k0 + p.k1) / 2;
      stack.push_back({p.t0, p.t1, km + 1, p.k1});
      stack.push_back({p.t0, p.t1, p.k0, km});
    } else {
      const double tm = 0.5 * (p.t0 + p.t1);
      stack.push_back({tm, p.t1, p.k0, p.k1});
      stack.push_back({p.t0, tm, p.k0, p.k1});
    }
  }
  // The ends of the heights in bounds (as arcMotionFree's b at each).
  GlobalState e = b;
  for (double z : {z0, z0 + (count - 1) * gap}) {
    e[kDofZ] = z;
    if (!inBounds(e)) return false;
  }
  return true;
}

collision::MotionKind PlanningContext::moveKind(const GlobalState& a, const GlobalState& b) {
  const double c = std::cos(a[kDofTheta]), s = std::sin(a[kDofTheta]);
  const double ex = b[kDofX] - a[kDofX], ey = b[kDofY] - a[kDofY];
  return collision::motionKindOf(c * ex + s * ey, -s * ex + c * ey,
                                 wrapAngle(b[kDofTheta] - a[kDofTheta]));
}

bool PlanningContext::stepFree(const GlobalState& a, const GlobalState& b,
                               collision::MotionKind kind) const {
  thread_local collision::PlacedShapes shapes;  // GEN_STATE's hot path: no allocation per step
  checker->worldShapes(toBodyState(b), &shapes, kind);
  const double sweep = sweepBound(a, b, horizontalReach(shapes, b[kDofX], b[kDofY]));
  if (!checker->anyOccupiedNear(shapes, sweep)) return true;
  return bisectedMotionFree(a, b, kind, sweep);
}

PlanningContextPtr makePlanningContext(model::RobotModelConstPtr robot,
                                       std::shared_ptr<const collision::MapSnapshot> map,
                                       const PlannerConfig& config, const world::Bounds& bounds) {
  if (!robot) throw PlanningError("makePlanningContext: no robot model");
  if (!map) throw PlanningError("makePlanningContext: no map");
  if (!(bounds.x_max > bounds.x_min) || !(bounds.y_max > bounds.y_min))
    throw PlanningError("makePlanningContext: empty bounds");
  if (config.levels.empty()) throw PlanningError(config.source + ": levels: no DOF level");
  for (std::size_t i = 0; i < config.levels.size(); ++i)
    if (config.levels[i].inputs.empty())
      throw PlanningError(config.source + ": levels[" + std::to_string(i) +
                          "].inputs: empty input set");
  auto ctx = std::make_shared<PlanningContext>();
  ctx->robot = robot;
  ctx->map = map;
  ctx->config = config;
  // The model's reachable waist range must contain the planner's (else standingPosture throws).
  if (config.waist_min < robot->minWaistHeight() - 1e-9 ||
      config.waist_max > robot->maxWaistHeight() + 1e-9)
    throw PlanningError(config.source + ": waist_height: [" + std::to_string(config.waist_min) +
                        ", " + std::to_string(config.waist_max) + "] outside what the model " +
                        robot->name() + " can stand at [" +
                        std::to_string(robot->minWaistHeight()) + ", " +
                        std::to_string(robot->maxWaistHeight()) + "]");
  ctx->nominal_waist_height = config.nominal_waist_height > 0.0 ? config.nominal_waist_height
                                                                : robot->halfSittingWaistHeight();
  if (ctx->nominal_waist_height < config.waist_min || ctx->nominal_waist_height > config.waist_max)
    throw PlanningError(config.source + ": waist_height: the nominal (half-sitting) height " +
                        std::to_string(ctx->nominal_waist_height) + " is outside [min, max]");
  const int n = numGlobalDofs(config);
  ob::RealVectorBounds b(n);
  b.setLow(kDofX, bounds.x_min);
  b.setHigh(kDofX, bounds.x_max);
  b.setLow(kDofY, bounds.y_min);
  b.setHigh(kDofY, bounds.y_max);
  b.setLow(kDofTheta, -M_PI);
  b.setHigh(kDofTheta, M_PI);
  b.setLow(kDofZ, config.waist_min);
  b.setHigh(kDofZ, config.waist_max);
  int k = kNumBaseDofs;
  for (const auto& g : config.joint_groups) {
    for (const std::string& j : g.second) {
      const int idx = robot->jointIndex(j);
      if (idx < 0)
        throw PlanningError(config.source + ": joint_groups." + g.first + ": unknown joint '" + j +
                            "' in robot " + robot->name());
      ctx->joint_model_index.push_back(idx);
      b.setLow(k, robot->joints()[idx].lower);
      b.setHigh(k, robot->joints()[idx].upper);
      ++k;
    }
  }
  ctx->space =
      std::make_shared<GlobalStateSpace>(n, Metric{config.w_z, config.w_q, config.w_joint});
  ctx->space->setBounds(b);
  collision::CheckerOptions options;
  // The checker's D is the largest of the levels' (what a clearance must reach for no preview).
  options.preview_distance = config.preview_distance;
  for (const DofLevel& lv : config.levels)
    options.preview_distance = std::max(options.preview_distance, lv.preview_distance);
  static_cast<common::StepLimits&>(options.step_limits) = config.step_limits;
  options.step_limits.sway = config.sway;
  ctx->checker = std::make_shared<collision::WholeBodyChecker>(robot, map, options);
  ctx->si = std::make_shared<ob::SpaceInformation>(ctx->space);
  ctx->si->setStateValidityChecker(
      std::make_shared<BodyStateValidityChecker>(ctx->si.get(), ctx.get()));
  ctx->si->setup();
  const GlobalState nominal = ctx->nominalState(0.0, 0.0, 0.0);
  ctx->levels = std::make_shared<LevelSet>(
      ctx->config, n, std::vector<double>(nominal.begin() + kNumBaseDofs, nominal.end()));
  return ctx;
}

BodyStateValidityChecker::BodyStateValidityChecker(ob::SpaceInformation* si,
                                                   const PlanningContext* context)
    : ob::StateValidityChecker(si), context_(context) {}

bool BodyStateValidityChecker::isValid(const ob::State* state) const {
  if (!si_->satisfiesBounds(state)) return false;
  return context_->checker->isFree(context_->toBodyState(context_->space->toGlobal(state)));
}

}  // namespace planning
}  // namespace humanoid_mldof
