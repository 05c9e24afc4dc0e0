// plan: offline multi-level DOF planning on a scenario file (no ROS master needed).
//   plan --scenario FILE [--planner multilevel-connect|multilevel-rrt|full-connect|full-rrt]
//        [--seed N] [--time-limit S] [--config planner.yaml] [--json] [--png FILE] [--runs N]
// --runs N plans N seeds (seed, seed+1, ...) in one process and prints a summary line.
// Exit code 0 when solved, 1 otherwise (bad input included: the error is printed).
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <iostream>
#include <string>

#include <nlohmann/json.hpp>

#include "humanoid_mldof/collision/map_snapshot.h"
#include "humanoid_mldof/planning/multilevel_planner.h"
#include "humanoid_mldof/planning/plan.h"
#include "humanoid_mldof/viz/canvas.h"
#include "humanoid_mldof/walking/walk_command.h"
#include "humanoid_mldof/world/scenario.h"

using namespace humanoid_mldof;
using nlohmann::json;

namespace {

void usage(std::ostream& os) {
  os << "usage: plan --scenario FILE [--planner "
        "multilevel-connect|multilevel-rrt|full-connect|full-rrt]\n"
        "            [--seed N] [--time-limit S] [--config PLANNER.yaml] [--json] [--png FILE]\n"
        "            [--runs N]   (N seeds from --seed on, one process, summary line)\n";
}

json toJson(const planning::PlanResult& r) {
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
  j["path"] = json::array();
  for (const auto& s : r.path)
    j["path"].push_back(
        {{"x", s.x}, {"y", s.y}, {"theta", s.theta}, {"z", s.z}, {"level", s.level}});
  j["commands"] = json::array();
  for (const auto& c : r.commands) {
    if (c.type == walking::WalkCommand::Type::Move)
      j["commands"].push_back({{"type", "move"}, {"dx", c.dx}, {"dy", c.dy}, {"dtheta", c.dtheta}});
    else
      j["commands"].push_back({{"type", "waist"}, {"dz", c.dz}});
  }
  j["error"] = r.error.empty() ? json(nullptr) : json(r.error);
  return j;
}

viz::Color levelColor(int level) {
  static const viz::Color colors[] = {viz::Color::blue(), viz::Color::red(), viz::Color::green(),
                                      viz::Color::orange()};
  return colors[level % 4];
}

// The paper's Fig. 9: the explored trees from above (x-y) and from the side (x-z), nodes
// coloured by DOF level, the obstacles and the path.
void drawPng(const world::Scenario& sc, const planning::PlanResult& r, const std::string& path) {
  viz::Canvas canvas(1400, 1000);
  canvas.setTitle(sc.name + ": " + r.planner + " seed " + std::to_string(r.seed) +
                  (r.solved ? "" : " (not solved)"));
  viz::Panel& top = canvas.addPanel(0.0, 0.0, 1.0, 0.62);
  viz::Panel& side = canvas.addPanel(0.0, 0.62, 1.0, 0.38);
  top.setTitle("from above");
  top.setXLabel("x [m]");
  top.setYLabel("y [m]");
  top.setEqualAspect();
  top.setLimits(sc.bounds.x_min, sc.bounds.x_max, sc.bounds.y_min, sc.bounds.y_max);
  side.setTitle("from the side (waist height z)");
  side.setXLabel("x [m]");
  side.setYLabel("z [m]");
  double zmax = 1.8;
  for (const auto& b : sc.obstacles) zmax = std::max(zmax, b.center.z() + 0.5 * b.size.z());
  side.setLimits(sc.bounds.x_min, sc.bounds.x_max, 0.0, zmax);
  const viz::Color obstacle = viz::Color::gray().withAlpha(0.6);
  for (const auto& b : sc.obstacles) {
    top.rotatedRect({b.center.x(), b.center.y()}, {b.size.x(), b.size.y()}, b.yaw, obstacle,
                    viz::Color::black());
    // Side view: the box's x extent (yaw taken into account) over its height.
    const double hx =
        0.5 * (std::fabs(std::cos(b.yaw)) * b.size.x() + std::fabs(std::sin(b.yaw)) * b.size.y());
    side.rect(b.center.x() - hx, b.center.z() - 0.5 * b.size.z(), b.center.x() + hx,
              b.center.z() + 0.5 * b.size.z(), obstacle, viz::Color::black());
  }
  if (r.planner_object) {
    const auto& cfg = r.planner_object->context().config;
    std::vector<std::vector<std::array<double, 4>>> top_edges(cfg.levels.size()),
        side_edges(cfg.levels.size());
    std::vector<viz::Points2> top_pts(cfg.levels.size()), side_pts(cfg.levels.size());
    for (const planning::SearchTree* t :
         {r.planner_object->startTree(), r.planner_object->goalTree()}) {
      if (!t) continue;
      for (const auto& n : t->nodes()) {
        const auto& s = n->state;
        top_pts[n->level].emplace_back(s[planning::kDofX], s[planning::kDofY]);
        side_pts[n->level].emplace_back(s[planning::kDofX], s[planning::kDofZ]);
        if (!n->parent) continue;
        const auto& p = n->parent->state;
        top_edges[n->level].push_back(
            {p[planning::kDofX], p[planning::kDofY], s[planning::kDofX], s[planning::kDofY]});
        side_edges[n->level].push_back(
            {p[planning::kDofX], p[planning::kDofZ], s[planning::kDofX], s[planning::kDofZ]});
      }
    }
    for (std::size_t l = 0; l < cfg.levels.size(); ++l) {
      const viz::Color c = levelColor(static_cast<int>(l));
      top.segments(top_edges[l], c.withAlpha(0.5), 0.8);
      side.segments(side_edges[l], c.withAlpha(0.5), 0.8);
      top.points(top_pts[l], c, 1.5);
      side.points(side_pts[l], c, 1.5);
      top.legend("level " + cfg.levels[l].name, c, viz::Marker::Circle);
    }
  }
  viz::Points2 ptop, pside;
  for (const auto& s : r.path) {
    ptop.emplace_back(s.x, s.y);
    pside.emplace_back(s.x, s.z);
  }
  top.polyline(ptop, viz::Color::black(), 2.5);
  side.polyline(pside, viz::Color::black(), 2.5);
  top.legend("path", viz::Color::black(), viz::Marker::Line);
  top.circle({sc.start.x, sc.start.y}, 0.08, viz::Color::green(), viz::Color::black());
  top.circle({sc.goal.x, sc.goal.y}, 0.08, viz::Color::orange(), viz::Color::black());
  canvas.save(path);
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0.0 : v[v.size() / 2];
}

// --runs N: seeds seed .. seed+N-1 on one map in one process (the map is built once, outside the
// timing); prints each run's JSON line with --json, then a summary line.
int summarize(planning::PlanRequest req, int runs, bool as_json) {
  req.map = collision::MapSnapshot::create(world::buildOctree(req.scenario));
  req.robot = model::RobotModel::loadDefault();
  req.keep_trees = false;
  std::vector<double> times, checks, nodes;
  int solved = 0;
  const std::uint32_t first = req.seed;
  for (int i = 0; i < runs; ++i) {
    req.seed = first + static_cast<std::uint32_t>(i);
    const planning::PlanResult r = planning::plan(req);
    if (as_json) std::cout << toJson(r).dump() << "\n";
    solved += r.solved ? 1 : 0;
    times.push_back(r.time_s);
    checks.push_back(static_cast<double>(r.collision_checks));
    nodes.push_back(static_cast<double>(r.nodes));
  }
  const double tmax = *std::max_element(times.begin(), times.end());
  std::cout << req.scenario.name << " " << req.planner << " seeds " << first << ".."
            << first + runs - 1 << ": solved " << solved << "/" << runs << ", time median "
            << median(times) * 1e3 << " ms (max " << tmax * 1e3 << " ms), collision checks median "
            << median(checks) << ", nodes median " << median(nodes) << std::endl;
  return solved == runs ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  std::string scenario_path, png, config_path = planning::defaultPlannerConfigPath();
  planning::PlanRequest req;
  bool as_json = false;
  int runs = 1;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&](const char* what) -> std::string {
      if (i + 1 >= argc) {
        std::cerr << "plan: " << a << ": missing " << what << "\n";
        usage(std::cerr);
        std::exit(1);
      }
      return argv[++i];
    };
    auto number = [&](const std::string& v, const std::string& opt) {
      char* end = nullptr;
      const double d = std::strtod(v.c_str(), &end);
      if (v.empty() || *end != '\0') {
        std::cerr << "plan: " << opt << ": not a number: '" << v << "'\n";
        std::exit(1);
      }
      return d;
    };
    if (a == "--scenario")
      scenario_path = value("FILE");
    else if (a == "--planner")
      req.planner = value("NAME");
    else if (a == "--seed") {
      const std::string v = value("N");
      const double d = number(v, a);
      if (d < 0 || d > 4294967295.0 || d != std::floor(d)) {
        std::cerr << "plan: --seed: expected a non-negative integer, got '" << v << "'\n";
        return 1;
      }
      req.seed = static_cast<std::uint32_t>(d);
    } else if (a == "--time-limit")
      req.time_limit_s = number(value("S"), a);
    else if (a == "--config")
      config_path = value("FILE");
    else if (a == "--json")
      as_json = true;
    else if (a == "--png")
      png = value("FILE");
    else if (a == "--runs") {
      const std::string v = value("N");
      const double d = number(v, a);
      if (d < 1 || d > 1e6 || d != std::floor(d)) {
        std::cerr << "plan: --runs: expected a positive integer, got '" << v << "'\n";
        return 1;
      }
      runs = static_cast<int>(d);
    } else if (a == "-h" || a == "--help") {
      usage(std::cout);
      return 0;
    } else {
      std::cerr << "plan: unknown option '" << a << "'\n";
      usage(std::cerr);
      return 1;
    }
  }
  if (scenario_path.empty()) {
    std::cerr << "plan: --scenario FILE is required\n";
    usage(std::cerr);
    return 1;
  }
  planning::PlanResult r;
  r.planner = req.planner;
  r.seed = req.seed;
  try {
    req.scenario = world::loadScenario(scenario_path);
    req.config = planning::loadPlannerConfig(config_path);
    req.keep_trees = !png.empty();
    if (runs > 1) return summarize(req, runs, as_json);
    r = planning::plan(req);
  } catch (const std::exception& e) {  // scenario / config files
    r.error = e.what();
  }
  if (as_json) {
    std::cout << toJson(r).dump() << std::endl;
  } else {
    std::cout << (r.solved ? "solved" : "NOT solved") << "  planner " << r.planner << "  seed "
              << r.seed << "  time " << r.time_s * 1e3 << " ms  nodes " << r.nodes
              << "  collision checks " << r.collision_checks << "  preview checks "
              << r.preview_checks << "  level switches " << r.level_switches << "\n";
    if (!r.solved)
      std::cout << "error: " << r.error << "\n";
    else {
      std::cout << "path: " << r.path.size() << " states, " << r.path_length_m << " m\n";
      for (const auto& c : r.commands) {
        if (c.type == walking::WalkCommand::Type::Move)
          std::cout << "  move dx " << c.dx << " dy " << c.dy << " dtheta "
                    << c.dtheta * 180.0 / M_PI << " deg\n";
        else
          std::cout << "  waist dz " << c.dz << "\n";
      }
    }
  }
  if (!png.empty() && !req.scenario.name.empty()) {
    try {
      drawPng(req.scenario, r, png);
    } catch (const std::exception& e) {
      std::cerr << "plan: --png " << png << ": " << e.what() << "\n";
      return 1;
    }
  }
  return r.solved ? 0 : 1;
}
