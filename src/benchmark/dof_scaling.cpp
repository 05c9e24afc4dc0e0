#include "humanoid_mldof/benchmark/dof_scaling.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <memory>
#include <sstream>
#include <stdexcept>

#include <ompl/base/MotionValidator.h>
#include <ompl/base/PlannerData.h>
#include <ompl/base/PlannerTerminationCondition.h>
#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/ScopedState.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/base/spaces/SE2StateSpace.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>
#include <yaml-cpp/yaml.h>
#include <nlohmann/json.hpp>

#include "humanoid_mldof/benchmark/bench.h"
#include "humanoid_mldof/benchmark/ompl_peers.h"
#include "humanoid_mldof/benchmark/qrrt_peer.h"
#include "humanoid_mldof/collision/map_snapshot.h"
#include "humanoid_mldof/collision/whole_body_checker.h"
#include "humanoid_mldof/common/share_directory.h"
#include "humanoid_mldof/common/statistics.h"
#include "humanoid_mldof/planning/multilevel_planner.h"
#include "humanoid_mldof/planning/planner_factory.h"
#include "humanoid_mldof/viz/canvas.h"
#include "humanoid_mldof/world/scenario.h"

namespace ob = ompl::base;
namespace og = ompl::geometric;
namespace fs = std::filesystem;

namespace humanoid_mldof {
namespace benchmark {

namespace {

using planning::GlobalState;
using planning::kDofTheta;
using planning::kDofX;
using planning::kDofY;
using planning::kNumBaseDofs;

std::string share(const std::string& rel) { return common::shareDirectory() + "/" + rel; }

// The full space of the peers: SE2 (the turn weighted so that one 10 degree input measures like
// one 0.05 m move, as in ompl_peers.h) x R^(n-3) (waist height, then the planned joints).
class FullPeers {
 public:
  explicit FullPeers(planning::PlanningContextPtr ctx) : ctx_(std::move(ctx)) {
    const int n = ctx_->dimension();
    const ob::RealVectorBounds& b = ctx_->space->getBounds();
    auto se2 = [&] {
      auto s = std::make_shared<ob::SE2StateSpace>();
      ob::RealVectorBounds xy(2);
      xy.setLow(0, b.low[kDofX]);
      xy.setHigh(0, b.high[kDofX]);
      xy.setLow(1, b.low[kDofY]);
      xy.setHigh(1, b.high[kDofY]);
      s->setBounds(xy);
      s->setSubspaceWeight(1, 0.05 / (10.0 * M_PI / 180.0));
      return s;
    };
    auto rest = std::make_shared<ob::RealVectorStateSpace>(n - 3);
    ob::RealVectorBounds rb(n - 3);
    for (int i = 3; i < n; ++i) {
      rb.setLow(i - 3, b.low[i]);
      rb.setHigh(i - 3, b.high[i]);
    }
    rest->setBounds(rb);
    auto compound = std::make_shared<ob::CompoundStateSpace>();
    compound->addSubspace(se2(), 1.0);
    compound->addSubspace(rest, 1.0);
    compound->lock();
    si_ = std::make_shared<ob::SpaceInformation>(compound);
    si_->setStateValidityChecker([this](const ob::State* s) { return ctx_->isFree(toGlobal(s)); });
    si_->setMotionValidator(std::make_shared<Motion>(si_.get(), this));
    si_->setup();
    // QRRT's first level: the base pose, free at the lowest waist or at the nominal posture.
    base_si_ = std::make_shared<ob::SpaceInformation>(se2());
    base_si_->setStateValidityChecker([this](const ob::State* s) {
      const auto* p = s->as<ob::SE2StateSpace::StateType>();
      GlobalState g = ctx_->nominalState(p->getX(), p->getY(), p->getYaw());
      if (ctx_->isFree(g)) return true;
      g[planning::kDofZ] = ctx_->config.waist_min;
      return ctx_->isFree(g);
    });
    base_si_->setup();
  }

