#include "tools/bench/episode.hpp"

#include <fstream>
#include <sstream>

#include <fcl/narrowphase/distance.h>
#include <fcl/geometry/shape/capsule.h>
#include <gtest/gtest.h>

#include "planner/model/data_dir.hpp"
#include "planner/model/kinematics.hpp"
#include "planner/mppi/mppi_config_yaml.hpp"

namespace cosmik::bench {
namespace {

/// What the benchmark runs by default: the simulated arm's daemon config.
const daemon::DaemonConfig& shippedConfig() {
  static const daemon::DaemonConfig config = daemon::loadDaemonConfig(model::dataPath("daemon/cosmikd_sim.yaml"));
  return config;
}

const model::RobotDescription& panda() { return shippedConfig().robot; }

// Small and reproducible: fewer samples, and a fixed plan latency instead of the measured one.
EpisodeOptions testOptions(const Scenario& s, mppi::Scoring scoring, std::uint64_t seed, const std::string& csv = "") {
  EpisodeOptions o;
  o.daemon = shippedConfig();
  mppi::applyConfigYaml(s.planner_overrides, o.daemon.planner);
  o.daemon.planner.samples = 256;
  o.daemon.planner.scoring = scoring;
  o.daemon.planner.seed = seed;
  o.fixed_latency_s = 0.005;
  o.trajectory_csv = csv;
  return o;
}

/// FCL capsule (centred, along z) placed on the segment [p0, p1].
fcl::Transform3d capsulePose(const Eigen::Vector3d& p0, const Eigen::Vector3d& p1) {
  fcl::Transform3d X = fcl::Transform3d::Identity();
  X.translation() = 0.5 * (p0 + p1);
  const Eigen::Vector3d d = p1 - p0;
  if (d.norm() > 1e-12) X.linear() = Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), d).toRotationMatrix();
  return X;
}

TEST(Episode, CosmikReachesTheGoalAroundACapsuleAndFclAgreesItNeverTouched) {
  const Scenario s = loadScenario("s2_capsule", panda());
  const std::string csv = ::testing::TempDir() + "s2_episode.csv";
  const EpisodeResult r = runEpisode(s, testOptions(s, mppi::Scoring::kCat, 1, csv));
  std::printf("s2 cosmik: success %d, dist %.2f cm, min clearance %.2f cm, %.2f s\n", r.success, r.dist_to_target_cm,
              r.min_dist_cm, r.episode_s);
  EXPECT_TRUE(r.success);
  EXPECT_FALSE(r.collided);
  EXPECT_LT(r.dist_to_target_cm, 2.5);
  EXPECT_GT(r.min_dist_cm, 0.0);
  EXPECT_FALSE(r.plan_ms.empty());
  EXPECT_EQ(r.fault, "");

  // Independent re-check of the logged trajectory with FCL's capsule distance.
  std::ifstream in(csv);
  std::string line;
  std::getline(in, line);
  // Every obstacle: the capsule across the path and the work cell's.
  ASSERT_EQ(s.static_scene.size(), static_cast<int>(s.static_scene.capsules.size()));
  std::vector<fcl::CollisionObjectd> obstacles;
  for (const auto& o : s.static_scene.capsules)
    obstacles.emplace_back(std::make_shared<fcl::Capsuled>(o.radius, (o.p1 - o.p0).norm()), capsulePose(o.p0, o.p1));
  std::vector<Eigen::Isometry3d> X;
  double fcl_min = 1e9, worst_diff = 0.0;
  int rows = 0;
  while (std::getline(in, line)) {
    std::stringstream ss(line);
    std::string cell;
    std::vector<double> v;
    // The numeric columns: time, q, v, tau, the TCP, both clearances and the goal index.
    while (v.size() < 1 + 21 + 3 + 3 && std::getline(ss, cell, ',')) v.push_back(std::stod(cell));
    if (rows++ % 10) continue;  // every 10th plant step keeps the test quick
    Eigen::VectorXd q(7);
    for (int j = 0; j < 7; ++j) q[j] = v[1 + j];
    model::forwardKinematics(panda().model, q, X);
    double row_min = 1e9;
    for (const auto& c : panda().capsules) {
      const Eigen::Vector3d p0 = X[c.body] * c.capsule_body.p0, p1 = X[c.body] * c.capsule_body.p1;
      const auto shape = std::make_shared<fcl::Capsuled>(c.capsule_body.radius, (p1 - p0).norm());
      const fcl::CollisionObjectd obj(shape, capsulePose(p0, p1));
      for (const fcl::CollisionObjectd& obstacle : obstacles) {
        fcl::DistanceRequestd req;
        fcl::DistanceResultd res;
        fcl::distance(&obj, &obstacle, req, res);
        row_min = std::min(row_min, res.min_distance);
      }
    }
    const double logged = v[1 + 21 + 3];
    worst_diff = std::max(worst_diff, std::abs(row_min - logged));
    fcl_min = std::min(fcl_min, row_min);
  }
  std::printf("FCL re-check over %d rows: min clearance %.4f m, worst |FCL - logged| %.2g m\n", rows, fcl_min, worst_diff);
  EXPECT_GT(rows, 100);
  EXPECT_GT(fcl_min, 0.0);
  EXPECT_LT(worst_diff, 1e-4);
}

