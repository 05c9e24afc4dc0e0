// OMPL's peer planners on the real stack (scenario map, WholeBodyChecker through the planning
// context): they solve the paper scenario with valid paths, reproducibly per seed; the directed
// control sampler keeps the nearest free input; QRRT's base level is a relaxation.
#include <atomic>
#include <chrono>
#include <cmath>
#include <iostream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <ompl/base/PlannerTerminationCondition.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/base/spaces/SE2StateSpace.h>
#include <ompl/control/PathControl.h>
#include <ompl/control/spaces/RealVectorControlSpace.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/tools/config/MagicConstants.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include "humanoid_mldof/benchmark/bench.h"
#include "humanoid_mldof/benchmark/ompl_peers.h"
#include "humanoid_mldof/benchmark/qrrt_peer.h"
#include "humanoid_mldof/collision/whole_body_checker.h"
#include "humanoid_mldof/common/share_directory.h"
#include "humanoid_mldof/planning/planner_config.h"
#include "humanoid_mldof/planning/state_space.h"

namespace ob = ompl::base;
namespace oc = ompl::control;
namespace og = ompl::geometric;
using humanoid_mldof::benchmark::BenchScene;
using humanoid_mldof::benchmark::loadBenchScene;
using humanoid_mldof::benchmark::PeerProblem;
using humanoid_mldof::benchmark::PeerSetup;
using humanoid_mldof::benchmark::QrrtPeer;
using humanoid_mldof::benchmark::Xytz;

namespace {

const std::string kPaper =
    humanoid_mldof::common::shareDirectory() + "/config/scenarios/paper_table1.yaml";

BenchScene& paperScene() {
  static BenchScene scene = loadBenchScene(kPaper);
  return scene;
}

struct Solved {
  bool exact = false;
  std::vector<Xytz> path;
  unsigned int vertices = 0;
  long iterations = 0;
};

// Terminates after `iterations` evaluations of the condition (planners evaluate it once per
// iteration), so a seed gives the same result on a loaded machine; time_limit is a safety net.
Solved solve(const PeerSetup& peers, const std::string& name, std::uint32_t seed, double time_limit,
             long iterations = 200000) {
  ompl::msg::setLogLevel(ompl::msg::LOG_NONE);  // setSeed's "already started" notice
  ompl::RNG::setSeed(seed);
  ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
  ob::PlannerPtr planner = peers.makePlanner(name);
  ob::ProblemDefinitionPtr pdef = peers.makeProblemDefinition(PeerSetup::isControlPlanner(name));
  planner->setProblemDefinition(pdef);
  planner->setup();
  std::atomic<long> evaluations{0};  // PRM evaluates the condition from two threads
  const auto deadline =
      std::chrono::steady_clock::now() + std::chrono::duration<double>(time_limit);
  planner->solve(ob::PlannerTerminationCondition(
      [&] { return ++evaluations > iterations || std::chrono::steady_clock::now() > deadline; }));
  Solved out;
  out.iterations = evaluations;
  out.exact = pdef->hasExactSolution();
  ob::PlannerData pd(planner->getSpaceInformation());
  planner->getPlannerData(pd);
  out.vertices = pd.numVertices();
  if (!pdef->hasSolution()) return out;
  ob::PathPtr path = pdef->getSolutionPath();
  if (auto* pc = dynamic_cast<oc::PathControl*>(path.get())) {
    for (auto* s : pc->getStates()) out.path.push_back(peers.toXytz(s));
  } else {
    for (auto* s : path->as<og::PathGeometric>()->getStates()) {
      out.path.push_back(peers.toXytz(s));
    }
  }
  return out;
}

// Every state and every motion (re-checked every 1 cm / 1°) free, in bounds and waist range;
// the path ends NEAR_ENOUGH to the goal.
void expectValidPath(const BenchScene& scene, const Solved& s, const std::string& name) {
  const auto& p = scene.peers->problem();
  ASSERT_GE(s.path.size(), 2u) << name;
  const auto& c = *scene.context;
  auto isFree = [&](const Xytz& v) {
    auto g = c.nominalState(v[0], v[1], v[2]);
    g[humanoid_mldof::planning::kDofZ] = v[3];
    return c.isFree(g);
  };
  for (std::size_t i = 0; i < s.path.size(); ++i) {
    const Xytz& v = s.path[i];
    EXPECT_TRUE(v[0] >= p.x_min && v[0] <= p.x_max && v[1] >= p.y_min && v[1] <= p.y_max)
        << name << " state " << i;
    EXPECT_TRUE(v[3] >= p.z_min - 1e-9 && v[3] <= p.z_max + 1e-9) << name << " state " << i;
    EXPECT_TRUE(isFree(v)) << name << " state " << i;
    if (i == 0) continue;
    const Xytz& a = s.path[i - 1];
    const double dth = std::remainder(v[2] - a[2], 2 * M_PI);
    const double len = std::hypot(v[0] - a[0], v[1] - a[1]) + std::abs(v[3] - a[3]);
    const int n = std::max(
        1, static_cast<int>(std::ceil(std::max(len / 0.01, std::abs(dth) / (M_PI / 180)))));
    for (int k = 1; k < n; ++k) {
      const double t = static_cast<double>(k) / n;
      const Xytz m{a[0] + t * (v[0] - a[0]), a[1] + t * (v[1] - a[1]), a[2] + t * dth,
                   a[3] + t * (v[3] - a[3])};
      ASSERT_TRUE(isFree(m)) << name << " motion " << i - 1 << "->" << i << " at t=" << t;
    }
  }
  EXPECT_LE(p.goal_distance(s.path.back(), p.goal), p.goal_tolerance) << name;
  EXPECT_NEAR(s.path.front()[0], p.start[0], 1e-9);
  EXPECT_NEAR(s.path.front()[1], p.start[1], 1e-9);
}

}  // namespace

