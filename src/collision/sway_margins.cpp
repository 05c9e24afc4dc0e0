#include "humanoid_mldof/collision/sway_margins.h"

#include <cmath>
#include <set>
#include <string>

#include "humanoid_mldof/collision/collision_error.h"
#include "humanoid_mldof/common/share_directory.h"
#include "humanoid_mldof/common/yaml_reader.h"

namespace humanoid_mldof {
namespace collision {

namespace {
// A body point's distance from the base axis for turning a length margin into a yaw margin.
constexpr double kYawReach = 0.3;  // [m]
}  // namespace

bool SwayMargins::operator==(const SwayMargins& o) const {
  for (int i = 0; i < kNumMotionKinds; ++i)
    if (kind[i].lateral != o.kind[i].lateral || kind[i].fore_aft != o.kind[i].fore_aft ||
        kind[i].yaw != o.kind[i].yaw)
      return false;
  return true;
}

std::string defaultSwayConfigPath() { return common::shareDirectory() + "/config/sway.yaml"; }

SwayMargins parseSwayMargins(const std::string& text, const std::string& source) {
  return common::rethrowAs<CollisionError>([&] {
    const common::YamlReader r(source);
    const common::RangeCheck check(source);
    const YAML::Node root = r.load(text, "sway configuration");
    std::set<std::string> keys{"safety_margin"};
    for (MotionKind k : kAllMotionKinds) keys.insert(toString(k));
    r.checkKeys(root, "", keys);
    auto margin = [&](const YAML::Node& map, const std::string& map_key, const std::string& k) {
      const std::string key = common::YamlReader::join(map_key, k);
      const double v = r.number(r.required(map, map_key, k), key);
      check.nonNegative(key, v);
      return v;
    };
    const double safety = margin(root, "", "safety_margin");
    SwayMargins m;
    for (MotionKind k : kAllMotionKinds) {
      const std::string name = toString(k);
      const YAML::Node n = r.required(root, "", name);
      r.checkKeys(n, name, {"lateral", "fore_aft", "yaw_deg"});
      m[k].lateral = margin(n, name, "lateral") + safety;
      m[k].fore_aft = margin(n, name, "fore_aft") + safety;
      m[k].yaw = margin(n, name, "yaw_deg") * M_PI / 180.0 + safety / kYawReach;
    }
    // Any covers every kind.
    for (MotionKind k : kAllMotionKinds) {
      const Sway& s = m[k];
      if (s.lateral > m[MotionKind::Any].lateral || s.fore_aft > m[MotionKind::Any].fore_aft ||
          s.yaw > m[MotionKind::Any].yaw)
        r.fail("any",
               "must be at least every other kind's margins (" + toString(k) + " exceeds it)");
    }
    return m;
  });
}

SwayMargins loadSwayMargins(const std::string& path) {
  const std::string text = common::rethrowAs<CollisionError>(
      [&] { return common::readTextFile(path, "the sway configuration"); });
  return parseSwayMargins(text, path);
}

}  // namespace collision
}  // namespace humanoid_mldof
