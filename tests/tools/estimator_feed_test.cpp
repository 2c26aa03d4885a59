// What the benchmark's estimator sends cosmikd of moving capsules: frames at the estimator's
// rate, each handed over only once it has arrived, captured where the scenario has them.
#include "tools/bench/estimator_feed.hpp"

#include <gtest/gtest.h>

namespace cosmik::bench {
namespace {

constexpr std::int64_t kT0Ns = 1'000'000'000;
constexpr std::int64_t kMs = 1'000'000;

/// A forearm moving at 1 m/s along +x from t = 0 for 2 s.
Scenario sweep() {
  Scenario s;
  s.name = "sweep";
  MovingCapsule m;
  m.radius_m = 0.05;
  m.keyframes.push_back({0.0, Eigen::Vector3d(0.0, 0.5, 0.3), Eigen::Vector3d(0.0, 0.8, 0.3)});
  m.keyframes.push_back({2.0, Eigen::Vector3d(2.0, 0.5, 0.3), Eigen::Vector3d(2.0, 0.8, 0.3)});
  s.moving_capsules.push_back(m);
  return s;
}

TEST(EstimatorFeed, HandsOverTheNewestArrivedFrameOnceWithItsCaptureTime) {
  const Scenario s = sweep();
  EstimatorFeed feed(s, EstimatorModel{}, kT0Ns);  // 25 Hz, 30 ms
  EXPECT_EQ(feed.arrivedBy(kT0Ns + 29 * kMs), nullptr) << "the first frame arrives after 30 ms";
  const daemon::HumanFrame* first = feed.arrivedBy(kT0Ns + 30 * kMs);
  ASSERT_NE(first, nullptr);
  EXPECT_EQ(first->capture_ns, kT0Ns);
  EXPECT_EQ(first->receive_ns, kT0Ns + 30 * kMs);
  EXPECT_EQ(feed.arrivedBy(kT0Ns + 31 * kMs), nullptr) << "nothing new";
  // At 0.1 s frames 0 (0 s) and 1 (0.04 s) have arrived, frame 2 (0.08 s) arrives at 0.11 s.
  const daemon::HumanFrame* at_01 = feed.arrivedBy(kT0Ns + 100 * kMs);
  ASSERT_NE(at_01, nullptr);
  EXPECT_EQ(at_01->sequence, 2u);
  EXPECT_EQ(at_01->capture_ns, kT0Ns + 40 * kMs);
  ASSERT_EQ(at_01->n, 1);
  EXPECT_NEAR(at_01->capsules[0].p_a_m[0], 0.04, 1e-9);
  EXPECT_NEAR(at_01->capsules[0].p_b_m[1], 0.8, 1e-9);
  EXPECT_DOUBLE_EQ(at_01->capsules[0].radius_m, 0.05);
  // Frames that arrived meanwhile are skipped: only the newest is handed over, as the triple
  // buffer to the planner keeps only the newest.
  const daemon::HumanFrame* at_05 = feed.arrivedBy(kT0Ns + 500 * kMs);
  ASSERT_NE(at_05, nullptr);
  EXPECT_EQ(at_05->capture_ns, kT0Ns + 440 * kMs);
  EXPECT_NEAR(at_05->capsules[0].p_a_m[0], 0.44, 1e-9);
}

TEST(EstimatorFeed, ASceneWithoutPeopleStillGetsItsEmptyFrames) {
  const Scenario nobody;
  EstimatorFeed feed(nobody, EstimatorModel{}, kT0Ns);
  const daemon::HumanFrame* f = feed.arrivedBy(kT0Ns + 200 * kMs);
  ASSERT_NE(f, nullptr);
  EXPECT_EQ(f->n, 0);
  EXPECT_EQ(f->capture_ns, kT0Ns + 160 * kMs);
}

}  // namespace
}  // namespace cosmik::bench
