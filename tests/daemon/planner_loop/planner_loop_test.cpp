// The planner thread's decisions, iteration by iteration on a virtual clock: when it plans and
// publishes, how it judges the age of human data under each stale policy, operator pause and
// resume, goal reached and goal abandoned.
#include <gtest/gtest.h>

#include <memory>
#include <vector>

#include "daemon/config/daemon_config.hpp"
#include "daemon/inputs/human_feed.hpp"
#include "daemon/inputs/input_validation.hpp"
#include "daemon/planner_loop/planner_loop.hpp"
#include "daemon/torque_loop/speed_separation.hpp"
#include "tests/planner/mppi/sphere_ahead.hpp"

namespace cosmik::daemon {
namespace {

constexpr std::int64_t kMs = 1'000'000;

Eigen::VectorXd qReady() {
  Eigen::VectorXd q(7);
  q << 0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785;
  return q;
}

class PlannerLoopTest : public ::testing::Test {
 protected:
  void SetUp() override { build(); }

  void build() {
    config_ = loadDaemonConfig(std::string(COSMIK_SOURCE_DIR) + "/daemon/cosmikd_sim.yaml");
    config_.planner.samples = 64;
    config_.planner.horizon = 20;
    config_.planner.threads = 1;
    edit_(config_);
    link_ = std::make_unique<PlannerLink>();
    planner_ = std::make_unique<PlannerLoop>(config_, PlannerPorts{*link_, humans_, scenes_, goals_, reports_});
  }

  /// The arm at rest at q in `mode`, measured at now; planned time is now (nothing slowed).
  void publishState(std::int64_t now_ns, const Eigen::VectorXd& q, LoopMode mode = LoopMode::kHold,
                    const Eigen::VectorXd& v = Eigen::VectorXd::Zero(7)) {
    RobotStateSample s;
    s.t_ns = now_ns;
    s.plan_clock_ns = now_ns;
    s.dof = 7;
    s.valid = true;
    s.mode = mode;
    for (int j = 0; j < 7; ++j) {
      s.q_rad[static_cast<std::size_t>(j)] = q[j];
      s.v_rad_s[static_cast<std::size_t>(j)] = v[j];
    }
    link_->states.writeFromWriter(s);
  }

  /// A forearm far from the arm, captured at capture_ns.
  void publishHuman(std::int64_t capture_ns) {
    HumanFrame h;
    h.sequence = ++human_seq_;
    h.receive_ns = capture_ns + 40 * kMs;
    h.capture_ns = capture_ns;
    h.n = 1;
    h.capsules[0] = {{1.0, 0.6, 0.3}, {1.2, 0.6, 0.3}, 0.05, 6};
    humans_.writeFromWriter(h);
  }

  void publishGoal(std::int64_t now_ns, std::int64_t id, const Eigen::VectorXd& q_goal) {
    GoalFrame g;
    g.goal_id = id;
    g.receive_ns = now_ns;
    g.joint_goal = true;
    g.dof = 7;
    for (int j = 0; j < 7; ++j) g.q_rad[static_cast<std::size_t>(j)] = q_goal[j];
    g.joint_tolerance_rad = 0.02;
    goals_.writeFromWriter(g);
  }

  const PlanReport& iterate(std::int64_t now_ns) {
    planner_->iterate(now_ns);
    return reports_.readFromReader();
  }

  /// The newest command to the torque loop, and its number (0: none yet).
  const PlannerCommand& newestCommand() { return link_->commands.readFromReader(); }
  std::uint64_t newestPlanSequence() { return newestCommand().plan.sequence; }

