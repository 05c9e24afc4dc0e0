#include "humanoid_mldof/planning/path_skeleton.h"

#include <algorithm>
#include <cmath>
#include <utility>

#include <ompl/base/MotionValidator.h>
#include <ompl/base/ProjectionEvaluator.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/PathSimplifier.h>

namespace humanoid_mldof {
namespace planning {

namespace ob = ompl::base;
namespace og = ompl::geometric;

namespace {

// The simplifier with its random choices from a given seed (OMPL seeds rng_ from the global
// stream at construction).
class SeededSimplifier : public og::PathSimplifier {
 public:
  SeededSimplifier(const ob::SpaceInformationPtr& si, std::uint32_t seed) : og::PathSimplifier(si) {
    rng_ = ompl::RNG(seed);
  }
};

}  // namespace

XytzMotionValidator::XytzMotionValidator(ob::SpaceInformation* si, Test test, double step_m,
                                         double step_rad)
    : ob::MotionValidator(si), test_(std::move(test)), step_m_(step_m), step_rad_(step_rad) {}

bool XytzMotionValidator::checkMotion(const ob::State* s1, const ob::State* s2) const {
  const bool ok = test_(toXytz(s1), toXytz(s2));
  (ok ? valid_ : invalid_)++;
  return ok;
}

bool XytzMotionValidator::checkMotion(const ob::State* s1, const ob::State* s2,
                                      std::pair<ob::State*, double>& last_valid) const {
  const Xytz a = toXytz(s1), b = toXytz(s2);
  const double dth = std::remainder(b[2] - a[2], 2.0 * M_PI);
  const int n = std::max(1, static_cast<int>(std::ceil(std::max(
                                {std::hypot(b[0] - a[0], b[1] - a[1]) / step_m_,
                                 std::abs(b[3] - a[3]) / step_m_, std::abs(dth) / step_rad_}))));
  Xytz prev = a;
  for (int k = 1; k <= n; ++k) {
    const double t = static_cast<double>(k) / n;
    const Xytz m{a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1]), wrapAngle(a[2] + t * dth),
                 a[3] + t * (b[3] - a[3])};
    if (!test_(prev, m)) {
      const double tv = static_cast<double>(k - 1) / n;
      if (last_valid.first != nullptr)
        si_->getStateSpace()->interpolate(s1, s2, tv, last_valid.first);
      last_valid.second = tv;
      invalid_++;
      return false;
    }
    prev = m;
  }
  valid_++;
  return true;
}

std::shared_ptr<ob::SE2StateSpace> makeSe2Space(double x_min, double x_max, double y_min,
                                                double y_max, double step_m, double step_rad) {
  auto se2 = std::make_shared<ob::SE2StateSpace>();
  ob::RealVectorBounds b(2);
  b.setLow(0, x_min);
  b.setHigh(0, x_max);
  b.setLow(1, y_min);
  b.setHigh(1, y_max);
  se2->setBounds(b);
  se2->setSubspaceWeight(1, step_m / step_rad);
  return se2;
}

ob::StateSpacePtr makeSe2xZSpace(double x_min, double x_max, double y_min, double y_max,
                                 double z_min, double z_max, double step_m, double step_rad) {
  auto z = std::make_shared<ob::RealVectorStateSpace>(1);
  z->setBounds(z_min, z_max);
  auto compound = std::make_shared<ob::CompoundStateSpace>();
  compound->addSubspace(makeSe2Space(x_min, x_max, y_min, y_max, step_m, step_rad), 1.0);
  compound->addSubspace(z, 1.0);
  compound->setName("SE2xZ");
  // (x, y) of the SE2 part: the projection KPIECE-style planners ask the space for.
  compound->registerDefaultProjection(
      std::make_shared<ob::SubspaceProjectionEvaluator>(compound.get(), 0));
  compound->lock();
  return compound;
}

Xytz toXytz(const ob::State* s) {
  const auto* cs = s->as<ob::CompoundState>();
  const auto* se2 = cs->as<ob::SE2StateSpace::StateType>(0);
  return {se2->getX(), se2->getY(), se2->getYaw(),
          cs->as<ob::RealVectorStateSpace::StateType>(1)->values[0]};
}

