// The plan JSON schema: what `plan --json` writes, `walk --plan-json` reads back.
#include <cmath>
#include <map>
#include <stdexcept>

#include <gtest/gtest.h>

#include "humanoid_mldof/planning/plan_json.h"

using namespace humanoid_mldof;
using planning::PlanResult;

namespace {

PlanResult samplePlan() {
  PlanResult r;
  r.solved = true;
  r.planner = "multilevel-connect";
  r.seed = 4000000000u;
  r.time_s = 0.0123;
  r.nodes = 321;
  r.collision_checks = 4567;
  r.preview_checks = 89;
  r.level_switches = 3;
  r.path_length_m = 2.5;
  planning::PathState a, b;
  a.x = 0.1;
  a.y = -0.2;
  a.theta = 0.3;
  a.z = 0.649;
  b.x = 1.1;
  b.y = 0.4;
  b.theta = -1.25;
  b.z = 0.5;
  b.level = 2;
  r.path = {a, b};
  r.commands = {common::WalkCommand::move(0.5, -0.1, 0.2), common::WalkCommand::waist(-0.149)};
  return r;
}

}  // namespace

TEST(PlanJson, RoundTripKeepsEveryWrittenField) {
  const PlanResult in = samplePlan();
  const PlanResult out = planning::readPlanJson(planning::writePlanJson(in), "mem");
  EXPECT_EQ(out.solved, in.solved);
  EXPECT_EQ(out.planner, in.planner);
  EXPECT_EQ(out.seed, in.seed);
  EXPECT_DOUBLE_EQ(out.time_s, in.time_s);
  EXPECT_EQ(out.nodes, in.nodes);
  EXPECT_EQ(out.collision_checks, in.collision_checks);
  EXPECT_EQ(out.preview_checks, in.preview_checks);
  EXPECT_EQ(out.level_switches, in.level_switches);
  EXPECT_DOUBLE_EQ(out.path_length_m, in.path_length_m);
  ASSERT_EQ(out.path.size(), in.path.size());
  for (std::size_t i = 0; i < in.path.size(); ++i) {
    EXPECT_DOUBLE_EQ(out.path[i].x, in.path[i].x);
    EXPECT_DOUBLE_EQ(out.path[i].y, in.path[i].y);
    EXPECT_DOUBLE_EQ(out.path[i].theta, in.path[i].theta);
    EXPECT_DOUBLE_EQ(out.path[i].z, in.path[i].z);
    EXPECT_EQ(out.path[i].level, in.path[i].level);
  }
  ASSERT_EQ(out.commands.size(), 2u);
  EXPECT_EQ(out.commands[0].type, common::WalkCommand::Type::Move);
  EXPECT_DOUBLE_EQ(out.commands[0].dx, 0.5);
  EXPECT_DOUBLE_EQ(out.commands[0].dy, -0.1);
  EXPECT_DOUBLE_EQ(out.commands[0].dtheta, 0.2);
  EXPECT_EQ(out.commands[1].type, common::WalkCommand::Type::WaistHeight);
  EXPECT_DOUBLE_EQ(out.commands[1].dz, -0.149);
  EXPECT_TRUE(out.error.empty());
}

TEST(PlanJson, AnUnsolvedPlanKeepsItsError) {
  PlanResult in;
  in.planner = "full-rrt";
  in.error = "the start is in collision";
  const PlanResult out = planning::readPlanJson(planning::writePlanJson(in), "mem");
  EXPECT_FALSE(out.solved);
  EXPECT_EQ(out.error, in.error);
  EXPECT_TRUE(out.path.empty());
  EXPECT_TRUE(out.commands.empty());
}

TEST(PlanJson, NanIsWrittenAsNullAndReadBackAsNan) {
  PlanResult in = samplePlan();
  in.commands[0].dx = std::nan("");
  const std::string text = planning::writePlanJson(in);
  EXPECT_NE(text.find("\"dx\":null"), std::string::npos);
  EXPECT_TRUE(std::isnan(planning::readPlanJson(text, "mem").commands[0].dx));
}