TEST(OmplPeers, EachPeerSolvesThePaperScenarioWithAValidPath) {
  BenchScene& scene = paperScene();
  for (const auto& name : PeerSetup::plannerNames()) {
    // control::RRT grows one tree with forward-only inputs and solves only part of the seeds
    // (bench: about a third within 1 s): it gets three seeds, the others one.
    const std::uint32_t seeds = PeerSetup::isControlPlanner(name) ? 3 : 1;
    Solved s;
    std::uint32_t seed = 1;
    for (; seed <= seeds; ++seed) {
      s = solve(*scene.peers, name, seed, 20.0);
      if (s.exact) break;
    }
    ASSERT_TRUE(s.exact) << name << " did not solve paper_table1 (seeds 1.." << seeds << ") in "
                         << s.iterations << " iterations";
    std::cerr << name << ": " << s.iterations << " iterations, " << s.vertices << " vertices\n";
    expectValidPath(scene, s, name);
  }
}

// Left alone, every peer plans with OMPL's own default range: SelfConfig's 0.2 × the space's
// maximum extent (QRRT: per level, of that level's space; BiTRRT scales it by OMPL's
// COST_MAX_MOTION_LENGTH_AS_SPACE_EXTENT_FRACTION, as its setup() does); a given range is used.
TEST(OmplPeers, DefaultRangeIsOmplsOwnAndAGivenRangeIsUsed) {
  BenchScene& scene = paperScene();
  const auto& peers = *scene.peers;
  const double fraction = ompl::magic::MAX_MOTION_LENGTH_AS_SPACE_EXTENT_FRACTION;
  const double full = peers.geometricSi()->getMaximumExtent() * fraction;
  EXPECT_NEAR(fraction, 0.2, 1e-12);
  EXPECT_GT(full, 1.0);  // 10 m × 6 m bounds: about 2.4 m, far above one 0.05 m input
  for (const auto& name : PeerSetup::plannerNames()) {
    if (PeerSetup::isControlPlanner(name)) continue;
    for (double range : {0.0, 0.37}) {
      ob::PlannerPtr p = peers.makePlanner(name, range);
      p->setProblemDefinition(peers.makeProblemDefinition(false));
      p->setup();
      const double r = PeerSetup::rangeOf(*p);
      if (!PeerSetup::hasRange(name)) {
        EXPECT_TRUE(std::isnan(r)) << name;
        continue;
      }
      const double ompl_default =
          name == "ompl-bitrrt"
              ? full * ompl::magic::COST_MAX_MOTION_LENGTH_AS_SPACE_EXTENT_FRACTION
              : full;
      EXPECT_NEAR(r, range > 0 ? range : ompl_default, 1e-12) << name << " range " << range;
    }
  }
}

