// The planner benchmark behind `rosrun humanoid_mldof bench`: in one process, on each scenario,
// this package's four multi-level planners and OMPL's peers (ompl_peers.h) run on the same map,
// with the same time limit and the same seeds, through ompl::tools::Benchmark, and every planner
// is judged by what its user gets: a walk (walk_judge.h).
//
// Per run, seed s: every planner is re-created after ompl::RNG::setSeed(s) (the multi-level
// planners with that seed), so each run is reproducible on its own and all planners see the same
// seeds. Parameters set on the benchmark's planner (its ParamSet) are applied to every run's
// planner.
//   - multi-level planners: planning::plan() (the facade users call): its solve, shortcut and
//     walking commands; its time is the whole call; its collision checks are PlanResult's.
//   - OMPL peers: solve() on the shared WholeBodyChecker (checks counted over solve() only), then
//     the user's post-processing: OMPL's PathSimplifier::reduceVertices + shortcutPath, then the
//     multi-level planners' own (peerWalk: the walker's states, planning::shortenWalk on the same
//     context, the commands as plan() makes them); all of it timed and its checks counted.
//   - the judge: the commands are walked by the pattern generator and the executed motion checked
//     against the map (WalkJudge). A run succeeds when the planner found an exact solution AND its
//     walk is walkable; "time to a walkable plan" = planning + post-processing time, the time
//     limit when the run failed. Planning time is the planner's solve() call timed around it
//     (plan() for the multi-level planners), not the benchmark's "time REAL", which also spans
//     ompl::tools::Benchmark's per-run thread and the join of its termination-condition thread.
//
// Range. Peers with a range (PeerSetup::hasRange) are first run over a sweep (sweep_ranges and
// OMPL's default) on calibration seeds (calibration_seed + r, disjoint from the reported seeds
// base_seed + r); the reported runs use the range that was best there (success rate, then median
// time to a walkable plan). Every sweep point is kept.
//
// Outputs in the output directory:
//   results.json           {"scenarios": {NAME: {"planners": {PLANNER: {"runs", "success_rate",
//                          "solved_rate", "time_median_s", "time_iqr_s": [q1, q3],
//                          "plan_time_median_s", "nodes_median", "collision_checks_median",
//                          "walk_steps_median", "walk_duration_median_s", "range_m",
//                          "range_is_default", "sweep": [{"range_m", "default", "runs",
//                          "success_rate", "time_median_s", "collision_checks_median"}], ...}},
//                          "log", "sweep_log", "plot"}}, ...}
//   NAME.log               the OMPL benchmark log of the reported runs (all planners merged into
//                          one experiment; ompl_benchmark_statistics.py reads it); the peers'
//                          range is a planner property ("range = ...") and a run property
//   NAME.sweep.log         the calibration runs, one planner entry per peer and range
//                          ("ompl-rrt@0.25", "ompl-rrt@default")
//   NAME.png               box plots of time and collision checks per planner, success rates
//   summary.png            success rate and median time of every planner on every scenario
//   benchmark.md           machine, date, command and the tables (when report_command is set;
//                          or at report_file)
// Statistics are over all runs of a planner, failed ones included (their time is the limit);
// walk steps and duration are over the walkable runs.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "humanoid_mldof/benchmark/ompl_peers.h"
#include "humanoid_mldof/benchmark/walk_judge.h"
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
  /// The peers' range sweep [m], besides OMPL's default (always part of it). Empty: the peers
  /// run at OMPL's default only.
  std::vector<double> sweep_ranges = {0.05, 0.1, 0.25, 0.5, 1.0};
  /// Calibration runs per sweep point, on seeds calibration_seed + r (0-based r), which must not
  /// overlap the reported seeds.
  int calibration_runs = 10;
  std::uint32_t calibration_seed = 1000001;
  /// When not empty: write a Markdown report (machine, date, this command, the tables, the
  /// PNGs) to report_file (empty: out_dir/benchmark.md).
  std::string report_command;
  std::string report_file;
  /// Progress lines ("scenario S: planner P run i/N"); default: stderr.
  std::function<void(const std::string&)> progress;
};

struct RunRecord {
  std::uint32_t seed = 0;
  bool solved = false;              // the planner's exact solution
  bool walkable = false;            // solved and its walk is free (the run's success)
  double time_s = 0.0;              // planning: the planner's solve() call
  double postprocess_s = 0.0;       // peers: simplification, shortenWalk, commands
  double time_to_walkable_s = 0.0;  // time_s + postprocess_s; the time limit when not walkable
  std::uint64_t nodes = 0;
  std::uint64_t collision_checks = 0;  // planning and post-processing, not the walk check
  std::uint64_t preview_checks = 0;
  std::size_t walk_commands = 0;
  std::size_t walk_steps = 0;
  double walk_duration_s = 0.0;
  std::string failure;  // why not walkable (empty when walkable)
};