void fromXytz(const Xytz& v, ob::State* s) {
  auto* cs = s->as<ob::CompoundState>();
  auto* se2 = cs->as<ob::SE2StateSpace::StateType>(0);
  se2->setXY(v[0], v[1]);
  // OMPL's SO2 bounds are [-π, π): wrapAngle's π is -π there.
  const double yaw = wrapAngle(v[2]);
  se2->setYaw(yaw >= M_PI ? yaw - 2.0 * M_PI : yaw);
  cs->as<ob::RealVectorStateSpace::StateType>(1)->values[0] = v[3];
}

std::array<double, 2> fullLevelSteps(const PlannerConfig& config) {
  std::array<double, 2> out{0.0, 0.0};
  if (config.levels.empty()) return out;
  const DofLevel& full = config.levels.back();
  for (const auto& u : full.inputs)
    for (std::size_t j = 0; j < u.size() && j < full.dof_indices.size(); ++j) {
      const int d = full.dof_indices[j];
      const double v = std::abs(u[j] * config.step_scale);
      if (d == kDofX || d == kDofY || d == kDofZ) out[0] = std::max(out[0], v);
      if (d == kDofTheta) out[1] = std::max(out[1], v);
    }
  return out;
}

bool baseStateFree(const PlanningContext& context, const Xytz& v) {
  thread_local GlobalState g;
  g = context.nominalState(v[0], v[1], v[2]);
  g[kDofZ] = v[3];
  return context.isFree(g);
}

bool baseMotionFree(const PlanningContext& context, const Xytz& a, const Xytz& b) {
  return baseStateFree(context, b) && baseStepFree(context, a, b);
}

bool baseStepFree(const PlanningContext& context, const Xytz& a, const Xytz& b) {
  GlobalState ga = context.nominalState(a[0], a[1], a[2]);
  GlobalState gb = context.nominalState(b[0], b[1], b[2]);
  ga[kDofZ] = a[3];
  gb[kDofZ] = b[3];
  return context.stepFree(ga, gb);
}

namespace {

// A base pose at waist height z with the given (nominal) joints: the skeleton's space has none.
PathState poseState(const std::vector<double>& joints, double x, double y, double theta, double z) {
  PathState p;
  p.x = x;
  p.y = y;
  p.theta = wrapAngle(theta);
  p.z = z;
  p.joints = joints;
  return p;
}

// The path's poses and waist heights, repeated ones (a level switch without a move: no motion
// to simplify) once; `source` (optional): each one's index in path.
std::vector<Xytz> distinctXytz(const std::vector<PathState>& path,
                               std::vector<std::size_t>* source = nullptr) {
  std::vector<Xytz> xytz;
  for (std::size_t i = 0; i < path.size(); ++i) {
    const PathState& p = path[i];
    const Xytz v{p.x, p.y, p.theta, p.z};
    if (!xytz.empty() && xytz.back() == v) continue;
    xytz.push_back(v);
    if (source != nullptr) source->push_back(i);
  }
  return xytz;
}

}  // namespace

std::vector<PathState> segmentsToPathStates(const std::vector<Xytz>& path,
                                            const PlanningContext& context,
                                            const SegmentConversion& opt) {
  std::vector<PathState> out;
  if (path.empty()) return out;
  const GlobalState nominal = context.nominalState(0.0, 0.0, 0.0);
  const std::vector<double> joints(nominal.begin() + kNumBaseDofs, nominal.end());
  auto push = [&](double x, double y, double theta, double z) {
    out.push_back(poseState(joints, x, y, theta, z));
  };
  push(path[0][0], path[0][1], path[0][2], path[0][3]);
  for (std::size_t i = 1; i < path.size(); ++i) {
    const Xytz& a = path[i - 1];
    const Xytz& b = path[i];
    const double dz = b[3] - a[3];
    double z = a[3];
    if (dz < -opt.epsilon) push(a[0], a[1], a[2], z = b[3]);
    const double length = std::hypot(b[0] - a[0], b[1] - a[1]);
    const double turn = wrapAngle(b[2] - a[2]);
    if (length > opt.epsilon || std::abs(turn) > opt.epsilon) {
      // Sagitta of a piece of length L/k turning θ/k: (L/k)(θ/k)/8.
      const double bow = length * std::abs(turn) / 8.0;
      const int k = std::max(1, static_cast<int>(std::ceil(std::sqrt(bow / opt.max_sagitta_m))));
      for (int j = 1; j <= k; ++j) {
        const double t = static_cast<double>(j) / k;
        push(a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1]), a[2] + t * turn, z);
      }
    }
    if (dz > opt.epsilon) push(b[0], b[1], b[2], b[3]);
  }
  return out;
}

