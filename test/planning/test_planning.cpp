// Tests of the multi-level DOF planner: metric, config, Fig. 5 functions (through a subclass, as
// they are protected), OMPL conventions (declared parameters, problem errors by type), the four
// variants on every shipped scenario, the level rule on the trees, determinism, bad input.
#include <gtest/gtest.h>

#include <dirent.h>
#include <chrono>
#include <cmath>
#include <fstream>
#include <map>
#include <sstream>
#include <tuple>

#include <octomap/OcTree.h>
#include <ompl/base/PlannerData.h>
#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/ScopedState.h>
#include <ompl/base/goals/GoalSpace.h>
#include <ompl/util/RandomNumbers.h>

#include "humanoid_mldof/collision/map_snapshot.h"
#include "humanoid_mldof/collision/whole_body_checker.h"
#include "humanoid_mldof/common/share_directory.h"
#include "humanoid_mldof/common/step_limits.h"
#include "humanoid_mldof/planning/multilevel_rrt.h"
#include "humanoid_mldof/planning/multilevel_rrt_connect.h"
#include "humanoid_mldof/planning/plan.h"
#include "humanoid_mldof/planning/planner_factory.h"
#include "humanoid_mldof/planning/short_walk.h"
#include "humanoid_mldof/world/scenario.h"

using namespace humanoid_mldof;
using namespace humanoid_mldof::planning;

namespace {

const double kDeg = M_PI / 180.0;

// A planner with the paper's functions (protected, as in OMPL's planners) opened for the tests.
template <class P>
class Testable : public P {
 public:
  using P::applyInput;
  using P::connect;
  using P::convertState;
  using P::extendFrom;
  using P::genState;
  using P::getInputs;
  using P::globalState;
  using P::nearEnough;
  using P::P;
  using typename P::ExtendResult;
};

template <class P>
std::shared_ptr<Testable<P>> testable(const PlanningContextPtr& ctx) {
  auto p = std::make_shared<Testable<P>>(ctx->si, ctx);
  p->setSeed(1);
  return p;
}

model::RobotModelConstPtr robot() {
  static model::RobotModelConstPtr r = model::RobotModel::loadDefault();
  return r;
}

PlannerConfig defaultConfig() {
  static PlannerConfig c = loadPlannerConfig(defaultPlannerConfigPath());
  return c;
}

// The paper's configuration exactly (the default adds free-space inputs).
PlannerConfig tableOneConfig() {
  static PlannerConfig c =
      loadPlannerConfig(common::shareDirectory() + "/config/planner_table1.yaml");
  return c;
}

std::string scenarioDir() { return common::shareDirectory() + "/config/scenarios"; }

std::vector<std::string> scenarioFiles() {
  std::vector<std::string> files;
  if (DIR* d = opendir(scenarioDir().c_str())) {
    while (dirent* e = readdir(d)) {
      const std::string n = e->d_name;
      if (n.size() > 5 && n.substr(n.size() - 5) == ".yaml")
        files.push_back(scenarioDir() + "/" + n);
    }
    closedir(d);
  }
  std::sort(files.begin(), files.end());
  return files;
}

// Scenario + map, built once per file.
struct Scene {
  world::Scenario scenario;
  collision::MapSnapshotConstPtr map;
};
const Scene& scene(const std::string& file) {
  static std::map<std::string, Scene> cache;
  auto it = cache.find(file);
  if (it != cache.end()) return it->second;
  Scene s;
  s.scenario = world::loadScenario(file);
  s.map = collision::MapSnapshot::create(world::buildOctree(s.scenario));
  return cache.emplace(file, s).first->second;
}

// A simple in-code scene: one box obstacle list on bounds ±3 × ±2.
Scene makeScene(const std::vector<world::Box>& boxes, world::Pose2D start, world::Pose2D goal) {
  Scene s;
  s.scenario.name = "test_scene";
  s.scenario.bounds = {-3.0, 3.0, -2.0, 2.0};
  s.scenario.resolution = 0.05;
  s.scenario.start = start;
  s.scenario.goal = goal;
  s.scenario.obstacles = boxes;
  s.map = collision::MapSnapshot::create(world::buildOctree(s.scenario));
  return s;
}

world::Box box(double sx, double sy, double sz, double cx, double cy, double cz) {
  world::Box b;
  b.size = {sx, sy, sz};
  b.center = {cx, cy, cz};
  return b;
}

PlanningContextPtr contextFor(const Scene& s, const PlannerConfig& c = defaultConfig()) {
  return makePlanningContext(robot(), s.map, c, s.scenario.bounds);
}

PlanRequest request(const Scene& s, const std::string& planner, std::uint32_t seed,
                    double time_limit = 10.0) {
  PlanRequest r;
  r.scenario = s.scenario;
  r.map = s.map;
  r.robot = robot();
  r.config = defaultConfig();
  r.planner = planner;
  r.seed = seed;
  r.time_limit_s = time_limit;
  return r;
}

GlobalState toGlobal(const PathState& p) {
  GlobalState g = {p.x, p.y, p.theta, p.z};
  g.insert(g.end(), p.joints.begin(), p.joints.end());
  return g;
}

// Every state free and in bounds/waist range, every motion free at a fine interpolation
// (1 cm, 2°), and the end NEAR_ENOUGH to the goal.
void expectValidPath(const Scene& s, const PlanResult& r) {
  ASSERT_TRUE(r.solved) << r.error;
  ASSERT_GE(r.path.size(), 2u);
  PlanningContextPtr ctx = contextFor(s);
  const Metric& m = ctx->space->metric();
  const GlobalState start =
      ctx->nominalState(s.scenario.start.x, s.scenario.start.y, s.scenario.start.theta);
  const GlobalState goal =
      ctx->nominalState(s.scenario.goal.x, s.scenario.goal.y, s.scenario.goal.theta);
  EXPECT_LT(m.distance(toGlobal(r.path.front()), start), 1e-9);
  EXPECT_LE(m.distance(toGlobal(r.path.back()), goal), ctx->config.near_enough + 1e-9);
  // Each edge as the walker executes it: a move along its constant-curvature arc, checked with
  // the kind that covers it right after the move before it (a foot may still stand where that
  // one put it) over its first sub-moves and its own kind beyond (planning::walkLegFree); a
  // standing change (waist, joints) stops the walk and is of the waist kind.
  namespace hcol = humanoid_mldof::collision;
  hcol::MotionKind previous = hcol::MotionKind::Waist;
  for (std::size_t i = 0; i < r.path.size(); ++i) {
    const GlobalState a = toGlobal(r.path[i]);
    ASSERT_TRUE(ctx->inBounds(a)) << "state " << i;
    EXPECT_GE(a[kDofZ], ctx->config.waist_min - 1e-9);
    EXPECT_LE(a[kDofZ], ctx->config.waist_max + 1e-9);
    if (i == 0) continue;
    const GlobalState b = toGlobal(r.path[i - 1]);
    const double trans = std::hypot(a[0] - b[0], a[1] - b[1]);
    const double rot = std::fabs(wrapAngle(a[2] - b[2]));
    double other = 0.0;  // waist and joints
    for (std::size_t d = kDofZ; d < a.size(); ++d) other = std::max(other, std::fabs(a[d] - b[d]));
    const bool move = trans > 1e-9 || rot > 1e-9;
    hcol::MotionKind kind = hcol::MotionKind::Waist, beyond = kind;
    double transition = 1.0;  // the fraction of the move checked with `kind`, `beyond` after it
    if (move) {
      const hcol::MotionKind own = PlanningContext::moveKind(b, a);
      kind = hcol::combine(previous, own);
      beyond = hcol::kindAfterTransition(previous, own);
      const double c = std::cos(b[2]), sn = std::sin(b[2]);
      const double ex = a[0] - b[0], ey = a[1] - b[1];
      transition = hcol::transitionFraction(c * ex + sn * ey, -sn * ex + c * ey,
                                            wrapAngle(a[2] - b[2]), ShortWalkLimits());
      previous = own;
    } else {
      previous = hcol::MotionKind::Waist;
    }
    // A move that also changes the joints is no walker motion: the straight interpolation. A
    // move that changes the waist alone is a ramp: its arc at heights every 5 mm between.
    double joints = 0.0;
    for (std::size_t d = kDofZ + 1; d < a.size(); ++d)
      joints = std::max(joints, std::fabs(a[d] - b[d]));
    const bool arc = move && joints < 1e-9;
    const double dz = a[kDofZ] - b[kDofZ];
    const int heights = arc ? static_cast<int>(std::ceil(std::fabs(dz) / 0.005)) : 0;
    // Finer than the planners' own motion checks (1 cm / 1 deg, config/planner.yaml).
    const int n = static_cast<int>(
        std::ceil(std::max({trans / 0.004, rot / (0.4 * kDeg), other / 0.004, 1.0})));
    for (int k = 0; k <= n; ++k) {
      const double t = static_cast<double>(k) / n;
      GlobalState x = b;
      if (arc) {
        x = arcState(b, a, t);
        for (int h = 0; h <= heights && heights > 0; ++h) {
          GlobalState xh = x;
          xh[kDofZ] = b[kDofZ] + dz * h / heights;
          ASSERT_TRUE(ctx->isFree(xh, 0.0, t > transition ? beyond : kind))
              << "ramp " << i - 1 << "->" << i << " collides at t=" << t << ", z=" << xh[kDofZ];
        }
      } else {
        for (std::size_t d = 0; d < x.size(); ++d) x[d] = b[d] + (a[d] - b[d]) * t;
        x[kDofTheta] = wrapAngle(b[2] + wrapAngle(a[2] - b[2]) * t);
      }
      ASSERT_TRUE(ctx->isFree(x, 0.0, arc && t > transition ? beyond : kind))
          << "motion " << i - 1 << "->" << i << " (" << hcol::toString(kind)
          << ") collides at t=" << t;
    }
  }
}

}  // namespace

