#include "humanoid_mldof/benchmark/bench.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <utility>

#include <ompl/base/ScopedState.h>
#include <ompl/control/SimpleSetup.h>
#include <ompl/geometric/SimpleSetup.h>
#include <ompl/tools/benchmark/Benchmark.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>
#include <nlohmann/json.hpp>

#include "humanoid_mldof/benchmark/ompl_peers.h"
#include "humanoid_mldof/collision/map_snapshot.h"
#include "humanoid_mldof/collision/whole_body_checker.h"
#include "humanoid_mldof/common/share_directory.h"
#include "humanoid_mldof/common/statistics.h"
#include "humanoid_mldof/model/robot_model.h"
#include "humanoid_mldof/planning/planner_factory.h"
#include "humanoid_mldof/planning/planner_config.h"
#include "humanoid_mldof/planning/state_space.h"
#include "humanoid_mldof/viz/canvas.h"
#include "humanoid_mldof/world/scenario.h"

namespace ob = ompl::base;
namespace oc = ompl::control;
namespace og = ompl::geometric;
namespace fs = std::filesystem;

namespace humanoid_mldof {
namespace benchmark {

namespace {

struct Counts {
  std::uint64_t checks = 0, previews = 0;
};

// Wraps a planner for ompl::tools::Benchmark: re-creates it for each run after seeding OMPL's
// RNG stream (reproducible runs), and snapshots the collision counter around solve() only.
class BenchPlanner : public ob::Planner {
 public:
  using Factory = std::function<ob::PlannerPtr(std::uint32_t seed)>;
  BenchPlanner(const ob::SpaceInformationPtr& si, const std::string& name, Factory factory,
               std::function<Counts()> counter)
      : ob::Planner(si, name), factory_(std::move(factory)), counter_(std::move(counter)) {
    probe_ = factory_(1);  // its parameters and specs describe every run's planner
    specs_ = probe_->getSpecs();
    params_.include(probe_->params());
    inner_ = probe_;
  }
  void startRun(std::uint32_t seed) {
    seed_ = seed;
    // Restarts the seed stream every RNG draws its seed from. OMPL logs an error when seeds were
    // drawn before (its warning that earlier RNGs are unaffected); every RNG of the run is
    // created below, so silence it.
    const ompl::msg::LogLevel level = ompl::msg::getLogLevel();
    ompl::msg::setLogLevel(ompl::msg::LOG_NONE);
    ompl::RNG::setSeed(seed);
    ompl::msg::setLogLevel(level);
    inner_ = factory_(seed);
    if (pdef_) inner_->setProblemDefinition(pdef_);
    inner_->setup();
  }
  void setProblemDefinition(const ob::ProblemDefinitionPtr& pdef) override {
    ob::Planner::setProblemDefinition(pdef);
    inner_->setProblemDefinition(pdef);
  }
  void setup() override {
    ob::Planner::setup();
    if (!inner_->isSetup()) inner_->setup();
  }
  void clear() override {
    ob::Planner::clear();
    inner_->clear();
  }
  ob::PlannerStatus solve(const ob::PlannerTerminationCondition& ptc) override {
    const Counts c0 = counter_();
    const ob::PlannerStatus status = inner_->solve(ptc);
    const Counts c1 = counter_();
    last_.checks = c1.checks - c0.checks;
    last_.previews = c1.previews - c0.previews;
    return status;
  }
  void getPlannerData(ob::PlannerData& data) const override { inner_->getPlannerData(data); }
  const Counts& lastCounts() const { return last_; }
  std::uint32_t seed() const { return seed_; }