  std::function<void(DaemonConfig&)> edit_ = [](DaemonConfig&) {};
  DaemonConfig config_;
  std::unique_ptr<PlannerLink> link_;
  rt::TripleBuffer<HumanFrame> humans_;
  rt::TripleBuffer<SceneFrame> scenes_;
  rt::TripleBuffer<GoalFrame> goals_;
  rt::TripleBuffer<PlanReport> reports_;
  std::unique_ptr<PlannerLoop> planner_;
  std::uint64_t human_seq_ = 0;
};

Eigen::VectorXd qAway() {
  Eigen::VectorXd q = qReady();
  q[0] = 0.6;
  return q;
}

TEST_F(PlannerLoopTest, AMovingForearmIsPlannedAgainstWhereItWillBe) {
  const Eigen::Vector3d v(-0.6, -0.5, 0.0);
  std::int64_t t = 10'000 * kMs;
  publishGoal(t, 5, qAway());
  const auto approach = [&] {
    PlanReport r;
    for (int k = 0; k < 6; ++k, t += 40 * kMs) {
      publishState(t, qReady());
      HumanFrame h;
      h.sequence = ++human_seq_;
      h.capture_ns = t - 30 * kMs;
      h.receive_ns = t;
      h.n = 1;
      const Eigen::Vector3d p_a = Eigen::Vector3d(0.9, 0.6, 0.4) + v * (0.04 * k), p_b = p_a + Eigen::Vector3d(0.2, 0.0, 0.0);
      h.capsules[0] = {{p_a.x(), p_a.y(), p_a.z()}, {p_b.x(), p_b.y(), p_b.z()}, 0.05, 6};
      humans_.writeFromWriter(h);
      r = iterate(t);
    }
    return r;
  };
  const PlanReport seen_and_predicted = approach();
  EXPECT_EQ(seen_and_predicted.human_predicted, 1);

  edit_ = [](DaemonConfig& c) { c.human.prediction.lookahead_s = 0.0; };
  build();
  publishGoal(t, 6, qAway());
  const PlanReport seen_only = approach();
  EXPECT_EQ(seen_only.human_predicted, 0);
  // The plan's own clearance is to the forearm where it will be: up to 0.03 s (age) + 0.3 s on
  // at 0.78 m/s, about 25 cm nearer, less the angle. The measured one is to the forearm as seen.
  EXPECT_LT(seen_and_predicted.predicted_min_clearance_m, seen_only.predicted_min_clearance_m - 0.08)
      << seen_and_predicted.predicted_min_clearance_m << " vs " << seen_only.predicted_min_clearance_m;
  EXPECT_NEAR(seen_and_predicted.measured_min_clearance_m, seen_only.measured_min_clearance_m, 1e-9);
}

TEST_F(PlannerLoopTest, WithoutAGoalItBeatsButDoesNotPlan) {
  const std::int64_t t = 10'000 * kMs;
  publishState(t, qReady());
  publishHuman(t - 50 * kMs);
  const PlanReport& r = iterate(t);
  EXPECT_EQ(r.idle, PlannerIdleReason::kNoGoal);
  EXPECT_FALSE(r.planned);
  EXPECT_EQ(newestPlanSequence(), 0u);
  EXPECT_EQ(link_->heartbeat.lastBeatNs(), t);
}

TEST_F(PlannerLoopTest, PlansTowardsAGoalWithFreshHumanDataGrownByItsAge) {
  std::int64_t t = 10'000 * kMs;
  publishState(t, qReady());
  publishHuman(t - 60 * kMs);
  publishGoal(t, 5, qAway());
  const PlanReport& r = iterate(t);
  ASSERT_EQ(r.idle, PlannerIdleReason::kNone) << toString(r.idle);
  EXPECT_TRUE(r.planned);
  EXPECT_EQ(r.goal_id, 5);
  EXPECT_EQ(r.goal_state, GoalState::kActive);
  EXPECT_FALSE(r.human_stale);
  EXPECT_NEAR(r.human_age_s, 0.060, 1e-9);
  EXPECT_NEAR(r.human_inflation_m, 0.060 * config_.human.speed_bound_m_s, 1e-9);
  EXPECT_EQ(newestPlanSequence(), 1u);
  EXPECT_EQ(r.plan.sequence, 1u);
  EXPECT_EQ(r.plan.t_start_ns, t);
  t += 20 * kMs;
  publishState(t, qReady());
  iterate(t);
  EXPECT_EQ(newestPlanSequence(), 2u);
}

// The arm turns about its base at 1.5 rad/s toward a hand 5 mm from its own: no plan can stop
// it short (0.075 rad at the 15 rad/s^2 limit), so what goes out is the fastest stop.
TEST_F(PlannerLoopTest, APlanIntoContactGoesOutAsTheFastestStop) {
  const auto run = [&](double toward) {
    build();
    const std::int64_t t = 10'000 * kMs;
    const mppi::Scene sphere = mppi::test::sphereAhead(config_.robot, qReady(), toward, 0.04, 0.005).scene;
    const Eigen::Vector3d& p = sphere.spheres[0].center;
    HumanFrame h;
    h.sequence = ++human_seq_;
    h.capture_ns = t;  // no inflation: the capsule is where it is
    h.receive_ns = t;
    h.n = 1;
    h.capsules[0] = {{p.x(), p.y(), p.z()}, {p.x(), p.y(), p.z()}, 0.04, 6};
    humans_.writeFromWriter(h);
    Eigen::VectorXd v = Eigen::VectorXd::Zero(7);
    v[0] = 1.5;
    publishState(t, qReady(), LoopMode::kTracking, v);
    publishGoal(t, 9, qAway());
    return iterate(t);
  };
  const PlanReport& r = run(+1.0);
  ASSERT_TRUE(r.planned) << toString(r.idle);
  EXPECT_EQ(r.contact_brakes, 1u);
  EXPECT_LT(r.contact_brake_depth_m, -0.005);
  EXPECT_LE(r.contact_brake_at_s, config_.contact_guard.window_s + 1e-9);
  const control::Plan& p = newestCommand().plan;
  EXPECT_EQ(p.sequence, 1u);
  EXPECT_DOUBLE_EQ(p.v0_rad_s[0], 1.5);
  const double a_max = config_.robot.model.joints[0].limits.a_max_rad_s2 * config_.planner.acceleration_limit_fraction;
  EXPECT_DOUBLE_EQ(p.a_rad_s2[0][0], -a_max);
  EXPECT_EQ(p.a_rad_s2[0][1], 0.0);
  EXPECT_NEAR(control::samplePlan(p, p.t_start_ns + 200 * kMs).v_rad_s[0], 0.0, 1e-12);
  // The same forearm behind the arm: the planner's own plan goes out.
  const PlanReport& behind = run(-1.0);
  ASSERT_TRUE(behind.planned);
  EXPECT_EQ(behind.contact_brakes, 0u);
}

TEST_F(PlannerLoopTest, APlanIntoAChasingForearmStaysWhenItsBrakeWouldLetItComeDeeper) {
  // The arm turns away at 1.5 rad/s (its hand at about 0.5 m/s); the forearm, 5 mm behind it
  // at the last frame, follows at 1 m/s (sim speed_bound_m_s). Along the plan it catches up a
  // few centimetres within the window; into the stopped arm it would come about 20 cm.
  const mppi::Scene sphere = mppi::test::sphereAhead(config_.robot, qReady(), -1.0, 0.04, 0.005).scene;
  const Eigen::Vector3d p_last = sphere.spheres[0].center;
  const Eigen::Vector3d v_m_s = Eigen::Vector3d::UnitZ().cross(p_last).normalized() * config_.human.speed_bound_m_s;
  Eigen::VectorXd v = Eigen::VectorXd::Zero(7);
  v[0] = 1.5;
  std::int64_t t = 10'000 * kMs;
  publishGoal(t, 9, qAway());
  PlanReport before, last;
  for (int k = 0; k < 8; ++k, t += 40 * kMs) {
    const Eigen::Vector3d p = p_last - v_m_s * (0.04 * (7 - k));
    HumanFrame h;
    h.sequence = ++human_seq_;
    h.capture_ns = t;  // no age: the capsule is where the frame says
    h.receive_ns = t;
    h.n = 1;
    h.capsules[0] = {{p.x(), p.y(), p.z()}, {p.x(), p.y(), p.z()}, 0.04, 6};
    humans_.writeFromWriter(h);
    publishState(t, qReady(), LoopMode::kTracking, v);
    before = last;
    last = iterate(t);
    ASSERT_TRUE(last.planned) << toString(last.idle);
  }
  EXPECT_EQ(last.contact_brakes_worse, before.contact_brakes_worse + 1);
  EXPECT_EQ(last.contact_both_touch, before.contact_both_touch + 1) << "the plan touches too, less deeply: it says so";
  EXPECT_LT(last.contact_both_touch_depth_m, 0.0);
  EXPECT_EQ(last.contact_brakes, before.contact_brakes);
  const control::Plan& p = newestCommand().plan;
  const double a_max = config_.robot.model.joints[0].limits.a_max_rad_s2 * config_.planner.acceleration_limit_fraction;
  EXPECT_GT(p.a_rad_s2[0][0], -a_max) << "the planner's plan, not the brake";
}

TEST_F(PlannerLoopTest, StopPolicyHoldsOffWhileTheHumanDataIsStaleAndResumesOnFreshData) {
  std::int64_t t = 10'000 * kMs;
  publishState(t, qReady());
  publishHuman(t - 10 * kMs);
  publishGoal(t, 5, qAway());
  ASSERT_TRUE(iterate(t).planned);
  // Past max_age (250 ms) without a new frame.
  t += 300 * kMs;
  publishState(t, qReady(), LoopMode::kTracking);
  const PlanReport& stale = iterate(t);
  EXPECT_EQ(stale.idle, PlannerIdleReason::kHumanStale);
  EXPECT_TRUE(stale.human_stale);
  EXPECT_FALSE(stale.planned);
  EXPECT_EQ(stale.goal_state, GoalState::kActive) << "the goal waits for fresh data";
  EXPECT_EQ(newestCommand().kind, PlannerCommand::Kind::kStop) << "the arm is told to stop";
  const std::uint64_t held = newestPlanSequence();
  t += 20 * kMs;
  iterate(t);
  EXPECT_EQ(newestPlanSequence(), held) << "no plan while stale";
  EXPECT_EQ(link_->heartbeat.lastBeatNs(), t) << "idle is not silent";
  publishHuman(t - 30 * kMs);
  t += 20 * kMs;
  publishState(t, qReady());
  EXPECT_TRUE(iterate(t).planned);
  EXPECT_GT(newestPlanSequence(), held);
}

TEST_F(PlannerLoopTest, InflatePolicyPlansOnWithGrownCapsulesUpToItsBound) {
  edit_ = [](DaemonConfig& c) {
    c.human.stale_policy = StaleHumanPolicy::kInflate;
    c.human.speed_bound_m_s = 1.0;
    c.human.max_inflation_m = 0.4;
  };
  build();
  std::int64_t t = 10'000 * kMs;
  publishState(t, qReady());
  publishHuman(t - 10 * kMs);
  publishGoal(t, 5, qAway());
  ASSERT_TRUE(iterate(t).planned);
  t += 300 * kMs;  // 310 ms old: stale, grown by 0.31 m
  publishState(t, qReady());
  const PlanReport& grown = iterate(t);
  EXPECT_TRUE(grown.human_stale);
  EXPECT_TRUE(grown.planned);
  EXPECT_NEAR(grown.human_inflation_m, 0.31, 1e-9);
  t += 100 * kMs;  // 410 ms: beyond max_inflation
  publishState(t, qReady());
  const PlanReport& beyond = iterate(t);
  EXPECT_EQ(beyond.idle, PlannerIdleReason::kHumanStale);
  EXPECT_FALSE(beyond.planned);
}

TEST_F(PlannerLoopTest, NoHumanDataYetCountsAsStaleOnlyWhenRequired) {
  std::int64_t t = 10'000 * kMs;
  publishState(t, qReady());
  publishGoal(t, 5, qAway());
  EXPECT_EQ(iterate(t).idle, PlannerIdleReason::kHumanStale);
  edit_ = [](DaemonConfig& c) { c.human.required = false; };
  build();
  publishState(t, qReady());
  publishGoal(t, 5, qAway());
  EXPECT_TRUE(iterate(t).planned);
}

TEST_F(PlannerLoopTest, OperatorPauseAndResume) {
  std::int64_t t = 10'000 * kMs;
  publishState(t, qReady());
  publishHuman(t);
  publishGoal(t, 5, qAway());
  ASSERT_TRUE(iterate(t).planned);
  planner_->requestPause();
  t += 20 * kMs;
  publishState(t, qReady());
  publishHuman(t);
  EXPECT_EQ(iterate(t).idle, PlannerIdleReason::kPaused);
  planner_->requestResume();
  t += 20 * kMs;
  publishState(t, qReady());
  publishHuman(t);
  EXPECT_TRUE(iterate(t).planned);
}

TEST_F(PlannerLoopTest, AGoalIsReachedOnlyAfterTheArmSettlesWithinTolerance) {
  std::int64_t t = 10'000 * kMs;
  publishState(t, qReady());
  publishHuman(t);
  Eigen::VectorXd q_goal = qReady();
  q_goal[0] += 0.01;  // within the 0.02 rad tolerance of where the arm is
  publishGoal(t, 8, q_goal);
  EXPECT_EQ(iterate(t).goal_state, GoalState::kActive);
  for (int i = 0; i < 9; ++i) {  // 180 ms at rest: settle_time is 200 ms
    t += 20 * kMs;
    publishState(t, qReady());
    publishHuman(t);
    EXPECT_EQ(iterate(t).goal_state, GoalState::kActive) << i;
  }
  t += 40 * kMs;
  publishState(t, qReady());
  publishHuman(t);
  const PlanReport& r = iterate(t);
  EXPECT_EQ(r.goal_state, GoalState::kReached);
  EXPECT_EQ(r.goals_reached, 1);
  EXPECT_EQ(r.idle, PlannerIdleReason::kGoalReached);
  EXPECT_FALSE(r.planned);
}

TEST_F(PlannerLoopTest, AFaultAbandonsTheGoal) {
  std::int64_t t = 10'000 * kMs;
  publishState(t, qReady());
  publishHuman(t);
  publishGoal(t, 5, qAway());
  ASSERT_TRUE(iterate(t).planned);
  t += 20 * kMs;
  publishState(t, qReady(), LoopMode::kFault);
  publishHuman(t);
  const PlanReport& r = iterate(t);
  EXPECT_EQ(r.goal_state, GoalState::kAbandoned);
  EXPECT_EQ(r.idle, PlannerIdleReason::kArmNotReady);
  // A new goal after the fault is cleared is pursued again.
  t += 20 * kMs;
  publishState(t, qReady());
  publishHuman(t);
  publishGoal(t, 6, qAway());
  EXPECT_TRUE(iterate(t).planned);
}

// A step slower than its share of the period lowers the rollouts of the next one (plan_t's
// n_rollouts reports them), down to min_samples; min_samples = samples fixes K. The budget here
// (20 ns) is one no step meets, so what follows does not depend on this machine's speed.
TEST_F(PlannerLoopTest, RolloutsFollowTheStepBudget) {
  for (const int floor : {32, 256}) {
    edit_ = [floor](DaemonConfig& c) {
      c.planner.samples = 256;
      c.sample_budget.min_samples = floor;
      c.sample_budget.step_fraction = 1e-6;
    };
    build();
    std::int64_t t = 10'000 * kMs;
    std::vector<int> rollouts;
    for (int i = 0; i < 4; ++i, t += 20 * kMs) {
      publishState(t, qReady());
      publishHuman(t);
      if (i == 0) publishGoal(t, 5, qAway());
      const PlanReport& r = iterate(t);
      ASSERT_TRUE(r.planned) << toString(r.idle);
      rollouts.push_back(r.rollouts);
    }
    EXPECT_EQ(rollouts, (std::vector<int>{256, floor, floor, floor}));
  }
}

/// The scenes a planner loop hands its planner; it never plans (no goal is sent).
class SceneRecorder : public JointPlanner {
 public:
  explicit SceneRecorder(mppi::Scene& last) : last_(last) {}
  std::string setScene(const mppi::Scene& scene) override {
    last_ = scene;
    return "";
  }
  void setGoal(const mppi::Goal&) override {}
  void setJointReference(const Eigen::VectorXd&) override {}
  void reset() override {}
  const control::Plan& optimize(const mppi::JointState&) override { return plan_; }
  void budgetNextStep(double) override {}
  void adoptControls(const control::Plan&) override {}
  void reportStep(PlanReport&) const override {}