std::vector<PathState> facedPathStates(const std::vector<Xytz>& path,
                                       const PlanningContext& context,
                                       const ShortWalkLimits& limits,
                                       const std::vector<std::vector<PathState>>* detours,
                                       std::vector<bool>* faced, const SegmentConversion& opt) {
  std::vector<PathState> out;
  if (faced != nullptr) faced->clear();
  if (path.empty()) return out;
  const GlobalState nominal = context.nominalState(0.0, 0.0, 0.0);
  const std::vector<double> joints(nominal.begin() + kNumBaseDofs, nominal.end());
  const auto state = [&](double x, double y, double theta, double z) {
    return poseState(joints, x, y, theta, z);
  };
  // No zero-length legs: a state equal to the last one is not appended.
  const auto push = [&](const PathState& p) {
    if (!out.empty() && samePose(out.back(), p) && std::abs(out.back().z - p.z) <= opt.epsilon)
      return;
    out.push_back(p);
  };
  out.push_back(state(path[0][0], path[0][1], path[0][2], path[0][3]));
  for (std::size_t i = 1; i < path.size(); ++i) {
    const Xytz& a = path[i - 1];
    const Xytz& b = path[i];
    const double h = out.back().theta;
    const double z = std::min(a[3], b[3]);
    const std::size_t mark = out.size();
    if (b[3] < a[3] - opt.epsilon) push(state(a[0], a[1], h, z));  // crouch, then move
    const double length = std::hypot(b[0] - a[0], b[1] - a[1]);
    bool walked_faced = false;
    if (length > opt.epsilon) {
      double phi = std::atan2(b[1] - a[1], b[0] - a[0]);
      const bool turns = std::abs(wrapAngle(phi - h)) > opt.epsilon;
      if (!turns) phi = h;  // on along the segment before (collinear within rounding)
      const PathState turned = state(a[0], a[1], phi, z);
      const PathState end = state(b[0], b[1], phi, z);
      const collision::MotionKind before = kindInto(out, out.size() - 1);
      const GlobalState gf = toGlobalState(out.back()), gt = toGlobalState(turned);
      walked_faced = (!turns || walkLegFree(context, before, gf, gt, limits)) &&
                     walkLegFree(context, turns ? PlanningContext::moveKind(gf, gt) : before, gt,
                                 toGlobalState(end), limits);
      if (walked_faced) {
        push(turned);
        push(end);
      }
    }
    if (!walked_faced && detours != nullptr && i - 1 < detours->size() &&
        !(*detours)[i - 1].empty()) {
      // The states the simplifier took out of this segment (the tree's), from a's own heading
      // and height: shortenWalk shortens them as it shortens the tree's path.
      out.resize(mark);
      push(state(a[0], a[1], a[2], a[3]));
      for (const PathState& p : (*detours)[i - 1]) push(p);
    } else if (!walked_faced) {
      // The simplifier's segment: from its start heading, θ interpolated (a sidestep, a crab).
      push(state(a[0], a[1], a[2], z));
      const std::vector<PathState> piece =
          segmentsToPathStates({{a[0], a[1], a[2], z}, {b[0], b[1], b[2], z}}, context, opt);
      for (std::size_t j = 1; j < piece.size(); ++j) push(piece[j]);
    }
    if (faced != nullptr) faced->push_back(walked_faced);
    if (b[3] > a[3] + opt.epsilon) push(state(b[0], b[1], out.back().theta, b[3]));  // stand up
  }
  const Xytz& last = path.back();
  push(state(last[0], last[1], last[2], last[3]));  // the last heading
  return out;
}

