#include "humanoid_mldof/benchmark/bench.h"

#include "humanoid_mldof/planning/path_skeleton.h"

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

#include <sys/utsname.h>

#include <chrono>
#include <ctime>
#include <limits>

#include <ompl/base/ScopedState.h>
#include <ompl/control/PathControl.h>
#include <ompl/control/SimpleSetup.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/PathSimplifier.h>
#include <ompl/geometric/SimpleSetup.h>
#include <ompl/tools/benchmark/Benchmark.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>
#include <nlohmann/json.hpp>

#include "humanoid_mldof/benchmark/ompl_peers.h"
#include "humanoid_mldof/benchmark/walk_judge.h"
#include "humanoid_mldof/collision/map_snapshot.h"
#include "humanoid_mldof/collision/whole_body_checker.h"
#include "humanoid_mldof/common/share_directory.h"
#include "humanoid_mldof/common/statistics.h"
#include "humanoid_mldof/model/robot_model.h"
#include "humanoid_mldof/planning/plan.h"
#include "humanoid_mldof/planning/planner_config.h"
#include "humanoid_mldof/planning/planner_factory.h"
#include "humanoid_mldof/planning/state_space.h"
#include "humanoid_mldof/viz/canvas.h"
#include "humanoid_mldof/walking/walking_config.h"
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
  double call_s = 0.0;  // the planner's solve() call, wall-clock
};

enum class Kind { MultiLevel, Geometric, Control };

Kind kindOf(const std::string& name) {
  const auto& ml = planning::plannerNames();
  if (std::find(ml.begin(), ml.end(), name) != ml.end()) return Kind::MultiLevel;
  return PeerSetup::isControlPlanner(name) ? Kind::Control : Kind::Geometric;
}

// A multi-level planner as its users run it: planning::plan() with the run's seed (solve,
// shortcut, walking commands), on the scene's map, robot and config. The whole call is the
// measured time. The path is handed to the problem definition for OMPL's benchmark properties.
class PlanFacade : public ob::Planner {
 public:
  PlanFacade(const planning::PlanningContextPtr& ctx, const world::Scenario& scenario,
             const std::string& name, std::uint32_t seed, double time_limit_s)
      : ob::Planner(ctx->si, name),
        ctx_(ctx),
        scenario_(scenario),
        seed_(seed),
        time_limit_s_(time_limit_s) {}
  ob::PlannerStatus solve(const ob::PlannerTerminationCondition&) override {
    planning::PlanRequest req;
    req.scenario = scenario_;
    // The scene's context, prebuilt like the peers' (same map, checker, config).
    req.context = ctx_;
    req.planner = getName();
    req.seed = seed_;
    req.time_limit_s = time_limit_s_;
    result_ = planning::plan(req);
    if (!result_.solved) return ob::PlannerStatus::TIMEOUT;
    auto path = std::make_shared<og::PathGeometric>(si_);
    ob::State* st = si_->allocState();
    for (const planning::PathState& p : result_.path) {
      planning::GlobalState g = ctx_->nominalState(p.x, p.y, p.theta);
      g[planning::kDofZ] = p.z;
      for (std::size_t k = 0; k < p.joints.size() && planning::kNumBaseDofs + k < g.size(); ++k)
        g[planning::kNumBaseDofs + k] = p.joints[k];
      ctx_->space->fromGlobal(g, st);
      path->append(st);
    }
    si_->freeState(st);
    pdef_->addSolutionPath(path, false, 0.0, getName());
    return ob::PlannerStatus::EXACT_SOLUTION;
  }
  void clear() override {
    ob::Planner::clear();
    result_ = planning::PlanResult();
  }
  const planning::PlanResult& result() const { return result_; }

 private:
  planning::PlanningContextPtr ctx_;
  world::Scenario scenario_;
  std::uint32_t seed_;
  double time_limit_s_;
  planning::PlanResult result_;
};

