#include "humanoid_mldof/benchmark/ompl_peers.h"

#include "humanoid_mldof/benchmark/qrrt_peer.h"
#include "humanoid_mldof/common/angles.h"
#include "humanoid_mldof/planning/path_skeleton.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <utility>

#include <limits>

#include <ompl/base/MotionValidator.h>
#include <ompl/base/ProjectionEvaluator.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/base/spaces/SE2StateSpace.h>
#include <ompl/control/DirectedControlSampler.h>
#include <ompl/control/StatePropagator.h>
#include <ompl/control/planners/rrt/RRT.h>
#include <ompl/control/spaces/RealVectorControlSpace.h>
#include <ompl/geometric/planners/kpiece/KPIECE1.h>
#include <ompl/geometric/planners/kpiece/LBKPIECE1.h>
#include <ompl/geometric/planners/prm/LazyPRM.h>
#include <ompl/geometric/planners/prm/PRM.h>
#include <ompl/geometric/planners/rrt/BiTRRT.h>
#include <ompl/geometric/planners/rrt/RRT.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>

namespace ob = ompl::base;
namespace oc = ompl::control;
namespace og = ompl::geometric;

namespace humanoid_mldof {
namespace benchmark {

namespace {

using common::wrapAngle;

// One discrete input per propagation step (duration = steps × step size 1).
class DiscreteInputPropagator : public oc::StatePropagator {
 public:
  DiscreteInputPropagator(oc::SpaceInformation* si, const PeerSetup* setup)
      : oc::StatePropagator(si), setup_(setup) {}
  void propagate(const ob::State* state, const oc::Control* control, double duration,
                 ob::State* result) const override {
    const int n = static_cast<int>(setup_->problem().inputs.size());
    const int k = std::clamp(
        static_cast<int>(
            std::lround(control->as<oc::RealVectorControlSpace::ControlType>()->values[0])),
        0, n - 1);
    const long steps = std::max(0L, std::lround(duration / si_->getPropagationStepSize()));
    Xytz v = setup_->toXytz(state);
    for (long i = 0; i < steps; ++i) v = setup_->applyInput(v, k);
    setup_->fromXytz(v, result);
  }

 private:
  const PeerSetup* setup_;
};

// Tries EVERY discrete input from the source, then keeps the in-bounds, collision-free result
// nearest to the target (validity checked in order of distance, so usually one check) — the
// same rule as the multi-level planner's GEN_STATE. Returns 0 steps when all are blocked.
class NearestInputSampler : public oc::DirectedControlSampler {
 public:
  NearestInputSampler(const oc::SpaceInformation* si, const PeerSetup* setup)
      : oc::DirectedControlSampler(si), setup_(setup) {
    for (std::size_t i = 0; i < setup_->problem().inputs.size(); ++i) {
      candidates_.push_back(si_->allocState());
    }
    order_.resize(candidates_.size());
  }
  ~NearestInputSampler() override {
    for (auto* s : candidates_) si_->freeState(s);
  }
  unsigned int sampleTo(oc::Control* control, const ob::State* source, ob::State* dest) override {
    const Xytz from = setup_->toXytz(source);
    for (std::size_t k = 0; k < candidates_.size(); ++k) {
      setup_->fromXytz(setup_->applyInput(from, static_cast<int>(k)), candidates_[k]);
      order_[k] = {si_->distance(candidates_[k], dest), static_cast<int>(k)};
    }
    std::sort(order_.begin(), order_.end());
    for (const auto& o : order_) {
      ob::State* c = candidates_[o.second];
      if (!si_->satisfiesBounds(c)) continue;
      if (!setup_->motionValid(from, setup_->toXytz(c))) continue;
      si_->copyState(dest, c);
      control->as<oc::RealVectorControlSpace::ControlType>()->values[0] = o.second;
      return 1;
    }
    return 0;
  }
  unsigned int sampleTo(oc::Control* control, const oc::Control* /*previous*/,
                        const ob::State* source, ob::State* dest) override {
    return sampleTo(control, source, dest);
  }

