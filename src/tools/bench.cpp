// bench: the multi-level DOF planners against OMPL's peers (see benchmark/bench.h).
//   bench [--runs N] [--quick] [--time-limit S] [--seed N] [--planners a,b,...]
//         [--config planner.yaml] --out DIR [SCENARIO.yaml ...]
#include <cstdlib>
#include <iostream>
#include <sstream>
#include <stdexcept>
#include <string>

#include <ompl/util/Console.h>

#include "humanoid_mldof/benchmark/bench.h"

namespace {

const char* kUsage =
    "usage: bench [--runs N] [--quick] [--time-limit S] [--seed N] [--planners a,b,...]\n"
    "             [--config planner.yaml] --out DIR [SCENARIO.yaml ...]\n"
    "  Runs the four multi-level planners and OMPL's peers (ompl-rrtconnect, ompl-rrt,\n"
    "  ompl-qrrt, ompl-control-rrt) on each scenario (default: config/scenarios/*.yaml) with\n"
    "  the same collision checker, time limit and seeds. Writes DIR/results.json, one OMPL\n"
    "  benchmark log and one PNG per scenario, and DIR/summary.png.\n"
    "  --runs N        seeded runs per planner and scenario (default 100)\n"
    "  --quick         10 runs (smoke test), unless --runs is given\n"
    "  --time-limit S  seconds per run (default 1)\n"
    "  --seed N        seed of run 0; run r uses N + r (default 1)\n";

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
  bool runs_given = false, quick = false;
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
  if (quick && !runs_given) options.runs = 10;
  if (options.out_dir.empty()) fail("--out DIR is required");

  ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
  try {
    const auto results = humanoid_mldof::benchmark::runBenchmark(options);
    std::cout << humanoid_mldof::benchmark::formatTable(results);
    std::cout << "wrote " << options.out_dir << "/results.json, " << results.size()
              << " OMPL logs and plots\n";
  } catch (const std::exception& e) {
    std::cerr << "bench: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
