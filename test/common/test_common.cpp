// The shared vocabulary and the YAML reading layer.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "humanoid_mldof/common/angles.h"
#include "humanoid_mldof/common/body_part.h"
#include "humanoid_mldof/common/planar_pose.h"
#include "humanoid_mldof/common/step_limits.h"
#include "humanoid_mldof/common/yaml_reader.h"

namespace hc = humanoid_mldof::common;

namespace {

// The message of the ConfigError f() throws ("no error" if none).
template <class F>
std::string errorOf(F f) {
  try {
    f();
  } catch (const hc::ConfigError& e) {
    return e.what();
  }
  return "no error";
}

}  // namespace

TEST(Angles, WrapIsHalfOpen) {
  EXPECT_DOUBLE_EQ(hc::wrapAngle(M_PI), M_PI);
  EXPECT_DOUBLE_EQ(hc::wrapAngle(-M_PI), M_PI);
  EXPECT_NEAR(hc::wrapAngle(3 * M_PI / 2), -M_PI / 2, 1e-15);
  EXPECT_NEAR(hc::wrapAngle(-7 * M_PI / 2), M_PI / 2, 1e-14);
  EXPECT_DOUBLE_EQ(90 * hc::kDegToRad, M_PI / 2);
  EXPECT_DOUBLE_EQ(M_PI * hc::kRadToDeg, 180.0);
}

TEST(PlanarPose, ComposeInverseRelative) {
  const hc::PlanarPose a{1.0, 2.0, M_PI / 2}, step{0.5, 0.1, 0.3};
  const hc::PlanarPose b = hc::compose(a, step);
  // Facing +y: forward is +y, left is -x.
  EXPECT_NEAR(b.x, 1.0 - 0.1, 1e-12);
  EXPECT_NEAR(b.y, 2.0 + 0.5, 1e-12);
  EXPECT_NEAR(b.theta, M_PI / 2 + 0.3, 1e-12);
  const hc::PlanarPose r = hc::relative(a, b);
  EXPECT_NEAR(r.x, step.x, 1e-12);
  EXPECT_NEAR(r.y, step.y, 1e-12);
  EXPECT_NEAR(r.theta, step.theta, 1e-12);
  const hc::PlanarPose id = hc::compose(a, hc::inverse(a));
  EXPECT_NEAR(id.x, 0.0, 1e-12);
  EXPECT_NEAR(id.y, 0.0, 1e-12);
  EXPECT_NEAR(id.theta, 0.0, 1e-12);
  // The relative yaw takes the short way round.
  EXPECT_NEAR(hc::relative({0, 0, 3.0}, {0, 0, -3.0}).theta, 2 * M_PI - 6.0, 1e-12);
}

TEST(BodyPart, NamesRoundTrip) {
  for (int i = 0; i < hc::kNumBodyParts; ++i) {
    const auto part = static_cast<hc::BodyPart>(i);
    hc::BodyPart back = hc::BodyPart::Head;
    ASSERT_TRUE(hc::bodyPartFromName(hc::toString(part), &back));
    EXPECT_EQ(back, part);
  }
  hc::BodyPart p;
  EXPECT_FALSE(hc::bodyPartFromName("foot", &p));
  EXPECT_EQ(hc::bodyPartNames(), "head, torso, left_hand, right_hand, left_elbow, right_elbow");
}

