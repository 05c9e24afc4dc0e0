// Upper-body joint commands through the whole walker chain: commands -> plan JSON -> pattern
// generator -> the executed motion, frame by frame, against the map with the arms where the
// walker streams them. An opening narrower than the hands' span: walked with the arms tucked it
// is free, with the nominal arms it is not (the check cannot pass vacuously). The scene is
// config/walks/arm_opening.yaml, the one the README's `walk --commands` figures use.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <limits>

#include "humanoid_mldof/collision/map_snapshot.h"
#include "humanoid_mldof/collision/whole_body_checker.h"
#include "humanoid_mldof/model/standing_balance.h"
#include "humanoid_mldof/planning/plan.h"
#include "humanoid_mldof/planning/plan_json.h"
#include "humanoid_mldof/walking/motion_check.h"
#include "humanoid_mldof/walking/multibody_zmp.h"
#include "humanoid_mldof/walking/pattern_generator.h"
#include "humanoid_mldof/world/scenario.h"

using namespace humanoid_mldof;
using walking::WalkCommand;
using walking::WalkCommands;

namespace {

using Targets = std::vector<std::pair<std::string, double>>;
const Targets kTucked = {{"l_shoulder_roll_joint", 0.0}, {"r_shoulder_roll_joint", 0.0}};

model::RobotModelConstPtr robot() {
  static const model::RobotModelConstPtr m = model::RobotModel::loadDefault();
  return m;
}

// Half the width of the body at posture q (base_link at the origin): the largest |y| of the
// exact collision shapes' boxes.
double halfWidth(collision::WholeBodyChecker& checker, const model::JointVector& q) {
  double w = 0.0;
  for (const auto& s : checker.exactWorldShapes(Eigen::Isometry3d::Identity(), q)) {
    Eigen::Vector3d lo, hi;
    collision::shapeAabb(s, &lo, &hi);
    w = std::max({w, std::fabs(lo.y()), std::fabs(hi.y())});
  }
  return w;
}

struct Walked {
  walking::WalkResult result;
  std::optional<walking::MotionCollision> hit;
  double min_zmp_margin = std::numeric_limits<double>::infinity();
};

// The commands as `plan --json` carries them, read back, walked and checked frame by frame.
Walked walkThroughJson(const WalkCommands& commands, const world::Scenario& scene) {
  planning::PlanResult plan;
  planning::PathState start;
  start.z = robot()->halfSittingWaistHeight();
  plan.path = {start};
  plan.commands = commands;
  const planning::PlanResult read =
      planning::readPlanJson(planning::writePlanJson(plan), "arm_opening.json");
  EXPECT_EQ(read.commands.size(), commands.size());
  const walking::PatternGenerator generator(robot(), walking::WalkingConfig::defaults());
  Walked w;
  w.result = generator.walk(read.commands, {0, 0, 0}, start.z);
  collision::WholeBodyChecker checker(
      robot(), collision::MapSnapshot::create(world::buildOctree(scene), {scene.floor_band}));
  w.hit = walking::checkMotion(checker, w.result.motion);
  const walking::WalkMotion& mo = w.result.motion;
  const auto zmp = walking::multibodyZmp(*robot(), mo);
  for (std::size_t k = 0; k < mo.size(); ++k)
    w.min_zmp_margin = std::min(w.min_zmp_margin,
                                walking::supportPolygon(mo.frames[k].support, mo.frames[k].l_sole,
                                                        mo.frames[k].r_sole, *robot())
                                    .signedMargin(zmp[k]));
  return w;
}

}  // namespace

