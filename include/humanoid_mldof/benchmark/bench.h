// The planner benchmark behind `rosrun humanoid_mldof bench`: in one process,
// on each scenario, this package's four multi-level planners and OMPL's peers (ompl_peers.h) run
// with the same collision checker (one collision::WholeBodyChecker per scene, shared by all), the
// same time limit and the same seeds, through ompl::tools::Benchmark.
//
// Per run r (0-based) every planner is re-created after ompl::RNG::setSeed(base_seed + r) (and,
// for the multi-level planners, with that seed), so each run is reproducible on its own and all
// planners see the same seed sequence. The seed is recorded as the run property "seed INTEGER".
// Collision checks are the checker's counter over solve() only ("collision checks INTEGER"), so
// OMPL's post-solve path checks are not counted; simplification is off.
//
// Outputs in the output directory:
//   results.json           {"scenarios": {NAME: {"planners": {PLANNER: {"runs", "success_rate",
//                          "time_median_s", "time_iqr_s": [q1, q3], "nodes_median",
//                          "collision_checks_median", ...}}, "log", "plot"}}, ...}
//   NAME.log               the OMPL benchmark log of the scenario (all planners merged into one
//                          experiment; ompl_benchmark_statistics.py reads it)
//   NAME.png               box plots of time and collision checks per planner, success rates
//   summary.png            success rate and median time of every planner on every scenario
// Statistics are over all runs of a planner, failed ones included (their time is ≈ the limit).
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "humanoid_mldof/benchmark/ompl_peers.h"
#include "humanoid_mldof/planning/state_space.h"
#include "humanoid_mldof/world/scenario.h"

namespace humanoid_mldof {
namespace benchmark {

/// One scene as every planner of the benchmark sees it: the scenario, the multi-level planners'
/// context (map, the shared WholeBodyChecker, config, SpaceInformation) and the OMPL peers on the
/// same checker.
struct BenchScene {
  world::Scenario scenario;
  planning::PlanningContextPtr context;
  std::unique_ptr<PeerSetup> peers;
};
/// Loads the scenario and its map (at the scenario's resolution), the planner config (empty:
/// the package default) and the default robot. Throws std::runtime_error naming the file.
BenchScene loadBenchScene(const std::string& scenario_yaml, const std::string& planner_config = "");
/// The peers' problem on a context: bounds, waist range, start/goal at the nominal waist, the
/// full level's inputs (× step_scale), validity = context->isFree, goal test = NEAR_ENOUGH.
PeerProblem peerProblem(const planning::PlanningContextPtr& context,
                        const world::Scenario& scenario);

struct BenchOptions {
  int runs = 100;
  double time_limit_s = 1.0;
  std::uint32_t base_seed = 1;
  std::string out_dir;                 // required
  std::vector<std::string> scenarios;  // YAML files; empty: defaultScenarios()
  std::vector<std::string> planners;   // empty: allPlannerNames()
  std::string planner_config;          // empty: planning::defaultPlannerConfigPath()
  /// Progress lines ("scenario S: planner P run i/N"); default: stderr.
  std::function<void(const std::string&)> progress;
};

struct RunRecord {
  std::uint32_t seed = 0;
  bool solved = false;
  double time_s = 0.0;
  std::uint64_t nodes = 0;
  std::uint64_t collision_checks = 0;
  std::uint64_t preview_checks = 0;
};

struct PlannerSummary {
  std::string name;
  int runs = 0;
  double success_rate = 0.0;  // fraction in [0, 1]
  double time_median_s = 0.0, time_q1_s = 0.0, time_q3_s = 0.0;
  double nodes_median = 0.0;
  double collision_checks_median = 0.0;
  std::vector<RunRecord> records;
};

struct ScenarioResult {
  std::string name;
  std::string source;    // the YAML
  std::string log_file;  // file name inside the output directory
  std::string plot_file;
  std::vector<PlannerSummary> planners;
};

/// "multilevel-connect", "multilevel-rrt", "full-connect", "full-rrt", then OMPL's peers.
std::vector<std::string> allPlannerNames();
/// config/scenarios/*.yaml of this package, sorted.
std::vector<std::string> defaultScenarios();

/// Statistics of a planner's runs (median/quartiles by linear interpolation).
PlannerSummary summarize(const std::string& name, const std::vector<RunRecord>& records);

/// Runs every selected planner on one scenario, writes NAME.log and NAME.png into out_dir.
/// Throws std::runtime_error naming the scenario file (unreadable, unplannable) or the option.
ScenarioResult benchmarkScenario(const std::string& scenario_yaml, const BenchOptions& options);

/// The whole benchmark: every scenario, then results.json and summary.png. Creates out_dir.
std::vector<ScenarioResult> runBenchmark(const BenchOptions& options);

void writeResultsJson(const std::vector<ScenarioResult>& results, const BenchOptions& options,
                      const std::string& path);
void writeScenarioPlot(const ScenarioResult& result, double time_limit_s, const std::string& path);
void writeSummaryPlot(const std::vector<ScenarioResult>& results, const std::string& path);
/// Planner × scenario table: success %, median time [ms], median collision checks.
std::string formatTable(const std::vector<ScenarioResult>& results);

}  // namespace benchmark
}  // namespace humanoid_mldof
