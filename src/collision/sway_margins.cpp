#include "humanoid_mldof/collision/sway_margins.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

#include <yaml-cpp/yaml.h>

#include "humanoid_mldof/collision/collision_error.h"
#include "humanoid_mldof/common/share_directory.h"

namespace humanoid_mldof {
namespace collision {

namespace {
// A body point's distance from the base axis for turning a length margin into a yaw margin.
constexpr double kYawReach = 0.3;  // [m]
}  // namespace

std::string toString(MotionKind kind) {
  switch (kind) {
    case MotionKind::Any:
      return "any";
    case MotionKind::Forward:
      return "forward";
    case MotionKind::Backward:
      return "backward";
    case MotionKind::Sideways:
      return "sideways";
    case MotionKind::Turn:
      return "turn";
    case MotionKind::Waist:
      return "waist";
  }
  return "?";
}

MotionKind motionKindFromName(const std::string& name) {
  for (MotionKind k : kAllMotionKinds)
    if (toString(k) == name) return k;
  throw CollisionError("unknown motion kind '" + name +
                       "' (expected any, forward, backward, sideways, turn or waist)");
}

MotionKind motionKindOf(double dx, double dy, double dtheta, double dz) {
  // Rounding of composed poses is no motion (a move computed from two states is never exact).
  constexpr double kEps = 1e-9;
  const bool x = std::abs(dx) > kEps, y = std::abs(dy) > kEps, t = std::abs(dtheta) > kEps;
  if (!x && !y && !t) return MotionKind::Waist;  // a waist change, or standing
  if (dz != 0.0) return MotionKind::Any;         // a waist change and a move in one input
  if (x && !y && !t) return dx > 0.0 ? MotionKind::Forward : MotionKind::Backward;
  if (y && !x && !t) return MotionKind::Sideways;
  if (t && !x && !y) return MotionKind::Turn;
  return MotionKind::Any;
}

MotionKind combine(MotionKind previous, MotionKind next) {
  if (previous == next) return next;
  if (previous == MotionKind::Waist) return next;
  if (next == MotionKind::Waist) return previous;
  return MotionKind::Any;
}

int subMovesLowerBound(double dx, double dy, double dtheta, const common::StepLimits& limits) {
  // Slightly generous limits: a sub-move exactly at a limit is one sub-move.
  constexpr double kTol = 1e-9;
  const double x = dx >= 0.0 ? dx / limits.max_forward : -dx / limits.max_backward;
  const double n = std::max({x, std::abs(dy) / limits.max_lateral, std::abs(dtheta) / limits.max_turn});
  return std::max(1, static_cast<int>(std::ceil(n - kTol)));
}

double transitionFraction(double dx, double dy, double dtheta, const common::StepLimits& limits) {
  if (motionKindOf(dx, dy, dtheta) == MotionKind::Any) return 1.0;
  return std::min(1.0, static_cast<double>(kTransitionSubMoves) /
                           subMovesLowerBound(dx, dy, dtheta, limits));
}

MotionKind kindAfterTransition(MotionKind previous, MotionKind next) {
  const MotionKind c = combine(previous, next);
  return c == MotionKind::Any ? next : c;
}

bool SwayMargins::operator==(const SwayMargins& o) const {
  for (int i = 0; i < kNumMotionKinds; ++i)
    if (kind[i].lateral != o.kind[i].lateral || kind[i].fore_aft != o.kind[i].fore_aft ||
        kind[i].yaw != o.kind[i].yaw)
      return false;
  return true;
}

std::string defaultSwayConfigPath() {
  return common::shareDirectory() + "/config/sway.yaml";
}

SwayMargins parseSwayMargins(const std::string& text, const std::string& source) {
  auto fail = [&](const std::string& key, const std::string& why) {
    throw CollisionError(source + ": " + key + ": " + why);
  };
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw CollisionError(source + ": " + e.what());
  }
  if (!root.IsMap()) fail("(root)", "expected a mapping");
  auto number = [&](const YAML::Node& n, const std::string& key) {
    if (!n || !n.IsScalar()) fail(key, "missing or not a number");
    double v = 0.0;
    try {
      v = n.as<double>();
    } catch (const YAML::Exception&) {
      fail(key, "not a number");
    }
    if (!std::isfinite(v) || v < 0.0) fail(key, "must be a finite number >= 0");
    return v;
  };
  for (const auto& kv : root) {
    const std::string key = kv.first.as<std::string>();
    if (key == "safety_margin") continue;
    try {
      motionKindFromName(key);
    } catch (const CollisionError&) {
      fail(key,
           "unknown key (expected safety_margin, any, forward, backward, sideways, turn, "
           "waist)");
    }
  }
  const double safety = number(root["safety_margin"], "safety_margin");
  SwayMargins m;
  for (MotionKind k : kAllMotionKinds) {
    const std::string name = toString(k);
    const YAML::Node n = root[name];
    if (!n || !n.IsMap()) fail(name, "missing (a mapping {lateral, fore_aft, yaw_deg})");
    for (const auto& kv : n) {
      const std::string f = kv.first.as<std::string>();
      if (f != "lateral" && f != "fore_aft" && f != "yaw_deg")
        fail(name + "." + f, "unknown key (expected lateral, fore_aft, yaw_deg)");
    }
    m[k].lateral = number(n["lateral"], name + ".lateral") + safety;
    m[k].fore_aft = number(n["fore_aft"], name + ".fore_aft") + safety;
    m[k].yaw = number(n["yaw_deg"], name + ".yaw_deg") * M_PI / 180.0 + safety / kYawReach;
  }
  // Any covers every kind.
  for (MotionKind k : kAllMotionKinds) {
    const Sway& s = m[k];
    if (s.lateral > m[MotionKind::Any].lateral || s.fore_aft > m[MotionKind::Any].fore_aft ||
        s.yaw > m[MotionKind::Any].yaw)
      fail("any", "must be at least every other kind's margins (" + toString(k) + " exceeds it)");
  }
  return m;
}

SwayMargins loadSwayMargins(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw CollisionError("cannot read the sway configuration " + path);
  std::stringstream ss;
  ss << in.rdbuf();
  return parseSwayMargins(ss.str(), path);
}

}  // namespace collision
}  // namespace humanoid_mldof