// --- metric -----------------------------------------------------------------------------------

TEST(Metric, QuaternionTermAndWeights) {
  const Metric m{400.0, 2.0, 1.0};
  const GlobalState a = {0, 0, 0, 0.6};
  GlobalState b = a;
  b[kDofTheta] = 10 * kDeg;
  // Yaw quaternions (cos θ/2, 0, 0, sin θ/2): Σ Δq² = (1 − cos 5°)² + sin² 5° = 2 − 2 cos 5°.
  const double dq2 = std::pow(1 - std::cos(5 * kDeg), 2) + std::pow(std::sin(5 * kDeg), 2);
  EXPECT_NEAR(m.distance(a, b), std::sqrt(2.0 * dq2), 1e-12);
  b = a;
  b[kDofZ] += 0.05;
  EXPECT_NEAR(m.distance(a, b), std::sqrt(400.0) * 0.05, 1e-12);
  b = a;
  b[kDofX] = 0.3;
  b[kDofY] = -0.4;
  EXPECT_NEAR(m.distance(a, b), 0.5, 1e-12);
  // Half a turn is the largest orientation distance: |Δq|² = 2.
  b = a;
  b[kDofTheta] = M_PI;
  EXPECT_NEAR(m.distance(a, b), 2.0, 1e-12);
}

TEST(Metric, ThetaWrapsAround) {
  const Metric m{400.0, 2.0, 1.0};
  const GlobalState a = {1, 2, 179 * kDeg, 0.5}, b = {1, 2, -179 * kDeg, 0.5};
  const GlobalState c = {1, 2, 1 * kDeg, 0.5}, d = {1, 2, -1 * kDeg, 0.5};
  EXPECT_NEAR(m.distance(a, b), m.distance(c, d), 1e-12);
  EXPECT_LT(m.distance(a, b), 0.05);
  EXPECT_NEAR(wrapAngle(3 * M_PI / 2), -M_PI / 2, 1e-12);
  EXPECT_NEAR(wrapAngle(-M_PI), M_PI, 1e-12);
}

TEST(Metric, StateSpaceUsesIt) {
  const Scene s = makeScene({}, {0, 0, 0}, {1, 0, 0});
  PlanningContextPtr ctx = contextFor(s);
  ompl::base::ScopedState<> a(ctx->space), b(ctx->space), c(ctx->space);
  ctx->space->fromGlobal({0, 0, 170 * kDeg, 0.5}, a.get());
  ctx->space->fromGlobal({1, 0, -170 * kDeg, 0.55}, b.get());
  EXPECT_NEAR(
      ctx->space->distance(a.get(), b.get()),
      ctx->space->metric().distance(ctx->space->toGlobal(a.get()), ctx->space->toGlobal(b.get())),
      1e-12);
  // Interpolation takes the short way round through ±180°.
  ctx->space->interpolate(a.get(), b.get(), 0.5, c.get());
  EXPECT_NEAR(std::fabs(c[kDofTheta]), M_PI, 1e-9);
  EXPECT_NEAR(c[kDofZ], 0.525, 1e-12);
}

// --- config -----------------------------------------------------------------------------------

TEST(Config, TableOneDefaults) {
  const PlannerConfig c = tableOneConfig();
  ASSERT_EQ(c.levels.size(), 2u);
  EXPECT_EQ(c.levels[0].trigger, "");
  EXPECT_EQ(c.levels[1].trigger, "head");
  EXPECT_EQ(c.levels[0].dof_indices, (std::vector<int>{kDofX, kDofY, kDofTheta}));
  EXPECT_EQ(c.levels[1].dof_indices, (std::vector<int>{kDofX, kDofY, kDofZ, kDofTheta}));
  ASSERT_EQ(c.levels[0].inputs.size(), 5u);
  ASSERT_EQ(c.levels[1].inputs.size(), 7u);
  EXPECT_EQ(c.levels[0].inputs[0], (std::vector<double>{0.05, 0, 0}));
  EXPECT_NEAR(c.levels[0].inputs[3][2], 10 * kDeg, 1e-12);  // degrees in the YAML
  EXPECT_NEAR(c.levels[0].inputs[4][2], -10 * kDeg, 1e-12);
  EXPECT_EQ(c.levels[1].inputs[3], (std::vector<double>{0, 0, 0.05, 0}));  // the z reading
  EXPECT_EQ(c.levels[1].inputs[4], (std::vector<double>{0, 0, -0.05, 0}));
  EXPECT_DOUBLE_EQ(c.w_z, 400.0);
  EXPECT_DOUBLE_EQ(c.w_q, 2.0);
  EXPECT_DOUBLE_EQ(c.preview_distance, 0.2);
  EXPECT_DOUBLE_EQ(c.waist_min, 0.39);  // Table I says 0.33; the legs walk from 0.383 m
  EXPECT_DOUBLE_EQ(c.waist_max, 0.67);
  EXPECT_TRUE(c.joint_groups.empty());  // torso is defined but no level uses it
  EXPECT_EQ(numGlobalDofs(c), 4);
  EXPECT_FALSE(c.levels[0].freeSpaceOnly(4));
  EXPECT_FALSE(c.levels[1].freeSpaceOnly(6));
}

TEST(Config, DefaultIsTableOnePlusFreeSpaceInputs) {
  const PlannerConfig t = tableOneConfig(), c = defaultConfig();
  ASSERT_EQ(c.levels.size(), t.levels.size());
  // Table I's inputs first, unchanged; the free-space inputs after them, on the base level only.
  ASSERT_EQ(c.levels[0].free_space_begin, t.levels[0].inputs.size());
  ASSERT_GT(c.levels[0].inputs.size(), t.levels[0].inputs.size());
  for (std::size_t i = 0; i < t.levels[0].inputs.size(); ++i) {
    EXPECT_EQ(c.levels[0].inputs[i], t.levels[0].inputs[i]);
    EXPECT_FALSE(c.levels[0].freeSpaceOnly(i));
  }
  EXPECT_TRUE(c.levels[0].freeSpaceOnly(t.levels[0].inputs.size()));
  // Tried near obstacles too (checked there like a Table I input); Table I has none.
  EXPECT_TRUE(c.free_space_inputs_near_obstacles);
  EXPECT_FALSE(t.free_space_inputs_near_obstacles);
  EXPECT_EQ(c.levels[1].inputs, t.levels[1].inputs);
  EXPECT_FALSE(c.levels[1].freeSpaceOnly(c.levels[1].inputs.size() - 1));
  // Degrees in the YAML here too, and the key of a bad free-space input is named.
  EXPECT_NEAR(c.levels[0].inputs.back()[2], -45 * kDeg, 1e-12);
}

