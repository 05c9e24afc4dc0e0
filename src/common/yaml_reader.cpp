#include "humanoid_mldof/common/yaml_reader.h"

#include <cmath>
#include <fstream>
#include <sstream>

namespace humanoid_mldof {
namespace common {

std::string readTextFile(const std::string& path, const std::string& what) {
  std::ifstream in(path);
  if (!in) throw ConfigError(path + ": cannot open " + what);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

void RangeCheck::fail(const std::string& field, const std::string& why) const {
  throw ConfigError(source_ + ": " + field + " " + why);
}

void RangeCheck::finite(const std::string& field, double v) const {
  if (!std::isfinite(v)) fail(field, "must be a finite number");
}

void RangeCheck::positive(const std::string& field, double v) const {
  finite(field, v);
  if (v <= 0.0) fail(field, "must be > 0 (got " + std::to_string(v) + ")");
}

void RangeCheck::nonNegative(const std::string& field, double v) const {
  finite(field, v);
  if (v < 0.0) fail(field, "must be >= 0 (got " + std::to_string(v) + ")");
}

YAML::Node YamlReader::load(const std::string& text, const std::string& what,
                            bool allow_empty) const {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    fail("", "YAML syntax error at line " + std::to_string(e.mark.line + 1) + ": " + e.msg);
  }
  if (!root.IsDefined() || root.IsNull()) {
    if (!allow_empty) fail("", "empty " + what);
    return YAML::Node(YAML::NodeType::Null);
  }
  return root;
}

void YamlReader::fail(const std::string& key, const std::string& why, const YAML::Node& at) const {
  std::string msg = source_ + ": " + (key.empty() ? "" : key + ": ") + why;
  if (at.IsDefined() && !at.Mark().is_null()) {
    msg += " (line " + std::to_string(at.Mark().line + 1) + ")";
  }
  throw ConfigError(msg);
}

void YamlReader::checkKeys(const YAML::Node& node, const std::string& key,
                           const std::set<std::string>& allowed) const {
  if (!node.IsMap()) fail(key, "expected a mapping", node);
  std::set<std::string> seen;
  for (const auto& kv : node) {
    if (!kv.first.IsScalar()) fail(key, "a key is not a string", kv.first);
    const std::string k = kv.first.Scalar();
    const std::string where = join(key, k);
    if (!allowed.count(k)) {
      std::string list;
      for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
      fail(where, "unknown key (allowed: " + list + ")", kv.first);
    }
    if (!seen.insert(k).second) fail(where, "duplicate key", kv.first);
  }
}

namespace {

// The key node of map[k] (its line is where the key is written; an empty value has none of its
// own, yaml-cpp marks it at the next token).
YAML::Node keyNode(const YAML::Node& map, const std::string& k) {
  for (const auto& kv : map)
    if (kv.first.IsScalar() && kv.first.Scalar() == k) return kv.first;
  return YAML::Node();
}

}  // namespace

YAML::Node YamlReader::required(const YAML::Node& map, const std::string& map_key,
                                const std::string& k) const {
  const YAML::Node n = map[k];
  if (!n.IsDefined()) fail(join(map_key, k), "missing required key", map);
  if (n.IsNull()) fail(join(map_key, k), "has no value", keyNode(map, k));
  return n;
}

YAML::Node YamlReader::optional(const YAML::Node& map, const std::string& map_key,
                                const std::string& k) const {
  const YAML::Node n = map[k];
  if (n.IsDefined() && n.IsNull()) fail(join(map_key, k), "has no value", keyNode(map, k));
  return n;
}

double YamlReader::number(const YAML::Node& n, const std::string& key) const {
  if (!n.IsScalar()) fail(key, "expected a number", n);
  double v = 0.0;
  try {
    v = n.as<double>();
  } catch (const YAML::Exception&) {
    fail(key, "expected a number, got '" + n.Scalar() + "'", n);
  }
  if (!std::isfinite(v)) fail(key, "expected a finite number, got '" + n.Scalar() + "'", n);
  return v;
}

double YamlReader::positive(const YAML::Node& n, const std::string& key) const {
  const double v = number(n, key);
  if (v <= 0.0) fail(key, "must be > 0, got " + n.Scalar(), n);
  return v;
}

std::vector<double> YamlReader::numbers(const YAML::Node& n, const std::string& key,
                                        std::size_t count) const {
  const std::string expect = "expected " + std::to_string(count) + " numbers";
  if (!n.IsSequence() || n.size() != count) fail(key, expect, n);
  std::vector<double> out;
  for (std::size_t i = 0; i < count; ++i) out.push_back(number(n[i], index(key, i)));
  return out;
}

std::string YamlReader::string(const YAML::Node& n, const std::string& key) const {
  if (!n.IsScalar() || n.Scalar().empty()) fail(key, "expected a non-empty string", n);
  return n.Scalar();
}

bool YamlReader::boolean(const YAML::Node& n, const std::string& key) const {
  if (!n.IsScalar()) fail(key, "expected true or false", n);
  try {
    return n.as<bool>();
  } catch (const YAML::Exception&) {
    fail(key, "expected true or false, got '" + n.Scalar() + "'", n);
  }
}

double YamlReader::number(const YAML::Node& map, const std::string& map_key, const std::string& k,
                          double fallback) const {
  const YAML::Node n = optional(map, map_key, k);
  return n.IsDefined() ? number(n, join(map_key, k)) : fallback;
}

}  // namespace common
}  // namespace humanoid_mldof