 private:
  const PeerSetup* setup_;
  std::vector<ob::State*> candidates_;
  std::vector<std::pair<double, int>> order_;
};

// One turn input measures as one translation input (see the header).
std::shared_ptr<ob::SE2StateSpace> makeSe2(const PeerProblem& p) {
  return planning::makeSe2Space(p.x_min, p.x_max, p.y_min, p.y_max, p.step_m, p.step_rad);
}

void require(bool ok, const std::string& what) {
  if (!ok) throw std::invalid_argument("PeerProblem: " + what);
}

}  // namespace

NearEnoughGoal::NearEnoughGoal(const ob::SpaceInformationPtr& si,
                               std::function<double(const ob::State*)> distance_to_goal)
    : ob::GoalState(si), distance_to_goal_(std::move(distance_to_goal)) {}

double NearEnoughGoal::distanceGoal(const ob::State* st) const { return distance_to_goal_(st); }

const std::vector<std::string>& PeerSetup::plannerNames() {
  static const std::vector<std::string> kNames = {
      "ompl-rrtconnect", "ompl-rrt",     "ompl-bitrrt", "ompl-kpiece1",    "ompl-lbkpiece1",
      "ompl-prm",        "ompl-lazyprm", "ompl-qrrt",   "ompl-control-rrt"};
  return kNames;
}

bool PeerSetup::hasRange(const std::string& name) {
  return name != "ompl-prm" && name != "ompl-control-rrt" &&
         std::find(plannerNames().begin(), plannerNames().end(), name) != plannerNames().end();
}

double PeerSetup::rangeOf(const ob::Planner& planner) {
  // The planners' own getters: the parameter strings are rounded.
  if (const auto* q = dynamic_cast<const QrrtPeer*>(&planner)) return q->fullLevelRange();
  if (const auto* p = dynamic_cast<const og::RRTConnect*>(&planner)) return p->getRange();
  if (const auto* p = dynamic_cast<const og::RRT*>(&planner)) return p->getRange();
  if (const auto* p = dynamic_cast<const og::BiTRRT*>(&planner)) return p->getRange();
  if (const auto* p = dynamic_cast<const og::KPIECE1*>(&planner)) return p->getRange();
  if (const auto* p = dynamic_cast<const og::LBKPIECE1*>(&planner)) return p->getRange();
  if (const auto* p = dynamic_cast<const og::LazyPRM*>(&planner)) return p->getRange();
  return std::numeric_limits<double>::quiet_NaN();
}

PeerSetup::PeerSetup(PeerProblem problem) : problem_(std::move(problem)) {
  const PeerProblem& p = problem_;
  require(p.x_max > p.x_min && p.y_max > p.y_min, "bounds: need x_min < x_max and y_min < y_max");
  require(p.z_max > p.z_min, "z_min/z_max: need z_min < z_max");
  require(p.step_m > 0 && p.step_rad > 0, "step_m and step_rad must be > 0");
  require(p.check_step_m > 0 && p.check_step_rad > 0,
          "check_step_m and check_step_rad must be > 0");
  require(!p.inputs.empty(), "inputs: the input set is empty");
  require(static_cast<bool>(p.is_free), "is_free: no validity function");
  require(static_cast<bool>(p.goal_distance), "goal_distance: no metric");
  require(p.goal_tolerance > 0, "goal_tolerance must be > 0");
  for (double v : {p.start[0], p.start[1], p.start[2], p.start[3], p.goal[0], p.goal[1], p.goal[2],
                   p.goal[3]}) {
    require(std::isfinite(v), "start/goal: not finite");
  }

  // SE2 × R(z), the space plan()'s path skeleton is simplified in too.
  space_ = planning::makeSe2xZSpace(p.x_min, p.x_max, p.y_min, p.y_max, p.z_min, p.z_max, p.step_m,
                                    p.step_rad);
  // A range-long motion is checked at its end only (one check per step, like one input).
  const double resolution = std::min(1.0, p.step_m / space_->getMaximumExtent());

  si_ = std::make_shared<ob::SpaceInformation>(space_);
  si_->setStateValidityChecker([this](const ob::State* s) { return problem_.is_free(toXytz(s)); });
  si_->setStateValidityCheckingResolution(resolution);
  si_->setMotionValidator(std::make_shared<planning::XytzMotionValidator>(
      si_.get(), [this](const Xytz& a, const Xytz& b) { return motionValid(a, b); },
      problem_.check_step_m, problem_.check_step_rad));
  si_->setup();

  // QRRT's (x, y, θ) level: free at the lowest or at the nominal waist (relaxation, see header).
  base_space_ = makeSe2(p);
  base_si_ = std::make_shared<ob::SpaceInformation>(base_space_);
  base_si_->setStateValidityChecker([this](const ob::State* s) {
    const auto* se2 = s->as<ob::SE2StateSpace::StateType>();
    const Xytz low{se2->getX(), se2->getY(), se2->getYaw(), problem_.z_min};
    if (problem_.is_free(low)) return true;
    const Xytz nominal{se2->getX(), se2->getY(), se2->getYaw(), problem_.nominal_z};
    return problem_.is_free(nominal);
  });
  base_si_->setStateValidityCheckingResolution(
      std::min(1.0, p.step_m / base_space_->getMaximumExtent()));
  base_si_->setup();

  // Discrete inputs as a 1-D control (the input index), one input per step.
  auto cspace = std::make_shared<oc::RealVectorControlSpace>(space_, 1);
  ob::RealVectorBounds cbounds(1);
  cbounds.setLow(0.0);
  cbounds.setHigh(static_cast<double>(p.inputs.size() - 1));
  cspace->setBounds(cbounds);
  control_si_ = std::make_shared<oc::SpaceInformation>(space_, cspace);
  control_si_->setStateValidityChecker(
      [this](const ob::State* s) { return problem_.is_free(toXytz(s)); });
  control_si_->setStateValidityCheckingResolution(resolution);
  control_si_->setStatePropagator(
      std::make_shared<DiscreteInputPropagator>(control_si_.get(), this));
  control_si_->setPropagationStepSize(1.0);
  control_si_->setMinMaxControlDuration(1, 1);
  control_si_->setDirectedControlSamplerAllocator([this](const oc::SpaceInformation* si) {
    return std::make_shared<NearestInputSampler>(si, this);
  });
  control_si_->setup();
}

PeerSetup::~PeerSetup() = default;

Xytz PeerSetup::toXytz(const ob::State* s) const { return planning::toXytz(s); }

void PeerSetup::fromXytz(const Xytz& v, ob::State* s) const { planning::fromXytz(v, s); }

bool PeerSetup::motionValid(const Xytz& a, const Xytz& b) const {
  const PeerProblem& p = problem_;
  if (!p.is_free(b)) return false;
  if (p.motion_free) return p.motion_free(a, b);
  const double dth = std::remainder(b[2] - a[2], 2.0 * M_PI);
  const int n = std::max(
      1, static_cast<int>(std::ceil(std::max({std::hypot(b[0] - a[0], b[1] - a[1]) / p.check_step_m,
                                              std::abs(b[3] - a[3]) / p.check_step_m,
                                              std::abs(dth) / p.check_step_rad}))));
  for (int k = 1; k < n; ++k) {
    const double t = static_cast<double>(k) / n;
    if (!p.is_free({a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1]), wrapAngle(a[2] + t * dth),
                    a[3] + t * (b[3] - a[3])})) {
      return false;
    }
  }
  return true;
}

