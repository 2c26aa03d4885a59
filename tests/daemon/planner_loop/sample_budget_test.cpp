// The planner's rollout budget: how many rollouts the next step samples, given how long the
// last ones took on this machine.
#include <gtest/gtest.h>

#include <algorithm>
#include <limits>

#include "daemon/planner_loop/sample_budget.hpp"

namespace cosmik::daemon {
namespace {

constexpr double kPeriod_s = 0.02;

/// A machine on which a step of K rollouts takes K * per_rollout_s.
struct Machine {
  double per_rollout_s;
  [[nodiscard]] double step(int k) const { return k * per_rollout_s; }
};

SampleBudgetConfig budget(double fraction, int min_samples) {
  SampleBudgetConfig c;
  c.step_fraction = fraction;
  c.min_samples = min_samples;
  return c;
}

TEST(SampleBudget, AMachineFastEnoughKeepsEveryRollout) {
  SampleBudget b(budget(0.75, 64), 1000, kPeriod_s);
  const Machine fast{6e-3 / 1000};  // 6 ms for 1000 rollouts
  int k = 1000;
  for (int i = 0; i < 50; ++i) k = b.next(k, fast.step(k));
  EXPECT_EQ(k, 1000);
}

TEST(SampleBudget, AFourTimesSlowerMachineSettlesOnWholeBlocksThatFitTheBudget) {
  SampleBudget b(budget(0.75, 64), 512, kPeriod_s);
  const Machine slow{0.05 / 512};  // 50 ms for 512 rollouts
  int k = 512;
  for (int i = 0; i < 50; ++i) k = b.next(k, slow.step(k));
  EXPECT_EQ(k % 16, 0);
  EXPECT_LE(slow.step(k), b.budgetSeconds());
  EXPECT_GT(slow.step(k + 16), b.budgetSeconds()) << "one more block would still have fit: K " << k;
  EXPECT_NEAR(b.budgetSeconds(), 0.015, 1e-12);
}

TEST(SampleBudget, AfterTheMachineFreesUpKGrowsByAtMostAnEighthPerStep) {
  SampleBudget b(budget(0.75, 64), 1024, kPeriod_s);
  int k = 1024;
  for (int i = 0; i < 30; ++i) k = b.next(k, Machine{1e-4}.step(k));  // 1.5 ms budget / 0.1 ms
  ASSERT_EQ(k, 144);
  const Machine fast{1e-6};
  int steps = 0;
  while (k < 1024) {
    const int grown = b.next(k, fast.step(k));
    EXPECT_LE(grown, k + std::max(16, k / 8)) << "step " << steps;
    EXPECT_GT(grown, k);
    k = grown;
    ++steps;
  }
  EXPECT_GE(steps, 10);
  EXPECT_LE(steps, 25);
}

TEST(SampleBudget, OneStepHeldOffTheCpuDoesNotThrowMostRolloutsAway) {
  SampleBudget b(budget(0.75, 64), 1000, kPeriod_s);
  const Machine m{10e-3 / 1000};  // 10 ms of a 15 ms budget
  int k = 1000;
  for (int i = 0; i < 10; ++i) k = b.next(k, m.step(k));
  ASSERT_EQ(k, 1000);
  k = b.next(k, 0.1);  // one 100 ms step
  EXPECT_GE(k, 300);
  EXPECT_LT(k, 1000);
  for (int i = 0; i < 40; ++i) k = b.next(k, m.step(k));
  EXPECT_EQ(k, 1000);
}

TEST(SampleBudget, NeverBelowTheFloorAndUnchangedWithoutAMeasurement) {
  SampleBudget b(budget(0.75, 64), 512, kPeriod_s);
  EXPECT_EQ(b.next(512, 0.0), 512);
  EXPECT_EQ(b.next(512, -1.0), 512);
  EXPECT_EQ(b.next(512, std::numeric_limits<double>::quiet_NaN()), 512);
  int k = 512;
  for (int i = 0; i < 20; ++i) k = b.next(k, 1.0);  // a second per step
  EXPECT_EQ(k, 64);
}

TEST(SampleBudget, AFloorAtTheMaximumFixesK) {
  SampleBudget b(budget(0.75, 256), 256, kPeriod_s);
  EXPECT_EQ(b.next(256, 1.0), 256);
}

}  // namespace
}  // namespace cosmik::daemon
