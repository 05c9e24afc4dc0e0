// The benchmark harness end to end on one scenario with 2 runs: results.json with every planner
// and key, the peers' ranges as measured, OMPL benchmark logs that parse the way
// ompl_benchmark_statistics.py reads them, the PNG plots; parameters reach every run's planner;
// `bench --quick` runs.
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <cairo.h>
#include <gtest/gtest.h>
#include <ompl/util/Console.h>
#include <nlohmann/json.hpp>

#include <ompl/tools/config/MagicConstants.h>

#include "humanoid_mldof/benchmark/bench.h"
#include "humanoid_mldof/benchmark/ompl_peers.h"
#include "humanoid_mldof/common/share_directory.h"

namespace fs = std::filesystem;
using humanoid_mldof::benchmark::allPlannerNames;
using humanoid_mldof::benchmark::BenchOptions;
using humanoid_mldof::benchmark::PeerSetup;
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
  std::map<std::string, std::string> common;  // "key = value" lines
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
    for (int k = 0; k < common; ++k) {
      const std::string l = next();
      const auto eq = l.find(" = ");
      EXPECT_NE(eq, std::string::npos) << l;
      if (eq != std::string::npos) pl.common[l.substr(0, eq)] = l.substr(eq + 3);
    }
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
  options.calibration_runs = 1;
  options.calibration_seed = 100;
  options.sweep_ranges = {0.25};
  options.out_dir = "/tmp/test_bench_" + std::to_string(getpid());
  options.scenarios = {kPaper};
  options.report_command = "test_bench";
  std::vector<std::string> progress;
  options.progress = [&](const std::string& s) { progress.push_back(s); };
  const auto results = runBenchmark(options);

  const auto names = allPlannerNames();
  ASSERT_EQ(names.size(), 13u);
  std::size_t ranged = 0;
  for (const auto& n : names) ranged += PeerSetup::hasRange(n) ? 1 : 0;
  EXPECT_EQ(ranged, 7u);  // every geometric peer but PRM
  // Calibration: each ranged peer at 0.25 m and at the default, once; then 2 runs of each.
  EXPECT_EQ(progress.size(), ranged * 2 * 1 + names.size() * 2);
  ASSERT_EQ(results.size(), 1u);
  ASSERT_EQ(results[0].planners.size(), names.size());

  // OMPL's default range on this scene, computed the way OMPL's SelfConfig does.
  const auto scene = humanoid_mldof::benchmark::loadBenchScene(kPaper);
  const double default_range = scene.peers->geometricSi()->getMaximumExtent() *
                               ompl::magic::MAX_MOTION_LENGTH_AS_SPACE_EXTENT_FRACTION;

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
    for (const char* key : {"runs", "success_rate", "solved_rate", "time_median_s", "time_iqr_s",
                            "nodes_median", "collision_checks_median", "walk_steps_median",
                            "walk_duration_median_s", "range_m", "range_is_default", "sweep"}) {
      EXPECT_TRUE(p.contains(key)) << n << " lacks " << key;
    }
    EXPECT_EQ(p["runs"].get<int>(), 2) << n;
    EXPECT_GE(p["success_rate"].get<double>(), 0.0);
    EXPECT_LE(p["success_rate"].get<double>(), p["solved_rate"].get<double>()) << n;
    ASSERT_EQ(p["time_iqr_s"].size(), 2u);
    EXPECT_LE(p["time_iqr_s"][0].get<double>(), p["time_median_s"].get<double>());
    EXPECT_GE(p["time_iqr_s"][1].get<double>(), p["time_median_s"].get<double>());
    EXPECT_GT(p["collision_checks_median"].get<double>(), 0.0) << n;
    EXPECT_GT(p["nodes_median"].get<double>(), 0.0) << n;
    if (p["success_rate"].get<double>() > 0.5) {
      EXPECT_GT(p["walk_steps_median"].get<double>(), 0.0) << n;
      EXPECT_GT(p["walk_duration_median_s"].get<double>(), 0.0) << n;
    }
    if (!PeerSetup::hasRange(n)) {
      EXPECT_TRUE(p["range_m"].is_null()) << n;
      EXPECT_TRUE(p["sweep"].empty()) << n;
      continue;
    }
    // The sweep: 0.25 m, then OMPL's default; the reported range is the best point's.
    ASSERT_EQ(p["sweep"].size(), 2u) << n;
    EXPECT_NEAR(p["sweep"][0]["range_m"].get<double>(), 0.25, 1e-12) << n;
    EXPECT_FALSE(p["sweep"][0]["default"].get<bool>());
    EXPECT_TRUE(p["sweep"][1]["default"].get<bool>());
    // (QRRT reports its full level, whose space is the same; BiTRRT's setup() scales it.)
    const double ompl_default =
        n == "ompl-bitrrt"
            ? default_range * ompl::magic::COST_MAX_MOTION_LENGTH_AS_SPACE_EXTENT_FRACTION
            : default_range;
    EXPECT_NEAR(p["sweep"][1]["range_m"].get<double>(), ompl_default, 1e-9) << n;
    const std::size_t best = p["range_is_default"].get<bool>() ? 1 : 0;
    EXPECT_DOUBLE_EQ(p["range_m"].get<double>(), p["sweep"][best]["range_m"].get<double>()) << n;
    // A peer built by bench with the reported setting has the reported range.
    const auto bp = humanoid_mldof::benchmark::makeBenchPlanner(
        scene, n, p["range_is_default"].get<bool>() ? 0.0 : p["range_m"].get<double>(), 1.0);
    humanoid_mldof::benchmark::startBenchRun(bp, 5);
    EXPECT_NEAR(PeerSetup::rangeOf(*humanoid_mldof::benchmark::innerPlanner(bp)),
                p["range_m"].get<double>(), 1e-9)
        << n;
  }
  // The paper's planner solves its own scene within 1 s, and its plans walk.
  EXPECT_EQ(planners["multilevel-connect"]["success_rate"].get<double>(), 1.0);

  // OMPL log: every planner, the added run properties, seeds base_seed + r, the range.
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
    EXPECT_FALSE(value(p, 0, "walkable BOOLEAN").empty());
    // Planning time is the planner's call, timed inside OMPL's "time REAL" (which also spans
    // the benchmark's threads).
    const double call = std::stod(value(p, 0, "planner call time REAL"));
    EXPECT_GT(call, 0.0) << p.name;
    EXPECT_LE(call, std::stod(value(p, 0, "time REAL"))) << p.name;
    EXPECT_DOUBLE_EQ(results[0].planners[k].records[0].time_s,
                     std::stod(value(p, 0, "planner call time REAL")))
        << p.name;
    // Walkable: planning + post-processing; not walkable: the limit.
    const double to_walkable = std::stod(value(p, 0, "time to walkable plan REAL"));
    if (value(p, 0, "walkable BOOLEAN") == "1") {
      // (The log's values are rounded to 6 digits.)
      EXPECT_NEAR(to_walkable, call + std::stod(value(p, 0, "postprocess time REAL")),
                  2e-5 * to_walkable)
          << p.name;
    } else {
      EXPECT_DOUBLE_EQ(to_walkable, options.time_limit_s) << p.name;
    }
    // The results.json figures are these runs' figures.
    const auto& rec = results[0].planners[k].records;
    EXPECT_EQ(std::to_string(rec[1].collision_checks), value(p, 1, "collision checks INTEGER"));
    if (PeerSetup::hasRange(names[k])) {
      const double reported = planners[names[k]]["range_m"].get<double>();
      EXPECT_NEAR(std::stod(value(p, 0, "range REAL")), reported, 1e-9) << p.name;
      if (names[k] != "ompl-qrrt") {  // QRRT declares no parameters
        ASSERT_TRUE(p.common.count("range")) << p.name;
        // (The log's parameter strings are rounded to 6 digits.)
        EXPECT_NEAR(std::stod(p.common.at("range")), reported, 1e-5 * reported) << p.name;
      }
    }
  }
  // The sweep log: one entry per peer and range.
  const auto sweep = parseLog(options.out_dir + "/" + results[0].sweep_log_file);
  ASSERT_EQ(sweep.size(), ranged * 2);
  EXPECT_NE(sweep[0].name.find("ompl-rrtconnect@0.25"), std::string::npos) << sweep[0].name;
  EXPECT_NE(sweep[1].name.find("ompl-rrtconnect@default"), std::string::npos) << sweep[1].name;
  EXPECT_EQ(value(sweep[0], 0, "seed INTEGER"), "100");
  EXPECT_NEAR(std::stod(sweep[0].common.at("range")), 0.25, 1e-12);
  EXPECT_NEAR(std::stod(sweep[1].common.at("range")), default_range, 1e-5 * default_range);

  // PNGs exist and are images of the canvas size; the report names the command.
  for (const std::string& f : {results[0].plot_file, std::string("summary.png")}) {
    const std::string path = options.out_dir + "/" + f;
    cairo_surface_t* s = cairo_image_surface_create_from_png(path.c_str());
    EXPECT_EQ(cairo_surface_status(s), CAIRO_STATUS_SUCCESS) << path;
    EXPECT_GT(cairo_image_surface_get_width(s), 500) << path;
    cairo_surface_destroy(s);
  }
  std::ifstream md(options.out_dir + "/benchmark.md");
  const std::string report((std::istreambuf_iterator<char>(md)), std::istreambuf_iterator<char>());
  EXPECT_NE(report.find("`test_bench`"), std::string::npos);
  EXPECT_NE(report.find("| " + scen + " |"), std::string::npos);
  EXPECT_NE(report.find("(" + results[0].plot_file + ")"), std::string::npos);

  // Merging the directory (as parallel per-scene runs are merged) keeps every figure.
  BenchOptions merge;
  merge.out_dir = options.out_dir + "_merged";
  merge.report_command = "merge";
  const auto merged = humanoid_mldof::benchmark::mergeBenchmarks({options.out_dir}, merge);
  ASSERT_EQ(merged.size(), 1u);
  ASSERT_EQ(merged[0].planners.size(), names.size());
  for (std::size_t k = 0; k < names.size(); ++k) {
    EXPECT_EQ(merged[0].planners[k].name, results[0].planners[k].name);
    EXPECT_DOUBLE_EQ(merged[0].planners[k].time_median_s, results[0].planners[k].time_median_s);
    EXPECT_EQ(merged[0].planners[k].sweep.size(), results[0].planners[k].sweep.size());
  }
  std::ifstream mf(merge.out_dir + "/results.json");
  EXPECT_EQ(nlohmann::json::parse(mf)["scenarios"], j["scenarios"]);
  EXPECT_TRUE(fs::exists(merge.out_dir + "/" + results[0].log_file));
  EXPECT_TRUE(fs::exists(merge.out_dir + "/benchmark.md"));
  fs::remove_all(merge.out_dir);
  fs::remove_all(options.out_dir);
}

