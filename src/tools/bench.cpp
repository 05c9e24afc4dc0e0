// bench: the multi-level DOF planners against OMPL's peers, judged on walkable plans (see
// benchmark/bench.h).
//   bench [--runs N] [--quick] [--time-limit S] [--seed N] [--planners a,b,...]
//         [--ranges r1,r2,...] [--calibration-runs N] [--calibration-seed N]
//         [--config planner.yaml] [--report FILE] --out DIR [SCENARIO.yaml ...]
#include <cstdlib>
#include <iostream>
#include <sstream>
#include <stdexcept>
#include <string>

#include <ompl/util/Console.h>

#include "humanoid_mldof/benchmark/bench.h"
#include "humanoid_mldof/benchmark/dof_scaling.h"

namespace {

const char* kUsage =
    "usage: bench [--runs N] [--quick] [--time-limit S] [--seed N] [--planners a,b,...]\n"
    "             [--ranges r1,r2,...] [--calibration-runs N] [--calibration-seed N]\n"
    "             [--config planner.yaml] [--report FILE] --out DIR [SCENARIO.yaml ...]\n"
    "  Runs the four multi-level planners and OMPL's peers (ompl-rrtconnect, ompl-rrt,\n"
    "  ompl-bitrrt, ompl-kpiece1, ompl-lbkpiece1, ompl-prm, ompl-lazyprm, ompl-qrrt,\n"
    "  ompl-control-rrt) on each scenario (default: config/scenarios/*.yaml) on the same map,\n"
    "  time limit and seeds, and judges each run by the walk of its plan. The peers' range is\n"
    "  chosen on calibration seeds over a sweep (the ranges and OMPL's default). Writes\n"
    "  DIR/results.json, OMPL benchmark logs (NAME.log, NAME.sweep.log), one PNG per scenario\n"
    "  and DIR/summary.png.\n"
    "  --runs N              reported runs per planner and scenario (default 100)\n"
    "  --quick               smoke test: 3 runs, 1 calibration run, unless given\n"
    "  --time-limit S        seconds per run (default 1)\n"
    "  --seed N              seed of run 0; run r uses N + r (default 1)\n"
    "  --ranges r1,r2,...    the peers' range sweep [m] besides OMPL's default\n"
    "                        (default 0.05,0.1,0.25,0.5,1; 'none': OMPL's default only)\n"
    "  --calibration-runs N  runs per sweep point (default 10; 0: OMPL's default range)\n"
    "  --calibration-seed N  seed of calibration run 0 (default 1000001)\n"
    "  --report FILE         also write a Markdown report (machine, date, command, tables)\n"
    "  --merge               the arguments are output directories of earlier runs with the\n"
    "                        same settings (e.g. one per scene): merge them into --out\n"
    "  --study dof-scaling   instead: the DOF-scaling study (benchmark/dof_scaling.h): scenes of\n"
    "                        3, 4, 6, 8, 10 plannable DOFs, multilevel-connect, full-connect,\n"
    "                        ompl-rrtconnect, ompl-qrrt; writes DIR/dof_scaling.json,\n"
    "                        DIR/dof_scaling.png and the report (--report, default\n"
    "                        DIR/results.md). Defaults there: --runs 100, --time-limit 2,\n"
    "                        --calibration-runs 5, --ranges 0.25,0.5,1, --config\n"
    "                        config/planner_upper_body.yaml; --quick: 3 runs, 1 calibration\n"
    "                        run at OMPL's default range, 0.5 s\n";

[[noreturn]] void fail(const std::string& msg) {
  std::cerr << "bench: " << msg << "\n" << kUsage;
  std::exit(1);
}

long parseInt(const std::string& opt, const std::string& v) {
  std::size_t pos = 0;
  long n = 0;
  try {
    n = std::stol(v, &pos);
  } catch (const std::exception&) {
    pos = 0;
  }
  if (pos != v.size() || v.empty()) fail(opt + ": expected an integer, got '" + v + "'");
  return n;
}

double parseDouble(const std::string& opt, const std::string& v) {
  std::size_t pos = 0;
  double d = 0;
  try {
    d = std::stod(v, &pos);
  } catch (const std::exception&) {
    pos = 0;
  }
  if (pos != v.size() || v.empty()) fail(opt + ": expected a number, got '" + v + "'");
  return d;
}

}  // namespace

