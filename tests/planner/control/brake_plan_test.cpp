// control::brakePlan: every joint decelerates at its limit and ends at rest on its own path.
#include <gtest/gtest.h>

#include <array>
#include <cmath>

#include "planner/control/brake_plan.hpp"

namespace cosmik::control {
namespace {

TEST(BrakePlan, EachJointStopsAtItsLimitAndThenHolds) {
  const std::array<double, 3> q0{0.1, -0.5, 1.0};
  const std::array<double, 3> v0{1.5, -0.25, 0.0};
  const std::array<double, 3> a_max{10.0, 5.0, 8.0};
  const double dt = 0.02;
  constexpr std::int64_t kStartNs = 3'000'000'000;
  Plan p;
  const int rest_after = brakePlan(p, kStartNs, q0, v0, a_max, dt, 20);
  ASSERT_EQ(p.stages, 20);
  EXPECT_EQ(p.dof, 3);
  EXPECT_EQ(p.t_start_ns, kStartNs);
  EXPECT_EQ(rest_after, 8) << "joint 1 rests after its eighth stage, the last to";
  EXPECT_DOUBLE_EQ(p.q0_rad[1], -0.5);
  EXPECT_DOUBLE_EQ(p.v0_rad_s[0], 1.5);
  // Joint 1: 1.5 rad/s at 10 rad/s^2 is 0.15 s, 7.5 stages: seven at the limit, the eighth
  // takes the last 0.1 rad/s.
  for (int t = 0; t < 7; ++t) EXPECT_DOUBLE_EQ(p.a_rad_s2[t][0], -10.0) << "stage " << t;
  EXPECT_NEAR(p.a_rad_s2[7][0], -5.0, 1e-9);
  // Joint 2: 0.25 rad/s at 5 rad/s^2 is 0.05 s, two stages at the limit and half of one.
  EXPECT_DOUBLE_EQ(p.a_rad_s2[0][1], 5.0);
  EXPECT_NEAR(p.a_rad_s2[2][1], 2.5, 1e-9);
  for (int t = 0; t < 20; ++t) {
    EXPECT_EQ(p.a_rad_s2[t][2], 0.0) << "a joint at rest stays there";
    if (t >= rest_after) {
      for (int j = 0; j < 3; ++j) EXPECT_EQ(p.a_rad_s2[t][j], 0.0) << "rested: stage " << t << " joint " << j;
    }
    for (int j = 0; j < 3; ++j) EXPECT_LE(std::abs(p.a_rad_s2[t][j]), a_max[static_cast<std::size_t>(j)] + 1e-12);
  }
  // At rest from the stop on, past q0 by the ideal stopping distance v^2 / 2a (0.1125 and
  // 0.00625 rad) plus the partial last stage's shortfall: 0.0005 and 0.00025 rad.
  const PlanSample end = samplePlan(p, kStartNs + 200'000'000);
  EXPECT_NEAR(end.v_rad_s[0], 0.0, 1e-12);
  EXPECT_NEAR(end.v_rad_s[1], 0.0, 1e-12);
  EXPECT_NEAR(end.q_rad[0], 0.1 + 0.1125 + 0.0005, 1e-9);
  EXPECT_NEAR(end.q_rad[1], -0.5 - 0.00625 - 0.00025, 1e-9);
  EXPECT_DOUBLE_EQ(end.q_rad[2], 1.0);
  // Never turning back: the speed only falls.
  double previous = 1.5;
  for (int t = 1; t <= 20; ++t) {
    const double v = samplePlan(p, kStartNs + std::llround(t * dt * 1e9)).v_rad_s[0];
    EXPECT_GE(v, -1e-12);
    EXPECT_LE(v, previous + 1e-12);
    previous = v;
  }
}

}  // namespace
}  // namespace cosmik::control