TEST(Bench, ParametersSetOnTheBenchPlannerReachEveryRunsPlanner) {
  ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
  const auto scene = humanoid_mldof::benchmark::loadBenchScene(kPaper);
  for (const std::string name : {"ompl-rrtconnect", "ompl-kpiece1"}) {
    const auto bp = humanoid_mldof::benchmark::makeBenchPlanner(scene, name, 0.0, 1.0);
    ASSERT_TRUE(bp->params().hasParam("range")) << name;
    ASSERT_TRUE(bp->params().setParam("range", "0.3")) << name;
    humanoid_mldof::benchmark::startBenchRun(bp, 7);
    const auto first = humanoid_mldof::benchmark::innerPlanner(bp);
    EXPECT_NEAR(PeerSetup::rangeOf(*first), 0.3, 1e-12) << name;
    humanoid_mldof::benchmark::startBenchRun(bp, 8);
    const auto second = humanoid_mldof::benchmark::innerPlanner(bp);
    EXPECT_NE(first.get(), second.get()) << name << ": each run has a fresh planner";
    EXPECT_NEAR(PeerSetup::rangeOf(*second), 0.3, 1e-12) << name;
    std::string v;
    ASSERT_TRUE(bp->params().getParam("range", v));
    EXPECT_NEAR(std::stod(v), 0.3, 1e-12);
  }
}

