#include "tools/bench/scenario.hpp"

#include <cstdio>
#include <fstream>
#include <stdexcept>

#include <gtest/gtest.h>

#include "planner/mppi/mppi_config_yaml.hpp"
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

const model::RobotDescription& openarm() {
  static const model::RobotDescription robot = model::loadRobotDescription(model::robotYaml("openarm"));
  return robot;
}

WorkspaceMap openarmWorkspace() {
  const auto path = shippedWorkspaceMap(model::robotYaml("openarm"));
  if (!path) throw std::runtime_error("no shipped workspace map for openarm");
  return loadWorkspaceMap(*path);
}

// Every scenario in OpenArm's workspace: its start TCP pose solves by IK from the ready pose
// (inside the joint limits, checked by the loader), the obstacles still stand across the path.
TEST(Scenario, EveryShippedScenarioFitsOpenArmThroughItsWorkspaceMap) {
  const WorkspaceMap map = openarmWorkspace();
  EXPECT_FALSE(map.identity());
  EXPECT_FALSE(shippedWorkspaceMap(model::defaultRobotYaml()).has_value());  // the Panda's are as written
  for (const auto& n : shippedScenarioNames()) {
    const Scenario s = loadScenario(n, openarm(), map);
    EXPECT_EQ(s.start_q_rad.size(), 7) << n;
    if (n == "s1_free") continue;
    const StraightLineClearance c = straightLineClearance(s, openarm());
    std::printf("openarm %-22s straight-line clearance: joint space %6.1f cm, Cartesian %6.1f cm\n", n.c_str(),
                c.joint_space_m * 100, c.cartesian_m * 100);
    EXPECT_LT(c.joint_space_m, 0.0) << n;
    EXPECT_LT(c.cartesian_m, 0.0) << n;
  }
}

