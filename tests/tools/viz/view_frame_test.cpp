#include "tools/viz/view_frame.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <vector>

#include "planner/model/data_dir.hpp"
#include "planner/mppi/clearance_probe.hpp"

namespace cosmik::viz {
namespace {

constexpr std::int64_t kNowUs = 1'700'000'000'000'000;
const std::vector<double> kReadyQ{0.0, -0.78, 0.0, -2.36, 0.0, 1.57, 0.78};

const daemon::DaemonConfig& simConfig() {
  static const daemon::DaemonConfig config = daemon::loadDaemonConfig(model::dataPath("daemon/cosmikd_sim.yaml"));
  return config;
}

robot_state_t readyState() {
  robot_state_t s{};
  s.n_joints = 7;
  s.q_rad = kReadyQ;
  s.v_rad_s.assign(7, 0.0);
  s.tau_measured_Nm.assign(7, 0.0);
  s.tau_commanded_Nm.assign(7, 0.0);
  s.mode = robot_state_t::MODE_TRACKING;
  return s;
}

human_capsules_t forearm(std::int64_t capture_us) {
  human_capsules_t h{};
  h.utime = capture_us;
  h.source = "cosmik-human";
  h.frame_id = "world";
  h.n_capsules = 1;
  h.p_a_m = {{0.6, 0.0, 0.3}};
  h.p_b_m = {{0.6, 0.2, 0.3}};
  h.radius_m = {0.06};
  h.body_part = {human_capsules_t::PART_FOREARM_RIGHT};
  h.n_position_std = 0;
  return h;
}

scene_t oneSphere() {
  scene_t s{};
  s.frame_id = "world";
  s.n_capsules = 0;
  s.n_boxes = 0;
  s.n_spheres = 1;
  s.sphere_center_m = {{0.3, -0.4, 0.2}};
  s.sphere_radius_m = {0.05};
  return s;
}

goal_t poseGoal(std::int64_t id, double x) {
  goal_t g{};
  g.goal_id = id;
  g.type = goal_t::TYPE_EE_POSE;
  g.frame_id = "world";
  g.p_frame_ee_m[0] = x;
  g.p_frame_ee_m[1] = 0.0;
  g.p_frame_ee_m[2] = 0.3;
  g.quat_frame_ee_wxyz[0] = 0.0;
  g.quat_frame_ee_wxyz[1] = 1.0;
  g.quat_frame_ee_wxyz[2] = 0.0;
  g.quat_frame_ee_wxyz[3] = 0.0;
  g.position_tolerance_m = 0.02;
  g.n_joints = 0;
  return g;
}

template <class Msg>
void push(ChannelStore& store, const std::string& channel, std::int64_t t_us, const Msg& msg) {
  std::vector<std::uint8_t> bytes(static_cast<std::size_t>(msg.getEncodedSize()));
  msg.encode(bytes.data(), 0, static_cast<int>(bytes.size()));
  ASSERT_TRUE(store.accept(channel, t_us, bytes.data(), static_cast<int>(bytes.size()))) << channel;
}

TEST(ViewFrame, RobotCapsulesAndTheirClearanceComeFromTheProjectsGeometry) {
  const auto& config = simConfig();
  ChannelStore store(config.lcm.channels);
  push(store, "COSMIK_ROBOT_STATE", kNowUs - 1000, readyState());
  push(store, "COSMIK_HUMAN_CAPSULES", kNowUs - 2000, forearm(kNowUs - 100'000));
  push(store, "COSMIK_SCENE", kNowUs - 5000, oneSphere());
  ViewFrameBuilder builder(config, ChartSettings{});
  const nlohmann::json f = builder.build(store, kNowUs);

  ASSERT_TRUE(f["robot"].is_object());
  const auto& rows = f["robot"]["capsules"];
  ASSERT_EQ(rows.size(), config.robot.capsules.size());
  // The smallest clearance drawn is the clearance probe's (the demo's and the bench's measure)
  // against the same obstacles: the person as seen and the scene.
  mppi::Scene obstacles;
  obstacles.capsules.push_back({{0.6, 0.0, 0.3}, {0.6, 0.2, 0.3}, 0.06});
  obstacles.spheres.push_back({{0.3, -0.4, 0.2}, 0.05});
  mppi::ClearanceProbe probe(config.robot);
  const Eigen::VectorXd q = Eigen::Map<const Eigen::VectorXd>(kReadyQ.data(), 7);
  const double expected_m = probe.evaluate(q, obstacles).scene_m;
  double drawn_min_m = 1e9;
  for (const auto& row : rows) {
    ASSERT_EQ(row.size(), 8u);
    drawn_min_m = std::min(drawn_min_m, row[7].get<double>());
  }
  EXPECT_NEAR(drawn_min_m, expected_m, 1e-4);
  // The chart's robot clearance is the same measure.
  EXPECT_NEAR(f["chart"]["clearance_m"].back().get<double>(), expected_m, 1e-4);
  const Eigen::Vector3d tcp = probe.X_world_tcp().translation();
  EXPECT_NEAR(f["robot"]["tcp"][0].get<double>(), tcp.x(), 1e-4);
  EXPECT_NEAR(f["robot"]["tcp"][2].get<double>(), tcp.z(), 1e-4);
  EXPECT_EQ(f["robot"]["mode"], "TRACKING");

  EXPECT_EQ(f["scene"]["source"], "COSMIK_SCENE (unverified)");
  EXPECT_EQ(f["scene"]["spheres"].size(), 1u);
  EXPECT_EQ(f["counts"]["robot_state"], 1);
  EXPECT_EQ(f["counts"]["human"], 1);
}

TEST(ViewFrame, HumanAgeAndInflationFollowTheDaemonsSettings) {
  const auto& config = simConfig();
  ChannelStore store(config.lcm.channels);
  push(store, "COSMIK_HUMAN_CAPSULES", kNowUs - 2000, forearm(kNowUs - 100'000));
  ViewFrameBuilder builder(config, ChartSettings{});
  const nlohmann::json f = builder.build(store, kNowUs);
  ASSERT_TRUE(f["human"].is_object());
  EXPECT_NEAR(f["human"]["age_s"].get<double>(), 0.1, 1e-4);
  const double expected_m = std::min(0.1 * config.human.speed_bound_m_s, config.human.max_inflation_m);
  EXPECT_NEAR(f["human"]["inflation_m"].get<double>(), expected_m, 1e-4);
  EXPECT_EQ(f["human"]["capsules"].size(), 1u);
  EXPECT_TRUE(f["human"]["predicted"].empty());  // one frame: no motion fit yet
  EXPECT_TRUE(f["robot"].is_null());
  EXPECT_TRUE(f["plan"].is_null());
  EXPECT_EQ(f["scene"]["source"], "config");
  EXPECT_EQ(f["human"]["refused"], "");
}

TEST(ViewFrame, APersonFrameTheDaemonWouldRefuseIsDrawnWithTheReason) {
  const auto& config = simConfig();
  ChannelStore store(config.lcm.channels);
  human_capsules_t h = forearm(kNowUs - 100'000);
  h.radius_m = {5.0};  // above human.max_radius_m
  push(store, "COSMIK_HUMAN_CAPSULES", kNowUs - 2000, h);
  ViewFrameBuilder builder(config, ChartSettings{});
  const nlohmann::json f = builder.build(store, kNowUs);
  EXPECT_NE(f["human"]["refused"].get<std::string>().find("radius"), std::string::npos) << f["human"]["refused"];
}

TEST(ViewFrame, AMovingForearmGetsAPredictedCopyAhead) {
  const auto& config = simConfig();
  ChannelStore store(config.lcm.channels);
  // 0.5 m/s along +y at 25 Hz: above the predictor's min_speed_m_s.
  for (int k = 0; k < 8; ++k) {
    human_capsules_t h = forearm(kNowUs - (8 - k) * 40'000);
    h.sequence = k;
    h.p_a_m[0][1] += 0.02 * k;
    h.p_b_m[0][1] += 0.02 * k;
    push(store, "COSMIK_HUMAN_CAPSULES", h.utime + 1000, h);
  }
  ViewFrameBuilder builder(config, ChartSettings{});
  const nlohmann::json f = builder.build(store, kNowUs);
  ASSERT_EQ(f["human"]["predicted"].size(), 1u);
  // Ahead of the newest frame along +y.
  EXPECT_GT(f["human"]["predicted"][0][1].get<double>(), f["human"]["capsules"][0][1].get<double>() + 0.05);
}

TEST(ViewFrame, PlanPathGoalAndChart) {
  const auto& config = simConfig();
  ChannelStore store(config.lcm.channels);
  push(store, "COSMIK_ROBOT_STATE", kNowUs - 1000, readyState());
  plan_t p{};
  p.n_stages = 5;
  p.n_joints = 7;
  p.q_rad.assign(5, kReadyQ);
  p.v_rad_s.assign(5, std::vector<double>(7, 0.0));
  p.a_rad_s2.assign(5, std::vector<double>(7, 0.0));
  p.min_clearance_m = 0.12;
  p.compute_time_s = 0.008;
  p.goal_id = 1;
  push(store, "COSMIK_PLAN", kNowUs - 3000, p);
  push(store, "COSMIK_GOAL", kNowUs - 9000, poseGoal(1, 0.4));
  push(store, "COSMIK_GOAL", kNowUs - 8000, poseGoal(2, 0.5));  // refused by the daemon, say
  status_t s{};
  s.goal_id = 1;
  s.goal_state = status_t::GOAL_ACTIVE;
  s.phase = status_t::PHASE_RUNNING;
  s.separation_m = -1.0;
  s.loop_latency_p99_s = 0.00025;
  push(store, "COSMIK_STATUS", kNowUs - 4000, s);
  ViewFrameBuilder builder(config, ChartSettings{});
  const nlohmann::json f = builder.build(store, kNowUs);

  ASSERT_EQ(f["plan"]["tcp_path"].size(), 5u);
  EXPECT_NEAR(f["plan"]["tcp_path"][4][0].get<double>(), f["robot"]["tcp"][0].get<double>(), 1e-4);
  EXPECT_NEAR(f["plan"]["compute_ms"].get<double>(), 8.0, 1e-4);
  // The goal the daemon says it pursues, not the newest goal_t seen.
  EXPECT_EQ(f["goal"]["id"], 1);
  EXPECT_NEAR(f["goal"]["p_world_tcp"][0].get<double>(), 0.4, 1e-9);
  EXPECT_EQ(f["status"]["goal_state"], "ACTIVE");
  EXPECT_EQ(f["status"]["fault"], "none");

  const auto& chart = f["chart"];
  ASSERT_EQ(chart["t_s"].size(), 301u);  // 30 s at 0.1 s
  EXPECT_EQ(chart["t_s"].back(), 0.0);
  EXPECT_NEAR(chart["plan_clearance_m"].back().get<double>(), 0.12, 1e-9);
  EXPECT_NEAR(chart["tcp_speed_m_s"].back().get<double>(), 0.0, 1e-9);
  EXPECT_NEAR(chart["loop_latency_p99_ms"].back().get<double>(), 0.25, 1e-4);
  EXPECT_TRUE(chart["separation_m"].back().is_null());  // -1: nobody seen
  EXPECT_TRUE(chart["plan_ms"].front().is_null());      // 30 s ago: nothing yet
}

TEST(ViewFrame, RolloutsLandInTheFrameOnlyWhenPublished) {
  const auto& config = simConfig();
  ChannelStore store(config.lcm.channels);
  ViewFrameBuilder builder(config, ChartSettings{});
  EXPECT_TRUE(builder.build(store, kNowUs)["rollouts"].is_null());  // the daemon's default: off

  rollouts_t m{};
  m.plan_sequence = 42;
  m.dt_s = 0.02;
  m.n_rollouts = 2;
  m.n_stages = 3;
  m.p_world_tcp_m = {{{0.3, 0.0, 0.5}, {0.31, 0.0, 0.5}, {0.32, 0.01, 0.49}},
                     {{0.3, 0.0, 0.5}, {0.3, -0.01, 0.5}, {0.29, -0.02, 0.5}}};
  m.weight = {0.7, 0.01};
  m.survival = {1.0, 0.25};
  push(store, config.lcm.channels.rollouts, kNowUs - 5000, m);
  EXPECT_EQ(store.rollouts.received(), 1);
  const nlohmann::json f = builder.build(store, kNowUs);
  const nlohmann::json& r = f["rollouts"];
  ASSERT_FALSE(r.is_null());
  EXPECT_EQ(f["counts"]["rollouts"], 1);
  EXPECT_EQ(r["plan_sequence"], 42);
  ASSERT_EQ(r["paths"].size(), 2u);
  ASSERT_EQ(r["paths"][1].size(), 3u);
  EXPECT_NEAR(r["paths"][0][2][0].get<double>(), 0.32, 1e-9);
  EXPECT_NEAR(r["paths"][1][2][1].get<double>(), -0.02, 1e-9);
  EXPECT_NEAR(r["weight"][0].get<double>(), 0.7, 1e-9);
  EXPECT_NEAR(r["survival"][1].get<double>(), 0.25, 1e-9);
  EXPECT_NEAR(r["age_s"].get<double>(), 0.005, 1e-9);

  // A datagram claiming more rollouts than rollouts_t allows is refused by the wire check.
  m.n_rollouts = rollouts_t::MAX_ROLLOUTS + 1;
  m.p_world_tcp_m.assign(static_cast<std::size_t>(m.n_rollouts), m.p_world_tcp_m[0]);
  m.weight.assign(static_cast<std::size_t>(m.n_rollouts), 0.0);
  m.survival = m.weight;
  std::vector<std::uint8_t> bytes(static_cast<std::size_t>(m.getEncodedSize()));
  m.encode(bytes.data(), 0, static_cast<int>(bytes.size()));
  EXPECT_FALSE(store.accept(config.lcm.channels.rollouts, kNowUs, bytes.data(), static_cast<int>(bytes.size())));
  EXPECT_EQ(store.rejected(), 1);
}

TEST(ViewFrame, RefusedDatagramsAreCountedNotDrawn) {
  const auto& config = simConfig();
  ChannelStore store(config.lcm.channels);
  const std::uint8_t junk[16] = {1, 2, 3};
  EXPECT_FALSE(store.accept("COSMIK_ROBOT_STATE", kNowUs, junk, sizeof junk));
  EXPECT_FALSE(store.accept("SOMETHING_ELSE", kNowUs, junk, sizeof junk));
  EXPECT_EQ(store.rejected(), 1);
  ViewFrameBuilder builder(config, ChartSettings{});
  EXPECT_TRUE(builder.build(store, kNowUs)["robot"].is_null());
}

}  // namespace
}  // namespace cosmik::viz
