#include "planner/control/plan_follower.hpp"

#include <cmath>

#include <gtest/gtest.h>

#include "planner/model/robot_description.hpp"
#include "tests/support/allocation_counter.hpp"

namespace cosmik::control {
namespace {

const model::RobotDescription& panda() {
  static const model::RobotDescription robot = model::loadRobotDescription(model::defaultRobotYaml());
  return robot;
}

Plan testPlan() {
  Plan p;
  p.dt_s = 0.02;
  p.dof = 7;
  p.stages = 50;
  const double q0[7] = {0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785};
  for (int j = 0; j < 7; ++j) {
    p.q0_rad[j] = q0[j];
    p.v0_rad_s[j] = 0.1 * j;
    for (int t = 0; t < 50; ++t) p.a_rad_s2[t][j] = 0.5 * ((t + j) % 3 - 1);
  }
  return p;
}

TEST(PlanFollower, TheReferenceIsThePlanSampledAndItsFeedForwardTheInverseDynamics) {
  PlanFollower f(panda().model);
  const Plan p = testPlan();
  constexpr std::int64_t kT = 33'000'000;
  const PlanSample s = samplePlan(p, kT);
  Eigen::VectorXd q(7), v(7), a(7), tau(7);
  for (int j = 0; j < 7; ++j) {
    q[j] = s.q_rad[j];
    v[j] = s.v_rad_s[j];
    a[j] = s.a_rad_s2[j];
  }
  model::RneaWorkspace ws(7);
  model::inverseDynamics(panda().model, q, v, a, tau, ws);
  const PlanReference& r = f.reference(p, kT);
  for (int j = 0; j < 7; ++j) {
    EXPECT_EQ(r.q_ref_rad[j], s.q_rad[j]);
    EXPECT_EQ(r.v_ref_rad_s[j], s.v_rad_s[j]);
    EXPECT_EQ(r.a_ref_rad_s2[j], s.a_rad_s2[j]);
    EXPECT_NEAR(r.tau_ff_Nm[j], tau[j], 1e-12);
  }
  EXPECT_FALSE(r.past_end);
  EXPECT_TRUE(f.reference(p, 2'000'000'000).past_end);
}

TEST(PlanFollower, HoldingTheFirstStageGivesItsEndStateAndAccelerationThroughoutThePlan) {
  PlanFollower f(panda().model);
  Plan p = testPlan();
  p.sequence = 7;
  const PlanSample x1 = samplePlan(p, 20'000'000);  // the end of stage 0
  Eigen::VectorXd q(7), v(7), a(7), tau(7);
  for (int j = 0; j < 7; ++j) {
    q[j] = x1.q_rad[j];
    v[j] = x1.v_rad_s[j];
    a[j] = p.a_rad_s2[0][j];
  }
  model::RneaWorkspace ws(7);
  model::inverseDynamics(panda().model, q, v, a, tau, ws);
  for (const std::int64_t t : {std::int64_t{0}, std::int64_t{7'000'000}, std::int64_t{33'000'000}}) {
    const PlanReference& r = f.reference(p, t, ReferenceTiming::kHoldFirstStage);
    for (int j = 0; j < 7; ++j) {
      EXPECT_NEAR(r.q_ref_rad[j], x1.q_rad[j], 1e-12) << "t " << t;
      EXPECT_NEAR(r.v_ref_rad_s[j], x1.v_rad_s[j], 1e-12);
      EXPECT_EQ(r.a_ref_rad_s2[j], p.a_rad_s2[0][j]);
      EXPECT_NEAR(r.tau_ff_Nm[j], tau[j], 1e-9);
    }
    EXPECT_FALSE(r.past_end);
  }
  // Staleness is the plan's, not the held stage's.
  EXPECT_TRUE(f.reference(p, 2'000'000'000, ReferenceTiming::kHoldFirstStage).past_end);
  // At 33 ms the continuous reference has moved on from x1*.
  const PlanReference& c = f.reference(p, 33'000'000);
  EXPECT_GT(std::abs(c.q_ref_rad[6] - x1.q_rad[6]), 1e-4);
}

TEST(PlanFollower, ReferenceDoesNotAllocate) {
  PlanFollower f(panda().model);
  const Plan p = testPlan();
  f.reference(p, 0);
  double sink = 0.0;
  std::uint64_t allocations = 0;
  {
    cosmik::test::AllocationCounter counter;
    for (int i = 0; i < 10000; ++i) sink += f.reference(p, std::int64_t{i} * 1'000'000).tau_ff_Nm[3];
    for (int i = 0; i < 1000; ++i)
      sink += f.reference(p, std::int64_t{i} * 1'000'000, ReferenceTiming::kHoldFirstStage).tau_ff_Nm[3];
    allocations = counter.count();
  }
  EXPECT_EQ(allocations, 0u);
  EXPECT_TRUE(std::isfinite(sink));
}

}  // namespace
}  // namespace cosmik::control