TEST(Scenario, WorkspaceMapScalesPosesAndLengthsAndTurnsTheTcp) {
  const WorkspaceMap map = openarmWorkspace();  // 0.5, turned about z, lower, the TCP turned half a turn
  ASSERT_DOUBLE_EQ(map.scale, 0.5);
  const Eigen::Matrix3d R = map.rotation.toRotationMatrix();
  const Scenario a = loadScenario("s4_pocket", panda());
  const Scenario b = loadScenario("s4_pocket", openarm(), map);
  ASSERT_EQ(a.static_scene.capsules.size(), b.static_scene.capsules.size());
  for (std::size_t i = 0; i < a.static_scene.capsules.size(); ++i) {
    EXPECT_LT((b.static_scene.capsules[i].p0 - (map.offset_m + R * (0.5 * a.static_scene.capsules[i].p0))).norm(), 1e-12);
    EXPECT_DOUBLE_EQ(b.static_scene.capsules[i].radius, 0.5 * a.static_scene.capsules[i].radius);
  }
  ASSERT_EQ(b.static_scene.spheres.size(), 1u);
  EXPECT_DOUBLE_EQ(b.static_scene.spheres[0].radius, 0.5 * a.static_scene.spheres[0].radius);
  EXPECT_LT((b.goals[0].p_world_tcp - (map.offset_m + R * (0.5 * a.goals[0].p_world_tcp))).norm(), 1e-12);
  EXPECT_DOUBLE_EQ(b.goals[0].tolerance_m, a.goals[0].tolerance_m);  // precision is not scaled
  // The TCP's z (down) turns with the map (about z: still down), its x turns and flips.
  const Eigen::Matrix3d Ra = a.goals[0].R_world_tcp->toRotationMatrix(), Rb = b.goals[0].R_world_tcp->toRotationMatrix();
  EXPECT_LT((Rb.col(2) - R * Ra.col(2)).norm(), 1e-12);
  EXPECT_LT((Rb.col(0) + R * Ra.col(0)).norm(), 1e-12);
  const Scenario m = loadScenario("s8_forearm_sweeps_across", openarm(), map);
  const Scenario m0 = loadScenario("s8_forearm_sweeps_across", panda());
  EXPECT_DOUBLE_EQ(m.moving_capsules[0].radius_m, 0.5 * m0.moving_capsules[0].radius_m);
  EXPECT_LT((m.moving_capsules[0].keyframes[1].p1 - (map.offset_m + R * (0.5 * m0.moving_capsules[0].keyframes[1].p1))).norm(), 1e-12);
  EXPECT_DOUBLE_EQ(m.moving_capsules[0].keyframes[1].t_s, m0.moving_capsules[0].keyframes[1].t_s);
  // A joint-space start belongs to one robot: it cannot be mapped.
  EXPECT_THROW(loadScenario(writeTemp("joint_start.yaml", "start_q_rad: [0, 0, 0, 1, 0, 0, 1]\ngoals:\n  - {position_m: [0.2, 0, 0.2]}\n"),
                            openarm(), map),
               std::invalid_argument);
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
  const std::string goal = "goals: [{position_m: [0.4, 0, 0.3]}]\n";
  EXPECT_NE(errorOf(head).find("goals: required"), std::string::npos);
  EXPECT_NE(errorOf(head + "goals: [{position_m: [0.4, 0.1]}]\n").find("goals[0].position_m: expected a list of 3"),
            std::string::npos);
  EXPECT_NE(errorOf(head + "goals: [{position_m: [0.4, 0.1, .nan]}]\n").find("goals[0].position_m[2]: must be finite"),
            std::string::npos);
  EXPECT_NE(errorOf(head + goal + "scene: {spheres: [{center_m: [0, 0, 0], radius_m: -1}]}\n")
                .find("scene.spheres[0].radius_m: must be > 0"),
            std::string::npos);
  EXPECT_NE(errorOf(head + goal + "scene: {boxes: [{center_m: [0, 0, 0], half_extents_m: [1, 1, 1], rpy_rad: [0, 0, 0]}]}\n")
                .find("scene.boxes[0].rpy_rad: unknown key"),
            std::string::npos);
  EXPECT_NE(errorOf(head + goal + "colour: blue\n").find("colour: unknown key"), std::string::npos);
  EXPECT_NE(errorOf("start_q_rad: [9, 0, 0, -1, 0, 1, 0]\n" + goal).find("start_q_rad[0]: outside the joint limits"),
            std::string::npos);
  EXPECT_NE(errorOf(head + goal + "moving_capsules:\n  - radius_m: 0.1\n"
                    "    keyframes: [{t_s: 1, p0_m: [0,0,0], p1_m: [0,0,1]}, {t_s: 0.5, p0_m: [0,0,0], p1_m: [0,0,1]}]\n")
                .find("moving_capsules[0].keyframes[1].t_s: must increase"),
            std::string::npos);
  EXPECT_NE(errorOf(head + goal + "moving_capsules:\n  - radius_m: 0.1\n"
                    "    speed: 1\n    keyframes: [{t_s: 1, p0_m: [0,0,0], p1_m: [0,0,1]}]\n")
                .find("moving_capsules[0].speed: unknown key"),
            std::string::npos);
  EXPECT_NE(errorOf(head + goal + "moving_capsules: [{radius_m: 0.1}]\n").find("moving_capsules[0].keyframes: required"),
            std::string::npos);
  EXPECT_NE(errorOf(head + "goals: [{position_m: [0.4, 0, 0.3], orientation_wxyz: [1e200, 0, 0, 0]}]\n")
                .find("goals[0].orientation_wxyz: expected a unit quaternion [w, x, y, z]"),
            std::string::npos);
  EXPECT_NE(errorOf("goals: [").find("not valid YAML"), std::string::npos);
  try {
    loadScenario("no_such_scenario", panda());
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("s1_free"), std::string::npos) << "lists the known names: " << e.what();
  }
}