TEST(OmplPeers, SameSeedSameResultDifferentSeedDifferentTree) {
  BenchScene& scene = paperScene();
  for (const std::string name : {"ompl-rrtconnect", "ompl-qrrt"}) {
    const Solved a = solve(*scene.peers, name, 3, 20.0), b = solve(*scene.peers, name, 3, 20.0);
    ASSERT_TRUE(a.exact && b.exact) << name;
    EXPECT_EQ(a.vertices, b.vertices) << name;
    ASSERT_EQ(a.path.size(), b.path.size()) << name;
    for (std::size_t i = 0; i < a.path.size(); ++i) {
      for (int k = 0; k < 4; ++k) EXPECT_DOUBLE_EQ(a.path[i][k], b.path[i][k]) << name;
    }
    const Solved c = solve(*scene.peers, name, 4, 20.0);
    EXPECT_TRUE(c.vertices != a.vertices || c.path.size() != a.path.size()) << name;
  }
}

TEST(OmplPeers, UsesThePlanningContextsCheckerAndCountsItsChecks) {
  BenchScene& scene = paperScene();
  auto& checker = *scene.context->checker;
  const auto before = checker.collisionChecks();
  const Solved s = solve(*scene.peers, "ompl-rrtconnect", 11, 20.0);
  ASSERT_TRUE(s.exact);
  EXPECT_GT(checker.collisionChecks() - before, s.path.size());
}

TEST(OmplPeers, InputsAreTheFullLevelOfTableOne) {
  const auto& p = paperScene().peers->problem();
  // (0.05,0,0,0), (0,±0.05,0,0), (0,0,±0.05,0), (0,0,0,±10°) in (x, y, z, θ): 7 inputs.
  ASSERT_EQ(p.inputs.size(), 7u);
  int forward = 0, lateral = 0, waist = 0, turn = 0;
  for (const auto& u : p.inputs) {
    const int nonzero = (u[0] != 0) + (u[1] != 0) + (u[2] != 0) + (u[3] != 0);
    EXPECT_EQ(nonzero, 1);
    forward += std::abs(u[0] - 0.05) < 1e-12;
    lateral += std::abs(std::abs(u[1]) - 0.05) < 1e-12;
    turn += std::abs(std::abs(u[2]) - 10 * M_PI / 180) < 1e-12;
    waist += std::abs(std::abs(u[3]) - 0.05) < 1e-12;
  }
  EXPECT_EQ(forward, 1);
  EXPECT_EQ(lateral, 2);
  EXPECT_EQ(turn, 2);
  EXPECT_EQ(waist, 2);
  EXPECT_DOUBLE_EQ(p.step_m, 0.05);
  // A turn input measures one step in the peers' space, like a translation input.
  const auto& si = paperScene().peers->geometricSi();
  ob::ScopedState<> a(si), b(si), c(si);
  const Xytz o{0, 0, 0, 0.6};
  paperScene().peers->fromXytz(o, a.get());
  paperScene().peers->fromXytz({0, 0, 10 * M_PI / 180, 0.6}, b.get());
  paperScene().peers->fromXytz({0.05, 0, 0, 0.6}, c.get());
  EXPECT_NEAR(si->distance(a.get(), b.get()), si->distance(a.get(), c.get()), 1e-12);
}