std::vector<Xytz> simplifiedPath(const ob::SpaceInformationPtr& si, const std::vector<Xytz>& path,
                                 std::uint32_t seed) {
  og::PathGeometric g(si);
  {
    ob::State* s = si->allocState();
    for (const Xytz& v : path) {
      fromXytz(v, s);
      g.append(s);
    }
    si->freeState(s);
  }
  SeededSimplifier simplifier(si, seed);
  simplifier.reduceVertices(g);
  simplifier.shortcutPath(g);
  std::vector<Xytz> out;
  for (const ob::State* s : g.getStates()) out.push_back(toXytz(s));
  return out;
}

bool facedMotionFree(const PlanningContext& context, const Xytz& a, const Xytz& b,
                     const ShortWalkLimits& limits) {
  const double length = std::hypot(b[0] - a[0], b[1] - a[1]);
  if (a[3] != b[3] || length < 1e-9) return baseMotionFree(context, a, b);
  const double phi = std::atan2(b[1] - a[1], b[0] - a[0]);
  GlobalState ga = context.nominalState(a[0], a[1], phi);
  GlobalState gb = context.nominalState(b[0], b[1], phi);
  ga[kDofZ] = a[3];
  gb[kDofZ] = b[3];
  return context.isFree(gb) && walkLegFree(context, collision::MotionKind::Turn, ga, gb, limits);
}

std::vector<Xytz> nudgedFacedSegments(const PlanningContext& context, const std::vector<Xytz>& path,
                                      const ShortWalkLimits& limits, const FacedNudge& nudge) {
  // Offsets of the two ends across the segment, the smallest total first (the simplifier's
  // line where it is free).
  std::vector<std::pair<double, double>> pairs;
  for (int u = -nudge.offsets; u <= nudge.offsets; ++u)
    for (int v = -nudge.offsets; v <= nudge.offsets; ++v)
      if (u != 0 || v != 0) pairs.push_back({u * nudge.offset_m, v * nudge.offset_m});
  std::stable_sort(pairs.begin(), pairs.end(), [](const auto& p, const auto& q) {
    return std::abs(p.first) + std::abs(p.second) < std::abs(q.first) + std::abs(q.second);
  });
  const auto free = [&](const Xytz& a, const Xytz& b) {
    return a[3] == b[3] && facedMotionFree(context, a, b, limits);
  };
  std::vector<Xytz> out;
  if (path.empty()) return out;
  out.push_back(path[0]);
  for (std::size_t i = 1; i < path.size(); ++i) {
    const Xytz a = out.back();
    const Xytz& b = path[i];
    const double length = std::hypot(b[0] - a[0], b[1] - a[1]);
    if (a[3] != b[3] || length < nudge.min_length_m || free(a, b)) {
      out.push_back(b);
      continue;
    }
    const double nx = -(b[1] - a[1]) / length, ny = (b[0] - a[0]) / length;
    bool found = false;
    Xytz a2{}, b2{};
    for (const auto& o : pairs) {
      a2 = {a[0] + o.first * nx, a[1] + o.first * ny, 0.0, a[3]};
      b2 = {b[0] + o.second * nx, b[1] + o.second * ny, 0.0, b[3]};
      a2[2] = b2[2] = std::atan2(b2[1] - a2[1], b2[0] - a2[0]);
      if ((found = baseStateFree(context, a2) && free(a2, b2))) break;
    }
    if (!found) {
      out.push_back(b);
      continue;
    }
    // Onto the line from the earliest of the last few vertices it is faced-free from, off it to
    // the farthest of the next few (else from a, back to b).
    std::size_t from = out.size() - 1;
    const std::size_t window = static_cast<std::size_t>(nudge.window);
    for (std::size_t k = out.size() > window ? out.size() - window : 0; k + 1 < out.size(); ++k)
      if (free(out[k], a2)) {
        from = k;
        break;
      }
    std::size_t to = i;
    for (std::size_t j = std::min(path.size() - 1, i + window); j > i; --j)
      if (free(b2, path[j])) {
        to = j;
        break;
      }
    out.resize(from + 1);
    out.push_back(a2);
    out.push_back(b2);
    out.push_back(path[to]);
    i = to;
  }
  return out;
}