TEST(YamlReader, OnePolicy) {
  const hc::YamlReader r("f.yaml");
  const YAML::Node root = r.load("a: 1\nb: {c: x}\nd:\n", "file");
  EXPECT_EQ(errorOf([&] {
              r.checkKeys(root, "", {"a", "b"});
            }),
            "f.yaml: d: unknown key (allowed: a, b) (line 3)");
  EXPECT_EQ(errorOf([&] { r.checkKeys(r.load("a: 1\na: 2\n", "file"), "", {"a"}); }),
            "f.yaml: a: duplicate key (line 2)");
  EXPECT_EQ(errorOf([&] { r.required(root, "", "e"); }).rfind("f.yaml: e: missing required key", 0),
            0u);
  EXPECT_EQ(errorOf([&] { r.required(root, "", "d"); }), "f.yaml: d: has no value (line 3)");
  EXPECT_EQ(errorOf([&] { r.optional(root, "", "d"); }), "f.yaml: d: has no value (line 3)");
  EXPECT_FALSE(r.optional(root, "", "e").IsDefined());
  EXPECT_EQ(r.number(root, "", "e", 7.5), 7.5);  // an absent optional key: its default
  EXPECT_EQ(r.number(root, "", "a", 7.5), 1.0);
  EXPECT_EQ(errorOf([&] { r.number(root["b"]["c"], "b.c"); }),
            "f.yaml: b.c: expected a number, got 'x' (line 2)");
  EXPECT_NE(errorOf([&] {
              r.number(r.load("v: .nan", "file")["v"], "v");
            }).find("v: expected a finite number"),
            std::string::npos);
  EXPECT_NE(errorOf([&] { r.load("a: [", "file"); }).find("f.yaml: YAML syntax error"),
            std::string::npos);
  EXPECT_EQ(errorOf([&] { r.load("", "thing"); }), "f.yaml: empty thing");
  EXPECT_TRUE(r.load("", "thing", true).IsNull());
  EXPECT_NE(errorOf([] {
              hc::readTextFile("/nonexistent/x.yaml", "file");
            }).find("/nonexistent/x.yaml: cannot open"),
            std::string::npos);
}

TEST(StepLimits, LoadedFromWalkingYaml) {
  // The packaged file holds the built-in defaults.
  const hc::StepLimits packaged = hc::loadStepLimits();
  const hc::StepLimits def;
  EXPECT_EQ(packaged.max_forward, def.max_forward);
  EXPECT_EQ(packaged.max_backward, def.max_backward);
  EXPECT_EQ(packaged.max_lateral, def.max_lateral);
  EXPECT_EQ(packaged.max_turn, def.max_turn);
  EXPECT_EQ(packaged.max_turn_inward, def.max_turn_inward);
  EXPECT_EQ(packaged.joint_limit_margin, def.joint_limit_margin);
  EXPECT_EQ(packaged.swing_height, def.swing_height);
  // An edited file changes them; keys that are not step limits are left to the walking loader.
  const auto path = std::filesystem::temp_directory_path() / "test_common_walking.yaml";
  {
    std::ofstream out(path);
    out << "dt: 0.005\nmax_forward: 0.2\nmax_turn_deg: 10\nswing_height: 0.04\n";
  }
  const hc::StepLimits edited = hc::loadStepLimits(path.string());
  EXPECT_EQ(edited.max_forward, 0.2);
  EXPECT_NEAR(edited.max_turn, 10 * M_PI / 180, 1e-15);
  EXPECT_EQ(edited.swing_height, 0.04);
  EXPECT_EQ(edited.max_backward, def.max_backward);
  {
    std::ofstream out(path);
    out << "max_forward: -0.1\n";
  }
  EXPECT_NE(errorOf([&] { hc::loadStepLimits(path.string()); }).find("max_forward must be > 0"),
            std::string::npos);
  std::filesystem::remove(path);
}

TEST(WalkTiming, LoadedFromWalkingYaml) {
  // The packaged file's timing is the walker's (config/walking.yaml).
  const hc::WalkTiming packaged = hc::loadWalkTiming();
  EXPECT_EQ(packaged.step_period, 0.8);
  EXPECT_EQ(packaged.waist_change_speed, 0.1);
  EXPECT_EQ(packaged.min_waist_change_time, 0.5);
  const auto path = std::filesystem::temp_directory_path() / "test_common_timing.yaml";
  {
    std::ofstream out(path);
    out << "dt: 0.005\nstep_period: 0.7\nwaist_change_speed: 0.2\n";
  }
  const hc::WalkTiming edited = hc::loadWalkTiming(path.string());
  EXPECT_EQ(edited.step_period, 0.7);
  EXPECT_EQ(edited.waist_change_speed, 0.2);
  EXPECT_EQ(edited.min_waist_change_time, hc::WalkTiming().min_waist_change_time);
  {
    std::ofstream out(path);
    out << "waist_change_speed: 0\n";
  }
  const std::string error = errorOf([&] { hc::loadWalkTiming(path.string()); });
  EXPECT_NE(error.find("waist_change_speed"), std::string::npos) << error;
  EXPECT_NE(error.find(path.string()), std::string::npos) << error;
  {
    std::ofstream out(path);
    out << "- 1\n";
  }
  EXPECT_NE(errorOf([&] { hc::loadWalkTiming(path.string()); }).find("expected a mapping"),
            std::string::npos);
  std::filesystem::remove(path);
}
