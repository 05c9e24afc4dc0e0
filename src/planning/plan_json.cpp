#include "humanoid_mldof/planning/plan_json.h"

#include <cmath>
#include <stdexcept>
#include <type_traits>

#include <nlohmann/json.hpp>

namespace humanoid_mldof {
namespace planning {

using nlohmann::json;

namespace {

json pathJson(const std::vector<PathState>& path) {
  json a = json::array();
  for (const auto& s : path)
    a.push_back({{"x", s.x}, {"y", s.y}, {"theta", s.theta}, {"z", s.z}, {"level", s.level}});
  return a;
}

json commandsJson(const common::WalkCommands& commands) {
  json a = json::array();
  for (const auto& c : commands) {
    if (c.type == common::WalkCommand::Type::Move) {
      json m = {{"type", "move"}, {"dx", c.dx}, {"dy", c.dy}, {"dtheta", c.dtheta}};
      if (c.dz != 0.0) m["dz"] = c.dz;  // a waist ramp while walking (absent: 0)
      a.push_back(std::move(m));
    } else if (c.type == common::WalkCommand::Type::WaistHeight) {
      a.push_back({{"type", "waist"}, {"dz", c.dz}});
    } else {
      json joints = json::object();
      for (const auto& [name, value] : c.joints) {
        if (joints.contains(name))
          throw std::runtime_error("plan JSON: a joints command names '" + name + "' twice");
        joints[name] = value;
      }
      a.push_back({{"type", "joints"}, {"joints", joints}});
    }
  }
  return a;
}

// A required number; null stands for NaN (JSON has no NaN).
double number(const json& j, const std::string& key, const std::string& where) {
  if (!j.contains(key)) throw std::runtime_error(where + ": missing key '" + key + "'");
  const json& v = j.at(key);
  if (v.is_null()) return std::nan("");
  if (!v.is_number()) throw std::runtime_error(where + "." + key + ": expected a number");
  return v.get<double>();
}

template <typename T>
void optionalNumber(const json& j, const std::string& key, const std::string& where, T* out) {
  if (!j.contains(key)) return;
  const double v = number(j, key, where);
  if (std::is_integral<T>::value && !std::isfinite(v))
    throw std::runtime_error(where + "." + key + ": expected a number");
  *out = static_cast<T>(v);
}

std::vector<PathState> readPath(const json& j, const std::string& source) {
  if (!j.contains("path") || !j["path"].is_array())
    throw std::runtime_error(source + ": missing array 'path'");
  std::vector<PathState> path;
  for (std::size_t i = 0; i < j["path"].size(); ++i) {
    const json& p = j["path"][i];
    const std::string where = source + ": path[" + std::to_string(i) + "]";
    if (!p.is_object()) throw std::runtime_error(where + ": expected an object");
    PathState s;
    s.x = number(p, "x", where);  // in order: errors name the first bad key
    s.y = number(p, "y", where);
    s.theta = number(p, "theta", where);
    s.z = number(p, "z", where);
    optionalNumber(p, "level", where, &s.level);
    path.push_back(s);
  }
  return path;
}

common::WalkCommands readCommands(const json& j, const std::string& source) {
  if (!j.contains("commands") || !j["commands"].is_array())
    throw std::runtime_error(source + ": missing array 'commands'");
  common::WalkCommands commands;
  for (std::size_t i = 0; i < j["commands"].size(); ++i) {
    const json& c = j["commands"][i];
    const std::string where = source + ": commands[" + std::to_string(i) + "]";
    if (!c.is_object() || !c.contains("type") || !c["type"].is_string())
      throw std::runtime_error(where + ": expected an object with a string 'type'");
    const std::string type = c["type"];
    if (type == "move") {
      const double dx = number(c, "dx", where);
      const double dy = number(c, "dy", where);
      const double dtheta = number(c, "dtheta", where);
      const double dz = c.contains("dz") ? number(c, "dz", where) : 0.0;
      commands.push_back(common::WalkCommand::move(dx, dy, dtheta, dz));
    } else if (type == "waist") {
      commands.push_back(common::WalkCommand::waist(number(c, "dz", where)));
    } else if (type == "joints") {
      if (!c.contains("joints") || !c["joints"].is_object())
        throw std::runtime_error(where +
                                 ": missing object 'joints' ({joint name: position [rad]})");
      std::vector<std::pair<std::string, double>> targets;
      for (const auto& [name, value] : c["joints"].items())
        targets.emplace_back(name, number(c["joints"], name, where + ".joints"));
      commands.push_back(common::WalkCommand::jointTargets(std::move(targets)));
    } else {
      throw std::runtime_error(where + ": unknown type '" + type + "' (move, waist or joints)");
    }
  }
  return commands;
}

}  // namespace

std::string writePlanJson(const PlanResult& r, const WalkFiguresJson* walk) {
  json j;
  j["solved"] = r.solved;
  j["planner"] = r.planner;
  j["seed"] = r.seed;
  j["time_s"] = r.time_s;
  j["nodes"] = r.nodes;
  j["collision_checks"] = r.collision_checks;
  j["preview_checks"] = r.preview_checks;
  j["level_switches"] = r.level_switches;
  j["path_length_m"] = r.path_length_m;
  j["path"] = pathJson(r.path);
  j["commands"] = commandsJson(r.commands);
  j["error"] = r.error.empty() ? json(nullptr) : json(r.error);
  if (walk) {
    j["steps"] = walk->steps;
    j["walk_duration_s"] = walk->duration_s;
    j["walk_duration_bound_s"] = walk->bound_s;
  }
  return j.dump();
}

PlanResult readPlanJson(const std::string& text, const std::string& source) {
  json j;
  try {
    j = json::parse(text);
  } catch (const json::parse_error& e) {
    throw std::runtime_error(source + ": not valid JSON: " + e.what());
  }
  if (!j.is_object())
    throw std::runtime_error(source + ": expected the JSON object `plan --json` prints");
  PlanResult r;
  r.solved = !j.contains("solved") || !j["solved"].is_boolean() || j["solved"].get<bool>();
  if (j.contains("planner") && j["planner"].is_string()) r.planner = j["planner"];
  if (j.contains("error") && j["error"].is_string()) r.error = j["error"];
  optionalNumber(j, "seed", source, &r.seed);
  optionalNumber(j, "time_s", source, &r.time_s);
  optionalNumber(j, "nodes", source, &r.nodes);
  optionalNumber(j, "collision_checks", source, &r.collision_checks);
  optionalNumber(j, "preview_checks", source, &r.preview_checks);
  optionalNumber(j, "level_switches", source, &r.level_switches);
  optionalNumber(j, "path_length_m", source, &r.path_length_m);
  r.commands = readCommands(j, source);
  r.path = readPath(j, source);
  return r;
}

}  // namespace planning
}  // namespace humanoid_mldof