/// One point of a peer's range sweep (calibration seeds).
struct SweepPoint {
  double range_m = 0.0;     // the range the planner ran with (OMPL's default: as configured)
  bool is_default = false;  // left to OMPL
  int runs = 0;
  double success_rate = 0.0;
  double time_median_s = 0.0;  // time to a walkable plan
  double collision_checks_median = 0.0;
};

struct PlannerSummary {
  std::string name;
  int runs = 0;
  double success_rate = 0.0;                                     // walkable, fraction in [0, 1]
  double solved_rate = 0.0;                                      // the planner's exact solutions
  double time_median_s = 0.0, time_q1_s = 0.0, time_q3_s = 0.0;  // time to a walkable plan
  double plan_time_median_s = 0.0;
  double nodes_median = 0.0;
  double collision_checks_median = 0.0;
  double walk_steps_median = 0.0;       // walkable runs only (0 when none)
  double walk_duration_median_s = 0.0;  // walkable runs only (0 when none)
  double range_m = 0.0;                 // NaN: no range (multi-level planners, PRM, control)
  bool range_is_default = false;
  std::vector<SweepPoint> sweep;
  std::vector<RunRecord> records;
};

struct ScenarioResult {
  std::string name;
  std::string source;          // the YAML
  std::string log_file;        // file names inside the output directory
  std::string sweep_log_file;  // empty without a sweep
  std::string plot_file;
  std::vector<PlannerSummary> planners;
};

/// Kernel, CPU model, logical CPUs and the load average now (for reports).
std::string benchMachineDescription();

/// "multilevel-connect", "multilevel-rrt", "full-connect", "full-rrt", then OMPL's peers.
std::vector<std::string> allPlannerNames();
/// config/scenarios/*.yaml of this package, sorted.
std::vector<std::string> defaultScenarios();

/// The planner the benchmark measures under `name` on a scene (an ompl::base::Planner for
/// ompl::tools::Benchmark), range as in PeerSetup::makePlanner (ignored without a range).
/// startBenchRun(planner, seed) re-creates its inner planner for a run: then
/// innerPlanner(planner) is the planner that will be measured, set up.
ompl::base::PlannerPtr makeBenchPlanner(const BenchScene& scene, const std::string& name,
                                        double range, double time_limit_s);
void startBenchRun(const ompl::base::PlannerPtr& bench_planner, std::uint32_t seed);
ompl::base::PlannerPtr innerPlanner(const ompl::base::PlannerPtr& bench_planner);

/// Statistics of a planner's runs (median/quartiles by linear interpolation).
PlannerSummary summarize(const std::string& name, const std::vector<RunRecord>& records);
/// The sweep point the headline figures use: highest success rate, then lowest median time.
std::size_t bestSweepPoint(const std::vector<SweepPoint>& sweep);

/// Runs every selected planner on one scenario, writes NAME.log and NAME.png into out_dir.
/// Throws std::runtime_error naming the scenario file (unreadable, unplannable) or the option.
ScenarioResult benchmarkScenario(const std::string& scenario_yaml, const BenchOptions& options);

/// The whole benchmark: every scenario, then results.json and summary.png. Creates out_dir.
std::vector<ScenarioResult> runBenchmark(const BenchOptions& options);

/// Merges the output directories of several runBenchmark() calls with the same settings (e.g.
/// one process per scene) into options.out_dir: results.json, logs, plots, summary.png and,
/// with options.report_command, the report. Throws std::runtime_error naming the directory.
std::vector<ScenarioResult> mergeBenchmarks(const std::vector<std::string>& dirs,
                                            const BenchOptions& options);

void writeResultsJson(const std::vector<ScenarioResult>& results, const BenchOptions& options,
                      const std::string& path);
void writeScenarioPlot(const ScenarioResult& result, double time_limit_s, const std::string& path);
void writeSummaryPlot(const std::vector<ScenarioResult>& results, const std::string& path);
/// Planner × scenario table: success %, median time [ms], median collision checks, walk.
std::string formatTable(const std::vector<ScenarioResult>& results);
/// The Markdown tables of the report: the headline, per scene and planner, each peer's sweep;
/// images linked with the prefix image_dir (e.g. "benchmark/").
std::string formatMarkdown(const std::vector<ScenarioResult>& results, const BenchOptions& options,
                           const std::string& image_dir = "");

}  // namespace benchmark
}  // namespace humanoid_mldof
