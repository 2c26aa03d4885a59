#include "planner/mppi/control_filter.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "planner/mppi/clearance_probe.hpp"
#include "planner/mppi/mppi_planner.hpp"
#include "tests/planner/mppi/sphere_ahead.hpp"

namespace cosmik::mppi {
namespace {

TEST(SavitzkyGolayFilter, CoefficientsAreTheTabulatedOnes) {
  // Savitzky & Golay (1964), quadratic smoothing: 5 points (-3 12 17 12 -3)/35, 7 points
  // (-2 3 6 7 6 3 -2)/21.
  const std::vector<double> five{-3, 12, 17, 12, -3}, seven{-2, 3, 6, 7, 6, 3, -2};
  const SavitzkyGolayFilter f5(2, 2, 1, 10), f7(3, 3, 1, 10);  // odd degree 3 = degree 2 for smoothing
  for (int i = 0; i < 5; ++i) EXPECT_NEAR(f5.coefficients()[i], five[i] / 35.0, 1e-12);
  for (int i = 0; i < 7; ++i) EXPECT_NEAR(f7.coefficients()[i], seven[i] / 21.0, 1e-12);
  EXPECT_FALSE(SavitzkyGolayFilter(0, 2, 1, 10).enabled());
}

TEST(SavitzkyGolayFilter, KeepsAPolynomialWhoseHistoryItContinues) {
  // A quadratic in the stage index per joint, its past given as history: unchanged except where
  // the repeated last stage stands in for the future (the last m stages).
  constexpr int kM = 3, kT = 20, kDof = 2;
  const auto value = [](int t, int j) { return static_cast<float>(0.3 + 0.1 * t * (j + 1) - 0.004 * t * t); };
  SavitzkyGolayFilter f(kM, 2, kDof, kT);
  std::vector<float> past, seq;
  for (int t = -kM; t < 0; ++t)
    for (int j = 0; j < kDof; ++j) past.push_back(value(t, j));
  for (int t = 0; t < kT; ++t)
    for (int j = 0; j < kDof; ++j) seq.push_back(value(t, j));
  f.pushHistory(past.data(), 1);  // in two pushes: the oldest row, then the other two
  f.pushHistory(past.data() + kDof, kM - 1);
  f.apply(seq.data());
  for (int t = 0; t < kT - kM; ++t)
    for (int j = 0; j < kDof; ++j) EXPECT_NEAR(seq[t * kDof + j], value(t, j), 1e-5) << t << " " << j;
}

TEST(SavitzkyGolayFilter, ShrinksStageToStageSteps) {
  constexpr int kT = 50;
  std::mt19937 rng(3);
  std::normal_distribution<float> n(0.f, 1.f);
  std::vector<float> seq(kT);
  for (float& a : seq) a = n(rng);
  const auto steps = [](const std::vector<float>& s) {
    double sum = 0.0;
    for (std::size_t t = 1; t < s.size(); ++t) sum += (s[t] - s[t - 1]) * (s[t] - s[t - 1]);
    return sum;
  };
  const double before = steps(seq);
  SavitzkyGolayFilter f(4, 2, 1, kT);
  f.apply(seq.data());
  EXPECT_LT(steps(seq), 0.2 * before);
}

TEST(SavitzkyGolayFilter, ThePlannerSmoothsItsMeanAfterTheUpdate) {
  // The first step samples around a zero mean either way, so the filtered planner's mean is the
  // filter applied to the other's (the history before the first step: zeros).
  static const model::RobotDescription robot = model::loadRobotDescription(model::defaultRobotYaml());
  MppiConfig plain;
  plain.samples = 256;
  plain.threads = 1;
  plain.savgol_half_window = 0;
  MppiConfig smoothed = plain;
  smoothed.savgol_half_window = 4;
  smoothed.savgol_order = 2;
  MppiPlanner a(robot, plain), b(robot, smoothed);
  Eigen::VectorXd q(7);
  q << 0.0, -0.6, 0.0, -2.2, 0.0, 1.6, 0.8;
  for (MppiPlanner* p : {&a, &b}) {
    p->setGoal({Eigen::Vector3d(0.4, 0.2, 0.4), std::nullopt});
    p->optimize({0, q, Eigen::VectorXd::Zero(7)});
  }
  std::vector<float> want = a.mean();
  SavitzkyGolayFilter f(4, 2, 7, plain.horizon);
  f.apply(want.data());
  ASSERT_EQ(b.mean().size(), want.size());
  for (std::size_t i = 0; i < want.size(); ++i) EXPECT_NEAR(b.mean()[i], want[i], 1e-5) << i;
  // The plan carries the smoothed mean (within the acceleration limits it is not clipped).
  const control::Plan& plan = b.optimize({20'000'000, q, Eigen::VectorXd::Zero(7)});
  for (int j = 0; j < 7; ++j) EXPECT_NEAR(plan.a_rad_s2[0][j], b.mean()[static_cast<std::size_t>(j)], 1e-6);
}

/// Smallest clearance (scene and self) at the stage ends of `a` integrated from (q0, v0), by the
/// exact capsule geometry of ClearanceProbe (not the rollout kernels).
double sequenceClearance(const model::RobotDescription& robot, const Scene& scene, Eigen::VectorXd q, Eigen::VectorXd v,
                         const std::vector<float>& a, double dt) {
  ClearanceProbe probe(robot);
  double worst = std::numeric_limits<double>::infinity();
  for (std::size_t t = 0; t * 7 < a.size(); ++t) {
    for (int j = 0; j < 7; ++j) {
      const double aj = a[t * 7 + static_cast<std::size_t>(j)];
      q[j] += v[j] * dt + 0.5 * aj * dt * dt;
      v[j] += aj * dt;
    }
    const Clearance c = probe.evaluate(q, scene);
    worst = std::min({worst, c.scene_m, c.self_m});
  }
  return worst;
}

TEST(SavitzkyGolayFilter, ASmoothedMeanThatComesCloserThanTheMarginGivesWayToTheUnsmoothedOne) {
  // The arm turns its base joint toward a sphere a few cm away. Two planners draw the same first
  // step; the smoothing one must hold SG(mean) unless that comes closer than the margin and than
  // the mean itself, and then the mean.
  static const model::RobotDescription robot = model::loadRobotDescription(model::defaultRobotYaml());
  Eigen::VectorXd q(7);
  q << 0.0, -0.3, 0.0, -2.0, 0.0, 1.7, 0.8;
  int refused = 0, kept = 0;
  for (const double gap : {0.02, 0.04, 0.08}) {
    for (const double speed : {0.3, 0.8}) {
      const test::SphereAhead ahead = test::sphereAhead(robot, q, 1.0, 0.05, gap);
      MppiConfig plain;
      plain.samples = 256;
      plain.threads = 1;
      plain.savgol_half_window = 0;
      MppiConfig smoothed = plain;
      smoothed.savgol_half_window = 4;
      MppiPlanner a(robot, plain), b(robot, smoothed);
      Eigen::VectorXd v = Eigen::VectorXd::Zero(7);
      v[0] = speed;
      for (MppiPlanner* p : {&a, &b}) {
        ASSERT_EQ(p->setScene(ahead.scene), "");
        p->setGoal({Eigen::Vector3d(0.3, 0.4, 0.4), std::nullopt});
        p->optimize({0, q, v});
      }
      std::vector<float> filtered = a.mean();
      SavitzkyGolayFilter f(4, 2, 7, plain.horizon);
      f.apply(filtered.data());
      const double c_filtered = sequenceClearance(robot, ahead.scene, q, v, filtered, plain.dt_s);
      const double c_mean = sequenceClearance(robot, ahead.scene, q, v, a.mean(), plain.dt_s);
      const std::vector<float>& want = b.stats().smoothing_refused ? a.mean() : filtered;
      for (std::size_t i = 0; i < want.size(); ++i) ASSERT_NEAR(b.mean()[i], want[i], 1e-5) << i;
      std::printf("gap %.2f speed %.1f: clearance smoothed %.4f, unsmoothed %.4f m: %s\n", gap, speed, c_filtered,
                  c_mean, b.stats().smoothing_refused ? "refused" : "smoothed");
      if (b.stats().smoothing_refused) {
        ++refused;
        EXPECT_LT(c_filtered, plain.safety_margin_m + 1e-4);
        EXPECT_LT(c_filtered, c_mean + 1e-4);
      } else {
        ++kept;
        EXPECT_TRUE(c_filtered > plain.safety_margin_m - 1e-4 || c_filtered > c_mean - 1e-4);
      }
    }
  }
  EXPECT_GT(refused, 0);  // both branches ran
  EXPECT_GT(kept, 0);
}

}  // namespace
}  // namespace cosmik::mppi
