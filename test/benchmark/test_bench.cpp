// The benchmark harness end to end on one scenario with 2 runs: results.json with every planner
// and key, an OMPL benchmark log that parses the way ompl_benchmark_statistics.py reads it, and
// the PNG plots.
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <cairo.h>
#include <gtest/gtest.h>
#include <ompl/util/Console.h>
#include <nlohmann/json.hpp>

#include "humanoid_mldof/benchmark/bench.h"
#include "humanoid_mldof/common/share_directory.h"

namespace fs = std::filesystem;
using humanoid_mldof::benchmark::allPlannerNames;
using humanoid_mldof::benchmark::BenchOptions;
using humanoid_mldof::benchmark::runBenchmark;
using humanoid_mldof::benchmark::RunRecord;
using humanoid_mldof::benchmark::summarize;

namespace {

const std::string kPaper =
    humanoid_mldof::common::shareDirectory() + "/config/scenarios/paper_table1.yaml";

// The log as ompl_benchmark_statistics.py's readBenchmarkLog parses it: header lines, then per
// planner its name, common properties, run property names, runs ("; "-separated values), '.'.
struct ParsedPlanner {
  std::string name;
  std::vector<std::string> properties;
  std::vector<std::vector<std::string>> runs;
};

int leadingInt(const std::string& line, const std::string& suffix) {
  EXPECT_NE(line.find(suffix), std::string::npos) << "expected '" << suffix << "' in: " << line;
  return std::atoi(line.c_str());
}

std::vector<ParsedPlanner> parseLog(const std::string& path) {
  std::ifstream in(path);
  EXPECT_TRUE(in.good()) << path;
  std::vector<std::string> lines;
  for (std::string l; std::getline(in, l);) lines.push_back(l);
  std::size_t i = 0;
  auto next = [&]() -> std::string {
    EXPECT_LT(i, lines.size()) << "log ended early";
    return i < lines.size() ? lines[i++] : std::string();
  };
  // Header up to the setup block <<<| ... |>>>.
  while (i < lines.size() && lines[i].rfind("<<<|", 0) != 0) ++i;
  while (i < lines.size() && lines[i].find("|>>>") == std::string::npos) ++i;
  ++i;
  while (i < lines.size() && lines[i].find(" planners") == std::string::npos) ++i;
  const int n = leadingInt(next(), " planners");
  std::vector<ParsedPlanner> out;
  for (int p = 0; p < n; ++p) {
    ParsedPlanner pl;
    pl.name = next();
    const int common = leadingInt(next(), "common properties");
    for (int k = 0; k < common; ++k) EXPECT_NE(next().find(" = "), std::string::npos);
    const int props = leadingInt(next(), "properties for each run");
    for (int k = 0; k < props; ++k) pl.properties.push_back(next());
    const int runs = leadingInt(next(), " runs");
    for (int r = 0; r < runs; ++r) {
      std::vector<std::string> values;
      std::string line = next(), v;
      std::stringstream ss(line);
      while (std::getline(ss, v, ';')) {
        if (!v.empty() && v[0] == ' ') v.erase(0, 1);
        values.push_back(v);
      }
      while (values.size() > static_cast<std::size_t>(props)) values.pop_back();  // trailing "; "
      EXPECT_EQ(values.size(), static_cast<std::size_t>(props)) << line;
      pl.runs.push_back(values);
    }
    // Optional progress block, then the terminating '.'.
    std::string l = next();
    if (l.find("progress properties") != std::string::npos) {
      while (i < lines.size() && lines[i] != ".") ++i;
      l = next();
    }
    EXPECT_EQ(l, ".") << "planner block of " << pl.name << " not terminated";
    out.push_back(pl);
  }
  return out;
}

std::string value(const ParsedPlanner& p, std::size_t run, const std::string& property) {
  for (std::size_t k = 0; k < p.properties.size(); ++k) {
    if (p.properties[k] == property) return p.runs.at(run).at(k);
  }
  ADD_FAILURE() << p.name << " has no run property '" << property << "'";
  return "";
}

}  // namespace

