// The optional rollouts_t: the rollouts picked from an MPPI step are the heaviest and the least
// surviving, their TCP paths start at the start state's TCP and follow the step's own applied
// controls through the model's kinematics; the planner loop publishes them at the configured
// rate and plans bit for bit as without them.
#include "daemon/planner_loop/rollout_sampler.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <memory>

#include "daemon/config/daemon_config.hpp"
#include "daemon/planner_loop/planner_loop.hpp"
#include "planner/model/kinematics.hpp"

namespace cosmik::daemon {
namespace {

constexpr std::int64_t kMs = 1'000'000;

DaemonConfig smallConfig() {
  DaemonConfig config = loadDaemonConfig(std::string(COSMIK_SOURCE_DIR) + "/daemon/cosmikd_sim.yaml");
  config.planner.samples = 64;
  config.planner.horizon = 20;
  config.planner.threads = 1;
  return config;
}

Eigen::VectorXd qReady() {
  Eigen::VectorXd q(7);
  q << 0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785;
  return q;
}

Eigen::Vector3d tcpAt(const model::RobotDescription& robot, const Eigen::VectorXd& q_rad) {
  std::vector<Eigen::Isometry3d> X_world_body;
  model::forwardKinematics(robot.model, q_rad, X_world_body);
  return model::framePose(robot.model, X_world_body, robot.tcp_frame).translation();
}

TEST(RolloutSampler, HeaviestAndLeastSurvivingRolloutsAlongTheirOwnControls) {
  const DaemonConfig config = smallConfig();
  mppi::MppiPlanner planner(config.robot, config.planner);
  mppi::Goal goal;
  goal.p_world_tcp = {0.45, -0.3, 0.3};
  planner.setGoal(goal);
  mppi::JointState x0;
  x0.q_rad = qReady();
  x0.v_rad_s = Eigen::VectorXd::Constant(7, 0.1);
  static_cast<void>(planner.optimize(x0));

  RolloutSampler sampler(config.robot, config.planner.samples);
  auto out = std::make_unique<RolloutSample>();
  const auto t0 = std::chrono::steady_clock::now();
  sampler.sample(planner, x0, *out);
  const double cost_us = std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count();
  std::printf("rollout sample: %d rollouts x %d stages in %.0f us\n", out->rollouts, out->stages, cost_us);

  ASSERT_EQ(out->rollouts, RolloutSample::kMaxRollouts);
  ASSERT_EQ(out->stages, config.planner.horizon + 1);
  EXPECT_EQ(out->dt_s, config.planner.dt_s);
  const std::span<const double> weights = planner.weights();
  const std::span<const float> survivals = planner.survivals();
  // The first ones are the heaviest, in order; the rest the least surviving of the others.
  EXPECT_EQ(out->weight[0], *std::max_element(weights.begin(), weights.end()));
  for (int r = 1; r < RolloutSampler::kBestRollouts; ++r) EXPECT_LE(out->weight[r], out->weight[r - 1]);
  for (int r = RolloutSampler::kBestRollouts; r < out->rollouts; ++r)
    EXPECT_LE(out->weight[r], out->weight[RolloutSampler::kBestRollouts - 1]);

  const Eigen::Vector3d p_start = tcpAt(config.robot, x0.q_rad);
  const double dt = config.planner.dt_s;
  const mppi::RolloutBuffers& buffers = planner.rollouts();
  for (int r = 0; r < out->rollouts; ++r) {
    const int k = out->rollout[r];
    ASSERT_GE(k, 0);
    ASSERT_LT(k, planner.samples());
    EXPECT_EQ(out->weight[r], weights[static_cast<std::size_t>(k)]);
    EXPECT_EQ(out->survival[r], survivals[static_cast<std::size_t>(k)]);
    EXPECT_GE(out->survival[r], 0.0);
    EXPECT_LE(out->survival[r], 1.0);
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(out->p_world_tcp_m[r][0][c], p_start[c], 1e-12);
    // Re-integrated here from the step's applied controls, whole vectors at a time.
    Eigen::VectorXd q = x0.q_rad, v = x0.v_rad_s, a(7);
    for (int i = 1; i < out->stages; ++i) {
      for (int j = 0; j < 7; ++j) a[j] = buffers.controlsAt(k / mppi::kLanes, i - 1)[j][k % mppi::kLanes];
      q += v * dt + 0.5 * dt * dt * a;
      v += dt * a;
      const Eigen::Vector3d p = tcpAt(config.robot, q);
      for (int c = 0; c < 3; ++c) EXPECT_NEAR(out->p_world_tcp_m[r][i][c], p[c], 1e-9) << "rollout " << k << " stage " << i;
    }
  }
  // The paths go somewhere: the last stage of the heaviest rollout is away from the start.
  const auto& last = out->p_world_tcp_m[0][out->stages - 1];
  EXPECT_GT((Eigen::Vector3d(last[0], last[1], last[2]) - p_start).norm(), 1e-4);
}

/// One planner loop with its ports, fed the arm at rest, a far person and a joint goal.
struct LoopRig {
  explicit LoopRig(const DaemonConfig& config, bool with_rollouts)
      : link(std::make_unique<PlannerLink>()),
        loop(config, PlannerPorts{*link, humans, scenes, goals, reports, with_rollouts ? &rollouts : nullptr}) {}