Xytz PeerSetup::applyInput(const Xytz& from, int index) const {
  const Xytz& u = problem_.inputs.at(static_cast<std::size_t>(index));
  const double c = std::cos(from[2]), s = std::sin(from[2]);
  return {from[0] + c * u[0] - s * u[1], from[1] + s * u[0] + c * u[1], wrapAngle(from[2] + u[2]),
          from[3] + u[3]};
}

void PeerSetup::setStartAndGoal(ob::ProblemDefinition& pdef) const {
  const ob::SpaceInformationPtr& si = pdef.getSpaceInformation();
  pdef.clearStartStates();
  pdef.clearSolutionPaths();
  ob::ScopedState<> start(si->getStateSpace());
  fromXytz(problem_.start, start.get());
  pdef.addStartState(start);
  auto goal = std::make_shared<NearEnoughGoal>(
      si, [this](const ob::State* s) { return problem_.goal_distance(toXytz(s), problem_.goal); });
  ob::ScopedState<> g(si->getStateSpace());
  fromXytz(problem_.goal, g.get());
  goal->setState(g);
  goal->setThreshold(problem_.goal_tolerance);
  pdef.setGoal(goal);
}

ob::ProblemDefinitionPtr PeerSetup::makeProblemDefinition(bool control) const {
  auto pdef = std::make_shared<ob::ProblemDefinition>(
      control ? std::static_pointer_cast<ob::SpaceInformation>(control_si_) : si_);
  setStartAndGoal(*pdef);
  return pdef;
}

ob::PlannerPtr PeerSetup::makePlanner(const std::string& name, double range) const {
  // Named like the benchmark names them; everything else stays at OMPL's defaults.
  auto geometric = [&](auto planner) -> ob::PlannerPtr {
    if (range > 0) planner->setRange(range);
    planner->setName(name);
    return planner;
  };
  if (name == "ompl-rrtconnect") return geometric(std::make_shared<og::RRTConnect>(si_));
  if (name == "ompl-rrt") return geometric(std::make_shared<og::RRT>(si_));
  if (name == "ompl-bitrrt") return geometric(std::make_shared<og::BiTRRT>(si_));
  if (name == "ompl-kpiece1") return geometric(std::make_shared<og::KPIECE1>(si_));
  if (name == "ompl-lbkpiece1") return geometric(std::make_shared<og::LBKPIECE1>(si_));
  if (name == "ompl-lazyprm") return geometric(std::make_shared<og::LazyPRM>(si_));
  if (name == "ompl-prm") {
    auto p = std::make_shared<og::PRM>(si_);
    p->setName(name);
    return p;
  }
  if (name == "ompl-qrrt") {
    std::vector<ob::SpaceInformationPtr> levels{base_si_, si_};
    return std::make_shared<QrrtPeer>(levels, range);
  }
  if (name == "ompl-control-rrt") {
    auto p = std::make_shared<oc::RRT>(control_si_);
    p->setName(name);
    return p;
  }
  std::string known;
  for (const auto& n : plannerNames()) known += (known.empty() ? "" : ", ") + n;
  throw std::invalid_argument("unknown OMPL peer planner '" + name + "' (known: " + known + ")");
}

}  // namespace benchmark
}  // namespace humanoid_mldof