// The directed sampler on a synthetic problem (known validity): tries every input, keeps the
// free one nearest to the target.
TEST(OmplPeers, DirectedSamplerKeepsTheNearestFreeInput) {
  PeerProblem p;
  p.x_min = -5;
  p.x_max = 5;
  p.y_min = -5;
  p.y_max = 5;
  const double d = 10 * M_PI / 180;
  p.inputs = {{0.05, 0, 0, 0},  {0, 0.05, 0, 0}, {0, -0.05, 0, 0}, {0, 0, 0, 0.05},
              {0, 0, 0, -0.05}, {0, 0, d, 0},    {0, 0, -d, 0}};
  int blocked_input = -1;  // the state reached by this input from the origin is "occupied"
  PeerSetup* self = nullptr;
  p.is_free = [&](const Xytz& v) {
    if (blocked_input < 0 || self == nullptr) return true;
    const Xytz b = self->applyInput({0, 0, 0, 0.5}, blocked_input);
    return std::abs(v[0] - b[0]) + std::abs(v[1] - b[1]) + std::abs(v[2] - b[2]) +
               std::abs(v[3] - b[3]) >
           1e-9;
  };
  p.goal_distance = [](const Xytz& a, const Xytz& b) { return std::abs(a[0] - b[0]); };
  PeerSetup peers(p);
  self = &peers;
  const auto& si = peers.controlSi();
  auto sampler = si->allocDirectedControlSampler();
  oc::Control* control = si->allocControl();
  ob::ScopedState<> src(si), dst(si);
  peers.fromXytz({0, 0, 0, 0.5}, src.get());

  // Target to the left: the +y step is nearest.
  peers.fromXytz({0, 1, 0, 0.5}, dst.get());
  ASSERT_EQ(sampler->sampleTo(control, src.get(), dst.get()), 1u);
  EXPECT_EQ(control->as<oc::RealVectorControlSpace::ControlType>()->values[0], 1);
  Xytz r = peers.toXytz(dst.get());
  EXPECT_NEAR(r[1], 0.05, 1e-12);
  EXPECT_NEAR(r[0], 0.0, 1e-12);

  // Target below: the −z step; when that is blocked, the next nearest (not nothing).
  peers.fromXytz({0, 0, 0, 0.35}, dst.get());
  ASSERT_EQ(sampler->sampleTo(control, src.get(), dst.get()), 1u);
  EXPECT_EQ(control->as<oc::RealVectorControlSpace::ControlType>()->values[0], 4);
  blocked_input = 4;
  peers.fromXytz({0, 0, 0, 0.35}, dst.get());
  ASSERT_EQ(sampler->sampleTo(control, src.get(), dst.get()), 1u);
  EXPECT_NE(control->as<oc::RealVectorControlSpace::ControlType>()->values[0], 4);
  r = peers.toXytz(dst.get());
  EXPECT_NEAR(r[3], 0.5, 1e-12);  // not the blocked lower waist

  // Everything blocked: trapped (0 steps).
  p.is_free = [](const Xytz&) { return false; };
  PeerSetup trapped(p);
  auto s2 = trapped.controlSi()->allocDirectedControlSampler();
  oc::Control* c2 = trapped.controlSi()->allocControl();
  ob::ScopedState<> src2(trapped.controlSi()), dst2(trapped.controlSi());
  trapped.fromXytz({0, 0, 0, 0.5}, src2.get());
  trapped.fromXytz({1, 0, 0, 0.5}, dst2.get());
  EXPECT_EQ(s2->sampleTo(c2, src2.get(), dst2.get()), 0u);
  trapped.controlSi()->freeControl(c2);
  si->freeControl(control);
}