  GlobalState toGlobal(const ob::State* s) const {
    const auto* cs = s->as<ob::CompoundState>();
    const auto* p = cs->as<ob::SE2StateSpace::StateType>(0);
    const auto* r = cs->as<ob::RealVectorStateSpace::StateType>(1);
    GlobalState g(ctx_->dimension());
    g[kDofX] = p->getX();
    g[kDofY] = p->getY();
    g[kDofTheta] = p->getYaw();
    for (int i = 3; i < ctx_->dimension(); ++i) g[i] = r->values[i - 3];
    return g;
  }
  void fromGlobal(const GlobalState& g, ob::State* s) const {
    auto* cs = s->as<ob::CompoundState>();
    auto* p = cs->as<ob::SE2StateSpace::StateType>(0);
    p->setXY(g[kDofX], g[kDofY]);
    p->setYaw(g[kDofTheta]);
    auto* r = cs->as<ob::RealVectorStateSpace::StateType>(1);
    for (int i = 3; i < ctx_->dimension(); ++i) r->values[i - 3] = g[i];
  }

  ob::ProblemDefinitionPtr problem(const GlobalState& start, const GlobalState& goal) const {
    auto pdef = std::make_shared<ob::ProblemDefinition>(si_);
    ob::ScopedState<> s(si_->getStateSpace()), g(si_->getStateSpace());
    fromGlobal(start, s.get());
    fromGlobal(goal, g.get());
    pdef->addStartState(s);
    const planning::Metric& m = ctx_->space->metric();
    auto goal_region = std::make_shared<NearEnoughGoal>(
        si_, [this, goal, m](const ob::State* st) { return m.distance(toGlobal(st), goal); });
    goal_region->setState(g);
    goal_region->setThreshold(ctx_->config.near_enough);
    pdef->setGoal(goal_region);
    return pdef;
  }

  ob::PlannerPtr make(const std::string& name, double range) const {
    if (name == "ompl-rrtconnect") {
      auto p = std::make_shared<og::RRTConnect>(si_);
      if (range > 0) p->setRange(range);
      return p;
    }
    if (name == "ompl-qrrt") {
      std::vector<ob::SpaceInformationPtr> levels{base_si_, si_};
      return std::make_shared<QrrtPeer>(levels, range);
    }
    throw std::runtime_error("dof-scaling: unknown peer planner '" + name + "'");
  }

 private:
  // The multi-level planners' step test: the end state free, then PlanningContext::stepFree.
  class Motion : public ob::MotionValidator {
   public:
    Motion(ob::SpaceInformation* si, const FullPeers* peers) : ob::MotionValidator(si), p_(peers) {}
    bool checkMotion(const ob::State* s1, const ob::State* s2) const override {
      const GlobalState a = p_->toGlobal(s1), b = p_->toGlobal(s2);
      const bool ok = p_->ctx_->isFree(b) && p_->ctx_->stepFree(a, b);
      (ok ? valid_ : invalid_)++;
      return ok;
    }
    bool checkMotion(const ob::State* s1, const ob::State* s2,
                     std::pair<ob::State*, double>& last_valid) const override {
      const bool ok = checkMotion(s1, s2);
      if (!ok) {
        if (last_valid.first) si_->copyState(last_valid.first, s1);
        last_valid.second = 0.0;
      }
      return ok;
    }

   private:
    const FullPeers* p_;
  };