namespace {
std::string configText() {
  std::ifstream in(defaultPlannerConfigPath());
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}
std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const auto p = text.find(from);
  EXPECT_NE(p, std::string::npos) << from;
  if (p != std::string::npos) text.replace(p, from.size(), to);
  return text;
}
void expectConfigError(const std::string& text, const std::string& needle) {
  try {
    parsePlannerConfig(text, "bad.yaml");
    ADD_FAILURE() << "no error, expected one naming '" << needle << "'";
  } catch (const PlanningError& e) {
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("bad.yaml"), std::string::npos) << e.what();
  }
}
}  // namespace

TEST(Config, BadInputNamesTheKey) {
  const std::string t = configText();
  expectConfigError(replaced(t, "  w_z: 400.0\n", ""), "metric.w_z: missing");
  expectConfigError(replaced(t, "preview_distance: 0.2", "preview_distanse: 0.2"),
                    "preview_distanse: unknown key");
  expectConfigError(replaced(t, "dofs: [x, y, z, theta]", "dofs: [x, y, w, theta]"),
                    "levels[1].dofs[2]: unknown DOF 'w'");
  expectConfigError(replaced(t, "      - [0.05, 0.0, 0.0]\n", "      - [0.05, 0.0]\n"),
                    "levels[0].inputs[0]: expected 3 numbers");
  expectConfigError(replaced(t, "      - [0.6, 0.0, 0.0]\n", "      - [0.6, 0.0]\n"),
                    "levels[0].free_space_inputs[1]: expected 3 numbers");
  expectConfigError(replaced(t, "trigger: head", "trigger: foot"), "levels[1].trigger");
  expectConfigError(replaced(t, "w_q: 2.0", "w_q: -2.0"), "metric.w_q: must be > 0");
  expectConfigError(replaced(t, "  max: 0.67", "  max: 0.2"), "waist_height");
  expectConfigError(replaced(t, "w_q: 2.0", "w_q: two"), "metric.w_q: expected a number");
  expectConfigError(replaced(t, "path_skeleton: both", "path_skeleton: maybe"),
                    "path_skeleton: expected true, false or both, got 'maybe'");
  // path_skeleton is read (both in the packaged file: the shortest walks), false and true too.
  using PathSkeleton = PlannerConfig::PathSkeleton;
  EXPECT_EQ(parsePlannerConfig(t, "t.yaml").path_skeleton, PathSkeleton::Both);
  EXPECT_EQ(parsePlannerConfig(replaced(t, "path_skeleton: both", "path_skeleton: true"), "t.yaml")
                .path_skeleton,
            PathSkeleton::Only);
  EXPECT_EQ(parsePlannerConfig(replaced(t, "path_skeleton: both", "path_skeleton: false"), "t.yaml")
                .path_skeleton,
            PathSkeleton::Off);
  // An empty input set.
  std::string empty =
      t.substr(0, t.find("    inputs:               # Table I inputs (x, y, theta)"));
  empty += "    inputs: []\n" + t.substr(t.find("  - name: xyztheta"));
  expectConfigError(empty, "levels[0].inputs: empty input set");
  EXPECT_THROW(loadPlannerConfig("/nonexistent/planner.yaml"), PlanningError);
}

TEST(Config, StepLimitsComeFromWalkingYaml) {
  // The leg envelope covers the steps config/walking.yaml allows, and follows an edited value.
  PlannerConfig c = defaultConfig();
  const humanoid_mldof::common::StepLimits file = humanoid_mldof::common::loadStepLimits();
  EXPECT_EQ(c.step_limits.max_forward, file.max_forward);
  EXPECT_EQ(c.step_limits.max_turn, file.max_turn);
  EXPECT_EQ(c.step_limits.swing_height, file.swing_height);
  const Scene s = makeScene({}, {0, 0, 0}, {1, 0, 0});
  c.step_limits.max_forward = 0.2;
  const PlanningContextPtr ctx = makePlanningContext(robot(), s.map, c, s.scenario.bounds);
  EXPECT_EQ(ctx->checker->options().step_limits.max_forward, 0.2);
  EXPECT_EQ(ctx->checker->options().step_limits.max_backward, file.max_backward);
}

TEST(Config, JointGroupLevelIsConfiguration) {
  // A third level controlling the torso, triggered by the torso preview: no code change.
  const std::string t = configText() +
                        "  - name: torso\n    trigger: torso\n"
                        "    dofs: [x, y, z, theta, torso]\n"
                        "    inputs:\n      - [0, 0, 0, 0, 0, 5]\n      - [0, 0, 0, 0, 5, 0]\n";
  const PlannerConfig c = parsePlannerConfig(t, "torso.yaml");
  ASSERT_EQ(c.levels.size(), 3u);
  ASSERT_EQ(c.joint_groups.size(), 1u);
  EXPECT_EQ(numGlobalDofs(c), 6);
  EXPECT_EQ(c.levels[2].dof_indices, (std::vector<int>{0, 1, 3, 2, 4, 5}));
  EXPECT_NEAR(c.levels[2].inputs[0][5], 5 * kDeg, 1e-12);
  const Scene s = makeScene({}, {0, 0, 0}, {1, 0, 0});
  PlanningContextPtr ctx = makePlanningContext(robot(), s.map, c, s.scenario.bounds);
  EXPECT_EQ(ctx->dimension(), 6);
  const model::BodyState b = ctx->toBodyState(ctx->nominalState(0, 0, 0));
  ASSERT_EQ(b.joint_overrides.size(), 2u);
  EXPECT_EQ(b.joint_overrides[0].first, robot()->jointIndex("chest_yaw_joint"));
  auto planner = testable<MultiLevelRRT>(ctx);
  GlobalState out;
  planner->applyInput(ctx->nominalState(0, 0, 0), 2, 0, false, out);
  EXPECT_NEAR(out[5] - ctx->nominalState(0, 0, 0)[5], 5 * kDeg, 1e-12);
}

// --- the paper's functions --------------------------------------------------------------------

TEST(Functions, InputsMoveInTheRobotFrame) {
  const Scene s = makeScene({}, {0, 0, 0}, {1, 0, 0});
  PlanningContextPtr ctx = contextFor(s);
  auto p = testable<MultiLevelRRTConnect>(ctx);
  const GlobalState x = ctx->nominalState(1.0, 0.5, 90 * kDeg);
  GlobalState out, back;
  p->applyInput(x, 0, 0, false, out);  // (0.05, 0, 0) facing +y
  EXPECT_NEAR(out[kDofX], 1.0, 1e-12);
  EXPECT_NEAR(out[kDofY], 0.55, 1e-12);
  EXPECT_NEAR(out[kDofZ], x[kDofZ], 1e-12);
  p->applyInput(x, 0, 1, false, out);  // (0, +0.05, 0): to the robot's left = -x
  EXPECT_NEAR(out[kDofX], 0.95, 1e-12);
  p->applyInput(x, 0, 3, false, out);  // +10°
  EXPECT_NEAR(out[kDofTheta], 100 * kDeg, 1e-12);
  p->applyInput(x, 1, 4, false, out);  // z −0.05: the robot stops and lowers its waist
  EXPECT_NEAR(out[kDofZ], x[kDofZ] - 0.05, 1e-12);
  EXPECT_NEAR(out[kDofX], x[kDofX], 1e-12);
  EXPECT_NEAR(out[kDofY], x[kDofY], 1e-12);
  EXPECT_EQ(p->getInputs(0).size(), 5u + 6u);  // Table I's, then the free-space inputs
  EXPECT_EQ(p->getInputs(1).size(), 7u);
  // The goal tree's reversed input undoes the forward one, for every input of every level.
  for (int level = 0; level < 2; ++level)
    for (std::size_t i = 0; i < p->getInputs(level).size(); ++i) {
      p->applyInput(x, level, static_cast<int>(i), true, back);
      p->applyInput(back, level, static_cast<int>(i), false, out);
      EXPECT_LT(ctx->space->metric().distance(out, x), 1e-12) << level << " " << i;
    }
}

TEST(Functions, ConvertAndGlobalStateRoundTrip) {
  const Scene s = makeScene({}, {0, 0, 0}, {1, 0, 0});
  PlanningContextPtr ctx = contextFor(s);
  auto p = testable<MultiLevelRRTConnect>(ctx);
  const GlobalState x = {0.3, -0.2, 0.7, 0.45};
  const std::vector<double> xc0 = p->convertState(x, 0);
  EXPECT_EQ(xc0, (std::vector<double>{0.3, -0.2, 0.7}));
  const std::vector<double> xc1 = p->convertState(x, 1);
  EXPECT_EQ(xc1, (std::vector<double>{0.3, -0.2, 0.45, 0.7}));
  EXPECT_EQ(p->globalState(xc0, 0, x), x);
  EXPECT_EQ(p->globalState(xc1, 1, x), x);
  // The base level does not control z: GLOBAL_STATE keeps the node's waist height.
  const GlobalState other = {9, 9, 0, 0.6};
  const GlobalState g = p->globalState(xc0, 0, other);
  EXPECT_EQ(g, (GlobalState{0.3, -0.2, 0.7, 0.6}));
  EXPECT_THROW(p->globalState(xc0, 1, x), PlanningError);
}