// QRRT's (x, y, θ) level accepts a base pose under the paper's high bar (obstacle 2, underside
// 1.4 m) where only a lowered waist fits, and rejects one inside the low box (obstacle 1).
TEST(OmplPeers, QrrtBaseLevelIsARelaxationOverTheWaistHeight) {
  BenchScene& scene = paperScene();
  const auto& peers = *scene.peers;
  const auto& base = peers.baseSi();
  const auto& full = peers.geometricSi();
  ob::ScopedState<ob::SE2StateSpace> b(base);
  b->setXY(2.0, 0.0);
  b->setYaw(0.0);
  ob::ScopedState<> nominal(full), low(full);
  peers.fromXytz({2.0, 0.0, 0.0, peers.problem().nominal_z}, nominal.get());
  peers.fromXytz({2.0, 0.0, 0.0, peers.problem().z_min}, low.get());
  EXPECT_FALSE(full->isValid(nominal.get())) << "the head should hit the bar at nominal waist";
  EXPECT_TRUE(full->isValid(low.get())) << "the lowest waist should pass under the bar";
  EXPECT_TRUE(base->isValid(b.get()));
  b->setXY(1.0, 0.0);
  EXPECT_FALSE(base->isValid(b.get())) << "inside obstacle 1 at every waist height";
}

// OMPL 1.5.2's MultiQuotient::getPlannerData also reads the level after the last one solved; when
// the time ran out before that level's first grow() its graph is empty and the read crashed
// `bench` (ompl::tools::Benchmark takes every run's planner data). The time runs out here right
// after the first level's solution, so the second level never grows.
TEST(OmplPeers, QrrtPlannerDataWhenTheTimeRanOutBetweenLevels) {
  auto space = [](unsigned int n) {
    auto s = std::make_shared<ob::RealVectorStateSpace>(n);
    s->setBounds(0.0, 1.0);
    auto si = std::make_shared<ob::SpaceInformation>(s);
    si->setStateValidityChecker([](const ob::State*) { return true; });
    si->setup();
    return si;
  };
  std::vector<ob::SpaceInformationPtr> levels{space(2), space(3)};
  struct Peer : QrrtPeer {
    using QrrtPeer::QrrtPeer;
    std::size_t solvedLevels() const { return solutions_.size(); }
  };
  ompl::RNG::setSeed(1);
  auto peer = std::make_shared<Peer>(levels, 0.0);
  auto pdef = std::make_shared<ob::ProblemDefinition>(levels.back());
  ob::ScopedState<> start(levels.back()), goal(levels.back());
  start = std::vector<double>{0.1, 0.1, 0.1};
  goal = std::vector<double>{0.9, 0.9, 0.9};
  pdef->setStartAndGoalStates(start, goal, 0.05);
  peer->setProblemDefinition(pdef);
  peer->setup();
  const ob::PlannerStatus status =
      peer->solve(ob::PlannerTerminationCondition([&] { return peer->solvedLevels() >= 1; }));
  EXPECT_EQ(status, ob::PlannerStatus::TIMEOUT);
  ASSERT_EQ(peer->solvedLevels(), 1u);
  EXPECT_EQ(peer->grownLevels(), 1u) << "the second level should not have grown";
  ob::PlannerData data(levels.back());
  peer->getPlannerData(data);
  EXPECT_EQ(data.numStartVertices(), 1u);
  EXPECT_GT(data.numVertices(), 1u) << "the first level's tree";
}

TEST(OmplPeers, BadInputNamesTheProblem) {
  PeerProblem p;
  p.x_min = -1;
  p.x_max = 1;
  p.y_min = -1;
  p.y_max = 1;
  p.inputs = {{0.05, 0, 0, 0}};
  p.goal_distance = [](const Xytz&, const Xytz&) { return 0.0; };
  auto expectError = [](const PeerProblem& q, const std::string& needle) {
    try {
      PeerSetup s(q);
      ADD_FAILURE() << "expected an error about " << needle;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
  };
  expectError(p, "is_free");
  p.is_free = [](const Xytz&) { return true; };
  PeerProblem q = p;
  q.inputs.clear();
  expectError(q, "inputs");
  q = p;
  q.z_min = 0.7;
  expectError(q, "z_min");
  q = p;
  q.start[0] = std::nan("");
  expectError(q, "start");
  PeerSetup ok(p);
  try {
    ok.makePlanner("ompl-no-such-planner");
    ADD_FAILURE() << "expected an unknown-planner error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("ompl-no-such-planner"), std::string::npos) << e.what();
  }
}