  planning::PlanningContextPtr ctx_;
  ob::SpaceInformationPtr si_, base_si_;
};

struct Run {
  bool solved = false;
  double time_s = 0.0;
  double checks = 0.0;
  double nodes = 0.0;
};

struct Case {
  std::string name;
  world::Scenario scenario;
  planning::PlanningContextPtr ctx;
  std::unique_ptr<FullPeers> peers;
  GlobalState start, goal;
};

// Set up and solve within `limit`: time (the limit when unsolved), success, collision checks.
Run timedSolve(ob::Planner& p, Case& c, double limit) {
  p.setup();
  const std::uint64_t c0 = c.ctx->checker->collisionChecks();
  const auto t0 = std::chrono::steady_clock::now();
  const ob::PlannerStatus st = p.solve(ob::timedPlannerTerminationCondition(limit));
  Run r;
  r.time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  r.solved = st == ob::PlannerStatus::EXACT_SOLUTION;
  if (!r.solved) r.time_s = limit;
  r.checks = static_cast<double>(c.ctx->checker->collisionChecks() - c0);
  return r;
}

Run runOurs(Case& c, const std::string& planner, std::uint32_t seed, double limit) {
  auto p = planning::makePlanner(planner, c.ctx, seed);
  auto pdef = std::make_shared<ob::ProblemDefinition>(c.ctx->si);
  ob::ScopedState<> s(c.ctx->si->getStateSpace()), g(c.ctx->si->getStateSpace());
  c.ctx->space->fromGlobal(c.start, s.get());
  c.ctx->space->fromGlobal(c.goal, g.get());
  pdef->setStartAndGoalStates(s, g, c.ctx->config.near_enough);
  p->setProblemDefinition(pdef);
  Run r = timedSolve(*p, c, limit);
  r.nodes = static_cast<double>((p->startTree() ? p->startTree()->size() : 0) +
                                (p->goalTree() ? p->goalTree()->size() : 0));
  return r;
}

Run runPeer(Case& c, const std::string& planner, double range, std::uint32_t seed, double limit) {
  const ompl::msg::LogLevel level = ompl::msg::getLogLevel();
  ompl::msg::setLogLevel(ompl::msg::LOG_NONE);  // seeds drawn before: OMPL's warning
  ompl::RNG::setSeed(seed);
  ob::PlannerPtr p = c.peers->make(planner, range);
  p->setProblemDefinition(c.peers->problem(c.start, c.goal));
  Run r = timedSolve(*p, c, limit);
  ob::PlannerData data(p->getSpaceInformation());
  p->getPlannerData(data);
  r.nodes = data.numVertices();
  ompl::msg::setLogLevel(level);
  return r;
}

struct Summary {
  int runs = 0;
  double success = 0, time = 0, checks = 0, nodes = 0;
};

Summary summarizeRuns(const std::vector<Run>& runs) {
  Summary s;
  s.runs = static_cast<int>(runs.size());
  std::vector<double> t, c, n;
  int ok = 0;
  for (const Run& r : runs) {
    ok += r.solved;
    t.push_back(r.time_s);
    c.push_back(r.checks);
    n.push_back(r.nodes);
  }
  if (runs.empty()) return s;
  s.success = static_cast<double>(ok) / runs.size();
  s.time = common::quantile(t, 0.5);
  s.checks = common::quantile(c, 0.5);
  s.nodes = common::quantile(n, 0.5);
  return s;
}

void writePlot(const std::vector<DofScalingRow>& rows, const std::vector<std::string>& planners,
               const std::string& path) {
  viz::Canvas canvas(1400, 600);
  canvas.setTitle("DOF scaling: median planning time and collision checks against plannable DOFs");
  std::vector<viz::Panel*> panels = canvas.grid(1, 2);
  panels[0]->setTitle("median time to a solution [s] (failures count as the time limit)");
  panels[1]->setTitle("median collision checks");
  for (viz::Panel* p : panels) {
    p->setXLabel("plannable DOFs");
    p->setLogY();
  }
  panels[0]->setYLabel("s");
  panels[1]->setYLabel("checks");
  for (std::size_t k = 0; k < planners.size(); ++k) {
    viz::Points2 t, c;
    for (const DofScalingRow& r : rows) {
      if (r.planner != planners[k]) continue;
      t.emplace_back(r.dofs, std::max(r.time_median_s, 1e-6));
      c.emplace_back(r.dofs, std::max(r.collision_checks_median, 1.0));
    }
    const viz::Color color = viz::palette(static_cast<int>(k));
    panels[0]->polyline(t, color, 2.0);
    panels[0]->points(t, color, 4.0);
    panels[1]->polyline(c, color, 2.0);
    panels[1]->points(c, color, 4.0);
    panels[0]->legend(planners[k], color, viz::Marker::Line);
  }
  canvas.save(path);
}

std::string fmt(const char* f, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, v);
  return buf;
}

}  // namespace

std::vector<DofScalingCase> dofScalingCases() {
  const std::string s = share("config/scenarios/");
  return {
      {s + "narrow_gap.yaml", {"xytheta"}},
      {s + "paper_table1.yaml", {"xytheta", "xyztheta"}},
      {s + "upper_body/chest_beam.yaml", {"xytheta", "xyztheta", "chest", "head"}},
      {s + "upper_body/arm_slit.yaml", {"xytheta", "xyztheta", "left_arm", "right_arm"}},
      {s + "upper_body/upper_body_course.yaml",
       {"xytheta", "xyztheta", "chest", "head", "left_arm", "right_arm"}},
  };
}

planning::PlannerConfig selectLevels(const std::string& config_yaml,
                                     const std::vector<std::string>& levels) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(config_yaml);
  } catch (const std::exception& e) {
    throw planning::PlanningError(config_yaml + ": " + e.what());
  }
  YAML::Node kept(YAML::NodeType::Sequence);
  std::vector<std::string> found;
  for (const auto& l : root["levels"]) {
    const std::string name = l["name"].as<std::string>();
    if (std::find(levels.begin(), levels.end(), name) == levels.end()) continue;
    kept.push_back(l);
    found.push_back(name);
  }
  for (const std::string& n : levels)
    if (std::find(found.begin(), found.end(), n) == found.end())
      throw planning::PlanningError(config_yaml + ": levels: no level named '" + n + "'");
  root["levels"] = kept;
  YAML::Emitter out;
  out << root;
  std::string label = config_yaml + " [levels";
  for (const std::string& n : levels) label += " " + n;
  return planning::parsePlannerConfig(out.c_str(), label + "]");
}

