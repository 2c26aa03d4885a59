// One GB-MPC step on a small problem (the Panda swinging its TCP past a capsule that blocks the
// direct way), its solution checked with independent tools: FCL for every distance along the
// plan as the torque loop will execute it, the joint limits, the warm start's effect.
#include "planner/gbmpc/gbmpc_planner.hpp"

#include <gtest/gtest.h>

#include "planner/control/plan.hpp"
#include "planner/gbmpc/goal_residual.hpp"
#include "planner/model/kinematics.hpp"
#include "tests/planner/geometry/fcl_reference.hpp"
#include "tests/planner/model/test_support.hpp"

namespace cosmik::gbmpc {
namespace {

const model::RobotDescription& panda() {
  static const model::RobotDescription robot = model::loadRobotDescription(model::test::pandaYamlPath());
  return robot;
}

Eigen::Isometry3d tcpAt(const Eigen::VectorXd& q) {
  std::vector<Eigen::Isometry3d> X;
  model::forwardKinematics(panda().model, q, X);
  return model::framePose(panda().model, X, panda().tcp_frame);
}

/// Start at the ready pose, goal with joint 1 turned by 1.2 rad, and an upright capsule where
/// the TCP would pass halfway along the direct swing.
struct Problem {
  Eigen::VectorXd q0 = model::test::qReady();
  mppi::Goal goal;
  mppi::Scene scene;
  Problem() {
    Eigen::VectorXd q_goal = q0, q_mid = q0;
    q_goal[0] += 1.2;
    q_mid[0] += 0.6;
    const Eigen::Isometry3d X_goal = tcpAt(q_goal);
    goal = {X_goal.translation(), Eigen::Quaterniond(X_goal.linear())};
    const Eigen::Vector3d p_mid = tcpAt(q_mid).translation();
    scene.capsules.push_back({p_mid - Eigen::Vector3d(0, 0, 0.05), p_mid + Eigen::Vector3d(0, 0, 0.05), 0.03});
  }
};

GbmpcOptions generousOptions() {
  GbmpcOptions o;
  o.max_iterations = 300;
  o.max_solve_time_s = 20.0;
  o.compensate_latency = false;  // one step, no arm executing meanwhile
  return o;
}

/// The states the torque loop's plan sampling reaches at each stage end.
std::vector<control::PlanSample> stageEnds(const control::Plan& plan) {
  std::vector<control::PlanSample> out;
  for (int t = 1; t <= plan.stages; ++t)
    out.push_back(
        control::samplePlan(plan, plan.t_start_ns + static_cast<std::int64_t>(std::llround(t * plan.dt_s * 1e9))));
  return out;
}

TEST(GbmpcPlanner, SolutionKeepsEveryPairBeyondTheMarginByFclAndTheJointLimits) {
  const Problem p;
  const mppi::MppiConfig config;
  GbmpcPlanner planner(panda(), config, generousOptions());
  planner.setGoal(p.goal);
  ASSERT_EQ(planner.setScene(p.scene), "");
  const control::Plan plan = planner.optimize({1'000'000'000, p.q0, Eigen::VectorXd::Zero(7)});
  const SolveStats& st = planner.stats();
  std::printf("cold solve: %s after %d iterations, %.1f ms, objective %.3f, violation %.1e, min clearance %.4f m\n",
              toString(st.status), st.iterations, st.solve_s * 1e3, st.objective, st.constraint_violation,
              st.predicted_min_clearance_m);
  ASSERT_EQ(st.status, SolveStatus::kConverged);

  const geometry::test::FclShape obstacle = geometry::test::toFcl(p.scene.capsules.front());
  std::vector<Eigen::Isometry3d> X;
  std::vector<geometry::Capsule> robot_world;
  double min_scene = 1e9, min_self = 1e9;
  for (const control::PlanSample& s : stageEnds(plan)) {
    Eigen::VectorXd q(7);
    for (int j = 0; j < 7; ++j) {
      const model::JointLimits& lim = panda().model.joints[static_cast<std::size_t>(j)].limits;
      q[j] = s.q_rad[static_cast<std::size_t>(j)];
      EXPECT_GE(q[j], lim.q_min_rad + config.joint_limit_margin_rad - 1e-6);
      EXPECT_LE(q[j], lim.q_max_rad - config.joint_limit_margin_rad + 1e-6);
      EXPECT_LE(std::abs(s.v_rad_s[static_cast<std::size_t>(j)]),
                lim.v_max_rad_s * config.velocity_limit_fraction + 1e-6);
    }
    model::forwardKinematics(panda().model, q, X);
    model::placeCapsules(panda(), X, robot_world);
    for (const geometry::Capsule& c : robot_world)
      min_scene = std::min(min_scene, geometry::test::fclDistance(geometry::test::toFcl(c), obstacle).distance);
    for (const auto& [a, b] : panda().self_pairs)
      min_self = std::min(min_self,
                          geometry::test::fclDistance(geometry::test::toFcl(robot_world[static_cast<std::size_t>(a)]),
                                                      geometry::test::toFcl(robot_world[static_cast<std::size_t>(b)]))
                              .distance);
  }
  for (int t = 0; t < plan.stages; ++t)
    for (int j = 0; j < 7; ++j)
      EXPECT_LE(std::abs(plan.a_rad_s2[static_cast<std::size_t>(t)][static_cast<std::size_t>(j)]),
                panda().model.joints[static_cast<std::size_t>(j)].limits.a_max_rad_s2 + 1e-9);
  std::printf("along the plan (FCL): robot-obstacle %.4f m, self %.4f m, margin %.3f m\n", min_scene, min_self,
              config.safety_margin_m);
  EXPECT_GE(min_scene, config.safety_margin_m - 1e-4);
  EXPECT_GE(min_self, config.safety_margin_m - 1e-4);
  // The capsule was in the way: the constraint is active at the solution.
  EXPECT_LT(min_scene, config.safety_margin_m + 0.01);
  EXPECT_NEAR(min_scene, st.predicted_min_clearance_m, 1e-6);
  // And the plan goes toward the goal.
  const control::PlanSample end = stageEnds(plan).back();
  Eigen::VectorXd q_end(7);
  for (int j = 0; j < 7; ++j) q_end[j] = end.q_rad[static_cast<std::size_t>(j)];
  EXPECT_LT((tcpAt(q_end).translation() - p.goal.p_world_tcp).norm(),
            0.5 * (tcpAt(p.q0).translation() - p.goal.p_world_tcp).norm());
}

TEST(GbmpcPlanner, WarmStartFromTheShiftedSolutionNeedsFewerIterations) {
  const Problem p;
  GbmpcPlanner planner(panda(), mppi::MppiConfig{}, generousOptions());
  planner.setGoal(p.goal);
  ASSERT_EQ(planner.setScene(p.scene), "");
  const control::Plan first = planner.optimize({1'000'000'000, p.q0, Eigen::VectorXd::Zero(7)});
  const int cold = planner.stats().iterations;
  EXPECT_FALSE(planner.stats().warm_started);
  // One stage later, from where the plan has taken the arm.
  const control::PlanSample s = control::samplePlan(first, first.t_start_ns + 20'000'000);
  Eigen::VectorXd q(7), v(7);
  for (int j = 0; j < 7; ++j) {
    q[j] = s.q_rad[static_cast<std::size_t>(j)];
    v[j] = s.v_rad_s[static_cast<std::size_t>(j)];
  }
  static_cast<void>(planner.optimize({first.t_start_ns + 20'000'000, q, v}));
  std::printf("iterations: cold %d, warm %d\n", cold, planner.stats().iterations);
  EXPECT_TRUE(planner.stats().warm_started);
  EXPECT_EQ(planner.stats().status, SolveStatus::kConverged);
  EXPECT_LT(planner.stats().iterations, cold);
}

TEST(GbmpcPlanner, LatencyCompensationKeepsTheCommittedStagesAsTheArmExecutesThem) {
  const Problem p;
  GbmpcOptions o = generousOptions();
  o.compensate_latency = true;
  // Before the first solve the latency is taken as this: 25 stages. The solve must end within
  // them, so they also leave a sanitizer build time for a few Ipopt iterations.
  o.max_solve_time_s = 0.5;
  GbmpcPlanner planner(panda(), mppi::MppiConfig{}, o);
  planner.setGoal(p.goal);
  ASSERT_EQ(planner.setScene(p.scene), "");
  const control::Plan plan = planner.optimize({1'000'000'000, p.q0, Eigen::VectorXd::Zero(7)});
  constexpr int kCommitted = 25;
  ASSERT_EQ(planner.stats().committed_stages, kCommitted);
  // After a reset the arm rests while the solve runs.
  for (int t = 0; t < kCommitted; ++t)
    for (int j = 0; j < 7; ++j)
      EXPECT_NEAR(plan.a_rad_s2[static_cast<std::size_t>(t)][static_cast<std::size_t>(j)], 0.0, 1e-7);
  double moved = 0.0;
  for (int j = 0; j < 7; ++j) moved += std::abs(plan.a_rad_s2[kCommitted][static_cast<std::size_t>(j)]);
  EXPECT_GT(moved, 0.1);
}

TEST(GbmpcPlanner, RefusesBadSettingsAndScenesNamingTheField) {
  GbmpcOptions o;
  o.max_solve_time_s = -1.0;
  try {
    GbmpcPlanner planner(panda(), mppi::MppiConfig{}, o);
    FAIL() << "accepted a negative max_solve_time_s";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("gbmpc.max_solve_time_s"), std::string::npos) << e.what();
  }
  GbmpcPlanner planner(panda(), mppi::MppiConfig{}, GbmpcOptions{});
  mppi::Scene bad;
  bad.capsules.push_back({{0, 0, std::nan("")}, {0, 0, 1}, 0.1});
  EXPECT_NE(planner.setScene(bad).find("capsules[0]"), std::string::npos);
}

TEST(GoalResidual, IsTheSe3LogarithmOfTheTcpInTheGoalFrame) {
  mppi::Goal goal{{0.4, 0.1, 0.3}, Eigen::Quaterniond(Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitX()))};
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = goal.R_world_tcp->toRotationMatrix();
  X.translation() = goal.p_world_tcp;
  EXPECT_LT(goalError(goal, X).norm(), 1e-12);
  // A pure rotation about the goal's z axis: omega = theta z, rho = 0.
  X.linear() =
      goal.R_world_tcp->toRotationMatrix() * Eigen::AngleAxisd(0.5, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const Vector6d e = goalError(goal, X);
  EXPECT_LT(e.head<3>().norm(), 1e-12);
  EXPECT_NEAR(e[5], 0.5, 1e-12);
  // A pure translation: rho is it in the goal frame.
  X.linear() = goal.R_world_tcp->toRotationMatrix();
  X.translation() = goal.p_world_tcp + Eigen::Vector3d(0, 0.2, 0);
  const Vector6d f = goalError(goal, X);
  EXPECT_LT((f.head<3>() - goal.R_world_tcp->toRotationMatrix().transpose() * Eigen::Vector3d(0, 0.2, 0)).norm(),
            1e-12);
  EXPECT_LT(f.tail<3>().norm(), 1e-12);
}

}  // namespace
}  // namespace cosmik::gbmpc