TEST(Bench, QuickRunOfTheToolIsASmokeTest) {
  const std::string dir = "/tmp/test_bench_tool_" + std::to_string(getpid());
  const std::string cmd = std::string(HUMANOID_MLDOF_BENCH_TOOL) +
                          " --quick --planners multilevel-connect,ompl-rrtconnect,ompl-prm"
                          " --ranges 0.5 --out " +
                          dir + " --report " + dir + "/report.md " + kPaper + " > " + dir +
                          ".out 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
  std::ifstream jf(dir + "/results.json");
  ASSERT_TRUE(jf.good());
  const nlohmann::json j = nlohmann::json::parse(jf);
  EXPECT_EQ(j["runs"].get<int>(), 3);
  EXPECT_EQ(j["scenarios"]["paper_table1"]["planners"].size(), 3u);
  EXPECT_TRUE(fs::exists(dir + "/report.md"));
  fs::remove_all(dir);
  fs::remove(dir + ".out");
}

// `bench --study dof-scaling --quick`, the tool itself (no timing assertions): one row per case
// and planner, the DOF ladder 3, 4, 6, 8, 10, and the PNG and the report written.
TEST(Bench, DofScalingStudyQuickRun) {
  const std::string dir = "/tmp/test_bench_dof_scaling_" + std::to_string(getpid());
  const std::string cmd = std::string(HUMANOID_MLDOF_BENCH_TOOL) +
                          " --study dof-scaling --quick --runs 2 --out " + dir + " > " + dir +
                          ".out 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
  std::ifstream jf(dir + "/dof_scaling.json");
  ASSERT_TRUE(jf.good());
  const nlohmann::json j = nlohmann::json::parse(jf);
  ASSERT_EQ(j["rows"].size(), 20u);  // 5 scenes x 4 planners
  std::map<int, std::set<std::string>> planners_by_dofs;
  for (const auto& r : j["rows"]) {
    for (const char* key : {"scenario", "dofs", "planner", "success_rate", "time_median_s",
                            "collision_checks_median", "nodes_median"})
      EXPECT_TRUE(r.contains(key)) << key;
    EXPECT_GE(r["success_rate"].get<double>(), 0.0);
    EXPECT_LE(r["success_rate"].get<double>(), 1.0);
    EXPECT_EQ(r["runs"].get<int>(), 2);
    planners_by_dofs[r["dofs"].get<int>()].insert(r["planner"].get<std::string>());
  }
  EXPECT_EQ(planners_by_dofs.size(), 5u);
  for (int d : {3, 4, 6, 8, 10}) EXPECT_EQ(planners_by_dofs[d].size(), 4u) << d << " DOFs";
  EXPECT_TRUE(fs::exists(dir + "/dof_scaling.png"));
  EXPECT_TRUE(fs::exists(dir + "/results.md"));
  fs::remove_all(dir);
  fs::remove(dir + ".out");
}