TEST(Bench, TwoRunsOnOneScenarioWriteResultsLogAndPlots) {
  ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
  BenchOptions options;
  options.runs = 2;
  options.time_limit_s = 1.0;
  options.base_seed = 5;
  options.out_dir = "/tmp/test_bench_" + std::to_string(getpid());
  options.scenarios = {kPaper};
  std::vector<std::string> progress;
  options.progress = [&](const std::string& s) { progress.push_back(s); };
  const auto results = runBenchmark(options);

  const auto names = allPlannerNames();
  ASSERT_EQ(names.size(), 8u);
  EXPECT_EQ(progress.size(), names.size() * 2);
  ASSERT_EQ(results.size(), 1u);
  ASSERT_EQ(results[0].planners.size(), names.size());

  // results.json
  std::ifstream jf(options.out_dir + "/results.json");
  ASSERT_TRUE(jf.good());
  const nlohmann::json j = nlohmann::json::parse(jf);
  const std::string scen = results[0].name;
  ASSERT_TRUE(j["scenarios"].contains(scen)) << j.dump();
  const auto& planners = j["scenarios"][scen]["planners"];
  for (const auto& n : names) {
    ASSERT_TRUE(planners.contains(n)) << n;
    const auto& p = planners[n];
    for (const char* key : {"runs", "success_rate", "time_median_s", "time_iqr_s", "nodes_median",
                            "collision_checks_median"}) {
      EXPECT_TRUE(p.contains(key)) << n << " lacks " << key;
    }
    EXPECT_EQ(p["runs"].get<int>(), 2) << n;
    EXPECT_GE(p["success_rate"].get<double>(), 0.0);
    EXPECT_LE(p["success_rate"].get<double>(), 1.0);
    ASSERT_EQ(p["time_iqr_s"].size(), 2u);
    EXPECT_LE(p["time_iqr_s"][0].get<double>(), p["time_median_s"].get<double>());
    EXPECT_GE(p["time_iqr_s"][1].get<double>(), p["time_median_s"].get<double>());
    EXPECT_GT(p["collision_checks_median"].get<double>(), 0.0) << n;
    EXPECT_GT(p["nodes_median"].get<double>(), 0.0) << n;
  }
  // The paper's planner solves its own scene within 1 s.
  EXPECT_EQ(planners["multilevel-connect"]["success_rate"].get<double>(), 1.0);

  // OMPL log: every planner, the added run properties, seeds base_seed + r.
  const std::string log = options.out_dir + "/" + results[0].log_file;
  const auto parsed = parseLog(log);
  ASSERT_EQ(parsed.size(), names.size());
  for (std::size_t k = 0; k < parsed.size(); ++k) {
    const auto& p = parsed[k];
    EXPECT_NE(p.name.find(names[k]), std::string::npos) << p.name;
    ASSERT_EQ(p.runs.size(), 2u) << p.name;
    EXPECT_EQ(value(p, 0, "seed INTEGER"), "5");
    EXPECT_EQ(value(p, 1, "seed INTEGER"), "6");
    EXPECT_GT(std::stol(value(p, 0, "collision checks INTEGER")), 0) << p.name;
    EXPECT_GT(std::stod(value(p, 0, "time REAL")), 0.0) << p.name;
    EXPECT_FALSE(value(p, 0, "solved BOOLEAN").empty());
    // The results.json figures are these runs' figures.
    const auto& rec = results[0].planners[k].records;
    EXPECT_EQ(std::to_string(rec[1].collision_checks), value(p, 1, "collision checks INTEGER"));
  }

  // PNGs exist and are images of the canvas size.
  for (const std::string& f : {results[0].plot_file, std::string("summary.png")}) {
    const std::string path = options.out_dir + "/" + f;
    cairo_surface_t* s = cairo_image_surface_create_from_png(path.c_str());
    EXPECT_EQ(cairo_surface_status(s), CAIRO_STATUS_SUCCESS) << path;
    EXPECT_GT(cairo_image_surface_get_width(s), 500) << path;
    cairo_surface_destroy(s);
  }
  fs::remove_all(options.out_dir);
}

TEST(Bench, SummaryStatistics) {
  std::vector<RunRecord> r(4);
  const double t[4] = {0.004, 0.001, 0.003, 0.002};
  for (int i = 0; i < 4; ++i) {
    r[i].time_s = t[i];
    r[i].solved = i != 2;
    r[i].collision_checks = 100 * (i + 1);
    r[i].nodes = 10;
  }
  const auto s = summarize("x", r);
  EXPECT_EQ(s.runs, 4);
  EXPECT_DOUBLE_EQ(s.success_rate, 0.75);
  EXPECT_DOUBLE_EQ(s.time_median_s, 0.0025);
  EXPECT_DOUBLE_EQ(s.time_q1_s, 0.00175);
  EXPECT_DOUBLE_EQ(s.time_q3_s, 0.00325);
  EXPECT_DOUBLE_EQ(s.collision_checks_median, 250);
}

TEST(Bench, BadOptionsNameTheProblem) {
  BenchOptions o;
  o.out_dir = "/tmp/test_bench_bad_" + std::to_string(getpid());
  o.scenarios = {kPaper};
  o.runs = 1;
  auto expectError = [](const BenchOptions& opt, const std::string& needle) {
    try {
      runBenchmark(opt);
      ADD_FAILURE() << "expected an error about " << needle;
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
  };
  BenchOptions b = o;
  b.planners = {"no-such-planner"};
  expectError(b, "no-such-planner");
  b = o;
  b.time_limit_s = 0;
  expectError(b, "time-limit");
  b = o;
  b.runs = 0;
  expectError(b, "runs");
  b = o;
  b.scenarios = {"/nonexistent/scene.yaml"};
  expectError(b, "/nonexistent/scene.yaml");
  b = o;
  b.out_dir = "/proc/forbidden_dir";
  expectError(b, "/proc/forbidden_dir");
  fs::remove_all(o.out_dir);
}