TEST(Functions, NearEnough) {
  const Scene s = makeScene({}, {0, 0, 0}, {1, 0, 0});
  PlanningContextPtr ctx = contextFor(s);
  auto p = testable<MultiLevelRRTConnect>(ctx);
  const GlobalState a = {0, 0, 0, 0.6};
  EXPECT_TRUE(p->nearEnough(a, a));
  EXPECT_TRUE(p->nearEnough(a, {0.09, 0, 0, 0.6}));
  EXPECT_FALSE(p->nearEnough(a, {0.11, 0, 0, 0.6}));
  EXPECT_FALSE(p->nearEnough(a, {0, 0, 0, 0.65}));         // one z step is far (w_z)
  EXPECT_FALSE(p->nearEnough(a, {0, 0, 10 * kDeg, 0.6}));  // one turn input is not near
  EXPECT_TRUE(p->nearEnough({0, 0, M_PI, 0.6}, {0.05, 0, -M_PI + 0.01, 0.6}));
}

TEST(Functions, GenStateKeepsTheFreeInputNearestToTheTarget) {
  // A wall right in front: forward is blocked, so GEN_STATE must pick a free input.
  const Scene s = makeScene({box(0.2, 3.0, 2.0, 0.45, 0.0, 1.0)}, {0, 0, 0}, {-1, 0, 0});
  PlanningContextPtr ctx = contextFor(s);
  auto p = testable<MultiLevelRRT>(ctx);
  TreeNode near;
  near.state = ctx->nominalState(0.0, 0.0, 0.0);
  near.level = 0;
  TreeNode out;
  // Target straight ahead, far: forward is nearest but must not collide... find x where the
  // forward step collides and the sidestep doesn't.
  double x = 0.3;  // from close to the wall backwards (the model of a forward walk is short)
  GlobalState fwd;
  for (; x > -1.0; x -= 0.01) {
    near.state = ctx->nominalState(x, 0.0, 0.0);
    p->applyInput(near.state, 0, 0, false, fwd);
    // near clear by 3 cm (motion checks keep a clearance that covers their sub-step gaps).
    // Checked as GEN_STATE does from a root: each input with its own kind of motion.
    if (ctx->isFree(near.state, 0.03, humanoid_mldof::collision::MotionKind::Forward) &&
        !ctx->isFree(fwd, 0.0, humanoid_mldof::collision::MotionKind::Forward))
      break;
  }
  ASSERT_GT(x, -1.0);
  // near is 3 cm clear: the long +y sidestep (a free-space input, tried near the wall too) is the
  // free input nearest to a target ahead-left.
  near.clearance = 0.03;
  ASSERT_TRUE(p->genState(near, ctx->nominalState(3.0, 0.3, 0.0), false, out));
  EXPECT_EQ(out.input, 7);
  EXPECT_TRUE(ctx->isFree(out.state, 0.0, humanoid_mldof::collision::MotionKind::Sideways));
  // From a node with no clearance shown (a tight spot) only the Table I inputs near obstacles.
  near.clearance = 0.0;
  ASSERT_TRUE(p->genState(near, ctx->nominalState(3.0, 0.3, 0.0), false, out));
  EXPECT_EQ(out.input, 1);
  // Free-space inputs only in the open: the Table I +y sidestep.
  PlannerConfig open_only = defaultConfig();
  open_only.free_space_inputs_near_obstacles = false;
  PlanningContextPtr ctx_open = contextFor(s, open_only);
  auto p_open = testable<MultiLevelRRT>(ctx_open);
  ASSERT_TRUE(p_open->genState(near, ctx_open->nominalState(3.0, 0.3, 0.0), false, out));
  EXPECT_EQ(out.input, 1);
  EXPECT_TRUE(ctx->isFree(out.state, 0.0, humanoid_mldof::collision::MotionKind::Sideways));
  // Enclosed in the base level: every input collides → Trapped.
  const Scene box_scene =
      makeScene({box(0.1, 1.0, 2.0, 0.3, 0, 1), box(0.1, 1.0, 2.0, -0.3, 0, 1),
                 box(1.0, 0.1, 2.0, 0, 0.36, 1), box(1.0, 0.1, 2.0, 0, -0.36, 1)},
                {0, 0, 0}, {1, 0, 0});
  PlanningContextPtr ctx2 = contextFor(box_scene);
  auto p2 = testable<MultiLevelRRT>(ctx2);
  near.state = ctx2->nominalState(0.0, 0.0, 0.0);
  if (ctx2->isFree(near.state)) {
    GlobalState step;
    bool any_free = false;
    for (int i = 0; i < 5; ++i) {
      p2->applyInput(near.state, 0, i, false, step);
      any_free = any_free || ctx2->isFree(step);
    }
    EXPECT_EQ(p2->genState(near, ctx2->nominalState(2, 0, 0), false, out), any_free);
  }
}

TEST(Functions, GenStateChecksEachInputOfANodeOnce) {
  // A wall ahead: from a node near it GEN_STATE rejects some inputs before it accepts one.
  const Scene s = makeScene({box(0.2, 3.0, 2.0, 0.45, 0.0, 1.0)}, {0, 0, 0}, {-1, 0, 0});
  PlanningContextPtr ctx = contextFor(s);
  auto p = testable<MultiLevelRRT>(ctx);
  TreeNode near;
  near.state = ctx->nominalState(0.1, 0.0, 0.0);
  near.level = 0;
  near.clearance = 0.03;
  const std::vector<GlobalState> targets = {
      ctx->nominalState(3.0, 0.3, 0.0), ctx->nominalState(3.0, -0.4, 0.0),
      ctx->nominalState(0.1, 2.0, 0.0), ctx->nominalState(-2.0, 0.0, 0.0)};
  // The answers of a planner that checks every input afresh.
  auto fresh = [&](const TreeNode& n, const GlobalState& target, TreeNode& out) {
    return testable<MultiLevelRRT>(ctx)->genState(n, target, false, out);
  };
  auto same = [](const TreeNode& a, const TreeNode& b) {
    return a.state == b.state && a.level == b.level && a.input == b.input &&
           a.input_level == b.input_level && a.clearance == b.clearance && a.parent == b.parent;
  };
  for (int pass = 0; pass < 2; ++pass) {
    std::uint64_t checks = 0;  // p's own
    for (const GlobalState& t : targets) {
      TreeNode out, expected;
      const std::uint64_t c0 = ctx->checker->collisionChecks();
      const bool ok = p->genState(near, t, false, out);
      checks += ctx->checker->collisionChecks() - c0;
      ASSERT_EQ(ok, fresh(near, t, expected));
      if (ok) {
        EXPECT_TRUE(same(out, expected));
      }
    }
    if (pass == 0) {
      EXPECT_GT(checks, 0u);
    } else {
      // Every input of the node was checked in the first pass: no check, the same answers.
      EXPECT_EQ(checks, 0u);
      EXPECT_GT(p->stats().verdicts_reused, 0u);
    }
  }
  // A node whose fields differ (no clearance shown: long inputs refused near the wall) is
  // checked again, and answers as such a node.
  near.clearance = 0.0;
  const std::uint64_t checks0 = ctx->checker->collisionChecks();
  TreeNode out, expected;
  const bool ok = p->genState(near, targets[0], false, out);
  EXPECT_GT(ctx->checker->collisionChecks(), checks0);
  ASSERT_EQ(ok, fresh(near, targets[0], expected));
  if (ok) {
    EXPECT_TRUE(same(out, expected));
  }
}

