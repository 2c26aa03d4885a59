#include "tools/bench/scenario.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <tuple>

#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/capsule.h>
#include <fcl/narrowphase/collision.h>
#include <gtest/gtest.h>

#include "daemon/config/daemon_config.hpp"
#include "planner/model/data_dir.hpp"
#include "planner/model/kinematics.hpp"
#include "planner/mppi/clearance_probe.hpp"
#include "planner/mppi/mppi_config.hpp"
#include "planner/mppi/mppi_config_yaml.hpp"
#include "planner/mppi/scene_yaml.hpp"
#include "tools/bench/estimator_feed.hpp"
#include "tools/bench/inverse_kinematics.hpp"
#include "tools/bench/paper_table.hpp"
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
  EXPECT_EQ(names.front(), "s1_free");
  EXPECT_EQ(names.back(), "s10_forearm_drops_on_path") << "by number, not as text";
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

mppi::Scene workCell() {
  return mppi::readStaticScene(config::YamlMap::loadFile(model::dataPath("tools/scenarios/scenes/workcell.yaml")));
}

bool sameCapsule(const geometry::Capsule& a, const geometry::Capsule& b) {
  return a.p0 == b.p0 && a.p1 == b.p1 && a.radius == b.radius;
}

/// The TCP's joint positions at each goal, by IK from the start (then from the last goal).
std::vector<Eigen::VectorXd> goalConfigurations(const Scenario& s) {
  std::vector<Eigen::VectorXd> qs;
  Eigen::VectorXd q = s.start_q_rad;
  for (const ScenarioGoal& g : s.goals) {
    const auto q_goal = solveIk(panda(), {g.p_world_tcp, g.R_world_tcp}, q);
    EXPECT_TRUE(q_goal.has_value()) << s.name << ": no IK solution for a goal";
    if (!q_goal) continue;
    qs.push_back(q = *q_goal);
  }
  return qs;
}

TEST(Scenario, IncludedScenesAddTheirObstaclesAfterTheScenariosOwn) {
  const std::string dir = ::testing::TempDir() + "include_scenes/";
  std::filesystem::create_directories(dir + "cells");
  std::ofstream(dir + "cells/cell.yaml") << "capsules: [{p0_m: [1, 0, 0], p1_m: [1, 0, 1], radius_m: 0.1}]\n"
                                            "boxes: [{center_m: [0, 1, 0], half_extents_m: [0.1, 0.2, 0.3]}]\n";
  std::ofstream(dir + "scenario.yaml") << "start_q_rad: [0, -0.78, 0, -2.35, 0, 1.57, 0.78]\n"
                                          "goals: [{position_m: [0.4, 0, 0.3]}]\n"
                                          "include_scenes: [cells/cell.yaml, " + dir + "cells/cell.yaml]\n"
                                          "scene: {capsules: [{p0_m: [0, 0, 2], p1_m: [0, 1, 2], radius_m: 0.05}]}\n";
  const Scenario s = loadScenario(dir + "scenario.yaml", panda());
  ASSERT_EQ(s.static_scene.capsules.size(), 3u);
  EXPECT_EQ(s.static_scene.capsules[0].p0, Eigen::Vector3d(0, 0, 2)) << "the scenario's own obstacles come first";
  EXPECT_EQ(s.static_scene.capsules[1].p0, Eigen::Vector3d(1, 0, 0));
  EXPECT_EQ(s.static_scene.capsules[2].radius, 0.1);
  ASSERT_EQ(s.static_scene.boxes.size(), 2u);
  EXPECT_EQ(s.static_scene.boxes[1].half_extents, Eigen::Vector3d(0.1, 0.2, 0.3));
  EXPECT_TRUE(s.static_scene.spheres.empty());
}

TEST(Scenario, ABadIncludedSceneIsRefusedNamingTheFileAndTheKey) {
  const std::string head = "start_q_rad: [0, -0.78, 0, -2.35, 0, 1.57, 0.78]\ngoals: [{position_m: [0.4, 0, 0.3]}]\n";
  writeTemp("cell_ok.yaml", "spheres: [{center_m: [0, 0, 1], radius_m: 0.1}]\n");
  writeTemp("cell_unknown_key.yaml", "cylinders: []\n");
  writeTemp("cell_bad_radius.yaml", "capsules: [{p0_m: [0, 0, 0], p1_m: [0, 0, 1], radius_m: 0}]\n");
  EXPECT_NE(errorOf(head + "include_scenes: [cell_ok.yaml, no_such_cell.yaml]\n")
                .find("bad_scenario.yaml: include_scenes[1]: no such file: "),
            std::string::npos);
  EXPECT_NE(errorOf(head + "include_scenes: [cell_unknown_key.yaml]\n").find("cell_unknown_key.yaml: cylinders: unknown key"),
            std::string::npos);
  EXPECT_NE(errorOf(head + "include_scenes: [cell_bad_radius.yaml]\n")
                .find("cell_bad_radius.yaml: capsules[0].radius_m: must be > 0"),
            std::string::npos);
  EXPECT_NE(errorOf(head + "include_scenes: [[cell_ok.yaml]]\n").find("bad_scenario.yaml: include_scenes"),
            std::string::npos);
}

