#include "planner/mppi/mppi_planner.hpp"

#include <cmath>

#include <gtest/gtest.h>

#include "planner/model/kinematics.hpp"

namespace cosmik::mppi {
namespace {

const model::RobotDescription& panda() {
  static const model::RobotDescription robot = model::loadRobotDescription(model::defaultRobotYaml());
  return robot;
}

Eigen::VectorXd ready() {
  Eigen::VectorXd q(7);
  q << 0.0, -M_PI / 4, 0.0, -3 * M_PI / 4, 0.0, M_PI / 2, M_PI / 4;
  return q;
}

Eigen::Vector3d tcpPosition(const Eigen::VectorXd& q) {
  std::vector<Eigen::Isometry3d> X;
  model::forwardKinematics(panda().model, q, X);
  return model::framePose(panda().model, X, panda().tcp_frame).translation();
}

/// Closed loop with perfect tracking: the next start state is the plan's state one period later.
JointState advance(const control::Plan& plan, std::int64_t t_next) {
  const control::PlanSample s = control::samplePlan(plan, t_next);
  JointState x{t_next, Eigen::VectorXd(7), Eigen::VectorXd(7)};
  for (int j = 0; j < 7; ++j) {
    x.q_rad[j] = s.q_rad[j];
    x.v_rad_s[j] = s.v_rad_s[j];
  }
  return x;
}

/// One planning period. [ns]
std::int64_t periodNs(const MppiConfig& c) { return std::llround(c.dt_s * 1e9); }

MppiConfig smallConfig(Scoring scoring) {
  MppiConfig c;
  c.samples = 256;
  c.horizon = 30;
  c.threads = 2;
  c.scoring = scoring;
  return c;
}

TEST(MppiPlanner, RejectsAnInvalidConfigurationNamingTheField) {
  MppiConfig c;
  c.temperature = -1.0;
  try {
    MppiPlanner p(panda(), c);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("temperature"), std::string::npos) << e.what();
  }
  c = MppiConfig{};
  c.noise_std_rad_s2 = {1.0, 2.0};
  EXPECT_THROW(MppiPlanner(panda(), c), std::invalid_argument);
}

TEST(MppiPlanner, SceneOverCapacityIsRefusedWithAReason) {
  MppiConfig c = smallConfig(Scoring::kCat);
  c.max_scene_spheres = 2;
  MppiPlanner p(panda(), c);
  Scene s;
  s.spheres.resize(3, geometry::Sphere{Eigen::Vector3d(1, 1, 1), 0.1});
  const std::string err = p.setScene(s);
  EXPECT_NE(err.find("spheres"), std::string::npos) << err;
  s.spheres.resize(2);
  EXPECT_EQ(p.setScene(s), "");
}

TEST(MppiPlanner, IsDeterministicForASeedWhateverTheThreadCount) {
  std::vector<float> means[3];
  const int threads[3] = {1, 2, 2};
  for (int run = 0; run < 3; ++run) {
    MppiConfig c = smallConfig(Scoring::kCat);
    c.threads = threads[run];
    c.seed = 9;
    MppiPlanner p(panda(), c);
    p.setGoal({tcpPosition(ready()) + Eigen::Vector3d(0.1, -0.2, -0.1), std::nullopt});
    JointState x{0, ready(), Eigen::VectorXd::Zero(7)};
    for (int i = 0; i < 5; ++i) x = advance(p.optimize(x), x.t_ns + periodNs(c));
    means[run] = p.mean();
  }
  EXPECT_EQ(means[0], means[1]);
  EXPECT_EQ(means[1], means[2]);
  MppiConfig c = smallConfig(Scoring::kCat);
  c.seed = 10;
  MppiPlanner other(panda(), c);
  other.setGoal({tcpPosition(ready()) + Eigen::Vector3d(0.1, -0.2, -0.1), std::nullopt});
  other.optimize({0, ready(), Eigen::VectorXd::Zero(7)});
  EXPECT_NE(other.mean(), means[0]);
}

// Fewer active rollouts are the first rollouts of the full set: the same plan as a planner
// built with that many, and K can change between steps (the daemon's sample budget).
TEST(MppiPlanner, FewerActiveSamplesPlanLikeAPlannerBuiltWithThatMany) {
  const Eigen::Vector3d goal = tcpPosition(ready()) + Eigen::Vector3d(0.1, -0.2, -0.1);
  MppiConfig small = smallConfig(Scoring::kCat);
  small.samples = 96;
  MppiPlanner built_small(panda(), small);
  MppiConfig large = small;
  large.samples = 1000;
  MppiPlanner lowered(panda(), large);
  lowered.setActiveSamples(96);
  EXPECT_EQ(lowered.samples(), 96);
  EXPECT_EQ(lowered.blocks(), 6);
  JointState a{0, ready(), Eigen::VectorXd::Zero(7)}, b = a;
  for (MppiPlanner* p : {&built_small, &lowered}) p->setGoal({goal, std::nullopt});
  for (int i = 0; i < 5; ++i) {
    a = advance(built_small.optimize(a), a.t_ns + periodNs(small));
    b = advance(lowered.optimize(b), b.t_ns + periodNs(small));
  }
  EXPECT_EQ(built_small.mean(), lowered.mean());
  ASSERT_EQ(lowered.costs().size(), 96u);
  for (std::size_t k = 0; k < 96; ++k) EXPECT_EQ(lowered.costs()[k], built_small.costs()[k]) << k;
  double sum = 0.0;
  for (const double w : lowered.weights()) sum += w;
  EXPECT_NEAR(sum, 1.0, 1e-12);

  // Back up, and beyond the configured K: clamped to it.
  lowered.setActiveSamples(5000);
  EXPECT_EQ(lowered.samples(), 1000);
  EXPECT_EQ(lowered.blocks(), 63);
  lowered.optimize(b);
  EXPECT_EQ(lowered.costs().size(), 1000u);
  lowered.setActiveSamples(0);
  EXPECT_EQ(lowered.samples(), 1);
}

// A reachable goal in free space: the closed loop of MPPI with perfect tracking converges.
class Convergence : public ::testing::TestWithParam<Scoring> {};

TEST_P(Convergence, ReachesAFreeSpaceGoalWithPerfectTracking) {
  const MppiConfig c = smallConfig(GetParam());
  MppiPlanner p(panda(), c);
  const Eigen::Vector3d goal = tcpPosition(ready()) + Eigen::Vector3d(0.15, 0.25, -0.15);
  p.setGoal({goal, std::nullopt});
  JointState x{0, ready(), Eigen::VectorXd::Zero(7)};
  const double initial = (tcpPosition(x.q_rad) - goal).norm();
  for (int i = 0; i < 200; ++i) x = advance(p.optimize(x), x.t_ns + periodNs(c));
  const double final_err = (tcpPosition(x.q_rad) - goal).norm();
  std::printf("%s: TCP error %.3f m -> %.4f m after 4 s, speed %.3f rad/s\n", toString(GetParam()), initial,
              final_err, x.v_rad_s.norm());
  EXPECT_LT(final_err, 0.01);
  EXPECT_LT(x.v_rad_s.norm(), 0.1);
}

TEST_P(Convergence, StaysClearOfAnObstacleAcrossThePath) {
  const MppiConfig c = smallConfig(GetParam());
  MppiPlanner p(panda(), c);
  const Eigen::Vector3d start = tcpPosition(ready());
  const Eigen::Vector3d goal = start + Eigen::Vector3d(0.0, -0.4, -0.15);
  // A horizontal bar halfway, at the height of the straight line between start and goal.
  Scene scene;
  const Eigen::Vector3d mid = 0.5 * (start + goal);
  scene.capsules.push_back({mid - Eigen::Vector3d(0.2, 0, 0), mid + Eigen::Vector3d(0.2, 0, 0), 0.04});
  ASSERT_EQ(p.setScene(scene), "");
  p.setGoal({goal, std::nullopt});
  JointState x{0, ready(), Eigen::VectorXd::Zero(7)};
  double min_pred = 1e9;
  for (int i = 0; i < 250; ++i) {
    x = advance(p.optimize(x), x.t_ns + periodNs(c));
    min_pred = std::min(min_pred, p.stats().predicted_min_clearance_m);
  }
  const double final_err = (tcpPosition(x.q_rad) - goal).norm();
  std::printf("%s: final error %.4f m, smallest predicted clearance %.4f m\n", toString(GetParam()), final_err, min_pred);
  EXPECT_GT(min_pred, 0.0);
  EXPECT_LT(final_err, 0.03);
}

INSTANTIATE_TEST_SUITE_P(BothScorers, Convergence, ::testing::Values(Scoring::kCat, Scoring::kVanilla),
                         [](const auto& info) { return std::string(toString(info.param)); });

TEST(MppiPlanner, WeightsAreANormalisedSoftmaxOfTheScores) {
  MppiPlanner p(panda(), smallConfig(Scoring::kVanilla));
  p.setGoal({tcpPosition(ready()) + Eigen::Vector3d(0.1, 0.1, 0.0), std::nullopt});
  p.optimize({0, ready(), Eigen::VectorXd::Zero(7)});
  const auto& w = p.weights();
  const auto& L = p.costs();
  double sum = 0.0;
  std::size_t best = 0;
  for (std::size_t k = 0; k < w.size(); ++k) {
    sum += w[k];
    if (L[k] < L[best]) best = k;
  }
  EXPECT_NEAR(sum, 1.0, 1e-9);
  for (std::size_t k = 0; k < w.size(); ++k) {
    EXPECT_LE(w[k], w[best] + 1e-15);
    EXPECT_NEAR(w[k] / w[best], std::exp(-(L[k] - L[best]) / p.config().temperature), 1e-9);
  }
}

}  // namespace
}  // namespace cosmik::mppi