TEST(Functions, GenStateOnTheGoalTreeAnswersAsAFreshCheck) {
  // Goal tree, a node near a wall with a parent: its edge is rechecked for each pair kind (once
  // per kind, kept with the node's verdicts); every answer equals a fresh planner's, and asking
  // again checks nothing.
  const Scene s = makeScene({box(0.2, 3.0, 2.0, 0.45, 0.0, 1.0)}, {-1, 0, 0}, {0, 0, 0});
  PlanningContextPtr ctx = contextFor(s);
  auto p = testable<MultiLevelRRTConnect>(ctx);
  TreeNode parent;
  parent.state = ctx->nominalState(0.0, 0.0, 0.0);
  parent.goal_tree = true;
  TreeNode near;
  near.state = ctx->nominalState(-0.05, 0.0, 0.0);
  near.parent = &parent;
  near.input = 0;  // (0.05, 0, 0) walked forward from near reaches the parent
  near.goal_tree = true;
  near.clearance = 0.03;
  const std::vector<GlobalState> targets = {
      ctx->nominalState(-3.0, 0.3, 0.0), ctx->nominalState(0.1, 2.0, 0.0),
      ctx->nominalState(0.1, -2.0, 0.5), ctx->nominalState(-2.0, 0.0, 1.0)};
  auto same = [](const TreeNode& a, const TreeNode& b) {
    return a.state == b.state && a.level == b.level && a.input == b.input &&
           a.input_level == b.input_level && a.clearance == b.clearance && a.parent == b.parent;
  };
  int accepted = 0;
  for (int pass = 0; pass < 2; ++pass) {
    for (const GlobalState& t : targets) {
      TreeNode out, expected;
      const std::uint64_t c0 = ctx->checker->collisionChecks();
      const bool ok = p->genState(near, t, true, out);
      const std::uint64_t checks = ctx->checker->collisionChecks() - c0;
      ASSERT_EQ(ok, testable<MultiLevelRRTConnect>(ctx)->genState(near, t, true, expected));
      if (pass == 1) {
        EXPECT_EQ(checks, 0u);
      }
      if (ok) {
        ++accepted;
        EXPECT_TRUE(same(out, expected));
      }
    }
  }
  EXPECT_GT(accepted, 0);
}

TEST(Functions, BisectedMotionFreeCoversTheWholeMotion) {
  // Straight motions in the cluttered room, long and short, with and without a waist change:
  // where the coarse-to-fine check says free, exact checks every 5 mm / 0.5 deg along the motion
  // all pass; motions whose end collides fail.
  const Scene& s = scene(scenarioDir() + "/cluttered_room.yaml");
  PlanningContextPtr ctx = contextFor(s);
  ompl::RNG rng;
  rng.setLocalSeed(7);
  int free = 0, blocked = 0;
  for (int i = 0; i < 300; ++i) {
    const GlobalState a = ctx->nominalState(rng.uniformReal(-3.0, 3.0), rng.uniformReal(-2.0, 2.0),
                                            rng.uniformReal(-M_PI, M_PI));
    if (!ctx->isFree(a)) continue;
    GlobalState b = ctx->nominalState(a[kDofX] + rng.uniformReal(-0.8, 0.8),
                                      a[kDofY] + rng.uniformReal(-0.8, 0.8),
                                      a[kDofTheta] + rng.uniformReal(-0.8, 0.8));
    if (i % 3 == 0) b[kDofZ] = rng.uniformReal(ctx->config.waist_min, ctx->config.waist_max);
    if (!ctx->inBounds(b)) continue;
    const bool ok = ctx->bisectedMotionFree(a, b);
    // Given the sweep from b's shapes (as GEN_STATE has them), the same answer.
    const auto shapes = ctx->checker->worldShapes(ctx->toBodyState(b));
    const double sweep = PlanningContext::sweepBound(
        a, b, humanoid_mldof::collision::horizontalReach(shapes, b[kDofX], b[kDofY]));
    EXPECT_EQ(ok, ctx->bisectedMotionFree(a, b, humanoid_mldof::collision::MotionKind::Any, sweep));
    if (!ctx->isFree(b)) {
      EXPECT_FALSE(ok);
    }
    if (!ok) {
      ++blocked;
      continue;
    }
    ++free;
    const double n =
        std::ceil(std::max({std::hypot(b[kDofX] - a[kDofX], b[kDofY] - a[kDofY]) / 0.005,
                            std::fabs(wrapAngle(b[kDofTheta] - a[kDofTheta])) / (0.5 * M_PI / 180),
                            std::fabs(b[kDofZ] - a[kDofZ]) / 0.005, 1.0}));
    for (int k = 0; k <= n; ++k) {
      GlobalState g = a;
      const double t = k / n;
      for (std::size_t d = 0; d < g.size(); ++d) g[d] = a[d] + (b[d] - a[d]) * t;
      g[kDofTheta] = wrapAngle(a[kDofTheta] + wrapAngle(b[kDofTheta] - a[kDofTheta]) * t);
      ASSERT_TRUE(ctx->isFree(g)) << "motion " << i << " at t " << t;
    }
  }
  EXPECT_GT(free, 20);
  EXPECT_GT(blocked, 20);
}

TEST(Functions, ConnectOnAnEmptyTreeIsTrapped) {
  const Scene s = makeScene({}, {0, 0, 0}, {1, 0, 0});
  PlanningContextPtr ctx = contextFor(s);
  auto p = testable<MultiLevelRRTConnect>(ctx);
  SearchTree empty(ctx->space->metric(), 1, false);
  const TreeNode placeholder;
  const TreeNode* last = &placeholder;  // connect() must overwrite it
  EXPECT_EQ(p->connect(empty, ctx->nominalState(1, 0, 0), &last,
                       ompl::base::plannerNonTerminatingCondition()),
            Testable<MultiLevelRRTConnect>::ExtendResult::Trapped);
  EXPECT_EQ(last, nullptr);
}

TEST(Functions, ExtendingWithTheSameInputAgainGivesTheChildItMade) {
  // Open floor: from the root toward the same target GEN_STATE picks the same input twice; the
  // second extension returns the child of the first instead of adding a copy of it.
  const Scene s = makeScene({}, {0, 0, 0}, {3, 0, 0});
  PlanningContextPtr ctx = contextFor(s);
  for (const bool goal_tree : {false, true}) {
    auto p = testable<MultiLevelRRTConnect>(ctx);
    SearchTree tree(ctx->space->metric(), 1, goal_tree);
    TreeNode root;
    root.state = ctx->nominalState(0, 0, 0);
    root.goal_tree = goal_tree;
    root.clearance = 0.5;
    const TreeNode* r = tree.add(root);
    const GlobalState target = ctx->nominalState(3.0, 0.5, 0.0);
    TreeNode* first = nullptr;
    TreeNode* second = nullptr;
    ASSERT_NE(p->extendFrom(tree, *r, target, &first),
              Testable<MultiLevelRRTConnect>::ExtendResult::Trapped);
    ASSERT_NE(p->extendFrom(tree, *r, target, &second),
              Testable<MultiLevelRRTConnect>::ExtendResult::Trapped);
    EXPECT_EQ(first, second);
    EXPECT_EQ(tree.size(), 2u);
    EXPECT_EQ(p->stats().duplicates_skipped, 1u);
    // Toward another target another input: a new child.
    TreeNode* third = nullptr;
    p->extendFrom(tree, *r, ctx->nominalState(-3.0, 0.0, 0.0), &third);
    ASSERT_TRUE(third);
    EXPECT_NE(third, first);
    EXPECT_EQ(tree.size(), 3u);
  }
}

TEST(Trees, NoNodeHasTwoChildrenFromOneInput) {
  // Cluttered room, seed 7: the nearest node to many samples is extended with the same input
  // again and again (without the check ~140 of 613 nodes were such copies).
  const Scene& s = scene(scenarioDir() + "/cluttered_room.yaml");
  for (const std::string planner : {"multilevel-connect", "multilevel-rrt"}) {
    PlanRequest req = request(s, planner, 7, 20.0);
    req.keep_trees = true;
    const PlanResult r = plan(req);
    ASSERT_TRUE(r.solved) << r.error;
    EXPECT_GT(r.planner_object->stats().duplicates_skipped, 0u) << planner;
    for (const SearchTree* t : {r.planner_object->startTree(), r.planner_object->goalTree()}) {
      if (!t) continue;
      std::map<std::tuple<const TreeNode*, int, int>, int> made;
      for (const auto& node : t->nodes())
        if (node->parent) ++made[{node->parent, node->input, node->input_level}];
      for (const auto& m : made) EXPECT_EQ(m.second, 1) << planner;
    }
  }
}