 private:
  Factory factory_;
  std::function<Counts()> counter_;
  ob::PlannerPtr probe_, inner_;
  Counts last_;
  std::uint32_t seed_ = 0;
};

// ompl::tools::Benchmark whose experiment can absorb the planners of other benchmarks of the same
// scene (the multi-level planners, the geometric peers and the control peer need different
// SpaceInformation objects, hence different Benchmark instances), so a scene has ONE log.
class SceneBenchmark : public ompl::tools::Benchmark {
 public:
  using ompl::tools::Benchmark::Benchmark;
  void absorb(const ompl::tools::Benchmark& other) {
    const CompleteExperiment& e = other.getRecordedExperimentData();
    for (const auto& p : e.planners) exp_.planners.push_back(p);
    exp_.setupInfo += "\n" + e.setupInfo;
    exp_.totalDuration += e.totalDuration;
  }
};

std::string stripPrefix(const std::string& name) {
  for (const char* prefix : {"geometric_", "control_"}) {
    const std::string p(prefix);
    if (name.compare(0, p.size(), p) == 0) return name.substr(p.size());
  }
  return name;
}

double number(const std::map<std::string, std::string>& run, const std::string& key) {
  auto it = run.find(key);
  if (it == run.end() || it->second.empty()) return 0.0;
  try {
    return std::stod(it->second);
  } catch (const std::exception&) {
    return 0.0;
  }
}

// Colour of a planner, stable across plots (its index in allPlannerNames()).
viz::Color plannerColor(const std::string& name) {
  const auto names = allPlannerNames();
  const auto it = std::find(names.begin(), names.end(), name);
  return viz::palette(it == names.end() ? 9 : static_cast<int>(it - names.begin()));
}

}  // namespace

PeerProblem peerProblem(const planning::PlanningContextPtr& ctx, const world::Scenario& sc) {
  const planning::PlannerConfig& cfg = ctx->config;
  PeerProblem p;
  p.x_min = sc.bounds.x_min;
  p.x_max = sc.bounds.x_max;
  p.y_min = sc.bounds.y_min;
  p.y_max = sc.bounds.y_max;
  p.z_min = cfg.waist_min;
  p.z_max = cfg.waist_max;
  p.nominal_z = ctx->nominal_waist_height;
  p.start = {sc.start.x, sc.start.y, sc.start.theta, ctx->nominal_waist_height};
  p.goal = {sc.goal.x, sc.goal.y, sc.goal.theta, ctx->nominal_waist_height};
  // The full level's inputs (Table I's (x, y, z, θ) set), scaled like the planner's.
  const planning::DofLevel& full = cfg.levels.back();
  double step_m = 0.0, step_rad = 0.0;
  for (const auto& u : full.inputs) {
    Xytz v{0, 0, 0, 0};
    for (std::size_t j = 0; j < u.size() && j < full.dof_indices.size(); ++j) {
      const int idx = full.dof_indices[j];
      if (idx >= planning::kNumBaseDofs) {
        throw std::runtime_error(
            cfg.source + ": level '" + full.name +
            "' plans joint groups; the OMPL peers support x, y, theta, z only");
      }
      v[static_cast<std::size_t>(idx)] = u[j] * cfg.step_scale;
    }
    step_m = std::max({step_m, std::abs(v[0]), std::abs(v[1]), std::abs(v[3])});
    step_rad = std::max(step_rad, std::abs(v[2]));
    p.inputs.push_back(v);
  }
  if (step_m > 0) p.step_m = step_m;
  if (step_rad > 0) p.step_rad = step_rad;
  p.is_free = [ctx](const Xytz& v) {
    thread_local planning::GlobalState g;
    g = ctx->nominalState(v[0], v[1], v[2]);
    g[planning::kDofZ] = v[3];
    return ctx->isFree(g);
  };
  // The multi-level planners' own motion test (PlanningContext::stepFree: a sweep bound, else
  // sub-steps with the clearance that covers the gaps between them).
  p.motion_free = [ctx](const Xytz& a, const Xytz& b) {
    planning::GlobalState ga = ctx->nominalState(a[0], a[1], a[2]);
    planning::GlobalState gb = ctx->nominalState(b[0], b[1], b[2]);
    ga[planning::kDofZ] = a[3];
    gb[planning::kDofZ] = b[3];
    return ctx->stepFree(ga, gb);
  };
  p.check_step_m = cfg.check_step_m;
  p.check_step_rad = cfg.check_step_rad;
  const planning::Metric metric = ctx->space->metric();
  p.goal_distance = [metric](const Xytz& a, const Xytz& b) {
    return metric.distance(a.data(), b.data(), 4);
  };
  p.goal_tolerance = cfg.near_enough;
  return p;
}

BenchScene loadBenchScene(const std::string& scenario_yaml, const std::string& planner_config) {
  BenchScene scene;
  try {
    scene.scenario = world::loadScenario(scenario_yaml);
    const planning::PlannerConfig config = planning::loadPlannerConfig(
        planner_config.empty() ? planning::defaultPlannerConfigPath() : planner_config);
    auto map = collision::MapSnapshot::create(world::buildOctree(scene.scenario));
    scene.context = planning::makePlanningContext(model::RobotModel::loadDefault(), map, config,
                                                  scene.scenario.bounds);
    scene.peers = std::make_unique<PeerSetup>(peerProblem(scene.context, scene.scenario));
  } catch (const std::exception& e) {
    throw std::runtime_error(scenario_yaml + ": cannot set up the benchmark: " + e.what());
  }
  return scene;
}

std::vector<std::string> allPlannerNames() {
  std::vector<std::string> names = planning::plannerNames();
  for (const auto& n : PeerSetup::plannerNames()) names.push_back(n);
  return names;
}

std::vector<std::string> defaultScenarios() {
  const fs::path dir = fs::path(common::shareDirectory()) / "config" / "scenarios";
  std::vector<std::string> out;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    if (e.is_regular_file() && e.path().extension() == ".yaml") out.push_back(e.path().string());
  }
  if (ec) throw std::runtime_error(dir.string() + ": cannot list scenarios (" + ec.message() + ")");
  std::sort(out.begin(), out.end());
  return out;
}

PlannerSummary summarize(const std::string& name, const std::vector<RunRecord>& records) {
  PlannerSummary s;
  s.name = name;
  s.records = records;
  s.runs = static_cast<int>(records.size());
  if (records.empty()) return s;
  std::vector<double> t, nodes, checks;
  int solved = 0;
  for (const auto& r : records) {
    solved += r.solved ? 1 : 0;
    t.push_back(r.time_s);
    nodes.push_back(static_cast<double>(r.nodes));
    checks.push_back(static_cast<double>(r.collision_checks));
  }
  s.success_rate = static_cast<double>(solved) / static_cast<double>(records.size());
  s.time_median_s = common::quantile(t, 0.5);
  s.time_q1_s = common::quantile(t, 0.25);
  s.time_q3_s = common::quantile(t, 0.75);
  s.nodes_median = common::quantile(nodes, 0.5);
  s.collision_checks_median = common::quantile(checks, 0.5);
  return s;
}

ScenarioResult benchmarkScenario(const std::string& scenario_yaml, const BenchOptions& options) {
  if (options.runs <= 0) throw std::runtime_error("bench: --runs must be > 0");
  if (!(options.time_limit_s > 0) || !std::isfinite(options.time_limit_s)) {
    throw std::runtime_error("bench: --time-limit must be > 0 seconds");
  }
  if (options.out_dir.empty()) throw std::runtime_error("bench: no output directory (--out)");
  const std::vector<std::string> selected =
      options.planners.empty() ? allPlannerNames() : options.planners;
  const auto known = allPlannerNames();
  for (const auto& n : selected) {
    if (std::find(known.begin(), known.end(), n) == known.end()) {
      throw std::runtime_error("bench: unknown planner '" + n + "'");
    }
  }
  auto progress = options.progress ? options.progress
                                   : std::function<void(const std::string&)>(
                                         [](const std::string& s) { std::cerr << s << std::endl; });

  BenchScene scene = loadBenchScene(scenario_yaml, options.planner_config);
  const world::Scenario& scenario = scene.scenario;
  const planning::PlanningContextPtr ctx = scene.context;
  const std::unique_ptr<PeerSetup>& peers = scene.peers;
  auto counter = [ctx]() {
    return Counts{ctx->checker->collisionChecks(), ctx->checker->previewChecks()};
  };

  // Three groups, one Benchmark each (different SpaceInformation), merged into one log.
  og::SimpleSetup ml_setup(ctx->si);
  {
    ob::ScopedState<> s(ctx->space), g(ctx->space);
    ctx->space->fromGlobal(
        ctx->nominalState(scenario.start.x, scenario.start.y, scenario.start.theta), s.get());
    ctx->space->fromGlobal(ctx->nominalState(scenario.goal.x, scenario.goal.y, scenario.goal.theta),
                           g.get());
    ml_setup.setStartAndGoalStates(s, g, ctx->config.near_enough);
  }
  og::SimpleSetup peer_setup(peers->geometricSi());
  peers->setStartAndGoal(*peer_setup.getProblemDefinition());
  oc::SimpleSetup control_setup(peers->controlSi());
  peers->setStartAndGoal(*control_setup.getProblemDefinition());

  std::vector<std::unique_ptr<SceneBenchmark>> groups;
  groups.push_back(std::make_unique<SceneBenchmark>(ml_setup, scenario.name));
  groups.push_back(std::make_unique<SceneBenchmark>(peer_setup, scenario.name));
  groups.push_back(std::make_unique<SceneBenchmark>(control_setup, scenario.name));
  std::vector<int> group_size(3, 0);
  for (const auto& name : selected) {
    const bool ml = std::find(planning::plannerNames().begin(), planning::plannerNames().end(),
                              name) != planning::plannerNames().end();
    const int gi = ml ? 0 : (PeerSetup::isControlPlanner(name) ? 2 : 1);
    BenchPlanner::Factory factory;
    ob::SpaceInformationPtr si;
    if (ml) {
      si = ctx->si;
      factory = [ctx, name](std::uint32_t seed) -> ob::PlannerPtr {
        return planning::makePlanner(name, ctx, seed);
      };
    } else {
      const PeerSetup* p = peers.get();
      si = gi == 2 ? std::static_pointer_cast<ob::SpaceInformation>(peers->controlSi())
                   : peers->geometricSi();
      factory = [p, name](std::uint32_t) { return p->makePlanner(name); };
    }
    auto bp = std::make_shared<BenchPlanner>(si, name, factory, counter);
    if (group_size[gi] == 0) {
      if (gi == 0) ml_setup.setPlanner(bp);
      if (gi == 1) peer_setup.setPlanner(bp);
      if (gi == 2) control_setup.setPlanner(bp);
    }
    groups[gi]->addPlanner(bp);
    ++group_size[gi];
  }

  // Request(maxTime, maxMem, runCount, timeBetweenUpdates, displayProgress, saveConsoleOutput,
  // simplify): no console file, no simplification.
  const ompl::tools::Benchmark::Request req(options.time_limit_s, 4096.0,
                                            static_cast<unsigned int>(options.runs), 0.05, false,
                                            false, false);
  for (int gi = 0; gi < 3; ++gi) {
    if (group_size[gi] == 0) continue;
    SceneBenchmark& b = *groups[gi];
    b.addExperimentParameter("base seed", "INTEGER", std::to_string(options.base_seed));
    b.setPreRunEvent([&b, &options, &progress, &scenario](const ob::PlannerPtr& planner) {
      auto* bp = static_cast<BenchPlanner*>(planner.get());
      const unsigned int r = b.getStatus().activeRun;
      progress("scenario " + scenario.name + ": " + bp->getName() + " run " +
               std::to_string(r + 1) + "/" + std::to_string(options.runs));
      bp->startRun(options.base_seed + r);
    });
    b.setPostRunEvent(
        [](const ob::PlannerPtr& planner, ompl::tools::Benchmark::RunProperties& run) {
          auto* bp = static_cast<BenchPlanner*>(planner.get());
          run["collision checks INTEGER"] = std::to_string(bp->lastCounts().checks);
          run["preview checks INTEGER"] = std::to_string(bp->lastCounts().previews);
          run["seed INTEGER"] = std::to_string(bp->seed());
        });
    b.benchmark(req);
  }

  ScenarioResult result;
  result.name = scenario.name;
  result.source = scenario_yaml;
  result.log_file = scenario.name + ".log";
  result.plot_file = scenario.name + ".png";
  SceneBenchmark* base = nullptr;
  for (int gi = 0; gi < 3; ++gi) {
    if (group_size[gi] == 0) continue;
    for (const auto& p : groups[gi]->getRecordedExperimentData().planners) {
      std::vector<RunRecord> records;
      for (const auto& run : p.runs) {
        RunRecord r;
        r.seed = static_cast<std::uint32_t>(number(run, "seed INTEGER"));
        r.solved = number(run, "solved BOOLEAN") != 0.0;
        r.time_s = number(run, "time REAL");
        r.nodes = static_cast<std::uint64_t>(number(run, "graph states INTEGER"));
        r.collision_checks = static_cast<std::uint64_t>(number(run, "collision checks INTEGER"));
        r.preview_checks = static_cast<std::uint64_t>(number(run, "preview checks INTEGER"));
        records.push_back(r);
      }
      result.planners.push_back(summarize(stripPrefix(p.name), records));
    }
    if (base == nullptr) {
      base = groups[gi].get();
    } else {
      base->absorb(*groups[gi]);
    }
  }
  const fs::path dir(options.out_dir);
  if (base != nullptr) {
    std::ofstream out(dir / result.log_file);
    if (!out || !base->saveResultsToStream(out)) {
      throw std::runtime_error((dir / result.log_file).string() + ": cannot write the OMPL log");
    }
  }
  writeScenarioPlot(result, options.time_limit_s, (dir / result.plot_file).string());
  return result;
}

std::vector<ScenarioResult> runBenchmark(const BenchOptions& options_in) {
  BenchOptions options = options_in;
  if (options.out_dir.empty()) throw std::runtime_error("bench: no output directory (--out)");
  std::error_code ec;
  fs::create_directories(options.out_dir, ec);
  if (ec || !fs::is_directory(options.out_dir)) {
    throw std::runtime_error(options.out_dir + ": cannot create the output directory" +
                             (ec ? " (" + ec.message() + ")" : std::string()));
  }
  if (options.scenarios.empty()) options.scenarios = defaultScenarios();
  if (options.scenarios.empty()) throw std::runtime_error("bench: no scenario files");
  std::vector<ScenarioResult> results;
  for (const auto& s : options.scenarios) results.push_back(benchmarkScenario(s, options));
  writeResultsJson(results, options, (fs::path(options.out_dir) / "results.json").string());
  writeSummaryPlot(results, (fs::path(options.out_dir) / "summary.png").string());
  return results;
}

void writeResultsJson(const std::vector<ScenarioResult>& results, const BenchOptions& options,
                      const std::string& path) {
  nlohmann::json j;
  j["runs"] = options.runs;
  j["time_limit_s"] = options.time_limit_s;
  j["base_seed"] = options.base_seed;
  j["seeds"] = "run r (0-based) of every planner uses seed base_seed + r";
  j["scenarios"] = nlohmann::json::object();
  for (const auto& sc : results) {
    nlohmann::json s;
    s["source"] = sc.source;
    s["log"] = sc.log_file;
    s["plot"] = sc.plot_file;
    s["planners"] = nlohmann::json::object();
    for (const auto& p : sc.planners) {
      nlohmann::json pj;
      pj["runs"] = p.runs;
      pj["success_rate"] = p.success_rate;
      pj["time_median_s"] = p.time_median_s;
      pj["time_iqr_s"] = {p.time_q1_s, p.time_q3_s};
      pj["nodes_median"] = p.nodes_median;
      pj["collision_checks_median"] = p.collision_checks_median;
      std::vector<double> previews;
      for (const auto& r : p.records) previews.push_back(static_cast<double>(r.preview_checks));
      pj["preview_checks_median"] = common::quantile(previews, 0.5);
      s["planners"][p.name] = pj;
    }
    j["scenarios"][sc.name] = s;
  }
  std::ofstream out(path);
  out << j.dump(2) << "\n";
  if (!out) throw std::runtime_error(path + ": cannot write results");
}

void writeScenarioPlot(const ScenarioResult& result, double time_limit_s, const std::string& path) {
  viz::Canvas canvas(1500, 520);
  canvas.setTitle(result.name + ": " +
                  std::to_string(result.planners.empty() ? 0 : result.planners.front().runs) +
                  " seeded runs per planner, time limit " + [&] {
                    char b[32];
                    std::snprintf(b, sizeof(b), "%g s", time_limit_s);
                    return std::string(b);
                  }());
  auto panels = canvas.grid(1, 3);
  std::vector<std::string> labels;
  std::vector<std::vector<double>> times, checks;
  std::vector<double> success;
  std::vector<viz::Color> colors;
  for (const auto& p : result.planners) {
    labels.push_back(p.name);
    colors.push_back(plannerColor(p.name));
    success.push_back(100.0 * p.success_rate);
    std::vector<double> t, c;
    for (const auto& r : p.records) {
      t.push_back(r.time_s);
      c.push_back(std::max(1.0, static_cast<double>(r.collision_checks)));  // log axis
    }
    times.push_back(t);
    checks.push_back(c);
  }
  viz::Panel& pt = *panels[0];
  pt.setTitle("planning time (all runs)");
  pt.setYLabel("time [s]");
  pt.setLogY();
  pt.boxPlot(labels, times, colors);
  pt.segments({{-0.6, time_limit_s, static_cast<double>(labels.size()) - 0.4, time_limit_s}},
              viz::Color::red(), 1.0);
  pt.text(-0.55, time_limit_s * 1.05, "time limit", viz::Color::red(), 10.0);
  viz::Panel& pc = *panels[1];
  pc.setTitle("collision checks per solve");
  pc.setYLabel("checks");
  pc.setLogY();
  pc.boxPlot(labels, checks, colors);
  viz::Panel& ps = *panels[2];
  ps.setTitle("success rate");
  ps.setYLabel("solved [%]");
  ps.barChart(labels, success, colors, "%.0f%%");
  ps.setLimits(-0.6, std::max(1.0, static_cast<double>(labels.size())) - 0.4, 0, 112);
  canvas.save(path);
}

void writeSummaryPlot(const std::vector<ScenarioResult>& results, const std::string& path) {
  viz::Canvas canvas(1400, 560);
  canvas.setTitle("benchmark summary: success rate and median time per scenario");
  viz::Panel& ps = canvas.addPanel(0.0, 0.0, 0.42, 1.0);
  viz::Panel& pt = canvas.addPanel(0.42, 0.0, 0.42, 1.0);
  viz::Panel& pl = canvas.addPanel(0.84, 0.0, 0.16, 1.0);  // the legend, beside the data
  pl.setAxesVisible(false);
  std::vector<std::string> scen;
  std::vector<std::string> planners;
  for (const auto& sc : results) {
    scen.push_back(sc.name);
    for (const auto& p : sc.planners) {
      if (std::find(planners.begin(), planners.end(), p.name) == planners.end()) {
        planners.push_back(p.name);
      }
    }
  }
  ps.setTitle("success rate");
  ps.setYLabel("solved [%]");
  ps.setXCategories(scen);
  ps.setLimits(-0.6, std::max(1.0, static_cast<double>(scen.size())) - 0.4, 0, 105);
  pt.setTitle("median planning time");
  pt.setYLabel("time [s]");
  pt.setXCategories(scen);
  pt.setLogY();
  const double n = std::max<double>(1.0, static_cast<double>(planners.size()));
  const double w = 0.8 / n;
  for (std::size_t k = 0; k < planners.size(); ++k) {
    const viz::Color c = plannerColor(planners[k]);
    viz::Points2 pts;
    for (std::size_t i = 0; i < results.size(); ++i) {
      for (const auto& p : results[i].planners) {
        if (p.name != planners[k]) continue;
        const double x = static_cast<double>(i) - 0.4 + w * (static_cast<double>(k) + 0.5);
        ps.rect(x - 0.45 * w, 0, x + 0.45 * w, 100.0 * p.success_rate, c);
        pts.emplace_back(x, std::max(1e-6, p.time_median_s));
      }
    }
    pt.points(pts, c, 4.0);
    pl.legend(planners[k], c);
  }
  double t_lo = 1e300, t_hi = 0;
  for (const auto& sc : results) {
    for (const auto& p : sc.planners) {
      t_lo = std::min(t_lo, std::max(1e-6, p.time_median_s));
      t_hi = std::max(t_hi, std::max(1e-6, p.time_median_s));
    }
  }
  if (t_hi > 0) {
    pt.setLimits(-0.6, std::max(1.0, static_cast<double>(scen.size())) - 0.4, t_lo / 2, t_hi * 2);
  }
  canvas.save(path);
}

std::string formatTable(const std::vector<ScenarioResult>& results) {
  std::ostringstream os;
  char line[256];
  for (const auto& sc : results) {
    os << "scenario " << sc.name << "\n";
    std::snprintf(line, sizeof(line), "  %-20s %8s %12s %21s %12s %10s\n", "planner", "success",
                  "median [ms]", "IQR [ms]", "med. checks", "med. nodes");
    os << line;
    for (const auto& p : sc.planners) {
      std::snprintf(line, sizeof(line), "  %-20s %7.0f%% %12.2f %9.2f .. %8.2f %12.0f %10.0f\n",
                    p.name.c_str(), 100.0 * p.success_rate, 1e3 * p.time_median_s,
                    1e3 * p.time_q1_s, 1e3 * p.time_q3_s, p.collision_checks_median,
                    p.nodes_median);
      os << line;
    }
  }
  return os.str();
}

}  // namespace benchmark
}  // namespace humanoid_mldof
