// The human motion predictor: velocities fitted over the last frames, the moving capsules handed
// to the planner with them, and fits that start over when the frames stop belonging together.
#include <gtest/gtest.h>

#include <random>
#include <vector>

#include "daemon/planner_loop/human_prediction.hpp"

namespace cosmik::daemon {
namespace {

constexpr std::int64_t kMs = 1'000'000;
constexpr std::int64_t kFramePeriodNs = 40 * kMs;  // 25 Hz, as cosmik-human publishes

/// Frame k of a forearm whose endpoints move at v_m_s from (0.8, 0, 0.3) / (0.8, 0.25, 0.3),
/// each coordinate jittered by a Gaussian of jitter_m, plus a still head capsule.
HumanFrame frameAt(int k, const Eigen::Vector3d& v_m_s, std::mt19937* rng = nullptr, double jitter_m = 0.0) {
  std::normal_distribution<double> noise(0.0, jitter_m);
  const auto point = [&](Eigen::Vector3d p) {
    std::array<double, 3> a{};
    for (int i = 0; i < 3; ++i) a[static_cast<std::size_t>(i)] = p[i] + (rng != nullptr ? noise(*rng) : 0.0);
    return a;
  };
  HumanFrame f;
  f.sequence = static_cast<std::uint64_t>(k + 1);
  f.capture_ns = 5'000 * kMs + k * kFramePeriodNs;
  f.receive_ns = f.capture_ns + 30 * kMs;
  f.n = 2;
  const double t_s = static_cast<double>(k * kFramePeriodNs) * 1e-9;
  f.capsules[0] = {point(Eigen::Vector3d(0.8, 0.0, 0.3) + v_m_s * t_s), point(Eigen::Vector3d(0.8, 0.25, 0.3) + v_m_s * t_s),
                   0.05, 6};
  f.capsules[1] = {point({1.2, 0.0, 1.5}), point({1.2, 0.0, 1.5}), 0.12, 0};
  return f;
}

HumanPredictionConfig defaults() { return HumanPredictionConfig{}; }

TEST(HumanMotionPredictor, FitsAConstantVelocityExactlyAndHandsOnlyTheMovingCapsulesOn) {
  HumanMotionPredictor p(defaults(), 2.0, 0.25);
  const Eigen::Vector3d v(-0.6, 0.1, 0.05);
  Eigen::Vector3d v_a, v_b;
  for (int k = 0; k < 2; ++k) p.observe(frameAt(k, v));
  EXPECT_FALSE(p.velocity(0, v_a, v_b)) << "two frames are not a fit";
  std::vector<mppi::MovingCapsule> none;
  EXPECT_EQ(p.appendPredicted(0, none), 0);
  for (int k = 2; k < 8; ++k) p.observe(frameAt(k, v));
  EXPECT_EQ(p.framesInFit(), 8);
  ASSERT_TRUE(p.velocity(0, v_a, v_b));
  EXPECT_LT((v_a - v).norm(), 1e-9);
  EXPECT_LT((v_b - v).norm(), 1e-9);
  ASSERT_TRUE(p.velocity(1, v_a, v_b));
  EXPECT_LT(v_a.norm() + v_b.norm(), 1e-9);

  // Only the forearm moves: capsule 3 of a scene with 3 before the person's.
  std::vector<mppi::MovingCapsule> moving;
  ASSERT_EQ(p.appendPredicted(3, moving), 1);
  EXPECT_EQ(moving[0].index, 3);
  EXPECT_LT((moving[0].v_p0_m_s - v).norm(), 1e-9);
  EXPECT_LT((moving[0].v_p1_m_s - v).norm(), 1e-9);
  EXPECT_DOUBLE_EQ(moving[0].radius_rate_m_s, defaults().radius_growth_m_s);
}

// With a rest growth, a resting capsule is handed on too, in the frame's order: in place, growing
// at rest_radius_growth_m_s. Without a fit, or with prediction off, nothing is.
TEST(HumanMotionPredictor, ARestingCapsuleGrowsInPlaceWhenARestGrowthIsSet) {
  HumanPredictionConfig config = defaults();
  config.rest_radius_growth_m_s = 0.3;
  HumanMotionPredictor p(config, 2.0, 0.25);
  const Eigen::Vector3d v(-0.6, 0.1, 0.05);
  for (int k = 0; k < 2; ++k) p.observe(frameAt(k, v));
  std::vector<mppi::MovingCapsule> none;
  EXPECT_EQ(p.appendPredicted(0, none), 0) << "no fit, no prediction";
  for (int k = 2; k < 8; ++k) p.observe(frameAt(k, v));
  std::vector<mppi::MovingCapsule> predicted;
  ASSERT_EQ(p.appendPredicted(3, predicted), 2);
  EXPECT_EQ(predicted[0].index, 3);
  EXPECT_DOUBLE_EQ(predicted[0].radius_rate_m_s, config.radius_growth_m_s);
  EXPECT_EQ(predicted[1].index, 4);
  EXPECT_EQ(predicted[1].v_p0_m_s, Eigen::Vector3d::Zero());
  EXPECT_EQ(predicted[1].v_p1_m_s, Eigen::Vector3d::Zero());
  EXPECT_DOUBLE_EQ(predicted[1].radius_rate_m_s, 0.3);

  // Prediction off holds the resting capsule as seen too.
  config.lookahead_s = 0.0;
  HumanMotionPredictor off(config, 2.0, 0.25);
  for (int k = 0; k < 8; ++k) off.observe(frameAt(k, v));
  std::vector<mppi::MovingCapsule> frozen;
  EXPECT_EQ(off.appendPredicted(3, frozen), 0);
}

TEST(HumanMotionPredictor, JitterOfOneCentimetreNeitherHidesASwingNorMovesAStillPerson) {
  std::mt19937 rng(7);
  HumanMotionPredictor p(defaults(), 2.0, 0.25);
  const Eigen::Vector3d swing(-0.5, 0.0, 0.0);
  int swings_missed = 0, worst_k = -1;
  double worst_error_m_s = 0.0;
  int still_moving = 0;
  for (int k = 0; k < 400; ++k) {
    p.observe(frameAt(k, swing, &rng, 0.01));
    if (p.framesInFit() < 8) continue;
    Eigen::Vector3d v_a, v_b;
    ASSERT_TRUE(p.velocity(0, v_a, v_b));
    if ((v_a - swing).norm() > worst_error_m_s) worst_error_m_s = (v_a - swing).norm(), worst_k = k;
    std::vector<mppi::MovingCapsule> out;
    static_cast<void>(p.appendPredicted(0, out));
    int forearm = 0;
    for (const mppi::MovingCapsule& m : out) (m.index == 0 ? forearm : still_moving) += 1;
    if (forearm != 1) ++swings_missed;
  }
  EXPECT_EQ(swings_missed, 0);
  // 1 cm per axis over 8 frames at 25 Hz fits as about 0.04 m/s per axis: 5 sigma is 0.2 m/s.
  EXPECT_LT(worst_error_m_s, 0.2) << "at frame " << worst_k;
  // A still head's fit would have to cross 0.3 m/s, 7.7 sigma.
  EXPECT_EQ(still_moving, 0) << "head moving in 393 frames";
}

TEST(HumanMotionPredictor, ClampsToTheSpeedBound) {
  HumanMotionPredictor p(defaults(), 1.0, 0.25);
  const Eigen::Vector3d v(3.0, 0.0, 0.0);
  for (int k = 0; k < 6; ++k) p.observe(frameAt(k, v));
  Eigen::Vector3d v_a, v_b;
  ASSERT_TRUE(p.velocity(0, v_a, v_b));
  EXPECT_NEAR(v_a.norm(), 1.0, 1e-12);
  EXPECT_NEAR(v_a.x(), 1.0, 1e-12);
  std::vector<mppi::MovingCapsule> out;
  ASSERT_EQ(p.appendPredicted(0, out), 1);
  EXPECT_NEAR(out[0].v_p0_m_s.norm(), 1.0, 1e-12);
}

TEST(HumanMotionPredictor, AFitStartsOverOnAnotherCapsuleListAGapOrTimeRunningBack) {
  const Eigen::Vector3d v(-0.6, 0.0, 0.0);
  Eigen::Vector3d v_a, v_b;
  {
    HumanMotionPredictor p(defaults(), 2.0, 0.25);
    for (int k = 0; k < 6; ++k) p.observe(frameAt(k, v));
    p.observe(frameAt(5, v));
    EXPECT_EQ(p.framesInFit(), 6) << "a frame seen already is not a new one";
    HumanFrame other = frameAt(6, v);
    other.capsules[1].body_part = 3;
    p.observe(other);
    EXPECT_EQ(p.framesInFit(), 1);
    EXPECT_FALSE(p.velocity(0, v_a, v_b));
    HumanFrame fewer = frameAt(7, v);
    fewer.n = 1;
    p.observe(fewer);
    EXPECT_EQ(p.framesInFit(), 1);
  }
  {
    HumanMotionPredictor p(defaults(), 2.0, 0.25);
    for (int k = 0; k < 6; ++k) p.observe(frameAt(k, v));
    p.observe(frameAt(13, v));  // 320 ms after frame 5: longer than the stale age
    EXPECT_EQ(p.framesInFit(), 1);
    p.observe(frameAt(12, v));  // older than the newest
    EXPECT_EQ(p.framesInFit(), 1);
  }
  {
    HumanPredictionConfig off = defaults();
    off.lookahead_s = 0.0;
    HumanMotionPredictor p(off, 2.0, 0.25);
    for (int k = 0; k < 6; ++k) p.observe(frameAt(k, v));
    std::vector<mppi::MovingCapsule> out;
    EXPECT_EQ(p.appendPredicted(0, out), 0);
    EXPECT_TRUE(out.empty());
  }
}

}  // namespace
}  // namespace cosmik::daemon