TEST(Trees, NearestNeighborIsTheNearestNode) {
  // Scanned (small tree) and from the GNAT (large): always a node at the least metric distance,
  // over states differing in every term of the metric (theta across the wrap, z, joints).
  const Scene s = makeScene({}, {0, 0, 0}, {1, 0, 0});
  PlanningContextPtr ctx = contextFor(s);
  const Metric& m = ctx->space->metric();
  ompl::RNG rng;
  rng.setLocalSeed(3);
  auto randomState = [&]() {
    GlobalState g = ctx->nominalState(rng.uniformReal(-2, 2), rng.uniformReal(-2, 2),
                                      rng.uniformReal(-M_PI, M_PI));
    g[kDofZ] += rng.uniformReal(-0.1, 0.0);
    for (std::size_t k = kNumBaseDofs; k < g.size(); ++k) g[k] += rng.uniformReal(-0.3, 0.3);
    return g;
  };
  const std::size_t scan = 200;  // scanned up to 200 nodes, the GNAT beyond
  SearchTree tree(m, 1, false, scan);
  int queries = 0;
  while (tree.size() < 3 * scan) {
    TreeNode n;
    n.state = randomState();
    tree.add(n);
    for (int q = 0; q < 3; ++q, ++queries) {
      const GlobalState x = randomState();
      double best = std::numeric_limits<double>::infinity();
      for (const auto& node : tree.nodes()) best = std::min(best, m.distance(x, node->state));
      const TreeNode* found = tree.nearestNeighbor(x);
      ASSERT_TRUE(found);
      ASSERT_EQ(m.distance(x, found->state), best) << "tree of " << tree.size();
    }
  }
  EXPECT_GT(queries, 1000);
}

// --- OMPL conventions -------------------------------------------------------------------------

TEST(Ompl, ParametersAreDeclaredWithTheConfigValues) {
  const Scene s = makeScene({}, {0, 0, 0}, {1, 0, 0});
  PlanningContextPtr ctx = contextFor(s);
  for (const std::string& name : plannerNames()) {
    auto p = makePlanner(name, ctx, 1);
    ompl::base::ParamSet& params = p->params();
    ASSERT_TRUE(params.hasParam("near_enough")) << name;
    ASSERT_TRUE(params.hasParam("max_connect_steps")) << name;
    EXPECT_EQ(params.hasParam("goal_bias"), name.find("rrt") != std::string::npos) << name;
    EXPECT_DOUBLE_EQ(std::stod(params["near_enough"].getValue()), ctx->config.near_enough);
    EXPECT_EQ(std::stoi(params["max_connect_steps"].getValue()), ctx->config.max_connect_steps);
    EXPECT_TRUE(params.setParam("near_enough", "0.25"));
    EXPECT_DOUBLE_EQ(p->getNearEnough(), 0.25);
    EXPECT_TRUE(params.setParam("max_connect_steps", "7"));
    EXPECT_EQ(p->getMaxConnectSteps(), 7);
  }
  auto rrt = std::make_shared<MultiLevelRRT>(ctx->si, ctx);
  EXPECT_DOUBLE_EQ(rrt->getGoalBias(), ctx->config.goal_bias);
  EXPECT_TRUE(rrt->params().setParam("goal_bias", "0.5"));
  EXPECT_DOUBLE_EQ(rrt->getGoalBias(), 0.5);
}

TEST(Ompl, ProblemErrorsAreClassifiedByType) {
  const Scene s = makeScene({box(0.2, 0.2, 2.0, 1.0, 1.0, 1.0)}, {0, 0, 0}, {2, 0, 0});
  PlanningContextPtr ctx = contextFor(s);
  namespace ob = ompl::base;
  ob::ScopedState<> free_state(ctx->si->getStateSpace()), blocked(ctx->si->getStateSpace());
  ctx->space->fromGlobal(ctx->nominalState(0, 0, 0), free_state.get());
  ctx->space->fromGlobal(ctx->nominalState(1, 1, 0), blocked.get());
  auto solve = [&](const ob::ProblemDefinitionPtr& pdef, const std::string& name) {
    auto p = makePlanner(name, ctx, 1);
    p->setProblemDefinition(pdef);
    const ob::PlannerStatus st = p->solve(ob::timedPlannerTerminationCondition(1.0));
    EXPECT_FALSE(p->lastError().empty()) << name;
    return ob::PlannerStatus::StatusType(st);
  };
  for (const std::string& name : plannerNames()) {
    // A goal region that is not a single state: the planners need an ompl::base::GoalState.
    auto region = std::make_shared<ob::ProblemDefinition>(ctx->si);
    region->addStartState(free_state);
    region->setGoal(std::make_shared<ob::GoalSpace>(ctx->si));
    EXPECT_EQ(solve(region, name), ob::PlannerStatus::UNRECOGNIZED_GOAL_TYPE) << name;
    auto bad_goal = std::make_shared<ob::ProblemDefinition>(ctx->si);
    bad_goal->setStartAndGoalStates(free_state, blocked);
    EXPECT_EQ(solve(bad_goal, name), ob::PlannerStatus::INVALID_GOAL) << name;
    auto bad_start = std::make_shared<ob::ProblemDefinition>(ctx->si);
    bad_start->setStartAndGoalStates(blocked, free_state);
    EXPECT_EQ(solve(bad_start, name), ob::PlannerStatus::INVALID_START) << name;
  }
}

// --- planning on every scenario ---------------------------------------------------------------

class Scenarios : public ::testing::TestWithParam<std::string> {};