TEST(Bench, SummaryStatistics) {
  std::vector<RunRecord> r(4);
  const double t[4] = {0.004, 0.001, 0.003, 0.002};
  for (int i = 0; i < 4; ++i) {
    r[i].time_s = 0.5 * t[i];
    r[i].time_to_walkable_s = t[i];
    r[i].solved = true;
    r[i].walkable = i != 2;
    r[i].collision_checks = 100 * (i + 1);
    r[i].nodes = 10;
    r[i].walk_steps = 10 * (i + 1);
    r[i].walk_duration_s = i + 1;
  }
  const auto s = summarize("x", r);
  EXPECT_EQ(s.runs, 4);
  EXPECT_DOUBLE_EQ(s.success_rate, 0.75);
  EXPECT_DOUBLE_EQ(s.solved_rate, 1.0);
  EXPECT_DOUBLE_EQ(s.time_median_s, 0.0025);
  EXPECT_DOUBLE_EQ(s.time_q1_s, 0.00175);
  EXPECT_DOUBLE_EQ(s.time_q3_s, 0.00325);
  EXPECT_DOUBLE_EQ(s.plan_time_median_s, 0.00125);
  EXPECT_DOUBLE_EQ(s.collision_checks_median, 250);
  // Walks: over the walkable runs (1, 2, 4) only.
  EXPECT_DOUBLE_EQ(s.walk_steps_median, 20);
  EXPECT_DOUBLE_EQ(s.walk_duration_median_s, 2.0);

  std::vector<humanoid_mldof::benchmark::SweepPoint> sweep(3);
  sweep[0].success_rate = 0.9;
  sweep[0].time_median_s = 0.001;
  sweep[1].success_rate = 1.0;
  sweep[1].time_median_s = 0.010;
  sweep[2].success_rate = 1.0;
  sweep[2].time_median_s = 0.005;
  EXPECT_EQ(humanoid_mldof::benchmark::bestSweepPoint(sweep), 2u);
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
  b = o;
  b.calibration_seed = o.base_seed;
  expectError(b, "overlap");
  b = o;
  b.sweep_ranges = {0.1, -1.0};
  expectError(b, "range");
  fs::remove_all(o.out_dir);
}