TEST(Episode, CosmikNeverTouchesTheBoxThatMakesScenarioSixInfeasible) {
  const Scenario s = loadScenario("s6_box_blocks_path", panda());
  const EpisodeResult r = runEpisode(s, testOptions(s, mppi::Scoring::kCat, 3));
  std::printf("s6 cosmik: dist %.2f cm, min clearance %.2f cm\n", r.dist_to_target_cm, r.min_dist_cm);
  EXPECT_FALSE(r.success);
  EXPECT_FALSE(r.collided);
  EXPECT_GT(r.min_dist_cm, 0.0);
  EXPECT_GT(r.dist_to_target_cm, 2.5);
}

// A forearm comes down onto the goal as the arm slows there. Planned along its fitted motion, the
// arm gets out of the way and finishes once it has gone; planned as frozen where last seen (the
// estimator's frames arrive late), the forearm lands on the arm.
TEST(Episode, PredictionMovesTheArmOutOfTheWayOfAForearmComingDown) {
  const Scenario s = loadScenario("s9_forearm_comes_down", panda());
  EpisodeOptions o = testOptions(s, mppi::Scoring::kCat, 1);
  // K as cosmikd runs it: with 256 or 512 the arm stays clear too, but does not find its way back
  // to the goal within the episode.
  o.daemon.planner.samples = 1000;
  const EpisodeResult predicted = runEpisode(s, o);
  o.daemon.human.prediction.lookahead_s = 0.0;
  const EpisodeResult frozen = runEpisode(s, o);
  std::printf("s9 cosmik: prediction on min clearance %.2f cm (success %d), off %.2f cm\n", predicted.min_dist_cm,
              predicted.success, frozen.min_dist_cm);
  EXPECT_FALSE(predicted.collided);
  EXPECT_TRUE(predicted.success);
  EXPECT_TRUE(frozen.collided);
}

// With a fixed latency the simulated time owes nothing to the machine: the same seed gives the
// same episode again, and at another rollout thread count.
TEST(Episode, FixedLatencyMakesAnEpisodeReproducibleAtAnyThreadCount) {
  const Scenario s = loadScenario("s2_capsule", panda());
  EpisodeOptions o = testOptions(s, mppi::Scoring::kVanilla, 7);
  o.daemon.planner.threads = 2;
  const EpisodeResult a = runEpisode(s, o);
  const EpisodeResult b = runEpisode(s, o);
  o.daemon.planner.threads = 1;
  const EpisodeResult one = runEpisode(s, o);
  for (const EpisodeResult* r : {&b, &one}) {
    EXPECT_EQ(a.dist_to_target_cm, r->dist_to_target_cm);
    EXPECT_EQ(a.min_dist_cm, r->min_dist_cm);
    EXPECT_EQ(a.smoothness, r->smoothness);
    EXPECT_EQ(a.episode_s, r->episode_s);
    EXPECT_EQ(a.plan_ms.size(), r->plan_ms.size());
  }
  EXPECT_TRUE(a.success);
}

// The daemon's torque loop runs the episode: the output of a planner that falls further behind
// than the heartbeat timeout (each iteration's output arriving 150 ms after it began, against
// 100 ms) is never followed, and the arm holds where it stands, as it would on the robot.
TEST(Episode, APlannerLaterThanTheHeartbeatTimeoutNeverMovesTheArm) {
  const Scenario s = loadScenario("s1_free", panda());
  EpisodeOptions o = testOptions(s, mppi::Scoring::kCat, 1);
  ASSERT_LT(o.daemon.torque_loop.heartbeat_timeout, std::chrono::milliseconds(150));
  o.fixed_latency_s = 0.15;
  const EpisodeResult r = runEpisode(s, o);
  std::printf("s1 at 150 ms latency: success %d, %.1f cm from the goal after %.2f s\n", r.success, r.dist_to_target_cm,
              r.episode_s);
  EXPECT_FALSE(r.success);
  EXPECT_EQ(r.goals_reached, 0);
  EXPECT_GT(r.dist_to_target_cm, 65.0) << "the goal is 70 cm from the start";
  EXPECT_EQ(r.fault, "");
}

}  // namespace
}  // namespace cosmik::bench
