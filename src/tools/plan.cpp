// plan: offline multi-level DOF planning on a scenario file (no ROS master needed).
//   plan --scenario FILE [--planner multilevel-connect|multilevel-rrt|full-connect|full-rrt]
//        [--seed N] [--time-limit S] [--config planner.yaml] [--json] [--png FILE] [--runs N]
// --runs N plans N seeds (seed, seed+1, ...) in one process and prints a summary line.
// Exit code 0 when solved, 1 otherwise (bad input included: the error is printed).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <iostream>
#include <optional>
#include <stdexcept>
#include <string>

#include "cli_args.h"
#include "humanoid_mldof/collision/map_snapshot.h"
#include "humanoid_mldof/common/statistics.h"
#include "humanoid_mldof/planning/multilevel_planner.h"
#include "humanoid_mldof/planning/plan.h"
#include "humanoid_mldof/planning/plan_json.h"
#include "humanoid_mldof/viz/canvas.h"
#include "humanoid_mldof/walking/walk_command.h"
#include "humanoid_mldof/walking/walk_bound.h"
#include "humanoid_mldof/world/scenario.h"

using namespace humanoid_mldof;

namespace {

const char* kUsage =
    "usage: plan --scenario FILE [--planner "
    "multilevel-connect|multilevel-rrt|full-connect|full-rrt]\n"
    "            [--seed N] [--time-limit S] [--config PLANNER.yaml] [--json] [--png FILE]\n"
    "            [--runs N]   (N seeds from --seed on, one process, summary line)\n";

// The walk the commands make: footsteps, its duration and the lower bound (walk_bound.h);
// none for an unsolved plan or commands the walker rejects (the reason on stderr).
std::optional<planning::WalkFiguresJson> walkOf(const planning::PlanResult& r) {
  if (!r.solved || r.path.empty()) return std::nullopt;
  static const model::RobotModelConstPtr robot = model::RobotModel::loadDefault();
  static const walking::WalkingConfig config =
      walking::WalkingConfig::load(walking::WalkingConfig::defaultPath());
  const planning::PathState& s = r.path.front();
  try {
    const walking::WalkFigures f =
        walking::walkFigures(r.commands, {s.x, s.y, s.theta}, s.z, *robot, config);
    return planning::WalkFiguresJson{f.steps, f.duration_s, f.lower_bound_s};
  } catch (const std::exception& e) {
    std::cerr << "plan: the walk of the plan: " << e.what() << "\n";
    return std::nullopt;
  }
}

viz::Color levelColor(int level) {
  static const viz::Color colors[] = {
      viz::Color::blue(),        viz::Color::red(),         viz::Color::green(),
      viz::Color::orange(),      viz::Color::hex(0x9467bd), viz::Color::hex(0x8c564b),
      viz::Color::hex(0xe377c2), viz::Color::hex(0x17becf), viz::Color::hex(0xbcbd22),
      viz::Color::hex(0x7f7f7f)};
  return colors[level % 10];
}

// The paper's Fig. 9: the explored trees from above (x-y) and from the side (x-z), nodes
// coloured by DOF level, the obstacles and the path.
void drawPng(const world::Scenario& sc, const planning::PlanResult& r, const std::string& path) {
  // With joint-group levels, a strip below: which DOF groups are active where along the path.
  const planning::LevelSet* level_set =
      r.planner_object ? r.planner_object->context().levels.get() : nullptr;
  const bool strip = level_set && level_set->hasJointLevels();
  viz::Canvas canvas(1400, strip ? 1250 : 1000);
  canvas.setTitle(sc.name + ": " + r.planner + " seed " + std::to_string(r.seed) +
                  (r.solved ? "" : " (not solved)"));
  const double f = strip ? 0.8 : 1.0;
  viz::Panel& top = canvas.addPanel(0.0, 0.0, 1.0, 0.62 * f);
  viz::Panel& side = canvas.addPanel(0.0, 0.62 * f, 1.0, 0.38 * f);
  if (strip) {
    viz::Panel& st = canvas.addPanel(0.0, 0.8, 1.0, 0.2);
    st.setTitle("active DOF groups along the tree's path (by x), z = the waist level");
    st.setXLabel("x [m]");
    st.setLimits(sc.bounds.x_min, sc.bounds.x_max, -0.5, level_set->jointLevels().size() + 0.5);
    const auto& cfg = r.planner_object->context().config;
    const std::vector<planning::PathState>& path = r.tree_path.empty() ? r.path : r.tree_path;
    // Row 0: the base-type level beyond levels[0] (waist); rows 1..: the joint-group levels.
    std::vector<int> rows = {-1};
    for (int j : level_set->jointLevels()) rows.push_back(j);
    for (std::size_t row = 0; row < rows.size(); ++row) {
      const viz::Color c = levelColor(static_cast<int>(row) + 1);
      std::vector<std::array<double, 4>> segs;
      for (std::size_t i = 0; i + 1 < path.size(); ++i) {
        const planning::LevelCombo& k = level_set->combo(path[i].level);
        const bool on = rows[row] < 0 ? k.base > 0 : ((k.active >> rows[row]) & 1u) != 0;
        if (on) segs.push_back({path[i].x, static_cast<double>(row), path[i + 1].x,
                                static_cast<double>(row)});
      }
      st.segments(segs, c, 10.0);
      st.text(sc.bounds.x_min + 0.05, static_cast<double>(row) + 0.25,
              rows[row] < 0 ? std::string("waist (z level)") : cfg.levels[rows[row]].name, c);
    }
  }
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
    // Colour = the level combination the node used (its inputs; level_set.h).
    const planning::LevelSet& levels = *r.planner_object->context().levels;
    const std::size_t n_levels = static_cast<std::size_t>(levels.size());
    std::vector<std::vector<std::array<double, 4>>> top_edges(n_levels), side_edges(n_levels);
    std::vector<viz::Points2> top_pts(n_levels), side_pts(n_levels);
    std::vector<std::size_t> used(n_levels, 0);
    for (const planning::SearchTree* t :
         {r.planner_object->startTree(), r.planner_object->goalTree()}) {
      if (!t) continue;
      for (const auto& n : t->nodes()) {
        const auto& s = n->state;
        ++used[n->level];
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
    for (std::size_t l = 0; l < n_levels; ++l) {
      if (!used[l] && l >= r.planner_object->context().config.levels.size()) continue;
      const viz::Color c = levelColor(static_cast<int>(l));
      top.segments(top_edges[l], c.withAlpha(0.5), 0.8);
      side.segments(side_edges[l], c.withAlpha(0.5), 0.8);
      top.points(top_pts[l], c, 1.5);
      side.points(side_pts[l], c, 1.5);
      top.legend("level " + levels.level(static_cast<int>(l)).name + " (" +
                     std::to_string(used[l]) + " nodes)",
                 c, viz::Marker::Circle);
    }
  }
  // A path from above and from the side, with its legend entry.
  auto drawPath = [&](const std::vector<planning::PathState>& path, const viz::Color& color,
                      double width, const std::string& name) {
    viz::Points2 ptop, pside;
    for (const auto& s : path) {
      ptop.emplace_back(s.x, s.y);
      pside.emplace_back(s.x, s.z);
    }
    top.polyline(ptop, color, width);
    side.polyline(pside, color, width);
    top.legend(name, color, viz::Marker::Line);
  };
  if (!r.tree_path.empty()) drawPath(r.tree_path, viz::Color::gray(), 1.5, "tree path");
  drawPath(r.path, viz::Color::black(), 2.5, r.tree_path.empty() ? "path" : "walk (post-processed)");
  top.circle({sc.start.x, sc.start.y}, 0.08, viz::Color::green(), viz::Color::black());
  top.circle({sc.goal.x, sc.goal.y}, 0.08, viz::Color::orange(), viz::Color::black());
  canvas.save(path);
}

// --runs N: seeds seed .. seed+N-1 on one map in one process (the map and the planning context
// are built once, outside the timing); prints each run's JSON line with --json, then a summary line.
int summarize(planning::PlanRequest req, int runs, bool as_json) {
  req.map = collision::MapSnapshot::create(world::buildOctree(req.scenario), {req.scenario.floor_band});
  req.robot = model::RobotModel::loadDefault();
  req.keep_trees = false;
  // One context for every seed (outside the timing, like the map); a config it cannot be
  // built from is left to plan(), which reports why.
  try {
    req.context =
        planning::makePlanningContext(req.robot, req.map, req.config, req.scenario.bounds);
  } catch (const std::exception&) {
    req.context = nullptr;
  }
  std::vector<double> times, calls, checks, nodes, steps, walk, ratio;
  int solved = 0;
  const std::uint32_t first = req.seed;
  for (int i = 0; i < runs; ++i) {
    req.seed = first + static_cast<std::uint32_t>(i);
    const auto t0 = std::chrono::steady_clock::now();
    const planning::PlanResult r = planning::plan(req);
    calls.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    const std::optional<planning::WalkFiguresJson> w = walkOf(r);
    if (as_json) std::cout << planning::writePlanJson(r, w ? &*w : nullptr) << "\n";
    if (w) {
      steps.push_back(w->steps);
      walk.push_back(w->duration_s);
      ratio.push_back(w->duration_s / w->bound_s);
    }
    solved += r.solved ? 1 : 0;
    times.push_back(r.time_s);
    checks.push_back(static_cast<double>(r.collision_checks));
    nodes.push_back(static_cast<double>(r.nodes));
  }
  const double tmax = *std::max_element(times.begin(), times.end());
  std::cout << req.scenario.name << " " << req.planner << " seeds " << first << ".."
            << first + runs - 1 << ": solved " << solved << "/" << runs << ", time median "
            << common::median(times) * 1e3 << " ms (max " << tmax * 1e3
            << " ms), plan() call median " << common::median(calls) * 1e3
            << " ms, collision checks median " << common::median(checks) << ", nodes median "
            << common::median(nodes) << ", steps median " << common::median(steps)
            << ", walk median " << common::median(walk) << " s (" << common::median(ratio)
            << "x the bound)" << std::endl;
  return solved == runs ? 0 : 1;
}

struct Options {
  std::string scenario_path, png, config_path = planning::defaultPlannerConfigPath();
  planning::PlanRequest req;
  bool as_json = false;
  int runs = 1;
};

Options parseArgs(tools::Args& args) {
  Options o;
  while (args.next()) {
    if (args.is("--scenario"))
      o.scenario_path = args.value("FILE");
    else if (args.is("--planner"))
      o.req.planner = args.value("NAME");
    else if (args.is("--seed"))
      o.req.seed = static_cast<std::uint32_t>(args.integer(0, 4294967295LL));
    else if (args.is("--time-limit"))
      o.req.time_limit_s = args.number("S");
    else if (args.is("--config"))
      o.config_path = args.value("FILE");
    else if (args.is("--json"))
      o.as_json = true;
    else if (args.is("--png"))
      o.png = args.value("FILE");
    else if (args.is("--runs"))
      o.runs = static_cast<int>(args.integer(1, 1000000));
    else
      args.unknown();
  }
  if (o.scenario_path.empty()) throw tools::UsageError("--scenario FILE is required");
  return o;
}

void printResult(const planning::PlanResult& r) {
  std::cout << (r.solved ? "solved" : "NOT solved") << "  planner " << r.planner << "  seed "
            << r.seed << "  time " << r.time_s * 1e3 << " ms  nodes " << r.nodes
            << "  collision checks " << r.collision_checks << "  preview checks "
            << r.preview_checks << "  level switches " << r.level_switches << "\n";
  if (!r.solved) {
    std::cout << "error: " << r.error << "\n";
    return;
  }
  std::cout << "path: " << r.path.size() << " states, " << r.path_length_m << " m\n";
  for (const auto& c : r.commands) {
    if (c.type == common::WalkCommand::Type::Move)
      std::cout << "  move dx " << c.dx << " dy " << c.dy << " dtheta " << c.dtheta * 180.0 / M_PI
                << " deg\n";
    else if (c.type == common::WalkCommand::Type::WaistHeight)
      std::cout << "  waist dz " << c.dz << "\n";
    else {
      std::cout << "  joints";
      for (const auto& [name, value] : c.joints)
        std::cout << " " << name << " " << value * 180.0 / M_PI << " deg";
      std::cout << "\n";
    }
  }
}

int run(tools::Args& args) {
  Options o = parseArgs(args);
  planning::PlanRequest& req = o.req;
  planning::PlanResult r;
  r.planner = req.planner;
  r.seed = req.seed;
  try {
    req.scenario = world::loadScenario(o.scenario_path);
    req.config = planning::loadPlannerConfig(o.config_path);
    req.keep_trees = !o.png.empty();
    if (o.runs > 1) return summarize(req, o.runs, o.as_json);
    r = planning::plan(req);
  } catch (const std::exception& e) {  // scenario / config files
    r.error = e.what();
  }
  if (o.as_json) {
    const std::optional<planning::WalkFiguresJson> w = walkOf(r);
    std::cout << planning::writePlanJson(r, w ? &*w : nullptr) << std::endl;
  } else {
    printResult(r);
  }
  if (!o.png.empty() && !req.scenario.name.empty()) {
    try {
      drawPng(req.scenario, r, o.png);
    } catch (const std::exception& e) {
      throw std::runtime_error("--png " + o.png + ": " + e.what());
    }
  }
  return r.solved ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) { return tools::runTool("plan", kUsage, argc, argv, run); }