TEST(WalkJoints, TuckedArmsPassAnOpeningNarrowerThanTheHandsThatNominalArmsHit) {
  const model::RobotModel& m = *robot();
  // Two walls across the path at x = 1.0 m; the gap between them, centred on y = 0.
  const world::Scenario scene = world::loadScenario("config/walks/arm_opening.yaml");
  ASSERT_EQ(scene.obstacles.size(), 2u);
  const world::Box& a = scene.obstacles[0];
  const world::Box& b = scene.obstacles[1];
  const double gap = (b.center.y() - 0.5 * b.size.y()) - (a.center.y() + 0.5 * a.size.y());
  EXPECT_NEAR(a.center.y() + 0.5 * a.size.y(), -0.5 * gap, 1e-9);
  collision::WholeBodyChecker checker(
      robot(), collision::MapSnapshot::create(world::buildOctree(scene), {scene.floor_band}));
  // The opening lies between the two postures' widths (the walk's sway needs a few cm more).
  model::JointVector tucked = m.halfSitting();
  for (const auto& [name, value] : kTucked) tucked[m.jointIndex(name)] = value;
  const double nominal_span = 2.0 * halfWidth(checker, m.halfSitting());
  const double tucked_span = 2.0 * halfWidth(checker, tucked);
  EXPECT_GT(nominal_span, 0.66);  // the hands' 0.67 m
  EXPECT_GT(nominal_span, gap);
  EXPECT_LT(tucked_span, gap - 0.06);

  // Tuck, walk through, arms back out: free at every 5 ms frame, balanced.
  const Targets out = {{"l_shoulder_roll_joint", 10 * M_PI / 180},
                       {"r_shoulder_roll_joint", -10 * M_PI / 180}};
  const Walked tuck =
      walkThroughJson({WalkCommand::jointTargets(kTucked), WalkCommand::move(2.2, 0, 0),
                       WalkCommand::jointTargets(out)},
                      scene);
  EXPECT_FALSE(tuck.hit.has_value())
      << "collision at t = " << tuck.hit->time_s << " s: " << tuck.hit->link;
  EXPECT_GT(tuck.min_zmp_margin, 0.01);
  // The arms really were tucked while the body was in the opening, and came out after.
  const walking::WalkMotion& mo = tuck.result.motion;
  const int l = m.jointIndex("l_shoulder_roll_joint");
  int in_opening = 0;
  for (std::size_t k = 0; k < mo.size(); ++k) {
    if (std::fabs(mo.frames[k].base.translation().x() - 1.0) > 0.3) continue;
    ++in_opening;
    ASSERT_EQ(mo.q(l, static_cast<Eigen::Index>(k)), 0.0) << k;
  }
  EXPECT_GT(in_opening, 100);
  EXPECT_NEAR(mo.q(l, static_cast<Eigen::Index>(mo.size() - 1)), 10 * M_PI / 180, 1e-12);
  EXPECT_GT(mo.frames.back().base.translation().x(), 2.0);

  // The same walk with the nominal arms hits the wall with an arm.
  const Walked nominal = walkThroughJson({WalkCommand::move(2.2, 0, 0)}, scene);
  ASSERT_TRUE(nominal.hit.has_value());
  const std::string& link = nominal.hit->link;
  EXPECT_TRUE(link.find("arm") != std::string::npos || link.find("wrist") != std::string::npos ||
              link.find("gripper") != std::string::npos || link.find("hand") != std::string::npos)
      << link;
  // Stopping inside the opening to put the arms back out there: standing tucked is free (the
  // last step sways the body only ~4 cm sideways, the ZMP reference being inside the soles),
  // and an arm hits the wall while the arms spread. The check sees the executed motion, the
  // joint motion included, not the planned poses.
  const Walked early =
      walkThroughJson({WalkCommand::jointTargets(kTucked), WalkCommand::move(1.0, 0, 0),
                       WalkCommand::jointTargets(out)},
                      scene);
  ASSERT_TRUE(early.hit.has_value());
  const walking::Phase* spread = nullptr;
  for (const walking::Phase& ph : early.result.plan.phases)
    if (ph.jointMotion()) spread = &ph;
  ASSERT_NE(spread, nullptr);
  EXPECT_GT(early.hit->time_s, spread->t_begin);
  EXPECT_LE(early.hit->time_s, spread->t_end);
  const std::string& arm = early.hit->link;
  EXPECT_TRUE(arm.find("arm") != std::string::npos || arm.find("wrist") != std::string::npos ||
              arm.find("gripper") != std::string::npos || arm.find("hand") != std::string::npos)
      << arm;
}

TEST(WalkJoints, ConsecutiveJointCommandsAreNotMerged) {
  // The planner merges runs of equal relative inputs; joint targets are absolute and distinct.
  const WalkCommands merged =
      planning::mergeCommands({WalkCommand::jointTargets({{"chest_pitch_joint", 0.2}}),
                               WalkCommand::jointTargets({{"chest_pitch_joint", 0.4}}),
                               WalkCommand::move(0.1, 0, 0), WalkCommand::move(0.1, 0, 0)});
  ASSERT_EQ(merged.size(), 3u);
  EXPECT_EQ(merged[0].joints.at(0).second, 0.2);
  EXPECT_EQ(merged[1].joints.at(0).second, 0.4);
  EXPECT_DOUBLE_EQ(merged[2].dx, 0.2);
}