TEST(Scenario, AKeyGivenTwiceIsRefusedWithItsFullPath) {
  const std::string head = "start_q_rad: [0, -0.78, 0, -2.35, 0, 1.57, 0.78]\n";
  const std::string goal = "goals: [{position_m: [0.4, 0, 0.3]}]\n";
  EXPECT_NE(errorOf(head + goal + "episode_s: 5\nepisode_s: 6\n").find("bad_scenario.yaml: episode_s: given twice"),
            std::string::npos);
  EXPECT_NE(errorOf(head + "goals: [{position_m: [0.4, 0, 0.3], tolerance_m: 0.1, tolerance_m: 0.2}]\n")
                .find("bad_scenario.yaml: goals[0].tolerance_m: given twice"),
            std::string::npos);
  EXPECT_NE(errorOf(head + goal + "scene: {capsules: [{p0_m: [0, 0, 0], p0_m: [1, 0, 0], p1_m: [0, 0, 1], radius_m: 0.1}]}\n")
                .find("bad_scenario.yaml: scene.capsules[0].p0_m: given twice"),
            std::string::npos);
  EXPECT_NE(errorOf(head + goal +
                    "moving_capsules:\n  - radius_m: 0.1\n    keyframes: [{t_s: 1, t_s: 2, p0_m: [0,0,0], p1_m: [0,0,1]}]\n")
                .find("bad_scenario.yaml: moving_capsules[0].keyframes[0].t_s: given twice"),
            std::string::npos);
}

// The scenario's `planner:` map and `--set` overrides go through the planner's settings table.
TEST(Scenario, PlannerSettingsAreReadByKeyAndAKeyGivenTwiceIsRefused) {
  const std::string head = "start_q_rad: [0, -0.78, 0, -2.35, 0, 1.57, 0.78]\ngoals: [{position_m: [0.4, 0, 0.3]}]\n";
  const Scenario s = loadScenario(writeTemp("planner_scenario.yaml", head + "planner: {samples: 64, weights: {collision: 5}, "
                                                                            "scoring: vanilla, seed: 7}\n"),
                                  panda());
  mppi::MppiConfig c;
  mppi::applyConfigYaml(s.planner_overrides, c);
  EXPECT_EQ(c.samples, 64);
  EXPECT_EQ(c.weights.collision, 5.0);
  EXPECT_EQ(c.scoring, mppi::Scoring::kVanilla);
  EXPECT_EQ(c.seed, 7u);
  mppi::applyConfigYaml(config::YamlMap::parseOverride("cat.tau_c=0.5", "--set"), c);
  EXPECT_EQ(c.cat.tau_c, 0.5);

  const auto plannerError = [&](const std::string& planner) {
    try {
      mppi::MppiConfig d;
      mppi::applyConfigYaml(loadScenario(writeTemp("planner_scenario.yaml", head + planner), panda()).planner_overrides, d);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("(no error)");
  };
  EXPECT_NE(plannerError("planner: {samples: 64, samples: 128}\n").find("planner_scenario.yaml: planner.samples: given twice"),
            std::string::npos);
  EXPECT_NE(plannerError("planner: {weights: {collision: 5, collision: 6}}\n")
                .find("planner_scenario.yaml: planner.weights.collision: given twice"),
            std::string::npos);
  EXPECT_NE(plannerError("planner: {weights: {colision: 5}}\n")
                .find("planner_scenario.yaml: planner.weights.colision: unknown key"),
            std::string::npos);
  EXPECT_NE(plannerError("planner: {horizon: long}\n")
                .find("planner_scenario.yaml: planner.horizon: expected a whole number, got 'long'"),
            std::string::npos);
  try {
    mppi::applyConfigYaml(config::YamlMap::parseOverride("weights.control=much", "--set"), c);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()), "--set: weights.control: expected a number, got 'much'");
  }
}

}  // namespace
}  // namespace cosmik::bench
