// What the benchmark's planner sees of moving capsules: frames at the estimator's rate, each
// only once it has arrived, grown by their age, with velocities fitted from the frames seen.
#include "tools/bench/estimator_view.hpp"

#include <gtest/gtest.h>

namespace cosmik::bench {
namespace {

/// A forearm moving at 1 m/s along +x from t = 0 for 2 s, and a still box.
Scenario sweep(bool predictable) {
  Scenario s;
  s.name = "sweep";
  geometry::Box box;
  box.half_extents = Eigen::Vector3d(0.1, 0.1, 0.1);
  s.static_scene.boxes.push_back(box);
  s.static_scene.capsules.push_back({Eigen::Vector3d(0, 0, 1), Eigen::Vector3d(0, 0, 1.2), 0.05});
  MovingCapsule m;
  m.radius_m = 0.05;
  m.predictable = predictable;
  m.keyframes.push_back({0.0, Eigen::Vector3d(0.0, 0.5, 0.3), Eigen::Vector3d(0.0, 0.8, 0.3)});
  m.keyframes.push_back({2.0, Eigen::Vector3d(2.0, 0.5, 0.3), Eigen::Vector3d(2.0, 0.8, 0.3)});
  s.moving_capsules.push_back(m);
  return s;
}

TEST(EstimatorView, ShowsTheNewestArrivedFrameGrownByItsAgeWithItsFittedMotion) {
  const Scenario s = sweep(true);
  EstimatorModel model;  // 25 Hz, 30 ms, 2 m/s, prediction on
  EstimatorView view(s, model);
  const mppi::Scene& at_01 = view.sceneAt(0.1);
  ASSERT_EQ(at_01.capsules.size(), 2u);
  EXPECT_EQ(at_01.boxes.size(), 1u);
  // At 0.1 s frames 0 (0 s) and 1 (0.04 s) have arrived, frame 2 (0.08 s) arrives at 0.11 s.
  EXPECT_NEAR(at_01.capsules[1].p0.x(), 0.04, 1e-9);
  EXPECT_NEAR(at_01.lead_s, 0.06, 1e-9);
  EXPECT_NEAR(at_01.capsules[1].radius, 0.05 + 0.06 * 2.0, 1e-9);
  EXPECT_TRUE(at_01.moving.empty()) << "two frames are not a fit";

  const mppi::Scene& at_05 = view.sceneAt(0.5);
  // Frame 11 (0.44 s) is the newest arrived; eight frames fit 1 m/s along +x.
  EXPECT_NEAR(at_05.capsules[1].p0.x(), 0.44, 1e-9);
  ASSERT_EQ(at_05.moving.size(), 1u);
  EXPECT_EQ(at_05.moving[0].index, 1) << "after the static capsule";
  EXPECT_NEAR(at_05.moving[0].v_p0_m_s.x(), 1.0, 1e-6);
  EXPECT_NEAR(at_05.moving[0].v_p1_m_s.y(), 0.0, 1e-6);
  EXPECT_NEAR(at_05.extrapolate_max_s, at_05.lead_s + model.prediction.lookahead_s, 1e-12);
  EXPECT_TRUE(at_05.capsules[0].p0.isApprox(Eigen::Vector3d(0, 0, 1))) << "static obstacles as they are";
  // Where the planner places it 0.1 s into a plan: the truth at 0.6 s, not beyond what was seen.
  const geometry::Capsule then = at_05.capsuleAt(at_05.moving[0], 0.1);
  EXPECT_NEAR(then.p0.x(), 0.6, 1e-6);
}

TEST(EstimatorView, AnUnpredictableCapsuleOrPredictionOffIsFrozenWhereLastSeen) {
  const Scenario surprise = sweep(false);
  EstimatorView view(surprise, EstimatorModel{});
  EXPECT_TRUE(view.sceneAt(0.5).moving.empty());
  const Scenario s = sweep(true);
  EstimatorModel off;
  off.prediction.lookahead_s = 0.0;
  EstimatorView frozen(s, off);
  EXPECT_TRUE(frozen.sceneAt(0.5).moving.empty());
  EXPECT_NEAR(frozen.sceneAt(0.5).capsules[1].p0.x(), 0.44, 1e-9);
}

}  // namespace
}  // namespace cosmik::bench