// Every shipped scenario stands in the same work cell (the table and the two boxes), and the cell
// itself leaves the start and every goal outside the planner's margin: any avoidance the task
// needs is for the scenario's own obstacles.
TEST(Scenario, EveryShippedScenarioStandsInTheWorkCellClearOfItAtStartAndGoals) {
  const mppi::Scene cell = workCell();
  ASSERT_EQ(cell.capsules.size(), 5u);
  ASSERT_EQ(cell.size(), 5);
  const double margin_m = mppi::MppiConfig{}.safety_margin_m;
  mppi::ClearanceProbe probe(panda());
  for (const auto& n : shippedScenarioNames()) {
    const Scenario s = loadScenario(n, panda());
    for (const auto& c : cell.capsules)
      EXPECT_EQ(std::count_if(s.static_scene.capsules.begin(), s.static_scene.capsules.end(),
                              [&](const geometry::Capsule& o) { return sameCapsule(o, c); }),
                1)
          << n << " has each work-cell capsule once";
    std::vector<Eigen::VectorXd> qs = goalConfigurations(s);
    qs.push_back(s.start_q_rad);
    for (const Eigen::VectorXd& q : qs) EXPECT_GT(probe.evaluate(q, cell).scene_m, margin_m) << n;
  }
}

fcl::Transform3d capsulePose(const Eigen::Vector3d& p0, const Eigen::Vector3d& p1) {
  fcl::Transform3d X = fcl::Transform3d::Identity();
  X.translation() = 0.5 * (p0 + p1);
  const Eigen::Vector3d d = p1 - p0;
  if (d.norm() > 1e-12) X.linear() = Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), d).toRotationMatrix();
  return X;
}

