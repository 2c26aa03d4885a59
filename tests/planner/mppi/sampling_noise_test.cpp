// The sampled accelerations of one step, read back from the rollout buffers: per-stage spread
// equals the configured sigma, consecutive stages correlate by the configured AR(1) coefficient,
// and the wide-noise blocks sample at their scale.
#include <cmath>

#include <gtest/gtest.h>

#include "planner/mppi/mppi_planner.hpp"

namespace cosmik::mppi {
namespace {

struct Moments {
  double std_dev = 0.0;
  double lag1 = 0.0;
};

/// Std-dev and lag-1 correlation of joint j's first-step samples over the rollouts k with
/// pick(k) true (the mean is zero on the first step, and sigma is far below the limits).
template <class Pick>
Moments sampleMoments(const MppiPlanner& p, int j, Pick pick) {
  const RolloutBuffers& r = p.rollouts();
  double s2 = 0.0, s11 = 0.0;
  long n = 0, n1 = 0;
  for (int k = 2; k < p.samples(); ++k) {  // lanes 0 and 1 are the mean and the brake
    if (!pick(k / kLanes)) continue;
    for (int t = 0; t < r.horizon; ++t) {
      const double a = r.controlsAt(k / kLanes, t)[j][k % kLanes];
      s2 += a * a;
      ++n;
      if (t > 0) {
        s11 += a * r.controlsAt(k / kLanes, t - 1)[j][k % kLanes];
        ++n1;
      }
    }
  }
  const double var = s2 / n;
  return {std::sqrt(var), (s11 / n1) / var};
}

MppiPlanner firstStep(double rho, int wide_every) {
  static const model::RobotDescription robot = model::loadRobotDescription(model::defaultRobotYaml());
  MppiConfig c;
  c.noise_std_rad_s2.assign(7, 0.5);
  c.noise_correlation = rho;
  c.wide_noise_every = wide_every;
  c.wide_noise_scale = 2.0;
  MppiPlanner p(robot, c);
  Eigen::VectorXd q(7);
  q << 0.0, -0.6, 0.0, -2.2, 0.0, 1.6, 0.8;
  p.setGoal({Eigen::Vector3d(0.4, 0.0, 0.4), std::nullopt});
  p.optimize({0, q, Eigen::VectorXd::Zero(7)});
  return p;
}

TEST(SamplingNoise, ArOneNoiseKeepsSigmaAndCorrelatesNeighbouringStages) {
  for (const double rho : {0.0, 0.6, 0.9}) {
    const MppiPlanner p = firstStep(rho, 0);
    for (int j : {0, 6}) {
      const Moments m = sampleMoments(p, j, [](int) { return true; });
      std::printf("rho %.1f joint %d: std %.4f (want 0.5), lag-1 correlation %.3f\n", rho, j + 1, m.std_dev, m.lag1);
      EXPECT_NEAR(m.std_dev, 0.5, 0.5 * 0.03);
      EXPECT_NEAR(m.lag1, rho, 0.03);
    }
  }
}

TEST(SamplingNoise, WideBlocksSampleAtTheirScale) {
  const MppiPlanner p = firstStep(0.6, 4);
  const Moments wide = sampleMoments(p, 2, [](int b) { return b % 4 == 3; });
  const Moments narrow = sampleMoments(p, 2, [](int b) { return b % 4 != 3; });
  std::printf("wide blocks std %.4f, other blocks %.4f\n", wide.std_dev, narrow.std_dev);
  EXPECT_NEAR(narrow.std_dev, 0.5, 0.5 * 0.03);
  EXPECT_NEAR(wide.std_dev, 1.0, 1.0 * 0.05);
}

}  // namespace
}  // namespace cosmik::mppi
