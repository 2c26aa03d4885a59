#include "planner/mppi/scoring/vanilla_scorer.hpp"

#include <cmath>
#include <vector>

#include <gtest/gtest.h>

namespace cosmik::mppi {
namespace {

TEST(VanillaScorer, AddsWeightedPenaltiesPerStageUnderTheDiscount) {
  // One rollout, two stages, values exact in binary: by hand,
  //   stage 0:        1 + 10 * 0.25 + 100 * 0     = 3.5
  //   stage 1: 0.5  * (2 + 10 * 0   + 100 * 0.125) = 7.25
  //   terminal: 0.25 * 3                            = 0.75
  RolloutBuffers r;
  r.reset(1, 2, 1);
  r.task_cost[r.stageIndex(0, 0)] = 1.f;
  r.task_cost[r.stageIndex(0, 1)] = 2.f;
  r.collision_violation[r.stageIndex(0, 0)] = 0.25f;
  r.collision_violation[r.stageIndex(0, 1)] = 0.f;
  r.limit_violation[r.stageIndex(0, 0)] = 0.f;
  r.limit_violation[r.stageIndex(0, 1)] = 0.125f;
  r.terminal_cost[0] = 3.f;
  VanillaScorer v;
  v.weights.collision = 10.0;
  v.weights.joint_limit = 100.0;
  double cost = 0.0;
  v.score(r, 1, 0.5, &cost);
  EXPECT_EQ(cost, 3.5 + 7.25 + 0.75);
}

TEST(VanillaScorer, MatchesTheDiscountedSumForEveryRollout) {
  constexpr int kBlocks = 3, kT = 7;
  RolloutBuffers r;
  r.reset(kBlocks, kT, 2);
  for (int k = 0; k < kBlocks * kLanes; ++k) {
    for (int t = 0; t < kT; ++t) {
      const std::size_t i = r.stageIndex(k, t);
      r.task_cost[i] = 0.5f + 0.01f * static_cast<float>(k) + 0.1f * static_cast<float>(t);
      r.collision_violation[i] = (k + t) % 3 == 0 ? 0.002f * static_cast<float>(t + 1) : 0.f;
      r.limit_violation[i] = (k * t) % 5 == 1 ? 0.03f : 0.f;
    }
    r.terminal_cost[static_cast<std::size_t>(k)] = 4.f + 0.5f * static_cast<float>(k % 7);
  }
  VanillaScorer v;
  v.weights.collision = 700.0;
  v.weights.joint_limit = 30.0;
  const double gamma = 0.95;
  const int samples = kBlocks * kLanes - 5;  // a partial last block: only `samples` are scored
  std::vector<double> cost(static_cast<std::size_t>(kBlocks * kLanes), -1.0);
  v.score(r, samples, gamma, cost.data());
  for (int k = 0; k < samples; ++k) {
    double want = 0.0;
    for (int t = 0; t < kT; ++t) {
      const std::size_t i = r.stageIndex(k, t);
      want += std::pow(gamma, t) * (static_cast<double>(r.task_cost[i]) + 700.0 * r.collision_violation[i] +
                                    30.0 * r.limit_violation[i]);
    }
    want += std::pow(gamma, kT) * r.terminal_cost[static_cast<std::size_t>(k)];
    EXPECT_NEAR(cost[static_cast<std::size_t>(k)], want, 1e-12 * want) << "rollout " << k;
  }
  for (int k = samples; k < kBlocks * kLanes; ++k) EXPECT_EQ(cost[static_cast<std::size_t>(k)], -1.0);
}

TEST(VanillaScorer, FinalStateOnceDropsOnlyTheLastStageTaskCost) {
  // The same rollout as above, by hand: stage 1 keeps its penalty 0.5 * 100 * 0.125 = 6.25 and
  // loses its task cost 0.5 * 2.
  RolloutBuffers r;
  r.reset(1, 2, 1);
  r.task_cost[r.stageIndex(0, 0)] = 1.f;
  r.task_cost[r.stageIndex(0, 1)] = 2.f;
  r.collision_violation[r.stageIndex(0, 0)] = 0.25f;
  r.limit_violation[r.stageIndex(0, 1)] = 0.125f;
  r.terminal_cost[0] = 3.f;
  VanillaScorer v;
  v.weights.collision = 10.0;
  v.weights.joint_limit = 100.0;
  v.final_state_once = true;
  double cost = 0.0;
  v.score(r, 1, 0.5, &cost);
  EXPECT_EQ(cost, 3.5 + 6.25 + 0.75);
}

TEST(VanillaScorer, WithoutViolationsIsTheTaskCostAlone) {
  RolloutBuffers r;
  r.reset(1, 3, 1);  // zero-filled: no violations
  for (int k = 0; k < kLanes; ++k) {
    for (int t = 0; t < 3; ++t) r.task_cost[r.stageIndex(k, t)] = static_cast<float>(k + 1);
    r.terminal_cost[static_cast<std::size_t>(k)] = 0.f;
  }
  const VanillaScorer v;
  EXPECT_EQ(v.weights.collision, 1000.0);
  EXPECT_EQ(v.weights.joint_limit, 1000.0);
  double cost[kLanes];
  v.score(r, kLanes, 1.0, cost);
  for (int k = 0; k < kLanes; ++k) EXPECT_EQ(cost[k], 3.0 * (k + 1));
}

}  // namespace
}  // namespace cosmik::mppi