// The paper's scenario 6: the box across the path cuts every way from the pick to the place. The
// TCP starts on one side of its mid-plane and the goal lies on the other, so the TCP crosses that
// plane somewhere, within its reach of the shoulder (bounded by the sum of the joint offsets):
// every such point lies inside the box, and the TCP lies inside the hand's capsule. FCL finds
// the straight joint-space motion colliding with it too.
TEST(Scenario, ScenarioSixsBoxCutsEveryPathFromThePickToThePlace) {
  const Scenario s = loadScenario("s6_box_blocks_path", panda());
  EXPECT_TRUE(s.expect_infeasible);
  const mppi::Scene cell = workCell();
  ASSERT_EQ(s.static_scene.boxes.size(), 1u);
  ASSERT_EQ(s.static_scene.size(), cell.size() + 1) << "the box and the work cell";
  const geometry::Box& box = s.static_scene.boxes.front();
  ASSERT_TRUE(box.X_frame_box.linear().isIdentity(1e-12)) << "the check below takes an axis-aligned box";
  const Eigen::Vector3d c = box.X_frame_box.translation(), h = box.half_extents;

  const model::RobotModel& m = panda().model;
  std::vector<Eigen::Isometry3d> X;
  model::forwardKinematics(m, Eigen::VectorXd::Zero(m.dof()), X);
  const Eigen::Vector3d shoulder = X[2].translation();  // joint 2's origin: on joint 1's axis, fixed
  ASSERT_NEAR(shoulder.head<2>().norm(), 0.0, 1e-12);
  const int tcp = panda().tcp_frame;
  ASSERT_EQ(m.frames[static_cast<std::size_t>(tcp)].body, m.dof());
  double reach_m = m.frames[static_cast<std::size_t>(tcp)].X_body_frame.translation().norm();
  for (int j = 2; j < m.dof(); ++j) reach_m += m.joints[static_cast<std::size_t>(j)].X_parent_child0.translation().norm();
  std::printf("TCP reach from the shoulder <= %.3f m\n", reach_m);

  const Eigen::Vector3d p_start = model::framePose(m, (model::forwardKinematics(m, s.start_q_rad, X), X), tcp).translation();
  ASSERT_EQ(s.goals.size(), 1u);
  EXPECT_GT(p_start.y(), c.y() + h.y());
  EXPECT_LT(s.goals.front().p_world_tcp.y(), c.y() - h.y());
  int inside = 0;
  for (double x = -reach_m; x <= reach_m; x += 0.01)
    for (double z = -reach_m; z <= reach_m; z += 0.01) {
      const Eigen::Vector3d p = shoulder + Eigen::Vector3d(x, c.y() - shoulder.y(), z);
      if ((p - shoulder).norm() > reach_m) continue;
      ++inside;
      ASSERT_TRUE(((p - c).cwiseAbs().array() <= h.array()).all()) << "reachable and outside the box: " << p.transpose();
    }
  EXPECT_GT(inside, 10000);
  // The TCP is a point of the robot's geometry: inside a hand capsule (at any q; the start's).
  mppi::ClearanceProbe probe(panda());
  (void)probe.evaluate(s.start_q_rad, s.static_scene);
  bool tcp_in_a_capsule = false;
  for (const geometry::Capsule& rc : probe.robotCapsulesWorld()) {
    const Eigen::Vector3d d = rc.p1 - rc.p0;
    const double u = std::clamp((p_start - rc.p0).dot(d) / d.squaredNorm(), 0.0, 1.0);
    tcp_in_a_capsule = tcp_in_a_capsule || (p_start - (rc.p0 + u * d)).norm() < rc.radius;
  }
  EXPECT_TRUE(tcp_in_a_capsule);

  // The target is not inside the box (as it is in s6_target_in_box): the hand there is clear of
  // it. The arm that would hold it there is not: the base stands on the other side.
  const std::vector<Eigen::VectorXd> q_goal = goalConfigurations(s);
  ASSERT_EQ(q_goal.size(), 1u);
  mppi::Scene box_only;
  box_only.boxes.push_back(box);
  EXPECT_LT(probe.evaluate(q_goal.front(), box_only).scene_m, 0.0);
  int hand_capsules = 0;
  for (std::size_t i = 0; i < panda().capsules.size(); ++i)
    if (panda().capsules[i].name.rfind("hand", 0) == 0) {
      ++hand_capsules;
      EXPECT_GT(probe.robotCapsuleClearances()[i], 0.0) << panda().capsules[i].name;
    }
  EXPECT_EQ(hand_capsules, 2);

  // FCL: the straight joint-space motion to the goal runs into the box.
  const fcl::CollisionObjectd box_obj(std::make_shared<fcl::Boxd>(2.0 * h), fcl::Transform3d(box.X_frame_box.matrix()));
  int colliding = 0;
  for (int k = 0; k <= 100; ++k) {
    const Eigen::VectorXd q = s.start_q_rad + (q_goal.front() - s.start_q_rad) * (k / 100.0);
    model::forwardKinematics(m, q, X);
    for (const auto& rc : panda().capsules) {
      const Eigen::Vector3d p0 = X[rc.body] * rc.capsule_body.p0, p1 = X[rc.body] * rc.capsule_body.p1;
      const fcl::CollisionObjectd obj(std::make_shared<fcl::Capsuled>(rc.capsule_body.radius, (p1 - p0).norm()),
                                      capsulePose(p0, p1));
      fcl::CollisionRequestd req;
      fcl::CollisionResultd res;
      if (fcl::collide(&obj, &box_obj, req, res) > 0) {
        ++colliding;
        break;
      }
    }
  }
  std::printf("s6_box_blocks_path: %d of 101 configurations of the straight joint-space motion collide (FCL)\n", colliding);
  EXPECT_GT(colliding, 0);
}

// The report sets the paper's Table I beside the shipped scenario of each of its six, by name.
TEST(Scenario, EachOfThePapersSixScenariosIsAShippedOne) {
  const auto names = shippedScenarioNames();
  for (const auto& [name, number] : kPaperScenarios) {
    EXPECT_NE(std::find(names.begin(), names.end(), std::string(name)), names.end()) << name;
    const auto row = paperRow(name, "cosmik");
    ASSERT_TRUE(row.has_value()) << name;
    EXPECT_EQ(row->scenario, number);
  }
  EXPECT_EQ(paperRow("s6_box_blocks_path", "vanilla")->dist_to_obstacle_cm, -0.91);
  EXPECT_FALSE(paperRow("s6_target_in_box", "vanilla").has_value()) << "not the paper's scenario 6";
  EXPECT_FALSE(paperRow("s9_forearm_comes_down", "cosmik").has_value());
}

