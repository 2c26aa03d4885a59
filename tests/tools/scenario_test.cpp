#include "tools/bench/scenario.hpp"

#include <cstdio>
#include <fstream>

#include <gtest/gtest.h>

#include "tools/bench/straight_line.hpp"

namespace cosmik::bench {
namespace {

const model::RobotDescription& panda() {
  static const model::RobotDescription robot = model::loadRobotDescription(model::defaultRobotYaml());
  return robot;
}

std::string writeTemp(const std::string& name, const std::string& text) {
  const std::string path = ::testing::TempDir() + name;
  std::ofstream(path) << text;
  return path;
}

std::string errorOf(const std::string& yaml) {
  try {
    loadScenario(writeTemp("bad_scenario.yaml", yaml), panda());
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(Scenario, EveryShippedScenarioLoads) {
  const auto names = shippedScenarioNames();
  ASSERT_GE(names.size(), 7u);
  for (const auto& n : names) {
    const Scenario s = loadScenario(n, panda());
    EXPECT_EQ(s.start_q_rad.size(), 7);
    EXPECT_FALSE(s.goals.empty()) << n;
  }
}

// Scenarios 2-6 and the moving ones must put their obstacles across the path (the moving ones at
// some moment): the naive straight-line motions from start to goal collide, so avoidance is needed.
TEST(Scenario, ObstaclesStandAcrossTheStraightPathsOfScenariosTwoToSix) {
  for (const auto& n : shippedScenarioNames()) {
    if (n == "s1_free") continue;
    const StraightLineClearance c = straightLineClearance(loadScenario(n, panda()), panda());
    std::printf("%-22s straight-line clearance: joint space %6.1f cm, Cartesian %6.1f cm\n", n.c_str(),
                c.joint_space_m * 100, c.cartesian_m * 100);
    EXPECT_LT(c.joint_space_m, 0.0) << n;
    EXPECT_LT(c.cartesian_m, 0.0) << n;
  }
}

TEST(Scenario, MovingCapsuleInterpolatesAndRestsAfterItsLastKeyframe) {
  const Scenario s = loadScenario("s7_arm_rests_on_path", panda());
  ASSERT_EQ(s.moving_capsules.size(), 1u);
  const auto& m = s.moving_capsules.front();
  ASSERT_GE(m.keyframes.size(), 2u);
  const auto& a = m.keyframes[0];
  const auto& b = m.keyframes[1];
  const double tm = 0.5 * (a.t_s + b.t_s);
  EXPECT_TRUE(m.at(tm).p0.isApprox(0.5 * (a.p0 + b.p0), 1e-12));
  EXPECT_TRUE(m.at(m.keyframes.back().t_s + 5.0).p1.isApprox(m.keyframes.back().p1, 1e-12));
  EXPECT_TRUE(m.at(-1.0).p0.isApprox(a.p0, 1e-12));
  EXPECT_EQ(s.sceneAt(0.0).capsules.size(), 1u);
}

TEST(Scenario, BadInputIsRejectedNamingTheKey) {
  const std::string head = "start_q_rad: [0, -0.78, 0, -2.35, 0, 1.57, 0.78]\n";
  EXPECT_NE(errorOf(head).find("goals: missing"), std::string::npos);
  EXPECT_NE(errorOf(head + "goals: [{position_m: [0.4, 0.1]}]\n").find("goals[0].position_m: expected a list of 3"),
            std::string::npos);
  EXPECT_NE(errorOf(head + "goals: [{position_m: [0.4, 0.1, .nan]}]\n").find("goals[0].position_m[2]: must be finite"),
            std::string::npos);
  EXPECT_NE(errorOf(head + "goals: [{position_m: [0.4, 0, 0.3]}]\nobstacles: [{sphere: {center_m: [0, 0, 0], radius_m: -1}}]\n")
                .find("obstacles[0].sphere.radius_m: must be > 0"),
            std::string::npos);
  EXPECT_NE(errorOf(head + "goals: [{position_m: [0.4, 0, 0.3]}]\ncolour: blue\n").find("colour: unknown key"),
            std::string::npos);
  EXPECT_NE(errorOf("start_q_rad: [9, 0, 0, -1, 0, 1, 0]\ngoals: [{position_m: [0.4, 0, 0.3]}]\n")
                .find("start_q_rad[0]: outside the joint limits"),
            std::string::npos);
  EXPECT_NE(errorOf(head + "goals: [{position_m: [0.4, 0, 0.3]}]\nobstacles:\n  - capsule:\n      radius_m: 0.1\n"
                           "      keyframes: [{t_s: 1, p0_m: [0,0,0], p1_m: [0,0,1]}, {t_s: 0.5, p0_m: [0,0,0], p1_m: [0,0,1]}]\n")
                .find("keyframes[1].t_s: must increase"),
            std::string::npos);
  EXPECT_NE(errorOf(head + "goals: [{position_m: [0.4, 0, 0.3]}]\nobstacles:\n  - capsule:\n      radius_m: 0.1\n"
                           "      predictable: maybe\n      keyframes: [{t_s: 1, p0_m: [0,0,0], p1_m: [0,0,1]}]\n")
                .find("capsule.predictable: expected true or false"),
            std::string::npos);
  EXPECT_NE(errorOf(head + "goals: [{position_m: [0.4, 0, 0.3]}]\nobstacles:\n"
                           "  - capsule: {p0_m: [0,0,0], p1_m: [0,0,1], radius_m: 0.1, predictable: false}\n")
                .find("capsule.predictable: only a capsule with keyframes moves"),
            std::string::npos);
  EXPECT_NE(errorOf(head + "goals: [{position_m: [0.4, 0, 0.3], orientation_wxyz: [1e200, 0, 0, 0]}]\n")
                .find("goals[0].orientation_wxyz: quaternion too large to normalise"),
            std::string::npos);
  EXPECT_NE(errorOf("goals: [").find("YAML parse error"), std::string::npos);
  try {
    loadScenario("no_such_scenario", panda());
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("s1_free"), std::string::npos) << "lists the known names: " << e.what();
  }
}

}  // namespace
}  // namespace cosmik::bench
