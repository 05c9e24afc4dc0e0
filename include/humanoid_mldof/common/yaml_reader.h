// The one YAML reading layer of every loader (scenario, planner and walking configuration, the
// tools' input files), over yaml-cpp.
//
// Policy (the same for every file):
//   - Each loader declares every key it reads as required or optional. A missing required key is
//     an error ("missing required key"); a key written without a value is an error ("has no
//     value"). An optional key that is absent keeps its default, and the default is stated where
//     the key is documented (the struct field's comment in the loader's header and the comment in
//     the packaged YAML file).
//   - Every mapping is checked against the keys the loader knows: an unknown key is an error that
//     lists the allowed ones, a key given twice is an error.
//   - Numbers must parse as numbers and be finite (.nan/.inf are rejected); range checks are the
//     loader's.
//   - Every error is one message "<file>: <key path>: <reason> (line N)", the key path as written
//     (e.g. "levels[1].dofs[2]"), the line 1-based where yaml-cpp knows it. YamlReader throws
//     ConfigError; each module's loader re-throws it as its own error type (rethrowAs).
#pragma once

#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

namespace humanoid_mldof {
namespace common {

/// A bad configuration file; what() is "<file>: <key path>: <reason> (line N)".
class ConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Runs f() and re-throws a ConfigError as `Error` (same message), so that each module keeps
/// reporting its own error type.
template <class Error, class F>
auto rethrowAs(F&& f) -> decltype(f()) {
  try {
    return f();
  } catch (const ConfigError& e) {
    throw Error(e.what());
  }
}

/// The whole text of a file; ConfigError "<path>: cannot open <what>" if it cannot be read.
std::string readTextFile(const std::string& path, const std::string& what);

/// Range checks of loaded (or hand-set) values; errors "<source>: <field> <reason>" as
/// ConfigError.
class RangeCheck {
 public:
  explicit RangeCheck(std::string source) : source_(std::move(source)) {}
  [[noreturn]] void fail(const std::string& field, const std::string& why) const;
  void finite(const std::string& field, double v) const;
  void positive(const std::string& field, double v) const;     // finite and > 0
  void nonNegative(const std::string& field, double v) const;  // finite and >= 0

 private:
  std::string source_;
};

/// Reads one YAML document; every error names `source` (the file) and the key path.
class YamlReader {
 public:
  explicit YamlReader(std::string source) : source_(std::move(source)) {}
  const std::string& source() const { return source_; }

  /// Parses `text`. A syntax error fails with its line; an empty document fails with
  /// "empty <what>" unless `allow_empty` (then the returned node is null).
  YAML::Node load(const std::string& text, const std::string& what, bool allow_empty = false) const;

  /// Throws ConfigError "<source>: <key>: <why> (line N)" (line of `at` when it has one).
  [[noreturn]] void fail(const std::string& key, const std::string& why,
                         const YAML::Node& at = YAML::Node()) const;

  /// `node` (at key path `key`, "" for the top level) is a mapping with only `allowed` keys, each
  /// at most once.
  void checkKeys(const YAML::Node& node, const std::string& key,
                 const std::set<std::string>& allowed) const;

  /// map[k] (map at key path `map_key`): fails when it is missing or has no value.
  YAML::Node required(const YAML::Node& map, const std::string& map_key,
                      const std::string& k) const;
  /// map[k], or an undefined node when absent (test with IsDefined()); fails when it is written
  /// without a value.
  YAML::Node optional(const YAML::Node& map, const std::string& map_key,
                      const std::string& k) const;

  /// A finite number.
  double number(const YAML::Node& n, const std::string& key) const;
  /// A finite number > 0.
  double positive(const YAML::Node& n, const std::string& key) const;
  /// Exactly `count` finite numbers.
  std::vector<double> numbers(const YAML::Node& n, const std::string& key, std::size_t count) const;
  /// A non-empty string.
  std::string string(const YAML::Node& n, const std::string& key) const;
  /// true or false.
  bool boolean(const YAML::Node& n, const std::string& key) const;

  /// map[k] as a number if present, else `fallback` (the documented default).
  double number(const YAML::Node& map, const std::string& map_key, const std::string& k,
                double fallback) const;

  /// "a.b" ("b" when a is empty).
  static std::string join(const std::string& a, const std::string& b) {
    return a.empty() ? b : a + "." + b;
  }
  /// "key[i]".
  static std::string index(const std::string& key, std::size_t i) {
    return key + "[" + std::to_string(i) + "]";
  }

 private:
  std::string source_;
};

}  // namespace common
}  // namespace humanoid_mldof