std::vector<DofScalingRow> runDofScaling(const DofScalingOptions& o) {
  if (o.out_dir.empty()) throw std::runtime_error("dof-scaling: no output directory (--out)");
  if (o.runs < 1) throw std::runtime_error("dof-scaling: runs must be >= 1");
  auto progress = o.progress ? o.progress : [](const std::string& s) {
    std::fprintf(stderr, "%s\n", s.c_str());
  };
  fs::create_directories(o.out_dir);
  const std::string config = o.config.empty() ? share("config/planner_upper_body.yaml") : o.config;
  const std::vector<DofScalingCase> cases = o.cases.empty() ? dofScalingCases() : o.cases;
  const std::string machine = benchMachineDescription();
  model::RobotModelConstPtr robot = model::RobotModel::loadDefault();
  std::vector<DofScalingRow> rows;
  for (const DofScalingCase& dc : cases) {
    Case c;
    c.scenario = world::loadScenario(dc.scenario);
    c.name = c.scenario.name;
    const planning::PlannerConfig cfg = selectLevels(config, dc.levels);
    auto map =
        collision::MapSnapshot::create(world::buildOctree(c.scenario), {c.scenario.floor_band});
    c.ctx = planning::makePlanningContext(robot, map, cfg, c.scenario.bounds);
    c.start = c.ctx->nominalState(c.scenario.start.x, c.scenario.start.y, c.scenario.start.theta);
    c.goal = c.ctx->nominalState(c.scenario.goal.x, c.scenario.goal.y, c.scenario.goal.theta);
    if (!c.ctx->isFree(c.start) || !c.ctx->isFree(c.goal))
      throw std::runtime_error(dc.scenario + ": start or goal in collision");
    c.peers = std::make_unique<FullPeers>(c.ctx);
    // x^G always holds z; it is plannable only when some level plans it.
    bool plans_z = false;
    for (const auto& lv : cfg.levels)
      for (int d : lv.dof_indices) plans_z = plans_z || d == planning::kDofZ;
    const int plannable = c.ctx->dimension() - (plans_z ? 0 : 1);
    for (const std::string& planner : o.planners) {
      const bool peer = planner.rfind("ompl-", 0) == 0;
      double range = std::numeric_limits<double>::quiet_NaN();
      if (peer) {
        // The range sweep on calibration seeds: success, then median time.
        std::vector<double> ranges = o.sweep_ranges;
        ranges.push_back(0.0);  // OMPL's default
        double best_s = -1, best_t = 0;
        for (double rg : ranges) {
          std::vector<Run> cal;
          for (int k = 0; k < o.calibration_runs; ++k)
            cal.push_back(runPeer(c, planner, rg, o.calibration_seed + k, o.time_limit_s));
          const Summary s = summarizeRuns(cal);
          progress("dof-scaling: " + c.name + " " + planner + " range " +
                   (rg > 0 ? fmt("%.2f", rg) : std::string("default")) + ": success " +
                   fmt("%.0f%%", 100 * s.success) + ", median " + fmt("%.3f s", s.time));
          if (s.success > best_s || (s.success == best_s && s.time < best_t)) {
            best_s = s.success;
            best_t = s.time;
            range = rg;
          }
        }
      }
      std::vector<Run> runs;
      for (int k = 0; k < o.runs; ++k) {
        const std::uint32_t seed = o.base_seed + k;
        runs.push_back(peer ? runPeer(c, planner, range, seed, o.time_limit_s)
                            : runOurs(c, planner, seed, o.time_limit_s));
      }
      const Summary s = summarizeRuns(runs);
      DofScalingRow row;
      row.scenario = c.name;
      row.dofs = plannable;
      row.planner = planner;
      row.runs = s.runs;
      row.success_rate = s.success;
      row.time_median_s = s.time;
      row.collision_checks_median = s.checks;
      row.nodes_median = s.nodes;
      row.range_m = range;
      rows.push_back(row);
      progress("dof-scaling: " + c.name + " (" + std::to_string(plannable) + " DOFs) " + planner +
               ": success " + fmt("%.0f%%", 100 * s.success) + ", median " + fmt("%.4f s", s.time) +
               ", checks " + fmt("%.0f", s.checks) + ", nodes " + fmt("%.0f", s.nodes));
    }
  }
  // JSON
  nlohmann::json j;
  j["rows"] = nlohmann::json::array();
  for (const DofScalingRow& r : rows) {
    nlohmann::json e = {{"scenario", r.scenario},
                        {"dofs", r.dofs},
                        {"planner", r.planner},
                        {"success_rate", r.success_rate},
                        {"time_median_s", r.time_median_s},
                        {"collision_checks_median", r.collision_checks_median},
                        {"nodes_median", r.nodes_median},
                        {"runs", r.runs}};
    e["range_m"] = std::isnan(r.range_m)
                       ? nlohmann::json(nullptr)
                       : (r.range_m > 0 ? nlohmann::json(r.range_m) : nlohmann::json("default"));
    j["rows"].push_back(e);
  }
  j["time_limit_s"] = o.time_limit_s;
  j["machine"] = machine;
  j["command"] = o.command;
  j["config"] = config;
  {
    std::ofstream out(fs::path(o.out_dir) / "dof_scaling.json");
    out << j.dump(2) << "\n";
    if (!out) throw std::runtime_error(o.out_dir + "/dof_scaling.json: cannot write");
  }
  const std::string png = (fs::path(o.out_dir) / "dof_scaling.png").string();
  writePlot(rows, o.planners, png);
  if (!o.docs_file.empty()) {
    std::ostringstream md;
    md << "# Does multi-level DOF planning pay off as the DOFs grow?\n\n"
       << "Produced by `" << o.command << "` (" << o.runs << " seeds per planner and scene, time "
       << "limit " << o.time_limit_s << " s; peers' range swept on " << o.calibration_runs
       << " calibration seeds per point).\n\n- machine: " << machine << "\n- config: levels of "
       << "`config/planner_upper_body.yaml`, per scene the ones listed in "
       << "`benchmark::dofScalingCases()`\n\n"
       << "| scene | DOFs | planner | success | median time [ms] | median checks | median nodes "
          "| range |\n|---|---|---|---|---|---|---|---|\n";
    for (const DofScalingRow& r : rows)
      md << "| " << r.scenario << " | " << r.dofs << " | " << r.planner << " | "
         << fmt("%.0f%%", 100 * r.success_rate) << " | " << fmt("%.2f", 1000 * r.time_median_s)
         << " | " << fmt("%.0f", r.collision_checks_median) << " | " << fmt("%.0f", r.nodes_median)
         << " | "
         << (std::isnan(r.range_m) ? std::string("-")
             : r.range_m > 0       ? fmt("%.2f", r.range_m)
                                   : std::string("default"))
         << " |\n";
    // Ratios full-DOF / multilevel at each scene.
    md << "\n| scene | DOFs | full-connect / multilevel-connect: checks | time | success "
          "(ml, full) |\n|---|---|---|---|---|\n";
    for (const DofScalingRow& a : rows) {
      if (a.planner != "multilevel-connect") continue;
      for (const DofScalingRow& b : rows) {
        if (b.planner != "full-connect" || b.scenario != a.scenario) continue;
        md << "| " << a.scenario << " | " << a.dofs << " | "
           << fmt("%.2f", b.collision_checks_median / std::max(1.0, a.collision_checks_median))
           << " | " << fmt("%.2f", b.time_median_s / std::max(1e-9, a.time_median_s)) << " | "
           << fmt("%.0f%%", 100 * a.success_rate) << ", " << fmt("%.0f%%", 100 * b.success_rate)
           << " |\n";
      }
    }
    std::string link = o.png_link;
    if (link.empty()) {
      std::error_code ec;
      const fs::path rel =
          fs::relative(fs::absolute(png), fs::absolute(fs::path(o.docs_file)).parent_path(), ec);
      link = ec ? png : rel.string();
    }
    md << "\n![time and checks against DOFs](" << link << ")\n";
    std::ofstream out(o.docs_file);
    out << md.str();
    if (!out) throw std::runtime_error(o.docs_file + ": cannot write");
  }
  return rows;
}

}  // namespace benchmark
}  // namespace humanoid_mldof