// Wraps a planner for ompl::tools::Benchmark: re-creates it for each run after seeding OMPL's
// RNG stream (reproducible runs), snapshots the collision counter around solve() only, and
// forwards its parameters: a value set on this planner is stored and applied to every run's
// planner before its setup().
class BenchPlanner : public ob::Planner {
 public:
  using Factory = std::function<ob::PlannerPtr(std::uint32_t seed)>;
  BenchPlanner(const ob::SpaceInformationPtr& si, const std::string& name, Kind kind,
               Factory factory, std::function<Counts()> counter,
               ob::ProblemDefinitionPtr probe_pdef)
      : ob::Planner(si, name),
        kind_(kind),
        factory_(std::move(factory)),
        counter_(std::move(counter)) {
    // The probe describes every run's planner: its specs, its parameters (set up on a problem,
    // so that the defaults OMPL configures in setup(), e.g. the range, are the ones reported).
    inner_ = factory_(1);
    probe_pdef_ = probe_pdef;
    if (probe_pdef) {
      inner_->setProblemDefinition(probe_pdef);
      inner_->setup();
    }
    specs_ = inner_->getSpecs();
    std::vector<std::string> names;
    inner_->params().getParamNames(names);
    for (const std::string& key : names) {
      params_.declareParam<std::string>(
          key,
          [this, key](const std::string& v) {
            set_values_[key] = v;
            inner_->params().setParam(key, v);
          },
          [this, key]() {
            std::string v;
            inner_->params().getParam(key, v);
            return v;
          });
    }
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
    for (const auto& kv : set_values_) inner_->params().setParam(kv.first, kv.second);
    // Outside a benchmark (no problem given yet) the probe's problem serves.
    if (pdef_ || probe_pdef_) inner_->setProblemDefinition(pdef_ ? pdef_ : probe_pdef_);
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
  // The run's time is this call, timed here rather than taken from ompl::tools::Benchmark's
  // "time REAL": that one also spans the benchmark's own machinery around solve(), the thread it
  // starts per run and the joining of its termination-condition thread, which polls in 1 ms
  // sleeps (0 to 1 ms per run, every planner alike), none of which a user of the planner runs.
  ob::PlannerStatus solve(const ob::PlannerTerminationCondition& ptc) override {
    const Counts c0 = counter_();
    const auto t0 = std::chrono::steady_clock::now();
    const ob::PlannerStatus status = inner_->solve(ptc);
    last_.call_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const Counts c1 = counter_();
    last_.checks = c1.checks - c0.checks;
    last_.previews = c1.previews - c0.previews;
    if (const auto* f = dynamic_cast<const PlanFacade*>(inner_.get())) {
      last_.checks = f->result().collision_checks;
      last_.previews = f->result().preview_checks;
    }
    return status;
  }
  void getPlannerData(ob::PlannerData& data) const override { inner_->getPlannerData(data); }
  const Counts& lastCounts() const { return last_; }
  std::uint32_t seed() const { return seed_; }
  Kind kind() const { return kind_; }
  const ob::PlannerPtr& inner() const { return inner_; }

 private:
  Kind kind_;
  Factory factory_;
  std::function<Counts()> counter_;
  ob::PlannerPtr inner_;
  ob::ProblemDefinitionPtr probe_pdef_;
  std::map<std::string, std::string> set_values_;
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

double quantileOf(std::vector<double> v, double p) { return common::quantile(std::move(v), p); }

std::string fmtRange(double r) {
  char b[32];
  std::snprintf(b, sizeof(b), "%g", r);
  return b;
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
  p.is_free = [ctx](const Xytz& v) { return planning::baseStateFree(*ctx, v); };
  // The multi-level planners' own motion test (PlanningContext::stepFree: a sweep bound, else
  // sub-steps with the clearance that covers the gaps between them); plan()'s path skeleton
  // is simplified under the same test (planning::baseMotionFree: is_free, then this).
  p.motion_free = [ctx](const Xytz& a, const Xytz& b) {
    return planning::baseStepFree(*ctx, a, b);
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
    auto map = collision::MapSnapshot::create(world::buildOctree(scene.scenario),
                                              {scene.scenario.floor_band});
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

namespace {

// One planner entry of a Benchmark run: its label in the log, the planner and its range.
struct Entry {
  std::string label, planner;
  double range = 0.0;  // <= 0: OMPL's default
};

std::shared_ptr<BenchPlanner> makeLabelled(const BenchScene& scene, const std::string& name,
                                           const std::string& label, double range,
                                           double time_limit_s) {
  const planning::PlanningContextPtr ctx = scene.context;
  auto counter = [ctx]() {
    return Counts{ctx->checker->collisionChecks(), ctx->checker->previewChecks()};
  };
  const Kind kind = kindOf(name);
  if (kind == Kind::MultiLevel) {
    const world::Scenario sc = scene.scenario;
    BenchPlanner::Factory factory = [ctx, sc, name, time_limit_s](std::uint32_t seed) {
      return std::make_shared<PlanFacade>(ctx, sc, name, seed, time_limit_s);
    };
    auto bp = std::make_shared<BenchPlanner>(ctx->si, label, kind, factory, counter, nullptr);
    return bp;
  }
  const PeerSetup* peers = scene.peers.get();
  const double r = PeerSetup::hasRange(name) ? range : 0.0;
  BenchPlanner::Factory factory = [peers, name, r](std::uint32_t) {
    return peers->makePlanner(name, r);
  };
  const bool control = kind == Kind::Control;
  const ob::SpaceInformationPtr si =
      control ? std::static_pointer_cast<ob::SpaceInformation>(peers->controlSi())
              : peers->geometricSi();
  return std::make_shared<BenchPlanner>(si, label, kind, factory, counter,
                                        peers->makeProblemDefinition(control));
}

// What the user gets from one run: post-processing, commands, the walk's verdict; written as run
// properties. Returns the failure reason (empty: walkable).
std::string judgeRun(BenchPlanner& bp, const BenchScene& scene, const WalkJudge& judge,
                     const ob::ProblemDefinitionPtr& pdef, double time_limit_s,
                     ompl::tools::Benchmark::RunProperties& run) {
  const double plan_time = bp.lastCounts().call_s;
  run["planner call time REAL"] = ompl::toString(plan_time);
  std::uint64_t checks = bp.lastCounts().checks;
  double post_s = 0.0;
  bool solved = pdef->hasExactSolution();
  std::string failure;
  walking::WalkCommands commands;
  Xytz start{0, 0, 0, 0}, end{0, 0, 0, 0};
  std::uint64_t nodes = static_cast<std::uint64_t>(number(run, "graph states INTEGER"));
  if (bp.kind() == Kind::MultiLevel) {
    const auto* f = dynamic_cast<const PlanFacade*>(bp.inner().get());
    const planning::PlanResult& r = f->result();
    nodes = r.nodes;
    solved = solved && r.solved;
    run["solve time REAL"] = ompl::toString(r.time_s);  // solve() alone, inside plan()
    if (!solved) failure = "not solved: " + r.error;
    if (solved && !r.path.empty()) {
      commands = r.commands;
      start = {r.path.front().x, r.path.front().y, r.path.front().theta, r.path.front().z};
      end = {r.path.back().x, r.path.back().y, r.path.back().theta, r.path.back().z};
    }
  } else if (!solved) {
    failure = pdef->hasApproximateSolution() ? "approximate solution only" : "not solved";
  } else {
    const PeerSetup& peers = *scene.peers;
    const auto t0 = std::chrono::steady_clock::now();
    const std::uint64_t c0 = scene.context->checker->collisionChecks();
    // The path as a geometric path of the peers' space (the control peer's states too).
    og::PathGeometric path(peers.geometricSi());
    const ob::PathPtr solution = pdef->getSolutionPath();
    if (auto* pc = dynamic_cast<oc::PathControl*>(solution.get())) {
      for (ob::State* st : pc->getStates()) path.append(st);
    } else {
      for (ob::State* st : solution->as<og::PathGeometric>()->getStates()) path.append(st);
    }
    // OMPL's standard post-processing of a solution, as its users apply it.
    og::PathSimplifier simplifier(peers.geometricSi());
    simplifier.reduceVertices(path);
    simplifier.shortcutPath(path);
    std::vector<Xytz> xytz;
    for (ob::State* st : path.getStates()) xytz.push_back(peers.toXytz(st));
    // Then the multi-level planners' post-processing, on the same context and checker.
    commands = peerWalk(*scene.context, xytz).commands;
    post_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    checks += scene.context->checker->collisionChecks() - c0;
    start = xytz.front();
    end = xytz.back();
  }
  WalkVerdict verdict;
  if (solved && failure.empty()) {
    verdict = judge.judge(commands, start, end);
    if (!verdict.walkable) failure = "walk: " + verdict.reason;
  }
  const bool walkable = solved && failure.empty();
  run["walkable BOOLEAN"] = walkable ? "1" : "0";
  run["postprocess time REAL"] = ompl::toString(post_s);
  run["time to walkable plan REAL"] = ompl::toString(walkable ? plan_time + post_s : time_limit_s);
  run["walk commands INTEGER"] = std::to_string(commands.size());
  run["walk steps INTEGER"] = std::to_string(verdict.steps);
  run["walk duration REAL"] = ompl::toString(verdict.duration_s);
  run["nodes INTEGER"] = std::to_string(nodes);
  run["collision checks INTEGER"] = std::to_string(checks);
  run["preview checks INTEGER"] = std::to_string(bp.lastCounts().previews);
  run["seed INTEGER"] = std::to_string(bp.seed());
  const double range = PeerSetup::rangeOf(*bp.inner());
  if (bp.kind() != Kind::MultiLevel && std::isfinite(range)) {
    char b[32];
    std::snprintf(b, sizeof(b), "%.17g", range);  // exact: results.json reports it
    run["range REAL"] = b;
  }
  return failure;
}

// Runs the entries `runs` times on seeds seed0 + r through ompl::tools::Benchmark (one per
// SpaceInformation, merged into one log written to log_text).
std::vector<PlannerSummary> runEntries(const BenchScene& scene, const WalkJudge& judge,
                                       const std::vector<Entry>& entries, std::uint32_t seed0,
                                       int runs, const BenchOptions& options,
                                       const std::function<void(const std::string&)>& progress,
                                       const std::string& experiment, const std::string& stage,
                                       std::string* log_text) {
  const world::Scenario& scenario = scene.scenario;
  const planning::PlanningContextPtr ctx = scene.context;
  const PeerSetup& peers = *scene.peers;
  og::SimpleSetup ml_setup(ctx->si);
  {
    ob::ScopedState<> s(ctx->space), g(ctx->space);
    ctx->space->fromGlobal(
        ctx->nominalState(scenario.start.x, scenario.start.y, scenario.start.theta), s.get());
    ctx->space->fromGlobal(ctx->nominalState(scenario.goal.x, scenario.goal.y, scenario.goal.theta),
                           g.get());
    ml_setup.setStartAndGoalStates(s, g, ctx->config.near_enough);
  }
  og::SimpleSetup peer_setup(peers.geometricSi());
  peers.setStartAndGoal(*peer_setup.getProblemDefinition());
  oc::SimpleSetup control_setup(peers.controlSi());
  peers.setStartAndGoal(*control_setup.getProblemDefinition());
  const ob::ProblemDefinitionPtr pdefs[3] = {ml_setup.getProblemDefinition(),
                                             peer_setup.getProblemDefinition(),
                                             control_setup.getProblemDefinition()};

  std::vector<std::unique_ptr<SceneBenchmark>> groups;
  groups.push_back(std::make_unique<SceneBenchmark>(ml_setup, experiment));
  groups.push_back(std::make_unique<SceneBenchmark>(peer_setup, experiment));
  groups.push_back(std::make_unique<SceneBenchmark>(control_setup, experiment));
  std::vector<std::vector<std::shared_ptr<BenchPlanner>>> members(3);
  std::map<const BenchPlanner*, std::vector<std::string>> failures;
  for (const auto& e : entries) {
    const Kind kind = kindOf(e.planner);
    const int gi = kind == Kind::MultiLevel ? 0 : (kind == Kind::Control ? 2 : 1);
    auto bp = makeLabelled(scene, e.planner, e.label, e.range, options.time_limit_s);
    if (members[gi].empty()) {
      if (gi == 0) ml_setup.setPlanner(bp);
      if (gi == 1) peer_setup.setPlanner(bp);
      if (gi == 2) control_setup.setPlanner(bp);
    }
    groups[gi]->addPlanner(bp);
    members[gi].push_back(bp);
  }

  // Request(maxTime, maxMem, runCount, timeBetweenUpdates, displayProgress, saveConsoleOutput,
  // simplify): no console file, no simplification by the harness (judgeRun post-processes).
  const ompl::tools::Benchmark::Request req(
      options.time_limit_s, 4096.0, static_cast<unsigned int>(runs), 0.05, false, false, false);
  for (int gi = 0; gi < 3; ++gi) {
    if (members[gi].empty()) continue;
    SceneBenchmark& b = *groups[gi];
    b.addExperimentParameter("base seed", "INTEGER", std::to_string(seed0));
    b.setPreRunEvent([&, seed0, runs](const ob::PlannerPtr& planner) {
      auto* bp = static_cast<BenchPlanner*>(planner.get());
      const unsigned int r = b.getStatus().activeRun;
      progress("scenario " + scenario.name + ": " + stage + bp->getName() + " run " +
               std::to_string(r + 1) + "/" + std::to_string(runs));
      bp->startRun(seed0 + r);
    });
    const ob::ProblemDefinitionPtr pdef = pdefs[gi];
    b.setPostRunEvent(
        [&, pdef](const ob::PlannerPtr& planner, ompl::tools::Benchmark::RunProperties& run) {
          auto* bp = static_cast<BenchPlanner*>(planner.get());
          failures[bp].push_back(judgeRun(*bp, scene, judge, pdef, options.time_limit_s, run));
        });
    b.benchmark(req);
  }

  std::vector<PlannerSummary> out;
  SceneBenchmark* base = nullptr;
  for (int gi = 0; gi < 3; ++gi) {
    if (members[gi].empty()) continue;
    const auto& planners = groups[gi]->getRecordedExperimentData().planners;
    for (std::size_t k = 0; k < planners.size() && k < members[gi].size(); ++k) {
      const auto& p = planners[k];
      const auto& why = failures[members[gi][k].get()];
      std::vector<RunRecord> records;
      double range = std::numeric_limits<double>::quiet_NaN();
      for (std::size_t i = 0; i < p.runs.size(); ++i) {
        const auto& run = p.runs[i];
        RunRecord r;
        r.seed = static_cast<std::uint32_t>(number(run, "seed INTEGER"));
        r.solved = number(run, "solved BOOLEAN") != 0.0;
        r.walkable = number(run, "walkable BOOLEAN") != 0.0;
        r.time_s = number(run, "planner call time REAL");
        r.postprocess_s = number(run, "postprocess time REAL");
        r.time_to_walkable_s = number(run, "time to walkable plan REAL");
        r.nodes = static_cast<std::uint64_t>(number(run, "nodes INTEGER"));
        r.collision_checks = static_cast<std::uint64_t>(number(run, "collision checks INTEGER"));
        r.preview_checks = static_cast<std::uint64_t>(number(run, "preview checks INTEGER"));
        r.walk_commands = static_cast<std::size_t>(number(run, "walk commands INTEGER"));
        r.walk_steps = static_cast<std::size_t>(number(run, "walk steps INTEGER"));
        r.walk_duration_s = number(run, "walk duration REAL");
        if (i < why.size()) r.failure = why[i];
        if (run.count("range REAL")) range = number(run, "range REAL");
        records.push_back(r);
      }
      PlannerSummary s = summarize(stripPrefix(p.name), records);
      s.range_m = range;
      out.push_back(s);
    }
    if (base == nullptr) {
      base = groups[gi].get();
    } else {
      base->absorb(*groups[gi]);
    }
  }
  if (base != nullptr && log_text != nullptr) {
    std::ostringstream os;
    if (!base->saveResultsToStream(os)) throw std::runtime_error("cannot write the OMPL log");
    *log_text = os.str();
  }
  return out;
}

// How the benchmark is run and judged (the report's method section).
const char* const kMethod = R"(## Method

- **Same problem for everyone.** Each scene's map, the robot, the planner config and the
  whole-body collision checker (`WholeBodyChecker`, swept-volume step test
  `PlanningContext::stepFree`) are shared; every planner gets the same time limit and the same
  seeds; collision checks are counted by the same counter.
- **The multi-level planners** run through `planning::plan()`, as their users call them: solve,
  shortcut, walking commands. Their time is the whole call.
- **OMPL's peers as their users run them**: RRTConnect, RRT, BiTRRT, KPIECE1, LBKPIECE1, PRM,
  LazyPRM and QRRT on SE2 × R(z) (the SO2 weight makes a 10° turn measure like a 0.05 m step),
  every parameter at OMPL's default except the range, which is swept (0.05–1 m and OMPL's own
  default, 0.2 × the space's maximum extent, set by `SelfConfig::configurePlannerRange`); the
  range used for the reported runs is the sweep point with the highest success rate, then the
  lowest median time, on calibration seeds that are not the reported ones. KPIECE uses the
  space's default projection, (x, y). `control::RRT` uses Table I's inputs (no range). Their
  solutions get OMPL's standard post-processing (`PathSimplifier::reduceVertices` +
  `shortcutPath`), as their users apply it, then the same post-processing as the multi-level
  planners' paths (below); all of it timed and its collision checks counted.
- **Judged on the walk, post-processed the same way.** Every plan becomes walking commands: the
  multi-level planners' are `plan()`'s (the tree's path through `planning::shortenWalk`). A
  peer's path is first converted to the states the walker stands at: a segment, whose waist
  height OMPL interpolates while moving, becomes a standing waist change before the move when
  it goes down and after it when it goes up (the executed posture is never higher than the
  planned one), and the planar move, split so that the walker's arcs stay within 1 cm of the
  segment (`peerPathToPathStates`). That path then goes through the same `planning::shortenWalk`
  on the same planning context (waist back to nominal where it is free, runs of moves merged
  into the arcs the walker executes, every motion checked), and its commands are made as
  `plan()` makes them (`peerWalk`). The commands are
  walked by the ZMP pattern generator and the executed motion is checked frame by frame against
  the map (`walking::checkMotion`) and the joint limits. A run succeeds when the planner solved
  exactly AND the walk is free; its time is the time to that walkable plan (planning +
  post-processing; a failed run counts as the time limit).
- **Timed around the planner's call.** Planning time is the wall-clock time of the planner's
  `solve()` (for the multi-level planners `plan()`), taken around that call, for every planner
  alike. OMPL's "time REAL", kept in the logs, is larger by the benchmark's own machinery:
  a thread per run and the join of the termination-condition thread, which polls in 1 ms sleeps
  (0 to 1 ms per run), which no user of a planner runs.
)";

std::string utcDate(std::chrono::system_clock::time_point t) {
  const std::time_t tt = std::chrono::system_clock::to_time_t(t);
  std::tm tm{};
  gmtime_r(&tt, &tm);
  char b[64];
  std::strftime(b, sizeof(b), "%Y-%m-%d %H:%M:%S", &tm);
  return b;
}

std::string loadAverage() {
  std::ifstream in("/proc/loadavg");
  std::string a, b, c;
  in >> a >> b >> c;
  return in ? a + " " + b + " " + c + " (1, 5, 15 min)" : std::string("unknown");
}

// Kernel, CPU model, logical CPUs and the load when the benchmark starts.
std::string machineDescription() {
  std::string out;
  utsname u{};
  if (uname(&u) == 0) out += std::string(u.sysname) + " " + u.release + " " + u.machine;
  std::ifstream cpu("/proc/cpuinfo");
  std::string model;
  int cpus = 0;
  for (std::string line; std::getline(cpu, line);) {
    if (line.rfind("model name", 0) == 0) {
      ++cpus;
      if (model.empty()) model = line.substr(line.find(':') + 2);
    }
  }
  if (!model.empty()) out += ", " + model;
  if (cpus > 0) out += ", " + std::to_string(cpus) + " logical CPUs";
  out += ", load at the start " + loadAverage();
  return out;
}

// --report FILE, else OUT/benchmark.md.
fs::path reportPath(const BenchOptions& options) {
  return options.report_file.empty() ? fs::path(options.out_dir) / "benchmark.md"
                                     : fs::path(options.report_file);
}

// The report's prefix of the PNGs in out_dir ("" when they sit beside it).
std::string imageDirFrom(const fs::path& report, const std::string& out_dir) {
  const std::string dir =
      fs::relative(fs::absolute(out_dir), fs::absolute(report).parent_path()).string();
  return dir.empty() || dir == "." ? "" : dir + "/";
}

void writeText(const fs::path& path, const std::string& text) {
  std::ofstream out(path);
  out << text;
  if (!out) throw std::runtime_error(path.string() + ": cannot write");
}

}  // namespace

std::string benchMachineDescription() { return machineDescription(); }

ob::PlannerPtr makeBenchPlanner(const BenchScene& scene, const std::string& name, double range,
                                double time_limit_s) {
  return makeLabelled(scene, name, name, range, time_limit_s);
}

void startBenchRun(const ob::PlannerPtr& bench_planner, std::uint32_t seed) {
  auto* bp = dynamic_cast<BenchPlanner*>(bench_planner.get());
  if (bp == nullptr) throw std::invalid_argument("startBenchRun: not a benchmark planner");
  bp->startRun(seed);
}

ob::PlannerPtr innerPlanner(const ob::PlannerPtr& bench_planner) {
  auto* bp = dynamic_cast<BenchPlanner*>(bench_planner.get());
  if (bp == nullptr) throw std::invalid_argument("innerPlanner: not a benchmark planner");
  return bp->inner();
}

PlannerSummary summarize(const std::string& name, const std::vector<RunRecord>& records) {
  PlannerSummary s;
  s.name = name;
  s.records = records;
  s.runs = static_cast<int>(records.size());
  s.range_m = std::numeric_limits<double>::quiet_NaN();
  if (records.empty()) return s;
  std::vector<double> t, plan_t, nodes, checks, steps, duration;
  int walkable = 0, solved = 0;
  for (const auto& r : records) {
    walkable += r.walkable ? 1 : 0;
    solved += r.solved ? 1 : 0;
    t.push_back(r.time_to_walkable_s);
    plan_t.push_back(r.time_s);
    nodes.push_back(static_cast<double>(r.nodes));
    checks.push_back(static_cast<double>(r.collision_checks));
    if (r.walkable) {
      steps.push_back(static_cast<double>(r.walk_steps));
      duration.push_back(r.walk_duration_s);
    }
  }
  const double n = static_cast<double>(records.size());
  s.success_rate = walkable / n;
  s.solved_rate = solved / n;
  s.time_median_s = quantileOf(t, 0.5);
  s.time_q1_s = quantileOf(t, 0.25);
  s.time_q3_s = quantileOf(t, 0.75);
  s.plan_time_median_s = quantileOf(plan_t, 0.5);
  s.nodes_median = quantileOf(nodes, 0.5);
  s.collision_checks_median = quantileOf(checks, 0.5);
  s.walk_steps_median = quantileOf(steps, 0.5);
  s.walk_duration_median_s = quantileOf(duration, 0.5);
  return s;
}

std::size_t bestSweepPoint(const std::vector<SweepPoint>& sweep) {
  std::size_t best = 0;
  for (std::size_t i = 1; i < sweep.size(); ++i) {
    const SweepPoint& a = sweep[i];
    const SweepPoint& b = sweep[best];
    if (a.success_rate > b.success_rate ||
        (a.success_rate == b.success_rate && a.time_median_s < b.time_median_s)) {
      best = i;
    }
  }
  return best;
}

ScenarioResult benchmarkScenario(const std::string& scenario_yaml, const BenchOptions& options) {
  if (options.runs <= 0) throw std::runtime_error("bench: --runs must be > 0");
  if (!(options.time_limit_s > 0) || !std::isfinite(options.time_limit_s)) {
    throw std::runtime_error("bench: --time-limit must be > 0 seconds");
  }
  if (options.out_dir.empty()) throw std::runtime_error("bench: no output directory (--out)");
  if (options.calibration_runs < 0)
    throw std::runtime_error("bench: --calibration-runs must be >= 0");
  for (double r : options.sweep_ranges) {
    if (!(r > 0) || !std::isfinite(r))
      throw std::runtime_error("bench: --ranges: every range must be > 0 m, got " + fmtRange(r));
  }
  {
    // Calibration and reported seeds must differ (the range is not chosen on reported runs).
    const std::uint64_t c0 = options.calibration_seed,
                        c1 = c0 + static_cast<std::uint64_t>(options.calibration_runs);
    const std::uint64_t b0 = options.base_seed, b1 = b0 + static_cast<std::uint64_t>(options.runs);
    if (options.calibration_runs > 0 && c0 < b1 && b0 < c1)
      throw std::runtime_error("bench: the calibration seeds " + std::to_string(c0) + ".." +
                               std::to_string(c1 - 1) + " overlap the reported seeds " +
                               std::to_string(b0) + ".." + std::to_string(b1 - 1));
  }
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

  const BenchScene scene = loadBenchScene(scenario_yaml, options.planner_config);
  const WalkJudge judge(scene.context->robot, scene.context->map,
                        walking::WalkingConfig::load(walking::WalkingConfig::defaultPath()));
  const fs::path dir(options.out_dir);
  ScenarioResult result;
  result.name = scene.scenario.name;
  result.source = scenario_yaml;
  result.log_file = result.name + ".log";
  result.plot_file = result.name + ".png";

  // The sweep on the calibration seeds, and each peer's range for the reported runs.
  std::map<std::string, std::vector<SweepPoint>> sweeps;
  std::map<std::string, std::pair<double, bool>> chosen;  // range, is default
  std::vector<Entry> calibration;
  for (const auto& n : selected) {
    if (!PeerSetup::hasRange(n)) continue;
    chosen[n] = {0.0, true};
    if (options.calibration_runs == 0) continue;
    for (double r : options.sweep_ranges) calibration.push_back({n + "@" + fmtRange(r), n, r});
    calibration.push_back({n + "@default", n, 0.0});
  }
  if (!calibration.empty()) {
    std::string log;
    const auto points =
        runEntries(scene, judge, calibration, options.calibration_seed, options.calibration_runs,
                   options, progress, result.name + " calibration", "calibration ", &log);
    for (std::size_t i = 0; i < points.size() && i < calibration.size(); ++i) {
      SweepPoint sp;
      sp.range_m = points[i].range_m;
      sp.is_default = calibration[i].range <= 0.0;
      sp.runs = points[i].runs;
      sp.success_rate = points[i].success_rate;
      sp.time_median_s = points[i].time_median_s;
      sp.collision_checks_median = points[i].collision_checks_median;
      sweeps[calibration[i].planner].push_back(sp);
    }
    for (auto& kv : sweeps) {
      const SweepPoint& best = kv.second[bestSweepPoint(kv.second)];
      chosen[kv.first] = {best.is_default ? 0.0 : best.range_m, best.is_default};
    }
    result.sweep_log_file = result.name + ".sweep.log";
    writeText(dir / result.sweep_log_file, log);
  }

  std::vector<Entry> reported;
  for (const auto& n : selected) {
    const auto it = chosen.find(n);
    reported.push_back({n, n, it == chosen.end() ? 0.0 : it->second.first});
  }
  std::string log;
  result.planners = runEntries(scene, judge, reported, options.base_seed, options.runs, options,
                               progress, result.name, "", &log);
  for (auto& p : result.planners) {
    const auto it = chosen.find(p.name);
    if (it != chosen.end()) p.range_is_default = it->second.second;
    const auto sw = sweeps.find(p.name);
    if (sw != sweeps.end()) p.sweep = sw->second;
  }
  writeText(dir / result.log_file, log);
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
  const std::string machine_before = machineDescription();
  const auto t0 = std::chrono::system_clock::now();
  std::vector<ScenarioResult> results;
  for (const auto& s : options.scenarios) results.push_back(benchmarkScenario(s, options));
  writeResultsJson(results, options, (fs::path(options.out_dir) / "results.json").string());
  writeSummaryPlot(results, (fs::path(options.out_dir) / "summary.png").string());
  if (!options.report_command.empty()) {
    const fs::path report = reportPath(options);
    const std::string image_dir = imageDirFrom(report, options.out_dir);
    std::ostringstream md;
    md << "# Benchmark: the multi-level planners against OMPL's, judged on walkable plans\n\n"
       << "Generated by `" << options.report_command << "`.\n\n"
       << "- date (UTC): " << utcDate(t0) << " to " << utcDate(std::chrono::system_clock::now())
       << "\n- machine: " << machine_before << "\n- load at the end: " << loadAverage() << "\n\n"
       << kMethod << "\n"
       << formatMarkdown(results, options, image_dir);
    writeText(report, md.str());
  }
  return results;
}

std::vector<ScenarioResult> mergeBenchmarks(const std::vector<std::string>& dirs,
                                            const BenchOptions& options_in) {
  BenchOptions options = options_in;
  if (options.out_dir.empty()) throw std::runtime_error("bench: no output directory (--out)");
  if (dirs.empty()) throw std::runtime_error("bench --merge: no benchmark directories");
  std::error_code ec;
  fs::create_directories(options.out_dir, ec);
  if (ec || !fs::is_directory(options.out_dir))
    throw std::runtime_error(options.out_dir + ": cannot create the output directory");
  auto real = [](const nlohmann::json& v) {
    return v.is_number() ? v.get<double>() : std::numeric_limits<double>::quiet_NaN();
  };
  nlohmann::json merged;
  std::vector<ScenarioResult> results;
  std::vector<std::string> dates, commands;
  std::string machine;
  for (std::size_t d = 0; d < dirs.size(); ++d) {
    const fs::path dir(dirs[d]);
    std::ifstream in(dir / "results.json");
    if (!in) throw std::runtime_error((dir / "results.json").string() + ": cannot read");
    const nlohmann::json j = nlohmann::json::parse(in);
    if (d == 0) {
      merged = j;
      merged["scenarios"] = nlohmann::json::object();
      options.runs = j.at("runs").get<int>();
      options.time_limit_s = j.at("time_limit_s").get<double>();
      options.base_seed = j.at("base_seed").get<std::uint32_t>();
      options.calibration_runs = j.at("calibration_runs").get<int>();
      options.calibration_seed = j.at("calibration_seed").get<std::uint32_t>();
      options.sweep_ranges = j.at("sweep_ranges_m").get<std::vector<double>>();
    } else if (j.at("runs") != merged.at("runs") ||
               j.at("time_limit_s") != merged.at("time_limit_s") ||
               j.at("base_seed") != merged.at("base_seed") ||
               j.at("calibration_runs") != merged.at("calibration_runs") ||
               j.at("sweep_ranges_m") != merged.at("sweep_ranges_m")) {
      throw std::runtime_error((dir / "results.json").string() + ": other settings than " +
                               dirs[0] + " (cannot merge)");
    }
    for (const auto& [name, sc] : j.at("scenarios").items()) {
      merged["scenarios"][name] = sc;
      ScenarioResult r;
      r.name = name;
      r.source = sc.value("source", "");
      r.log_file = sc.value("log", "");
      r.sweep_log_file = sc.value("sweep_log", "");
      r.plot_file = sc.value("plot", "");
      for (const std::string& f : {r.log_file, r.sweep_log_file, r.plot_file}) {
        if (!f.empty())
          fs::copy_file(dir / f, fs::path(options.out_dir) / f,
                        fs::copy_options::overwrite_existing);
      }
      for (const auto& [pname, pj] : sc.at("planners").items()) {
        PlannerSummary ps;
        ps.name = pname;
        ps.runs = pj.at("runs").get<int>();
        ps.success_rate = pj.at("success_rate").get<double>();
        ps.solved_rate = pj.at("solved_rate").get<double>();
        ps.time_median_s = pj.at("time_median_s").get<double>();
        ps.time_q1_s = pj.at("time_iqr_s").at(0).get<double>();
        ps.time_q3_s = pj.at("time_iqr_s").at(1).get<double>();
        ps.plan_time_median_s = pj.at("plan_time_median_s").get<double>();
        ps.nodes_median = pj.at("nodes_median").get<double>();
        ps.collision_checks_median = pj.at("collision_checks_median").get<double>();
        ps.walk_steps_median = pj.at("walk_steps_median").get<double>();
        ps.walk_duration_median_s = pj.at("walk_duration_median_s").get<double>();
        ps.range_m = real(pj.at("range_m"));
        ps.range_is_default = pj.at("range_is_default").get<bool>();
        for (const auto& sp : pj.at("sweep")) {
          SweepPoint p;
          p.range_m = real(sp.at("range_m"));
          p.is_default = sp.at("default").get<bool>();
          p.runs = sp.at("runs").get<int>();
          p.success_rate = sp.at("success_rate").get<double>();
          p.time_median_s = sp.at("time_median_s").get<double>();
          p.collision_checks_median = sp.at("collision_checks_median").get<double>();
          ps.sweep.push_back(p);
        }
        r.planners.push_back(ps);
      }
      // Planner order as the benchmark runs them (JSON objects are sorted by name).
      const auto order = allPlannerNames();
      auto rank = [&](const PlannerSummary& p) {
        return std::find(order.begin(), order.end(), p.name) - order.begin();
      };
      std::stable_sort(
          r.planners.begin(), r.planners.end(),
          [&](const PlannerSummary& a, const PlannerSummary& b) { return rank(a) < rank(b); });
      results.push_back(r);
    }
    // The part's own report (if any) says when and where it ran.
    std::ifstream md(dir / "benchmark.md");
    for (std::string line; std::getline(md, line);) {
      if (line.rfind("- date (UTC): ", 0) == 0) dates.push_back(line.substr(14));
      if (line.rfind("Generated by `", 0) == 0)
        commands.push_back(line.substr(13, line.rfind('`') - 12));
      if (line.rfind("- machine: ", 0) == 0 && machine.empty()) machine = line.substr(11);
    }
  }
  std::sort(results.begin(), results.end(),
            [](const ScenarioResult& a, const ScenarioResult& b) { return a.name < b.name; });
  writeText(fs::path(options.out_dir) / "results.json", merged.dump(2) + "\n");
  writeSummaryPlot(results, (fs::path(options.out_dir) / "summary.png").string());
  if (!options.report_command.empty()) {
    const fs::path report = reportPath(options);
    const std::string image_dir = imageDirFrom(report, options.out_dir);
    std::ostringstream md;
    md << "# Benchmark: the multi-level planners against OMPL's, judged on walkable plans\n\n"
       << "Merged by `" << options.report_command << "` from " << dirs.size()
       << " benchmark processes (one per scene, their times below; a scene's runs do not depend on "
          "the other scenes, so one process over all scenes gives the same runs).\n\n";
    for (std::size_t d = 0; d < dates.size(); ++d) {
      md << "- part " << d + 1 << ": " << (d < commands.size() ? commands[d] : std::string())
         << ", " << dates[d] << " (UTC)\n";
    }
    md << "- machine: " << (machine.empty() ? machineDescription() : machine) << "\n\n"
       << kMethod << "\n"
       << formatMarkdown(results, options, image_dir);
    writeText(report, md.str());
  }
  return results;
}

void writeResultsJson(const std::vector<ScenarioResult>& results, const BenchOptions& options,
                      const std::string& path) {
  auto num = [](double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(); };
  nlohmann::json j;
  j["runs"] = options.runs;
  j["time_limit_s"] = options.time_limit_s;
  j["base_seed"] = options.base_seed;
  j["seeds"] = "run r (0-based) of every planner uses seed base_seed + r";
  j["calibration_runs"] = options.calibration_runs;
  j["calibration_seed"] = options.calibration_seed;
  j["sweep_ranges_m"] = options.sweep_ranges;
  j["success"] =
      "an exact solution whose walk (pattern generator) is collision-free and within the joint "
      "limits; time_* are times to a walkable plan (planning + post-processing; the time limit "
      "for a failed run)";
  j["scenarios"] = nlohmann::json::object();
  for (const auto& sc : results) {
    nlohmann::json s;
    s["source"] = sc.source;
    s["log"] = sc.log_file;
    s["sweep_log"] = sc.sweep_log_file;
    s["plot"] = sc.plot_file;
    s["planners"] = nlohmann::json::object();
    for (const auto& p : sc.planners) {
      nlohmann::json pj;
      pj["runs"] = p.runs;
      pj["success_rate"] = p.success_rate;
      pj["solved_rate"] = p.solved_rate;
      pj["time_median_s"] = p.time_median_s;
      pj["time_iqr_s"] = {p.time_q1_s, p.time_q3_s};
      pj["plan_time_median_s"] = p.plan_time_median_s;
      pj["nodes_median"] = p.nodes_median;
      pj["collision_checks_median"] = p.collision_checks_median;
      pj["walk_steps_median"] = p.walk_steps_median;
      pj["walk_duration_median_s"] = p.walk_duration_median_s;
      std::vector<double> previews;
      std::map<std::string, int> failures;
      for (const auto& r : p.records) {
        previews.push_back(static_cast<double>(r.preview_checks));
        // Grouped by kind: without the run's details (tree sizes, collision time).
        if (!r.failure.empty())
          failures[r.failure.substr(0,
                                    std::min(r.failure.find(" ("), r.failure.find(" at t =")))]++;
      }
      pj["preview_checks_median"] = quantileOf(previews, 0.5);
      pj["failures"] = failures;
      pj["range_m"] = num(p.range_m);
      pj["range_is_default"] = p.range_is_default;
      pj["sweep"] = nlohmann::json::array();
      for (const auto& sp : p.sweep) {
        pj["sweep"].push_back({{"range_m", num(sp.range_m)},
                               {"default", sp.is_default},
                               {"runs", sp.runs},
                               {"success_rate", sp.success_rate},
                               {"time_median_s", sp.time_median_s},
                               {"collision_checks_median", sp.collision_checks_median}});
      }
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
      t.push_back(r.time_to_walkable_s);
      c.push_back(std::max(1.0, static_cast<double>(r.collision_checks)));  // log axis
    }
    times.push_back(t);
    checks.push_back(c);
  }
  viz::Panel& pt = *panels[0];
  pt.setTitle("time to a walkable plan (all runs)");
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
  ps.setTitle("walkable plans");
  ps.setYLabel("success [%]");
  ps.barChart(labels, success, colors, "%.0f%%");
  ps.setLimits(-0.6, std::max(1.0, static_cast<double>(labels.size())) - 0.4, 0, 112);
  canvas.save(path);
}

void writeSummaryPlot(const std::vector<ScenarioResult>& results, const std::string& path) {
  viz::Canvas canvas(1400, 560);
  canvas.setTitle("benchmark summary: walkable plans and median time to one per scenario");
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
  pt.setTitle("median time to a walkable plan");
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
  char line[320];
  for (const auto& sc : results) {
    os << "scenario " << sc.name << "\n";
    std::snprintf(line, sizeof(line), "  %-20s %8s %12s %21s %12s %10s %7s %9s %9s\n", "planner",
                  "success", "median [ms]", "IQR [ms]", "med. checks", "med. nodes", "steps",
                  "walk [s]", "range [m]");
    os << line;
    for (const auto& p : sc.planners) {
      char range[32] = "-";
      if (std::isfinite(p.range_m))
        std::snprintf(range, sizeof(range), "%.3g%s", p.range_m, p.range_is_default ? "*" : "");
      std::snprintf(line, sizeof(line),
                    "  %-20s %7.0f%% %12.2f %9.2f .. %8.2f %12.0f %10.0f %7.0f %9.1f %9s\n",
                    p.name.c_str(), 100.0 * p.success_rate, 1e3 * p.time_median_s,
                    1e3 * p.time_q1_s, 1e3 * p.time_q3_s, p.collision_checks_median, p.nodes_median,
                    p.walk_steps_median, p.walk_duration_median_s, range);
      os << line;
    }
  }
  os << "(time: to a walkable plan, failed runs count as the limit; steps and walk: medians over "
        "walkable runs; range * = OMPL's default)\n";
  return os.str();
}

namespace {

std::string fmtMs(double s) {
  char b[32];
  const double ms = 1e3 * s;
  std::snprintf(b, sizeof(b), ms < 10 ? "%.2f" : (ms < 100 ? "%.1f" : "%.0f"), ms);
  return b;
}

std::string fmtPct(double f) {
  char b[16];
  std::snprintf(b, sizeof(b), "%.0f %%", 100.0 * f);
  return b;
}

bool isPeer(const std::string& name) { return kindOf(name) != Kind::MultiLevel; }

}  // namespace

std::string formatMarkdown(const std::vector<ScenarioResult>& results, const BenchOptions& options,
                           const std::string& image_dir) {
  std::ostringstream md;
  char b[512];
  md << "Settings: " << options.runs << " reported runs per planner and scene (seeds "
     << options.base_seed << ".." << options.base_seed + options.runs - 1 << "), time limit "
     << options.time_limit_s << " s; the peers' range chosen per scene on "
     << options.calibration_runs << " calibration runs per range (seeds "
     << options.calibration_seed << "..), ranges";
  for (double r : options.sweep_ranges) md << " " << r;
  md << " m and OMPL's default.\n\n";
  md << "## Headline: multi-level RRT-connect against the best OMPL peer\n\n"
     << "| scene | multilevel-connect: success, median [ms], walk [s] | best peer (range) | "
        "its success, median [ms], walk [s] | time ratio |\n|---|---|---|---|---|\n";
  for (const auto& sc : results) {
    const PlannerSummary* ml = nullptr;
    const PlannerSummary* best = nullptr;
    for (const auto& p : sc.planners) {
      if (p.name == "multilevel-connect") ml = &p;
      if (!isPeer(p.name)) continue;
      if (best == nullptr || p.success_rate > best->success_rate ||
          (p.success_rate == best->success_rate && p.time_median_s < best->time_median_s))
        best = &p;
    }
    if (ml == nullptr || best == nullptr) continue;
    std::string range = "-";
    if (std::isfinite(best->range_m)) {
      std::snprintf(b, sizeof(b), "%.3g m%s", best->range_m,
                    best->range_is_default ? ", OMPL's default" : "");
      range = b;
    }
    std::snprintf(b, sizeof(b), "| %s | %s, %s, %.1f | %s (%s) | %s, %s, %.1f | %.2f |\n",
                  sc.name.c_str(), fmtPct(ml->success_rate).c_str(),
                  fmtMs(ml->time_median_s).c_str(), ml->walk_duration_median_s, best->name.c_str(),
                  range.c_str(), fmtPct(best->success_rate).c_str(),
                  fmtMs(best->time_median_s).c_str(), best->walk_duration_median_s,
                  best->time_median_s > 0 ? ml->time_median_s / best->time_median_s : 0.0);
    md << b;
  }
  md << "\nBest peer: highest success rate, then lowest median time, over the reported runs of "
        "every peer at its calibrated range.\n";
  for (const auto& sc : results) {
    md << "\n## " << sc.name << "\n\n"
       << "| planner | success | solved | median [ms] | IQR [ms] | checks | nodes | walk steps | "
          "walk [s] | range [m] |\n|---|---|---|---|---|---|---|---|---|---|\n";
    for (const auto& p : sc.planners) {
      std::string range = "-";
      if (std::isfinite(p.range_m)) {
        std::snprintf(b, sizeof(b), "%.3g%s", p.range_m, p.range_is_default ? " (default)" : "");
        range = b;
      }
      std::snprintf(b, sizeof(b),
                    "| %s | %s | %s | %s | %s–%s | %.0f | %.0f | %.0f | %.1f | %s |\n",
                    p.name.c_str(), fmtPct(p.success_rate).c_str(), fmtPct(p.solved_rate).c_str(),
                    fmtMs(p.time_median_s).c_str(), fmtMs(p.time_q1_s).c_str(),
                    fmtMs(p.time_q3_s).c_str(), p.collision_checks_median, p.nodes_median,
                    p.walk_steps_median, p.walk_duration_median_s, range.c_str());
      md << b;
    }
    bool any_sweep = false;
    for (const auto& p : sc.planners) any_sweep = any_sweep || !p.sweep.empty();
    if (any_sweep) {
      md << "\nRange sweep (calibration seeds): success, median time [ms], median checks\n\n"
         << "| peer |";
      const PlannerSummary* first = nullptr;
      for (const auto& p : sc.planners)
        if (!p.sweep.empty() && first == nullptr) first = &p;
      for (const auto& sp : first->sweep) {
        if (sp.is_default) {
          md << " default |";
        } else {
          md << " " << fmtRange(sp.range_m) << " m |";
        }
      }
      md << "\n|---|";
      for (std::size_t k = 0; k < first->sweep.size(); ++k) md << "---|";
      md << "\n";
      for (const auto& p : sc.planners) {
        if (p.sweep.empty()) continue;
        md << "| " << p.name << " |";
        for (const auto& sp : p.sweep) {
          std::snprintf(b, sizeof(b), " %s, %s, %.0f%s |", fmtPct(sp.success_rate).c_str(),
                        fmtMs(sp.time_median_s).c_str(), sp.collision_checks_median,
                        sp.is_default ? (" (" + fmtRange(sp.range_m) + " m)").c_str() : "");
          md << b;
        }
        md << "\n";
      }
    }
    md << "\n![" << sc.name << "](" << image_dir << sc.plot_file << ")\n";
  }
  md << "\n![summary](" << image_dir << "summary.png)\n";
  return md.str();
}

}  // namespace benchmark
}  // namespace humanoid_mldof