// The shift the planner places a bent upper body with is where the walker puts base_link:
// standing at the posture (a joint command, then the CoM settles over the feet), base_link is
// the model's balanced offset from the soles' midpoint, and it moved from the half-sitting stance
// by StandingBalance's shift. A bent chest moves it back by far more than the standing sway
// margin, so the check is not vacuous.
TEST(WalkJoints, StandingBalanceIsWhereTheWalkerPutsTheBase) {
  const model::RobotModel& m = *robot();
  const model::StandingBalance balance(m);
  const walking::PatternGenerator generator(robot(), walking::WalkingConfig::defaults());
  struct Case {
    double waist;
    Targets targets;
  };
  const std::vector<Case> cases = {
      {0.449, {{"chest_pitch_joint", 30 * M_PI / 180}}},
      {0.40, {{"chest_pitch_joint", 40 * M_PI / 180}}},
      {0.60,
       {{"chest_pitch_joint", 20 * M_PI / 180},
        {"l_shoulder_pitch_joint", -40 * M_PI / 180},
        {"r_shoulder_roll_joint", 0.0}}},
      {0.55, {{"head_pitch_joint", 25 * M_PI / 180}}},
  };
  for (const Case& c : cases) {
    // The base in the soles' frame at the last (settled) frame of a standing walk.
    auto settled = [&](const WalkCommands& cmds) {
      const walking::WalkResult w = generator.walk(cmds, {0, 0, 0}, c.waist);
      const walking::WalkFrame& f = w.motion.frames.back();
      const Eigen::Vector2d mid = 0.5 * (f.l_sole.translation() + f.r_sole.translation()).head<2>();
      return std::make_pair(Eigen::Vector2d(f.base.translation().head<2>() - mid),
                            model::JointVector(w.motion.q.col(w.motion.q.cols() - 1)));
    };
    const auto [nominal, q_nominal] = settled({});
    const auto [bent, q] = settled({WalkCommand::jointTargets(c.targets)});
    for (const auto& [name, value] : c.targets) ASSERT_NEAR(q[m.jointIndex(name)], value, 1e-12);
    EXPECT_LT((balance.baseOffset(c.waist, q) - bent).norm(), 1e-3) << c.waist;
    EXPECT_LT((balance.baseOffset(c.waist, q_nominal) - nominal).norm(), 1e-3) << c.waist;
    const model::StandingBalance::Result r = balance.at(c.waist, q);
    EXPECT_LT((r.shift - (bent - nominal)).norm(), 1e-3) << c.waist;
    // The legs keep the soles where the standing posture has them.
    const model::LinkPoses stand = m.forwardKinematics(m.standingPosture(c.waist));
    const model::LinkPoses at = m.forwardKinematics(r.q);
    for (const char* sole : {"l_sole", "r_sole"}) {
      const int i = m.linkIndex(sole);
      Eigen::Vector3d p = at[i].translation();
      p.head<2>() += r.shift;
      EXPECT_LT((p - stand[i].translation()).norm(), 1e-9) << sole;
    }
  }
  model::JointVector chest = m.halfSitting();
  chest[m.jointIndex("chest_pitch_joint")] = 30 * M_PI / 180;
  EXPECT_LT(balance.at(0.449, chest).shift.x(), -0.07);
  EXPECT_LT((balance.at(0.5, m.halfSitting()).shift).norm(), 1e-9);
}