int main(int argc, char** argv) {
  humanoid_mldof::benchmark::BenchOptions options;
  bool runs_given = false, quick = false, calibration_given = false, merge = false;
  bool time_given = false, ranges_given = false;
  std::string study;
  std::string command = "rosrun humanoid_mldof bench";
  for (int i = 1; i < argc; ++i) command += std::string(" ") + argv[i];
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) fail(a + ": missing value");
      return argv[++i];
    };
    if (a == "--help" || a == "-h") {
      std::cout << kUsage;
      return 0;
    } else if (a == "--runs") {
      const long n = parseInt(a, value());
      if (n <= 0 || n > 1000000) fail("--runs: must be in 1..1000000, got " + std::to_string(n));
      options.runs = static_cast<int>(n);
      runs_given = true;
    } else if (a == "--quick") {
      quick = true;
    } else if (a == "--time-limit") {
      options.time_limit_s = parseDouble(a, value());
      if (!(options.time_limit_s > 0)) fail("--time-limit: must be > 0 seconds");
      time_given = true;
    } else if (a == "--seed") {
      const long n = parseInt(a, value());
      if (n <= 0 || n > 4000000000L) fail("--seed: must be in 1..4000000000");
      options.base_seed = static_cast<std::uint32_t>(n);
    } else if (a == "--planners") {
      std::stringstream ss(value());
      std::string name;
      while (std::getline(ss, name, ',')) {
        if (!name.empty()) options.planners.push_back(name);
      }
    } else if (a == "--study") {
      study = value();
      if (study != "dof-scaling") fail("--study: unknown study '" + study + "' (dof-scaling)");
    } else if (a == "--ranges") {
      ranges_given = true;
      options.sweep_ranges.clear();
      const std::string list = value();
      std::stringstream ss(list);
      std::string r;
      while (list != "none" && std::getline(ss, r, ',')) {
        if (r.empty()) continue;
        const double d = parseDouble(a, r);
        if (!(d > 0)) fail("--ranges: every range must be > 0 m, got " + r);
        options.sweep_ranges.push_back(d);
      }
    } else if (a == "--calibration-runs") {
      const long n = parseInt(a, value());
      if (n < 0 || n > 100000) fail("--calibration-runs: must be in 0..100000");
      options.calibration_runs = static_cast<int>(n);
      calibration_given = true;
    } else if (a == "--calibration-seed") {
      const long n = parseInt(a, value());
      if (n <= 0 || n > 4000000000L) fail("--calibration-seed: must be in 1..4000000000");
      options.calibration_seed = static_cast<std::uint32_t>(n);
    } else if (a == "--merge") {
      merge = true;
    } else if (a == "--report") {
      options.report_file = value();
    } else if (a == "--config") {
      options.planner_config = value();
    } else if (a == "--out") {
      options.out_dir = value();
    } else if (!a.empty() && a[0] == '-') {
      fail("unknown option '" + a + "'");
    } else {
      options.scenarios.push_back(a);
    }
  }
  if (!study.empty()) {
    namespace hb = humanoid_mldof::benchmark;
    if (options.out_dir.empty()) fail("--out DIR is required");
    if (merge || !options.scenarios.empty()) fail("--study: takes no scenarios and no --merge");
    hb::DofScalingOptions so;
    so.out_dir = options.out_dir;
    so.runs = runs_given ? options.runs : (quick ? 3 : 100);
    so.calibration_runs = calibration_given ? options.calibration_runs : (quick ? 1 : 5);
    so.time_limit_s = time_given ? options.time_limit_s : (quick ? 0.5 : 2.0);
    so.base_seed = options.base_seed;
    so.calibration_seed = options.calibration_seed;
    if (ranges_given) so.sweep_ranges = options.sweep_ranges;
    else if (quick) so.sweep_ranges.clear();
    if (!options.planners.empty()) so.planners = options.planners;
    so.config = options.planner_config;
    so.command = command;
    so.docs_file = options.report_file.empty() ? options.out_dir + "/results.md" : options.report_file;
    ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
    try {
      const auto rows = hb::runDofScaling(so);
      std::cout << "wrote " << so.out_dir << "/dof_scaling.json (" << rows.size() << " rows), "
                << so.out_dir << "/dof_scaling.png, " << so.docs_file << "\n";
    } catch (const std::exception& e) {
      std::cerr << "bench: " << e.what() << "\n";
      return 1;
    }
    return 0;
  }
  if (quick && !runs_given) options.runs = 3;
  if (quick && !calibration_given) options.calibration_runs = 1;
  if (!options.report_file.empty()) options.report_command = command;
  if (options.out_dir.empty()) fail("--out DIR is required");

  ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
  try {
    const auto results =
        merge ? humanoid_mldof::benchmark::mergeBenchmarks(options.scenarios, options)
              : humanoid_mldof::benchmark::runBenchmark(options);
    std::cout << humanoid_mldof::benchmark::formatTable(results);
    std::cout << "wrote " << options.out_dir << "/results.json, " << results.size()
              << " scenarios' OMPL logs and plots";
    if (!options.report_file.empty()) std::cout << ", " << options.report_file;
    std::cout << "\n";
  } catch (const std::exception& e) {
    std::cerr << "bench: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
