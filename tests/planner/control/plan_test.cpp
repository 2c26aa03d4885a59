#include "planner/control/plan.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace cosmik::control {
namespace {

/// The instant `t_s` seconds after the clock's zero. [ns]
std::int64_t at(double t_s) { return std::llround(t_s * 1e9); }

Plan rampPlan() {
  Plan p;
  p.t_start_ns = at(2.0);
  p.dt_s = 0.02;
  p.dof = 2;
  p.stages = 3;
  p.q0_rad = {0.1, -0.2};
  p.v0_rad_s = {0.5, 0.0};
  p.a_rad_s2[0] = {1.0, -2.0};
  p.a_rad_s2[1] = {-1.0, 0.0};
  p.a_rad_s2[2] = {3.0, 4.0};
  return p;
}

TEST(Plan, ZeroOrderHoldIntegrationMatchesClosedForm) {
  const Plan p = rampPlan();
  // Inside stage 1 at 5 ms: state at the end of stage 0, then 5 ms of a = a[1].
  const double dt = 0.02, s = 0.005;
  const double q1 = 0.1 + 0.5 * dt + 0.5 * 1.0 * dt * dt, v1 = 0.5 + 1.0 * dt;
  const PlanSample x = samplePlan(p, at(2.0 + dt + s));
  EXPECT_NEAR(x.q_rad[0], q1 + v1 * s + 0.5 * -1.0 * s * s, 1e-12);
  EXPECT_NEAR(x.v_rad_s[0], v1 - 1.0 * s, 1e-12);
  EXPECT_DOUBLE_EQ(x.a_rad_s2[0], -1.0);
  EXPECT_NEAR(x.q_rad[1], -0.2 + 0.5 * -2.0 * dt * dt + (-2.0 * dt) * s, 1e-12);  // coasts in stage 1
  EXPECT_FALSE(x.past_end);
}

TEST(Plan, IsContinuousAcrossStageBoundaries) {
  const Plan p = rampPlan();
  for (int i = 1; i < 3; ++i) {
    const double tb = 2.0 + i * 0.02;
    const PlanSample a = samplePlan(p, at(tb - 1e-9)), b = samplePlan(p, at(tb + 1e-9));
    for (int j = 0; j < 2; ++j) {
      EXPECT_NEAR(a.q_rad[j], b.q_rad[j], 1e-8);
      EXPECT_NEAR(a.v_rad_s[j], b.v_rad_s[j], 1e-7);
    }
  }
}

TEST(Plan, BeforeStartIsTheStartStateAndPastTheEndCoasts) {
  const Plan p = rampPlan();
  const PlanSample before = samplePlan(p, at(1.0));
  EXPECT_DOUBLE_EQ(before.q_rad[0], 0.1);
  const PlanSample end = samplePlan(p, at(2.06));
  const PlanSample later = samplePlan(p, at(2.16));
  EXPECT_TRUE(later.past_end);
  EXPECT_DOUBLE_EQ(later.a_rad_s2[0], 0.0);
  EXPECT_NEAR(later.q_rad[0], end.q_rad[0] + end.v_rad_s[0] * 0.1, 1e-12);
}

TEST(Plan, PrecomputedBoundariesGiveBitIdenticalSamples) {
  Plan p = rampPlan();
  p.sequence = 5;
  PlanBoundaries b;
  EXPECT_FALSE(b.matches(p));
  b.build(p);
  EXPECT_TRUE(b.matches(p));
  for (double t = 1.99; t < 2.2; t += 0.0013) {
    const PlanSample direct = samplePlan(p, at(t)), cached = samplePlan(p, at(t), b);
    EXPECT_EQ(direct.q_rad, cached.q_rad) << t;
    EXPECT_EQ(direct.v_rad_s, cached.v_rad_s) << t;
    EXPECT_EQ(direct.a_rad_s2, cached.a_rad_s2) << t;
    EXPECT_EQ(direct.past_end, cached.past_end) << t;
  }
  p.sequence = 6;
  EXPECT_FALSE(b.matches(p));  // a new plan needs new boundaries
  p.sequence = 0;
  EXPECT_FALSE(b.matches(p));  // unnumbered plans are never cached
}

}  // namespace
}  // namespace cosmik::control