// The checker places a state with the chest bent where the walker puts the body: its exact
// upper-body shapes are the walker's standing frame's, moved by the half-sitting stance's offset
// (which the sway margins cover).
TEST(WalkJoints, CheckerPlacesABentChestWhereTheWalkerStands) {
  const model::RobotModel& m = *robot();
  const world::Scenario scene = world::loadScenario("config/walks/arm_opening.yaml");
  collision::WholeBodyChecker checker(
      robot(), collision::MapSnapshot::create(world::buildOctree(scene), {scene.floor_band}));
  const walking::PatternGenerator generator(robot(), walking::WalkingConfig::defaults());
  const double z = 0.449, pitch = 40 * M_PI / 180;
  const walking::WalkResult nominal = generator.walk({}, {0, 0, 0}, z);
  const walking::WalkResult bent =
      generator.walk({WalkCommand::jointTargets({{"chest_pitch_joint", pitch}})}, {0, 0, 0}, z);
  Eigen::Isometry3d base = bent.motion.frames.back().base;
  base.translation().head<2>() -= nominal.motion.frames.back().base.translation().head<2>();
  const collision::PlacedShapes walked =
      checker.exactWorldShapes(base, bent.motion.q.col(bent.motion.q.cols() - 1));
  model::BodyState s;
  s.waist_height = z;
  s.joint_overrides = {{m.jointIndex("chest_pitch_joint"), pitch}};
  const collision::PlacedShapes planned = checker.exactWorldShapes(s);
  ASSERT_EQ(walked.size(), planned.size());
  // The legs: the walker's soles stay under the planned stance, the model's at half-sitting's
  // offset from base_link (the step envelope stands for them in the planner's checks).
  std::vector<bool> leg(m.links().size(), false);
  for (model::Side side : {model::Side::Left, model::Side::Right})
    leg[m.linkIndex(m.joints()[m.legJoints(side)[0]].child_link)] = true;
  for (std::size_t i = 1; i < m.links().size(); ++i)
    leg[i] = leg[i] || (m.links()[i].parent >= 0 && leg[m.links()[i].parent]);
  const int head = m.linkIndex("head");
  double head_x = 0.0;
  for (std::size_t i = 0; i < walked.size(); ++i) {
    ASSERT_EQ(walked[i].link, planned[i].link);
    if (leg[walked[i].link]) continue;
    EXPECT_LT((walked[i].pose.translation() - planned[i].pose.translation()).norm(), 1e-3)
        << m.links()[walked[i].link].name;
    if (walked[i].link == head) head_x = planned[i].pose.translation().x();
  }
  // Without the shift the head would be 10 cm further forward.
  model::JointVector q = m.standingPosture(z);
  q[m.jointIndex("chest_pitch_joint")] = pitch;
  int heads = 0;
  for (const auto& sh :
       checker.exactWorldShapes(Eigen::Isometry3d(Eigen::Translation3d(0, 0, z)), q)) {
    if (sh.link != head) continue;
    ++heads;
    EXPECT_GT(sh.pose.translation().x() - head_x, 0.08);
  }
  EXPECT_GT(heads, 0);
}

// Each upper-body scene planned by the multi-level planner with config/planner_upper_body.yaml
// (fixed seeds), walked, the executed motion checked frame by frame (arms and chest where the
// walker streams them) and the multibody ZMP inside the support polygon.
class UpperBodyPlanAndWalk
    : public ::testing::TestWithParam<std::pair<std::string, std::uint32_t>> {};

TEST_P(UpperBodyPlanAndWalk, ExecutedMotionFreeAndZmpInside) {
  const auto& [name, seed] = GetParam();
  planning::PlanRequest req;
  req.scenario = world::loadScenario("config/scenarios/upper_body/" + name + ".yaml");
  const auto map = collision::MapSnapshot::create(world::buildOctree(req.scenario),
                                                  {req.scenario.floor_band});
  req.map = map;
  req.robot = robot();
  req.config = planning::loadPlannerConfig("config/planner_upper_body.yaml");
  req.seed = seed;
  req.time_limit_s = 20.0;
  const planning::PlanResult plan = planning::plan(req);
  ASSERT_TRUE(plan.solved) << name << ": " << plan.error;
  const walking::PatternGenerator generator(robot(), walking::WalkingConfig::defaults());
  const auto& start = plan.path.front();
  const walking::WalkResult walk =
      generator.walk(plan.commands, {start.x, start.y, start.theta}, start.z);
  const walking::WalkMotion& mo = walk.motion;
  ASSERT_GT(mo.size(), 1u);
  collision::WholeBodyChecker checker(robot(), map);
  const auto hit = walking::checkMotion(checker, mo);
  EXPECT_FALSE(hit.has_value()) << name << ": " << hit->link << " collides at t = " << hit->time_s
                                << " s";
  const auto zmp = walking::multibodyZmp(*robot(), mo);
  double margin = std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k < mo.size(); ++k)
    margin = std::min(margin, walking::supportPolygon(mo.frames[k].support, mo.frames[k].l_sole,
                                                      mo.frames[k].r_sole, *robot())
                                  .signedMargin(zmp[k]));
  EXPECT_GT(margin, 0.0) << name << ": multibody ZMP leaves the support polygon";
  std::cout << name << " seed " << seed << ": " << plan.commands.size() << " commands, walk "
            << mo.frames.back().t << " s, min multibody ZMP margin " << margin << " m\n";
  EXPECT_EQ(mo.joint_limit_violations, 0) << mo.first_limit_violation;
  int joints = 0;
  for (const auto& c : plan.commands) joints += c.type == WalkCommand::Type::Joints;
  if (name != "arm_slit") {
    EXPECT_GT(joints, 0) << name;
  }
}