/// The clearance between a scenario's one moving capsule at t_s and the arm with its TCP at `p`
/// (the goal's orientation, IK from the start).
double forearmClearanceAt(const Scenario& s, const Eigen::Vector3d& p, double t_s) {
  const auto q = solveIk(panda(), {p, s.goals.front().R_world_tcp}, s.start_q_rad);
  EXPECT_TRUE(q.has_value());
  if (!q) return 0.0;
  mppi::Scene scene;
  scene.capsules.push_back(s.moving_capsules.front().at(t_s));
  mppi::ClearanceProbe probe(panda());
  return probe.evaluate(*q, scene).scene_m;
}

// s9 and s10 are where vanilla MPPI touches and COSMIK-MPPI does not (README "Which scenarios tell
// the two MPPI methods apart"): their forearms are what the descriptions say. s9's, clear of the
// arm at the goal until 1.3 s, comes down at 0.9 m/s onto the hand there (2.0-3.0 s: the arm at
// the goal would be in contact) and is gone again, beyond the margin, from 3.6 s. s10's does the
// same at 0.6 m/s onto the straight path where it crosses y = 0 (0.3-1.35 s down, resting until
// 2.35 s).
TEST(Scenario, TheForearmsOfScenariosNineAndTenComeDownOntoTheArmsWayAndLiftAway) {
  const double margin_m = mppi::MppiConfig{}.safety_margin_m;
  struct Case {
    const char* name;
    Eigen::Vector3d spot;  // where the forearm comes down onto
    double t_top, t_down, t_up, t_gone;
    double descent_m_s;
  };
  const Scenario s9 = loadScenario("s9_forearm_comes_down", panda());
  const Eigen::Vector3d goal = s9.goals.front().p_world_tcp;
  const Eigen::Vector3d start = Eigen::Vector3d(0.45, 0.35, 0.25);
  for (const Case& c : {Case{"s9_forearm_comes_down", goal, 1.3, 2.0, 3.0, 3.6, 0.9},
                        Case{"s10_forearm_drops_on_path", 0.5 * (start + goal), 0.3, 1.35, 2.35, 2.95, 0.6}}) {
    const Scenario s = loadScenario(c.name, panda());
    ASSERT_EQ(s.moving_capsules.size(), 1u) << c.name;
    const MovingCapsule& arm = s.moving_capsules.front();
    for (double t : {0.0, c.t_top, c.t_gone, c.t_gone + 1.0})
      EXPECT_GT(forearmClearanceAt(s, c.spot, t), margin_m) << c.name << " t = " << t;
    for (double t : {c.t_down, 0.5 * (c.t_down + c.t_up), c.t_up})
      EXPECT_LT(forearmClearanceAt(s, c.spot, t), 0.0) << c.name << " t = " << t;
    EXPECT_NEAR((arm.at(c.t_top).p1 - arm.at(c.t_down).p1).norm() / (c.t_down - c.t_top), c.descent_m_s, 0.02) << c.name;
    EXPECT_NEAR((arm.at(c.t_down).p1 - c.spot).head<2>().norm(), 0.0, 1e-9) << c.name << ": right above the spot";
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

// Every scenario in each shipped robot's workspace (the Panda's as drawn, OpenArm's through its
// map): its start TCP pose solves by IK from the ready pose (inside the joint limits, checked by
// the loader), the obstacles still stand across the path, and the start and every goal clear the
// scene beyond the planner's margin (but in the negative controls, whose box reaches the base), as
// the redrawn ones (tools/scenarios/workspaces/openarm/) make it.
TEST(Scenario, EveryShippedScenarioFitsEachShippedRobotThroughItsWorkspaceMap) {
  const WorkspaceMap map = openarmWorkspace();
  EXPECT_FALSE(map.identity());
  EXPECT_FALSE(shippedWorkspaceMap(model::defaultRobotYaml()).has_value());  // the Panda's are as written
  const double margin_m = mppi::MppiConfig{}.safety_margin_m;
  for (const auto& [robot_name, robot, robot_map, sim_config] :
       {std::tuple<const char*, const model::RobotDescription&, WorkspaceMap, const char*>{"panda", panda(), WorkspaceMap{},
                                                                                         "daemon/cosmikd_sim.yaml"},
        {"openarm", openarm(), map, "daemon/cosmikd_openarm_sim.yaml"}}) {
    // A person at rest is planned grown by how far they can have moved since the capture: the
    // benchmark's frames are at least the estimator's latency old, and up to a frame period more;
    // with a rest growth, by that from the capture to the lookahead past now too.
    const EstimatorModel estimator;
    const daemon::HumanInputConfig human = daemon::loadDaemonConfig(model::dataPath(sim_config)).human;
    const double frame_age_s = estimator.latency_s + 1.0 / estimator.rate_hz;
    const double resting_person_growth_m =
        human.speed_bound_m_s * frame_age_s +
        human.prediction.rest_radius_growth_m_s * (frame_age_s + human.prediction.lookahead_s);
    for (const auto& n : shippedScenarioNames()) {
      const Scenario s = loadScenario(n, robot, robot_map);
      EXPECT_EQ(s.start_q_rad.size(), 7) << n;
      const StraightLineClearance c = straightLineClearance(s, robot);
      std::printf("%-7s %-26s straight-line clearance: joint space %6.1f cm, Cartesian %6.1f cm; start %5.1f cm (%s), "
                  "held there %5.1f cm (%s), goals %5.1f cm (%s), to the person's last rest %5.1f cm (%s)\n",
                  robot_name, n.c_str(), c.joint_space_m * 100, c.cartesian_m * 100, c.start_m * 100,
                  c.start_capsule.c_str(), c.start_held_m * 100, c.start_held_capsule.c_str(), c.goals_m * 100,
                  c.goals_capsule.c_str(), c.goals_to_last_rest_m * 100, c.goals_to_last_rest_capsule.c_str());
      if (!s.expect_infeasible) {
        EXPECT_GT(c.start_m, margin_m) << robot_name << " " << n << ": " << c.start_capsule;
        EXPECT_GT(c.goals_m, margin_m) << robot_name << " " << n << ": " << c.goals_capsule;
        EXPECT_GT(c.goals_to_last_rest_m, margin_m + resting_person_growth_m)
            << robot_name << " " << n << ": " << c.goals_to_last_rest_capsule;
      }
      // A negative control made so by where the person rests must be one: that rest is in the way.
      if (s.expect_infeasible && s.hasMovingObstacles()) {
        EXPECT_LE(c.goals_to_last_rest_m, margin_m + resting_person_growth_m) << robot_name << " " << n;
      }
      EXPECT_EQ(std::isfinite(c.goals_to_last_rest_m), s.hasMovingObstacles()) << robot_name << " " << n;
      if (n == "s1_free") continue;
      EXPECT_LT(c.joint_space_m, 0.0) << robot_name << " " << n;
      EXPECT_LT(c.cartesian_m, 0.0) << robot_name << " " << n;
    }
  }
}

TEST(Scenario, AScenarioRedrawnForAWorkspaceReplacesTheShippedOneThere) {
  const WorkspaceMap map = openarmWorkspace();
  ASSERT_FALSE(map.scenario_dir.empty());
  const Scenario redrawn = loadScenario("s3_long_capsule", openarm(), map);
  EXPECT_EQ(redrawn.source_path, map.scenario_dir + "/s3_long_capsule.yaml");
  EXPECT_EQ(redrawn.name, "s3_long_capsule");
  // Redrawn in the shipped frame and mapped the same: its work cell is the shipped one's.
  WorkspaceMap geometry_only = map;
  geometry_only.scenario_dir.clear();
  const Scenario shipped = loadScenario("s3_long_capsule", openarm(), geometry_only);
  ASSERT_EQ(redrawn.static_scene.capsules.size(), shipped.static_scene.capsules.size());
  for (std::size_t i = 1; i < shipped.static_scene.capsules.size(); ++i)
    EXPECT_TRUE(sameCapsule(redrawn.static_scene.capsules[i], shipped.static_scene.capsules[i])) << i;
  EXPECT_FALSE(sameCapsule(redrawn.static_scene.capsules[0], shipped.static_scene.capsules[0]));
  // A scenario it does not redraw is the shipped one, mapped.
  EXPECT_EQ(loadScenario("s1_free", openarm(), map).source_path, loadScenario("s1_free", panda()).source_path);
}

TEST(Scenario, WorkspaceMapScalesPosesAndLengthsAndTurnsTheTcp) {
  WorkspaceMap map = openarmWorkspace();  // 0.5, turned about z, lower, the TCP turned half a turn
  map.scenario_dir.clear();                // the shipped s4, mapped (not OpenArm's redrawn one)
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
  EXPECT_EQ(s.sceneAt(0.0).capsules.size(), s.static_scene.capsules.size() + 1);
  EXPECT_EQ(s.sceneAt(0.0).first_person_capsule, static_cast<int>(s.static_scene.capsules.size()));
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