TEST(PlanJson, ErrorsNameTheSourceAndTheFirstBadKey) {
  auto message = [](const std::string& text) {
    try {
      planning::readPlanJson(text, "f.json");
    } catch (const std::runtime_error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(message("{\"path\": []}"), "f.json: missing array 'commands'");
  EXPECT_EQ(message("{\"commands\": []}"), "f.json: missing array 'path'");
  EXPECT_EQ(message("{\"commands\": [{\"type\": \"move\", \"dx\": 1}], \"path\": []}"),
            "f.json: commands[0]: missing key 'dy'");
  EXPECT_EQ(message("{\"commands\": [{\"type\": \"jump\"}], \"path\": []}"),
            "f.json: commands[0]: unknown type 'jump' (move, waist or joints)");
  EXPECT_EQ(message("{\"commands\": [{\"type\": \"joints\"}], \"path\": []}"),
            "f.json: commands[0]: missing object 'joints' ({joint name: position [rad]})");
  EXPECT_EQ(message("{\"commands\": [{\"type\": \"joints\", \"joints\": [1]}], \"path\": []}"),
            "f.json: commands[0]: missing object 'joints' ({joint name: position [rad]})");
  EXPECT_EQ(message("{\"commands\": [{\"type\": \"joints\", \"joints\": {\"chest_pitch_joint\": "
                    "\"a\"}}], \"path\": []}"),
            "f.json: commands[0].joints.chest_pitch_joint: expected a number");
  EXPECT_EQ(message("{\"commands\": [], \"path\": [{\"x\": 0, \"y\": \"a\"}]}"),
            "f.json: path[0].y: expected a number");
  EXPECT_EQ(message("[1, 2]"), "f.json: expected the JSON object `plan --json` prints");
  EXPECT_EQ(message("{").rfind("f.json: not valid JSON", 0), 0u);
}

TEST(PlanJson, JointsCommandsRoundTripAsAnObjectOfNames) {
  PlanResult in = samplePlan();
  in.commands.push_back(common::WalkCommand::jointTargets({{"r_shoulder_roll_joint", -0.05},
                                                           {"l_shoulder_roll_joint", 0.05},
                                                           {"chest_pitch_joint", 0.4}}));
  in.commands.push_back(common::WalkCommand::move(0.2, 0.0, 0.0));
  const std::string text = planning::writePlanJson(in);
  EXPECT_NE(text.find("{\"joints\":{\"chest_pitch_joint\":0.4,\"l_shoulder_roll_joint\":0.05,"
                      "\"r_shoulder_roll_joint\":-0.05},\"type\":\"joints\"}"),
            std::string::npos)
      << text;
  const PlanResult out = planning::readPlanJson(text, "mem");
  ASSERT_EQ(out.commands.size(), 4u);
  const common::WalkCommand& c = out.commands[2];
  EXPECT_EQ(c.type, common::WalkCommand::Type::Joints);
  EXPECT_EQ(c.dx, 0.0);
  EXPECT_EQ(c.dz, 0.0);
  // The same targets (ordered by name: they move at once, the order means nothing).
  std::map<std::string, double> want(in.commands[2].joints.begin(), in.commands[2].joints.end());
  std::map<std::string, double> got(c.joints.begin(), c.joints.end());
  EXPECT_EQ(got, want);
  EXPECT_EQ(out.commands[3].type, common::WalkCommand::Type::Move);
  EXPECT_DOUBLE_EQ(out.commands[3].dx, 0.2);
  // A NaN target survives as NaN (the walker rejects it, naming the joint).
  in.commands[2].joints[0].second = std::nan("");
  EXPECT_TRUE(std::isnan(
      planning::readPlanJson(planning::writePlanJson(in), "mem").commands[2].joints.back().second));
  // A name given twice cannot be written as an object.
  in.commands[2].joints.push_back({"chest_pitch_joint", 0.1});
  EXPECT_THROW(planning::writePlanJson(in), std::runtime_error);
}