INSTANTIATE_TEST_SUITE_P(Scenes, UpperBodyPlanAndWalk,
                         ::testing::Values(std::make_pair(std::string("arm_slit"), 1u),
                                           std::make_pair(std::string("chest_beam"), 1u),
                                           std::make_pair(std::string("chest_beam"), 3u),
                                           std::make_pair(std::string("lintel_doorway"), 3u),
                                           std::make_pair(std::string("lintel_doorway"), 4u),
                                           std::make_pair(std::string("upper_body_course"), 4u)));

// The plan starts in the posture the robot has (walking_node's walk_state.stop_*): lowered waist,
// bent chest and a tucked arm, in free space. The commands begin with the return to nominal,
// and the walk from that posture (the walker starts there) is free and ends nominal.
namespace {

planning::PlanRequest startPostureRequest(const world::Scenario& scene, double waist,
                                          const Targets& joints) {
  planning::PlanRequest req;
  req.scenario = scene;
  req.map = collision::MapSnapshot::create(world::buildOctree(scene), {scene.floor_band});
  req.robot = robot();
  req.config = planning::loadPlannerConfig("config/planner.yaml");
  req.seed = 1;
  req.time_limit_s = 10.0;
  req.start_posture = planning::StartPosture{waist, joints};
  return req;
}

// Free space around the start; a block beside the way to the goal.
world::Scenario openScene() {
  world::Scenario s;
  s.name = "start_posture_open";
  s.bounds = {-1.0, 3.0, -1.5, 1.5};
  s.start = {0.0, 0.0, 0.0};
  s.goal = {2.0, 0.3, 0.0};
  world::Box b;
  b.size = {0.3, 0.3, 1.0};
  b.center = {1.0, -0.8, 0.5};
  s.obstacles = {b};
  return s;
}

}  // namespace

TEST(StartPosture, PlanBeginsWithTheReturnToNominalAndTheWalkFromThatPostureIsFree) {
  const model::RobotModel& m = *robot();
  const world::Scenario scene = openScene();
  const double z0 = 0.45, pitch = 0.5;
  const Targets joints = {{"chest_pitch_joint", pitch}, {"l_shoulder_roll_joint", 0.0}};
  const planning::PlanRequest req = startPostureRequest(scene, z0, joints);
  const planning::PlanResult plan = planning::plan(req);
  ASSERT_TRUE(plan.solved) << plan.error;
  ASSERT_GE(plan.commands.size(), 3u);
  const model::JointVector half = m.halfSitting();
  EXPECT_EQ(plan.commands[0].type, WalkCommand::Type::WaistHeight);
  EXPECT_NEAR(plan.commands[0].dz, m.halfSittingWaistHeight() - z0, 1e-9);
  ASSERT_EQ(plan.commands[1].type, WalkCommand::Type::Joints);
  ASSERT_EQ(plan.commands[1].joints.size(), 2u);
  for (const auto& [name, target] : plan.commands[1].joints)
    EXPECT_NEAR(target, half[m.jointIndex(name)], 1e-12) << name;
  // The path begins with the start state in its posture (planned joints), then nominal.
  ASSERT_GE(plan.path.size(), 2u);
  EXPECT_DOUBLE_EQ(plan.path[0].z, z0);
  EXPECT_NEAR(plan.path[1].z, m.halfSittingWaistHeight(), 1e-9);

  model::JointVector q0 = half;
  for (const auto& [name, value] : joints) q0[m.jointIndex(name)] = value;
  const walking::PatternGenerator generator(robot(), walking::WalkingConfig::defaults());
  const walking::WalkResult walk = generator.walk(plan.commands, {0, 0, 0}, z0, q0);
  const walking::WalkMotion& mo = walk.motion;
  ASSERT_GT(mo.size(), 1u);
  collision::WholeBodyChecker checker(robot(), req.map);
  const auto hit = walking::checkMotion(checker, mo);
  EXPECT_FALSE(hit.has_value()) << hit->link << " collides at t = " << hit->time_s << " s";
  EXPECT_EQ(mo.joint_limit_violations, 0) << mo.first_limit_violation;
  EXPECT_NEAR(walk.plan.final_waist, m.halfSittingWaistHeight(), 1e-9);
  for (const auto& [name, value] : joints) {
    const int j = m.jointIndex(name);
    EXPECT_NEAR(walk.plan.final_posture[j], half[j], 1e-9) << name;
    EXPECT_NEAR(mo.q(j, mo.q.cols() - 1), half[j], 1e-9) << name;
  }
  // Absent and nominal start postures plan the same walk as before.
  planning::PlanRequest nominal = req;
  nominal.start_posture = planning::StartPosture{m.halfSittingWaistHeight(), {}};
  planning::PlanRequest absent = req;
  absent.start_posture.reset();
  const planning::PlanResult a = planning::plan(nominal), b = planning::plan(absent);
  ASSERT_TRUE(a.solved && b.solved) << a.error << b.error;
  ASSERT_EQ(a.commands.size(), b.commands.size());
  ASSERT_EQ(a.commands.size() + 2, plan.commands.size());
  for (std::size_t i = 0; i < a.commands.size(); ++i) {
    EXPECT_EQ(a.commands[i].type, b.commands[i].type);
    EXPECT_EQ(a.commands[i].dx, plan.commands[i + 2].dx);
    EXPECT_EQ(a.commands[i].dy, plan.commands[i + 2].dy);
    EXPECT_EQ(a.commands[i].dtheta, plan.commands[i + 2].dtheta);
  }
}