  void feed(std::int64_t now_ns, std::uint64_t sequence) {
    RobotStateSample s;
    s.t_ns = now_ns;
    s.plan_clock_ns = now_ns;
    s.dof = 7;
    s.valid = true;
    s.mode = LoopMode::kHold;
    for (int j = 0; j < 7; ++j) s.q_rad[static_cast<std::size_t>(j)] = qReady()[j];
    link->states.writeFromWriter(s);
    HumanFrame h;
    h.sequence = sequence;
    h.capture_ns = now_ns - 10 * kMs;
    h.receive_ns = now_ns;
    h.n = 1;
    h.capsules[0] = {{1.0, 0.6, 0.3}, {1.2, 0.6, 0.3}, 0.05, 6};
    humans.writeFromWriter(h);
  }

  std::unique_ptr<PlannerLink> link;
  rt::TripleBuffer<HumanFrame> humans;
  rt::TripleBuffer<SceneFrame> scenes;
  rt::TripleBuffer<GoalFrame> goals;
  rt::TripleBuffer<PlanReport> reports;
  rt::TripleBuffer<RolloutSample> rollouts;
  PlannerLoop loop;
};

TEST(RolloutSampler, PlannerLoopPublishesAtItsRateAndPlansAsWithout) {
  DaemonConfig on = smallConfig();
  on.lcm.rollouts_rate_hz = 10.0;
  const DaemonConfig off = smallConfig();
  auto with = std::make_unique<LoopRig>(on, true);
  auto without = std::make_unique<LoopRig>(off, false);
  GoalFrame g;
  g.goal_id = 1;
  g.receive_ns = 1000 * kMs;
  g.joint_goal = true;
  g.dof = 7;
  Eigen::VectorXd q_goal = qReady();
  q_goal[0] = 0.6;
  for (int j = 0; j < 7; ++j) g.q_rad[static_cast<std::size_t>(j)] = q_goal[j];
  g.joint_tolerance_rad = 0.02;
  with->goals.writeFromWriter(g);
  without->goals.writeFromWriter(g);

  int published = 0;
  for (int i = 0; i < 25; ++i) {  // 0.5 s at the planner's 20 ms
    const std::int64_t now = 1000 * kMs + i * 20 * kMs;
    with->feed(now, static_cast<std::uint64_t>(i + 1));
    without->feed(now, static_cast<std::uint64_t>(i + 1));
    with->loop.iterate(now);
    without->loop.iterate(now);
    const control::Plan& a = with->link->commands.readFromReader().plan;
    const control::Plan& b = without->link->commands.readFromReader().plan;
    ASSERT_NE(a.sequence, 0u) << "iteration " << i << " did not plan";
    ASSERT_EQ(a.stages, b.stages);
    for (int s = 0; s < a.stages; ++s)
      for (int j = 0; j < 7; ++j)  // bit for bit
        ASSERT_EQ(a.a_rad_s2[static_cast<std::size_t>(s)][static_cast<std::size_t>(j)],
                  b.a_rad_s2[static_cast<std::size_t>(s)][static_cast<std::size_t>(j)])
            << "iteration " << i << " stage " << s;
    if (const RolloutSample* r = with->rollouts.tryReadFromReader(); r != nullptr) {
      ++published;
      EXPECT_EQ(r->plan_sequence, a.sequence);
      EXPECT_EQ(r->state_ns, now);
      EXPECT_EQ(r->rollouts, RolloutSample::kMaxRollouts);
      EXPECT_EQ(r->stages, on.planner.horizon + 1);
    }
  }
  EXPECT_EQ(published, 5);  // 10 Hz over 0.5 s
  EXPECT_EQ(without->rollouts.tryReadFromReader(), nullptr);
}

}  // namespace
}  // namespace cosmik::daemon