 private:
  mppi::Scene& last_;
  control::Plan plan_;
};

// human.uncertainty: sample changes what the planner plans against, and nothing else: the frame
// the LCM thread hands the torque loop keeps the capsules grown by sigmas std-devs, and its
// safety layer measures the same separation as under inflate.
TEST(HumanUncertainty, SamplingIsThePlannersAloneTheTorqueLoopKeepsTheInflatedPerson) {
  constexpr double kStd = 0.02, kRadius = 0.05;
  constexpr std::int64_t kWallUs = 1'700'000'000'000'000;
  const ReceiveTime now{10'000 * kMs, kWallUs};
  human_capsules_t msg;
  msg.utime = kWallUs - 40'000;
  msg.source = "cosmik-human";
  msg.frame_id = "world";
  msg.n_capsules = 1;
  msg.p_a_m = {{0.55, -0.1, 0.45}};
  msg.p_b_m = {{0.55, 0.2, 0.45}};
  msg.radius_m = {kRadius};
  msg.body_part = {human_capsules_t::PART_FOREARM_RIGHT};
  msg.n_position_std = 1;
  msg.position_std_m = {kStd};

  struct Seen {
    mppi::Scene planner_scene;
    HumanFrame torque_loop_frame;
    double separation_m = 0.0;
  };
  const auto run = [&](HumanUncertaintyMode mode) {
    DaemonConfig config = loadDaemonConfig(std::string(COSMIK_SOURCE_DIR) + "/daemon/cosmikd_sim.yaml");
    config.planner.samples = 64;
    config.planner.threads = 1;
    config.human.uncertainty.mode = mode;
    Seen seen;
    auto feed = std::make_unique<HumanFeed>();
    HumanFrame frame;
    EXPECT_EQ(checkHumanCapsules(msg, config.human, now, frame), "");
    feed->publish(frame);
    PlannerLink link;
    rt::TripleBuffer<SceneFrame> scenes;
    rt::TripleBuffer<GoalFrame> goals;
    rt::TripleBuffer<PlanReport> reports;
    PlannerLoop loop(config, PlannerPorts{link, feed->to_planner, scenes, goals, reports},
                     std::make_unique<SceneRecorder>(seen.planner_scene));
    loop.iterate(now.monotonic_ns);
    seen.torque_loop_frame = feed->to_torque_loop.readFromReader();
    SpeedSeparationMonitor monitor(config.robot, config.torque_loop.speed_separation);
    monitor.setHumans(seen.torque_loop_frame);
    const Eigen::VectorXd zero = Eigen::VectorXd::Zero(7);
    seen.separation_m = monitor.evaluate(qReady(), zero, zero, now.monotonic_ns).separation_m;
    return seen;
  };
  const Seen inflate = run(HumanUncertaintyMode::kInflate);
  const Seen sample = run(HumanUncertaintyMode::kSample);
  const double age_inflation_m =
      0.040 * loadDaemonConfig(std::string(COSMIK_SOURCE_DIR) + "/daemon/cosmikd_sim.yaml").human.speed_bound_m_s;
  const HumanUncertaintyConfig defaults;

  ASSERT_EQ(inflate.planner_scene.capsules.size(), 1u);
  EXPECT_NEAR(inflate.planner_scene.capsules[0].radius, kRadius + defaults.sigmas * kStd + age_inflation_m, 1e-12);
  EXPECT_TRUE(inflate.planner_scene.person_std_m.empty());
  ASSERT_EQ(sample.planner_scene.capsules.size(), 1u);
  EXPECT_NEAR(sample.planner_scene.capsules[0].radius, kRadius + defaults.residual_sigmas * kStd + age_inflation_m, 1e-12);
  EXPECT_EQ(sample.planner_scene.person_std_m, std::vector<double>{kStd});
  EXPECT_EQ(sample.planner_scene.first_person_capsule, 0);

  for (const Seen* s : {&inflate, &sample}) {
    EXPECT_EQ(s->torque_loop_frame.n, 1);
    EXPECT_DOUBLE_EQ(s->torque_loop_frame.capsules[0].radius_m, kRadius + defaults.sigmas * kStd);
  }
  EXPECT_EQ(sample.separation_m, inflate.separation_m);
  ASSERT_TRUE(std::isfinite(sample.separation_m));
}

}  // namespace
}  // namespace cosmik::daemon
