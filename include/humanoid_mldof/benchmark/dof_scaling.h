// The DOF-scaling study behind `bench --study dof-scaling`: does planning in only the DOFs the
// situation needs (the multi-level planner) pay off as the robot's plannable DOFs grow?
//
// A ladder of cases, each a scene with a planner configuration of N plannable DOFs (the levels
// of config/planner_upper_body.yaml a case keeps: N = 3, 4, 6, 8, 10): the multi-level planner
// (multilevel-connect), the full-DOF variant (full-connect: every level's DOFs all the time), and
// OMPL's RRTConnect and QRRT on the full N-dimensional space (SE2 x R^(N-3): waist and joints),
// every planner on the same PlanningContext (map, checker, counters), the same seeds and time
// limit. Only the planning is measured (solve(); no post-processing, no walk), for every planner
// alike: success = an exact solution within the time limit, time = solve time (the limit when
// it failed), collision checks = WholeBodyChecker::isFree calls during solve (motion sub-steps
// included), nodes = tree states (OMPL: PlannerData vertices).
//
// The peers' validity and motion test are the multi-level planners' (PlanningContext::isFree and
// stepFree). QRRT's first level is SE2 with the relaxation of ompl_peers.h (free at the lowest
// waist or at the nominal posture). Their range is swept ({0.25, 0.5, 1} and OMPL's default) on
// calibration seeds disjoint from the reported ones; the reported runs use the best point
// (success, then median time) — as the main benchmark does.
//
// Outputs: DIR/dof_scaling.json {"rows": [{"scenario", "dofs", "planner", "success_rate",
// "time_median_s", "collision_checks_median", "nodes_median", "runs", "range_m"}], "machine",
// "command", ...}, DIR/dof_scaling.png (median time and checks against the DOF count, per
// planner, log scale) and, when docs_file is set, a Markdown report (table, plot, machine,
// command).
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "humanoid_mldof/planning/planner_config.h"

namespace humanoid_mldof {
namespace benchmark {

struct DofScalingCase {
  std::string scenario;             // YAML file
  std::vector<std::string> levels;  // names of the config's levels the case keeps
};

/// The ladder: narrow_gap (3 DOFs: x, y, theta), paper_table1 (4: + z), chest_beam (6: + chest,
/// head), arm_slit (8: + both arms, no chest/head), upper_body_course (10: all).
std::vector<DofScalingCase> dofScalingCases();

/// config_yaml with only the named levels (in the file's order); the joint groups no kept level
/// names drop out of the state. Throws planning::PlanningError naming an unknown level.
planning::PlannerConfig selectLevels(const std::string& config_yaml,
                                     const std::vector<std::string>& levels);

struct DofScalingOptions {
  int runs = 100;
  int calibration_runs = 5;  // per sweep point of the peers' range
  double time_limit_s = 2.0;
  std::uint32_t base_seed = 1;
  std::uint32_t calibration_seed = 1000001;
  std::vector<double> sweep_ranges = {0.25, 0.5, 1.0};  // besides OMPL's default
  std::string out_dir;                                  // required
  std::string config;  // empty: config/planner_upper_body.yaml
  std::vector<DofScalingCase> cases;  // empty: dofScalingCases()
  std::vector<std::string> planners = {"multilevel-connect", "full-connect", "ompl-rrtconnect",
                                       "ompl-qrrt"};
  std::string command;    // the command line (for the report)
  std::string docs_file;  // empty: no Markdown report
  std::string png_link;   // how the report links the PNG (empty: the PNG's path)
  std::function<void(const std::string&)> progress;  // default: stderr
};

struct DofScalingRow {
  std::string scenario;
  int dofs = 0;
  std::string planner;
  int runs = 0;
  double success_rate = 0.0;
  double time_median_s = 0.0;
  double collision_checks_median = 0.0;
  double nodes_median = 0.0;
  double range_m = 0.0;  // NaN: no range (the multi-level planners)
};

/// Runs the study; writes dof_scaling.json, dof_scaling.png and the report. Throws
/// std::runtime_error naming the file or option.
std::vector<DofScalingRow> runDofScaling(const DofScalingOptions& options);

}  // namespace benchmark
}  // namespace humanoid_mldof