TEST_P(Scenarios, EveryVariantFindsAValidPath) {
  ASSERT_FALSE(scenarioFiles().empty());
  for (const std::string& file : scenarioFiles()) {
    const Scene& s = scene(file);
    PlanRequest req = request(s, GetParam(), 7, 20.0);
    req.keep_trees = true;
    const PlanResult r = plan(req);
    SCOPED_TRACE(s.scenario.name + " " + GetParam());
    expectValidPath(s, r);
    if (r.solved) {  // every variant ends exactly at the goal state, not merely NEAR_ENOUGH
      const GlobalState goal =
          contextFor(s)->nominalState(s.scenario.goal.x, s.scenario.goal.y, s.scenario.goal.theta);
      EXPECT_LT(contextFor(s)->space->metric().distance(toGlobal(r.path.back()), goal), 1e-9);
    }
    EXPECT_GT(r.collision_checks, 0u);
    EXPECT_FALSE(r.commands.empty());
    ASSERT_TRUE(r.planner_object);
    const PlannerStats& st = r.planner_object->stats();
    EXPECT_EQ(r.preview_checks, st.preview_checks + st.sweep_checks);
    if (GetParam().rfind("full", 0) == 0) {
      for (const auto& p : r.path) EXPECT_EQ(p.level, 1);
      EXPECT_EQ(r.level_switches, 0u);
      EXPECT_EQ(st.preview_checks, 0u);  // no level rule, no previews
    } else {
      // Every new node's level was previewed, or known from its clearance (>= D: none fires).
      EXPECT_GE(st.preview_checks + st.previews_reused, r.nodes - 1);
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Planners, Scenarios,
                         ::testing::Values("multilevel-connect", "multilevel-rrt", "full-connect",
                                           "full-rrt"));

TEST(LevelRule, AugmentedExactlyWherePreviewFiresOnTheTrees) {
  for (const std::string name : {"paper_table1.yaml", "low_beam.yaml"}) {
    const Scene& s = scene(scenarioDir() + "/" + name);
    for (const std::string planner : {"multilevel-connect", "multilevel-rrt"}) {
      PlanRequest req = request(s, planner, 3, 20.0);
      req.keep_trees = true;
      const PlanResult r = plan(req);
      ASSERT_TRUE(r.solved) << r.error;
      const auto& ctx = r.planner_object->context();
      int augmented = 0;
      std::size_t n = 0;
      for (const SearchTree* t : {r.planner_object->startTree(), r.planner_object->goalTree()}) {
        if (!t) continue;
        for (const auto& node : t->nodes()) {
          const bool fires =
              ctx.checker->previewFires(ctx.toBodyState(node->state), collision::BodyPart::Head);
          EXPECT_EQ(node->level, fires ? 1 : 0) << name << " " << planner;
          augmented += node->level;
          ++n;
          // z only changes along edges expanded at the augmented level.
          if (node->parent && node->input >= 0 && node->input_level == 0) {
            EXPECT_EQ(node->state[kDofZ], node->parent->state[kDofZ]);
          }
          // Goal tree: the edge is walked forward from this node, so its input is one of this
          // node's level (the level rule in the executed direction).
          if (t->goalTree() && node->parent) {
            EXPECT_EQ(node->input_level, node->level) << name << " " << planner;
          }
        }
      }
      EXPECT_GT(augmented, 0) << name << " " << planner;
      EXPECT_GT(r.level_switches, 0u);
      // The path passes under the beam: the waist went down somewhere.
      double zmin = 1.0;
      for (const auto& st : r.path) zmin = std::min(zmin, st.z);
      EXPECT_LT(zmin, ctx.nominal_waist_height - 0.04) << name << " " << planner;
      // getPlannerData: every vertex, tagged with its level.
      ompl::base::PlannerData data(ctx.si);
      r.planner_object->getPlannerData(data);
      EXPECT_EQ(data.numVertices(), n);
      EXPECT_EQ(data.numEdges(), n - (r.planner_object->goalTree() ? 2 : 1));
      int tagged = 0;
      for (unsigned i = 0; i < data.numVertices(); ++i) tagged += data.getVertex(i).getTag();
      EXPECT_EQ(tagged, augmented);
    }
  }
}

TEST(LevelRule, FullVariantsNeverDropZ) {
  const Scene& s = scene(scenarioDir() + "/paper_table1.yaml");
  for (const std::string planner : {"full-connect", "full-rrt"}) {
    PlanRequest req = request(s, planner, 5, 20.0);
    req.keep_trees = true;
    const PlanResult r = plan(req);
    ASSERT_TRUE(r.solved) << r.error;
    for (const SearchTree* t : {r.planner_object->startTree(), r.planner_object->goalTree()}) {
      if (!t) continue;
      for (const auto& node : t->nodes()) EXPECT_EQ(node->level, 1);
    }
  }
}

namespace {
// Largest horizontal distance of a shape point from the vertical axis through (x, y).
double reachOf(const collision::PlacedShapes& shapes, double x, double y) {
  double r = 0.0;
  for (const auto& sh : shapes) {
    Eigen::Vector3d lo, hi;
    collision::shapeAabb(sh, &lo, &hi);
    for (double cx : {lo.x(), hi.x()})
      for (double cy : {lo.y(), hi.y()}) r = std::max(r, std::hypot(cx - x, cy - y));
  }
  return r;
}
}  // namespace

TEST(FreeSpaceInputs, UsedOnlyWhereTheWholeSweepIsClearOrTheStepIsFree) {
  for (const bool near_obstacles : {false, true}) {
    PlannerConfig config = defaultConfig();
    config.free_space_inputs_near_obstacles = near_obstacles;
    int near_total = 0;
    for (const std::string name : {"paper_table1.yaml", "cluttered_room.yaml"}) {
      const Scene& s = scene(scenarioDir() + "/" + name);
      for (const std::string planner : {"multilevel-connect", "multilevel-rrt"}) {
        PlanRequest req = request(s, planner, 3, 20.0);
        req.config = config;
        req.keep_trees = true;
        const PlanResult r = plan(req);
        ASSERT_TRUE(r.solved) << r.error;
        const auto& ctx = r.planner_object->context();
        int long_edges = 0, near = 0;
        for (const SearchTree* t : {r.planner_object->startTree(), r.planner_object->goalTree()}) {
          if (!t) continue;
          for (const auto& node : t->nodes()) {
            if (!node->parent || node->input < 0) continue;
            if (!ctx.levels->level(node->input_level).freeSpaceOnly(node->input)) continue;
            ++long_edges;
            // Goal tree: the edge is walked from the node to its parent.
            const GlobalState& end = node->goal_tree ? node->parent->state : node->state;
            const GlobalState& from = node->goal_tree ? node->state : node->parent->state;
            // With the kind GEN_STATE checked it with: this input after the parent's (goal tree:
            // before it; the kinds combine either way round).
            const collision::MotionKind kind =
                collision::combine(ctx.inputKind(node->parent->input_level, node->parent->input),
                                   ctx.inputKind(node->input_level, node->input));
            const GlobalState& checked = node->state;  // GEN_STATE's shapes: the new node's
            const collision::PlacedShapes shapes =
                ctx.checker->worldShapes(ctx.toBodyState(checked), kind);
            const double sweep = PlanningContext::sweepBound(
                from, end, reachOf(shapes, checked[kDofX], checked[kDofY]));
            EXPECT_GT(sweep, 0.1);
            if (!ctx.checker->anyOccupiedNear(shapes, sweep)) continue;
            ++near;
            EXPECT_TRUE(near_obstacles) << name << " " << planner;
            // Near obstacles: every state along the step is free (exact checks every 5 mm / 0.5°).
            const double n = std::ceil(std::max(
                std::hypot(end[kDofX] - from[kDofX], end[kDofY] - from[kDofY]) / 0.005,
                std::fabs(wrapAngle(end[kDofTheta] - from[kDofTheta])) / (0.5 * M_PI / 180)));
            for (int k = 0; k <= n; ++k) {
              GlobalState g = from;
              const double t = k / n;
              for (std::size_t i = 0; i < g.size(); ++i) g[i] = from[i] + (end[i] - from[i]) * t;
              g[kDofTheta] =
                  wrapAngle(from[kDofTheta] + wrapAngle(end[kDofTheta] - from[kDofTheta]) * t);
              EXPECT_TRUE(ctx.isFree(g, 0.0, kind)) << name << " " << planner << " t " << t;
            }
          }
        }
        EXPECT_GT(long_edges, 0) << name << " " << planner;
        if (!near_obstacles) {
          EXPECT_EQ(near, 0);
        }
        near_total += near;
      }
    }
    // With the option the long inputs do reach in near obstacles.
    if (near_obstacles) {
      EXPECT_GT(near_total, 0);
    }
  }
  // The Table I configuration has none.
  const Scene& s = scene(scenarioDir() + "/paper_table1.yaml");
  PlanRequest req = request(s, "multilevel-connect", 3, 20.0);
  req.config = tableOneConfig();
  req.keep_trees = true;
  const PlanResult r = plan(req);
  ASSERT_TRUE(r.solved) << r.error;
  for (const SearchTree* t : {r.planner_object->startTree(), r.planner_object->goalTree()})
    for (const auto& node : t->nodes())
      if (node->input >= 0) {
        EXPECT_LT(node->input, 7);
      }
}

// --- determinism ------------------------------------------------------------------------------

namespace {
std::string fingerprint(const PlanResult& r) {
  std::ostringstream os;
  os.precision(17);
  os << r.solved << " " << r.nodes << " " << r.collision_checks << " " << r.preview_checks << " "
     << r.level_switches << " " << r.path_length_m << "|";
  for (const auto& s : r.path) os << s.x << "," << s.y << "," << s.theta << "," << s.z << ";";
  for (const auto& c : r.commands)
    os << c.dx << "," << c.dy << "," << c.dtheta << "," << c.dz << ";";
  return os.str();
}
}  // namespace

TEST(Determinism, SameSeedSameOutputDifferentSeedDifferentTree) {
  const Scene& s = scene(scenarioDir() + "/paper_table1.yaml");
  for (const std::string& planner : plannerNames()) {
    const PlanResult a = plan(request(s, planner, 11));
    const PlanResult b = plan(request(s, planner, 11));
    const PlanResult c = plan(request(s, planner, 12));
    ASSERT_TRUE(a.solved && c.solved) << a.error << c.error;
    EXPECT_EQ(fingerprint(a), fingerprint(b)) << planner;
    EXPECT_NE(fingerprint(a), fingerprint(c)) << planner;
  }
}

// --- commands ---------------------------------------------------------------------------------

TEST(Commands, CollinearMovesMergeIntoTheSameMotion) {
  // Four 5 cm steps forward, two 10 deg turns, a sidestep, a waist change, twenty steps forward.
  std::vector<PathState> raw;
  PathState p;
  p.z = 0.6;
  raw.push_back(p);
  auto step = [&](double dx, double dy, double dth) {
    p.x += std::cos(p.theta) * dx - std::sin(p.theta) * dy;
    p.y += std::sin(p.theta) * dx + std::cos(p.theta) * dy;
    p.theta = wrapAngle(p.theta + dth);
    raw.push_back(p);
  };
  for (int i = 0; i < 4; ++i) step(0.05, 0.0, 0.0);
  for (int i = 0; i < 2; ++i) step(0.0, 0.0, 10 * M_PI / 180);
  step(0.0, 0.05, 0.0);
  p.z = 0.5;
  raw.push_back(p);
  for (int i = 0; i < 20; ++i) step(0.05, 0.0, 0.0);
  const std::vector<PathState> m = mergeCollinearMoves(raw, 0.6);
  // Kept: the start, the run's end, the turns' end, the sidestep, the waist change, the 1 m run
  // split at 0.6 m, the end.
  const std::vector<std::size_t> kept = {0, 4, 6, 7, 8, 20, 28};
  ASSERT_EQ(m.size(), kept.size());
  for (std::size_t i = 0; i < kept.size(); ++i) {
    EXPECT_NEAR(m[i].x, raw[kept[i]].x, 1e-9) << i;
    EXPECT_NEAR(m[i].y, raw[kept[i]].y, 1e-9) << i;
    EXPECT_NEAR(m[i].theta, raw[kept[i]].theta, 1e-9) << i;
    EXPECT_DOUBLE_EQ(m[i].z, raw[kept[i]].z) << i;
  }
  // A turn and a step back in the middle of a run end it.
  std::vector<PathState> zigzag = {raw[0], raw[1], raw[2], raw[1]};
  EXPECT_EQ(mergeCollinearMoves(zigzag, 0.6).size(), 3u);
}

TEST(Commands, MergedAndReproduceThePath) {
  const Scene& s = scene(scenarioDir() + "/paper_table1.yaml");
  const PlanResult r = plan(request(s, "multilevel-connect", 2));
  ASSERT_TRUE(r.solved) << r.error;
  // Replaying the commands from the start reaches the path's end.
  double x = r.path.front().x, y = r.path.front().y, th = r.path.front().theta,
         z = r.path.front().z;
  for (std::size_t i = 0; i < r.commands.size(); ++i) {
    const auto& c = r.commands[i];
    if (i > 0) {
      const auto& p = r.commands[i - 1];
      const bool same =
          p.type == c.type && p.dx == c.dx && p.dy == c.dy && p.dtheta == c.dtheta && p.dz == c.dz;
      EXPECT_FALSE(same) << "unmerged equal commands at " << i;
    }
    if (c.type == common::WalkCommand::Type::WaistHeight) {
      z += c.dz;
    } else {
      x += std::cos(th) * c.dx - std::sin(th) * c.dy;
      y += std::sin(th) * c.dx + std::cos(th) * c.dy;
      th = wrapAngle(th + c.dtheta);
    }
  }
  EXPECT_NEAR(x, r.path.back().x, 1e-6);
  EXPECT_NEAR(y, r.path.back().y, 1e-6);
  EXPECT_NEAR(std::fabs(wrapAngle(th - r.path.back().theta)), 0.0, 1e-6);
  EXPECT_NEAR(z, r.path.back().z, 1e-6);
  EXPECT_LT(r.commands.size(), r.path.size());  // merging did something
  const common::WalkCommands merged =
      mergeCommands({common::WalkCommand::move(0.05, 0, 0), common::WalkCommand::move(0.05, 0, 0),
                     common::WalkCommand::move(0, 0, 0.1), common::WalkCommand::waist(-0.05),
                     common::WalkCommand::waist(-0.05), common::WalkCommand::waist(0.05)});
  ASSERT_EQ(merged.size(), 4u);
  EXPECT_NEAR(merged[0].dx, 0.1, 1e-12);
  EXPECT_NEAR(merged[2].dz, -0.1, 1e-12);
  EXPECT_NEAR(merged[3].dz, 0.05, 1e-12);
}

TEST(Commands, ShortcutKeepsTheCommandFormAndIsChecked) {
  for (const std::string name : {"paper_table1.yaml", "cluttered_room.yaml"}) {
    const Scene& s = scene(scenarioDir() + "/" + name);
    PlanRequest req = request(s, "multilevel-connect", 4);
    req.config.shortcut = false;  // the tree's own inputs
    const PlanResult plain = plan(req);
    req.config.shortcut = true;  // the default: the short walk
    const PlanResult cut = plan(req);
    ASSERT_TRUE(plain.solved && cut.solved) << plain.error << cut.error;
    expectValidPath(s, cut);  // every remaining motion re-checked at 1 cm / 2 deg
    EXPECT_LT(cut.path.size(), plain.path.size()) << name;
    EXPECT_LE(cut.path_length_m, plain.path_length_m + 1e-9) << name;
    EXPECT_GT(cut.collision_checks, plain.collision_checks);  // the shortcuts were checked
    // Still moves and waist changes only, and replaying them reaches the end.
    double x = cut.path.front().x, y = cut.path.front().y, th = cut.path.front().theta;
    double z = cut.path.front().z;
    for (const auto& c : cut.commands) {
      if (c.type == common::WalkCommand::Type::WaistHeight) {
        EXPECT_EQ(c.dx, 0.0);
        z += c.dz;
      } else {
        z += c.dz;  // a ramp: the waist changes while walking
        x += std::cos(th) * c.dx - std::sin(th) * c.dy;
        y += std::sin(th) * c.dx + std::cos(th) * c.dy;
        th = wrapAngle(th + c.dtheta);
      }
    }
    EXPECT_NEAR(x, cut.path.back().x, 1e-6);
    EXPECT_NEAR(y, cut.path.back().y, 1e-6);
    EXPECT_NEAR(z, cut.path.back().z, 1e-6);
  }
}

// --- bad input --------------------------------------------------------------------------------

namespace {
void expectFails(const PlanRequest& req, const std::string& needle, double max_time_s) {
  const auto t0 = std::chrono::steady_clock::now();
  const PlanResult r = plan(req);
  const double dt = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_FALSE(r.solved);
  EXPECT_NE(r.error.find(needle), std::string::npos) << "error: '" << r.error << "'";
  EXPECT_LT(dt, max_time_s) << r.error;
  EXPECT_TRUE(r.path.empty());
  EXPECT_TRUE(r.commands.empty());
}
}  // namespace

TEST(BadInput, EachCaseFailsWithAReason) {
  const Scene& s = scene(scenarioDir() + "/paper_table1.yaml");
  PlanRequest req = request(s, "multilevel-connect", 1, 1.0);
  {
    PlanRequest r = req;
    r.scenario.start = {1.0, 0.0, 0.0};  // inside Obstacle 1
    expectFails(r, "start state is in collision", 1.0);
    r = req;
    r.scenario.goal = {1.0, 0.2, 0.0};
    expectFails(r, "goal state is in collision", 1.0);
  }
  {
    PlanRequest r = req;
    r.scenario.start.x = 7.0;
    expectFails(r, "start (7, 0) is outside the bounds", 1.0);
    r = req;
    r.scenario.goal.y = -3.5;
    expectFails(r, "goal (3.5, -3.5) is outside the bounds", 1.0);
    r = req;
    r.scenario.start.theta = std::nan("");
    expectFails(r, "start pose is not finite", 1.0);
    r = req;
    r.scenario.goal.x = std::nan("");
    expectFails(r, "goal pose is not finite", 1.0);
  }
  for (double t : {0.0, -1.0, std::nan("")}) {
    PlanRequest r = req;
    r.time_limit_s = t;
    expectFails(r, "time limit must be a positive number", 1.0);
  }
  {
    PlanRequest r = req;
    r.planner = "rrt-star";
    expectFails(r, "unknown planner 'rrt-star'", 1.0);
    r = req;
    r.config.levels[1].inputs.clear();
    expectFails(r, "levels[1].inputs: empty input set", 1.0);
  }
}

TEST(BadInput, EnclosedGoalFailsWithinTheTimeLimit) {
  // The goal stands in a closed room (walls 2 m high around it): no path exists.
  const Scene s =
      makeScene({box(0.1, 1.4, 2.0, 1.3, 1.0, 1.0), box(0.1, 1.4, 2.0, 2.7, 1.0, 1.0),
                 box(1.5, 0.1, 2.0, 2.0, 0.25, 1.0), box(1.5, 0.1, 2.0, 2.0, 1.75, 1.0)},
                {-1.0, 0.0, 0.0}, {2.0, 1.0, 0.0});
  for (const std::string& planner : plannerNames()) {
    PlanRequest r = request(s, planner, 1, 0.5);
    const PlanResult res = plan(r);
    expectFails(r, "no path found within the time limit", 1.5);
    if (planner.find("connect") != std::string::npos) {
      EXPECT_NE(res.error.find("goal looks enclosed"), std::string::npos) << res.error;
    }
  }
}