std::vector<PathState> skeletonStates(const PlanningContext& context,
                                      const std::vector<PathState>& path,
                                      const std::vector<Xytz>& simple,
                                      const ShortWalkLimits& limits, std::vector<bool>* faced) {
  if (faced != nullptr) faced->clear();
  if (simple.size() < 2) return path;
  std::vector<std::size_t> source;  // per xytz state: its index in path
  const std::vector<Xytz> xytz = distinctXytz(path, &source);
  // Per segment between two of the path's own states (reduceVertices keeps them; shortcutPath's
  // new states are not among them): the path's states after its start, up to its end.
  std::vector<std::vector<PathState>> detours(simple.size() - 1);
  std::vector<long> index(simple.size(), -1);
  for (std::size_t v = 0, k = 0; v < simple.size(); ++v) {
    std::size_t m = k;
    while (m < xytz.size() && xytz[m] != simple[v]) ++m;
    if (m < xytz.size()) index[v] = static_cast<long>(k = m);
  }
  for (std::size_t v = 0; v + 1 < simple.size(); ++v)
    if (index[v] >= 0 && index[v + 1] > index[v])
      for (std::size_t j = source[static_cast<std::size_t>(index[v])] + 1;
           j <= source[static_cast<std::size_t>(index[v + 1])]; ++j)
        detours[v].push_back(path[j]);
  std::vector<PathState> out = facedPathStates(simple, context, limits, &detours, faced);
  for (PathState& s : out) {
    double best = 1e300;
    for (const PathState& t : path) {
      const double d = std::hypot(t.x - s.x, t.y - s.y) + std::abs(t.z - s.z);
      if (d < best) {
        best = d;
        s.level = t.level;
        s.level_name = t.level_name;
      }
    }
  }
  return out;
}

std::vector<PathState> pathSkeleton(const PlanningContext& context, const world::Bounds& bounds,
                                    const std::vector<PathState>& path, std::uint32_t seed,
                                    const ShortWalkLimits& limits, std::vector<bool>* faced,
                                    std::vector<Xytz>* simplified) {
  if (faced != nullptr) faced->clear();
  if (simplified != nullptr) simplified->clear();
  if (path.size() < 3) return path;
  const PlannerConfig& c = context.config;
  std::array<double, 2> steps = fullLevelSteps(c);
  if (!(steps[0] > 0.0)) steps[0] = 0.05;
  if (!(steps[1] > 0.0)) steps[1] = 10.0 * M_PI / 180.0;
  const ob::StateSpacePtr space =
      makeSe2xZSpace(bounds.x_min, bounds.x_max, bounds.y_min, bounds.y_max, c.waist_min,
                     c.waist_max, steps[0], steps[1]);
  auto si = std::make_shared<ob::SpaceInformation>(space);
  const PlanningContext* ctx = &context;
  const ShortWalkLimits* lim = &limits;
  si->setStateValidityChecker([ctx](const ob::State* s) { return baseStateFree(*ctx, toXytz(s)); });
  si->setStateValidityCheckingResolution(std::min(1.0, steps[0] / space->getMaximumExtent()));
  si->setMotionValidator(std::make_shared<XytzMotionValidator>(
      si.get(),
      [ctx, lim](const Xytz& a, const Xytz& b) { return facedMotionFree(*ctx, a, b, *lim); },
      c.check_step_m, c.check_step_rad));
  si->setup();
  const std::vector<Xytz> xytz = distinctXytz(path);
  // Each run at one waist height simplified on its own, its ends kept: the waist changes stay
  // the tree's standing changes (shortenWalk lowers the waist only where it is needed), not
  // slopes interpolated across a run, each of which would cost a stop.
  std::vector<Xytz> simple{xytz[0]};
  for (std::size_t i = 0; i + 1 < xytz.size();) {
    std::size_t j = i + 1;
    if (xytz[j][3] == xytz[i][3])
      while (j + 1 < xytz.size() && xytz[j + 1][3] == xytz[i][3]) ++j;
    if (j - i >= 2) {
      const std::vector<Xytz> run(xytz.begin() + i, xytz.begin() + j + 1);
      const std::vector<Xytz> s = simplifiedPath(si, run, seed + static_cast<std::uint32_t>(i));
      simple.insert(simple.end(), s.begin() + 1, s.end());
    } else {
      simple.push_back(xytz[j]);
    }
    i = j;
  }
  if (simplified != nullptr) *simplified = simple;
  return skeletonStates(context, path, simple, limits, faced);
}

}  // namespace planning
}  // namespace humanoid_mldof