// Crouched under a beam the upright head would hit: standing up there collides, the plan fails
// naming the return (no crash, no plan that the walker would execute into the beam).
TEST(StartPosture, AReturnThatCollidesFailsNamingIt) {
  world::Scenario scene = openScene();
  world::Box beam;  // underside 1.36 m: the head top is 1.54 m upright, 1.25 m at waist 0.36 m
  beam.size = {0.6, 3.0, 0.2};
  beam.center = {0.0, 0.0, 1.46};
  scene.obstacles.push_back(beam);
  const planning::PlanResult low =
      planning::plan(startPostureRequest(scene, 0.36, {{"chest_pitch_joint", 0.4}}));
  EXPECT_FALSE(low.solved);
  EXPECT_NE(low.error.find("start posture: returning the waist (0.36 -> "), std::string::npos)
      << low.error;
  EXPECT_NE(low.error.find("chest_pitch_joint (0.4 -> "), std::string::npos) << low.error;
  EXPECT_NE(low.error.find("collides with the map"), std::string::npos) << low.error;
  // The same crouch without the beam returns.
  EXPECT_TRUE(
      planning::plan(startPostureRequest(openScene(), 0.36, {{"chest_pitch_joint", 0.4}})).solved);
}

TEST(StartPosture, BadInputIsRejectedNamingIt) {
  const world::Scenario scene = openScene();
  const double z = robot()->halfSittingWaistHeight();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const std::vector<std::pair<planning::PlanRequest, std::string>> cases = {
      {startPostureRequest(scene, z, {{"no_such_joint", 0.0}}), "unknown joint 'no_such_joint'"},
      {startPostureRequest(scene, z, {{"l_knee_joint", 0.5}}), "'l_knee_joint' is a leg joint"},
      {startPostureRequest(scene, z, {{"chest_pitch_joint", nan}}),
       "chest_pitch_joint = nan is not finite"},
      {startPostureRequest(scene, z, {{"chest_pitch_joint", 2.0}}),
       "chest_pitch_joint = 2 rad is outside its limits"},
      {startPostureRequest(scene, z, {{"chest_pitch_joint", 0.1}, {"chest_pitch_joint", 0.2}}),
       "joint 'chest_pitch_joint' given twice"},
      {startPostureRequest(scene, nan, {}), "waist height nan is not finite"},
      {startPostureRequest(scene, 1.5, {}), "waist height 1.5 m is outside the robot's"},
  };
  for (const auto& [req, expected] : cases) {
    const planning::PlanResult r = planning::plan(req);
    EXPECT_FALSE(r.solved) << expected;
    EXPECT_NE(r.error.find("start posture: " + expected), std::string::npos)
        << "expected '" << expected << "', got '" << r.error << "'";
  }
}
