#include "planner/mppi/scoring/cat_scorer.hpp"

#include <cmath>

#include <gtest/gtest.h>

#include "planner/mppi/scoring/vanilla_scorer.hpp"

namespace cosmik::mppi {
namespace {

// Hand-made rollouts: one block, horizon 10; every rollout has the same task cost unless a test
// changes it, and violations where the test puts them.
class ScorerTest : public ::testing::Test {
 protected:
  static constexpr int kT = 10;
  void SetUp() override {
    r.reset(1, kT, 1);
    for (int k = 0; k < kLanes; ++k) {
      for (int t = 0; t < kT; ++t) {
        const auto i = r.stageIndex(k, t);
        r.task_cost[i] = 1.0f;
        r.collision_violation[i] = 0.f;
        r.limit_violation[i] = 0.f;
      }
      r.terminal_cost[k] = 2.0f;
    }
  }
  void violate(int k, int t, float v) { r.collision_violation[r.stageIndex(k, t)] = v; }
  RolloutBuffers r;
};

TEST_F(ScorerTest, SurvivalStaysInUnitIntervalAndNeverIncreases) {
  for (int t = 0; t < kT; ++t) violate(1, t, 0.01f * (t + 1));
  violate(2, 3, 0.5f);
  CatParameters p;
  p.p_max_collision = 0.9;
  CatScorer cat(p);
  double cost[kLanes];
  float S_T[kLanes];
  cat.score(r, kLanes, 0.98, cost, S_T);
  for (int k = 0; k < kLanes; ++k) {
    double S = 1.0;
    for (int t = 0; t < kT; ++t) {
      const double S_next = S * (1.0 - cat.hazard(r.collision_violation[r.stageIndex(k, t)], 0.0));
      EXPECT_GE(S_next, 0.0);
      EXPECT_LE(S_next, S);
      S = S_next;
    }
    EXPECT_NEAR(S_T[k], S, 1e-6);
    EXPECT_GE(S_T[k], 0.f);
    EXPECT_LE(S_T[k], 1.f);
  }
  EXPECT_FLOAT_EQ(S_T[0], 1.f);  // no violation, full survival
  EXPECT_LT(S_T[1], S_T[0]);
  // The worst violation of the batch (0.5) saturates the hazard at p_max on the first step.
  EXPECT_NEAR(S_T[2], 1.0 - 0.9, 1e-6);
}

TEST_F(ScorerTest, EarlyViolationScoresWorseThanTheSameViolationLate) {
  violate(1, 1, 0.05f);
  violate(2, kT - 2, 0.05f);
  CatScorer cat;
  double cost[kLanes];
  cat.score(r, kLanes, 0.98, cost);
  EXPECT_GT(cost[1], cost[2]);  // lower pseudo-cost is better
  EXPECT_GT(cost[2], cost[0]);  // and any violation is worse than none
}

TEST_F(ScorerTest, BaselinesKeepEveryRewardPositiveAcrossSteps) {
  CatParameters p;
  p.epsilon = 1e-6;
  CatScorer cat(p);
  double cost[kLanes];
  for (int step = 0; step < 20; ++step) {
    // The worst task cost grows and shrinks between steps; b must cover it every time.
    const float worst = step % 2 ? 50.f : 3.f;
    r.task_cost[r.stageIndex(5, 4)] = worst;
    r.terminal_cost[7] = 2.f * worst;
    cat.score(r, kLanes, 0.98, cost);
    for (int k = 0; k < kLanes; ++k) {
      for (int t = 0; t < kT; ++t) EXPECT_GT(cat.stageBaseline() - r.task_cost[r.stageIndex(k, t)], 0.0);
      EXPECT_GT(cat.terminalBaseline() - r.terminal_cost[k], 0.0);
      EXPECT_LT(cost[k], 0.0);  // pseudo-cost = minus a positive survival-weighted reward
    }
  }
}

TEST_F(ScorerTest, CollisionScaleFollowsTheBatchWorstAsAnEma) {
  CatParameters p;
  p.tau_c = 0.5;
  CatScorer cat(p);
  double cost[kLanes];
  violate(3, 2, 0.2f);
  cat.score(r, kLanes, 1.0, cost);
  EXPECT_NEAR(cat.collisionScale(), 0.2, 1e-7);  // first batch initialises it
  violate(3, 2, 0.0f);
  cat.score(r, kLanes, 1.0, cost);
  EXPECT_NEAR(cat.collisionScale(), 0.1, 1e-7);  // 0.5 * 0.2 + 0.5 * 0
  for (int i = 0; i < 60; ++i) cat.score(r, kLanes, 1.0, cost);
  EXPECT_NEAR(cat.collisionScale(), p.c_max_floor, 1e-12);  // floored, never zero
}

// After a violation-free stretch the EMA sits at its floor: without the guard every violating
// rollout of the next batch saturates at p_max, whatever its violation; with it the worst one is
// at p_max and the others graded below.
TEST_F(ScorerTest, BatchMaxGuardKeepsHazardsGradedAfterAFreeStretch) {
  for (const CatScale scale : {CatScale::kEma, CatScale::kEmaOrBatchMax}) {
    CatParameters p;
    p.scale = scale;
    CatScorer cat(p);
    double cost[kLanes];
    violate(1, 2, 0.f);
    violate(2, 2, 0.f);
    for (int i = 0; i < 200; ++i) cat.score(r, kLanes, 1.0, cost);
    ASSERT_NEAR(cat.collisionScale(), p.c_max_floor, 1e-12);
    violate(1, 2, 0.01f);
    violate(2, 2, 0.02f);
    float S_T[kLanes];
    cat.score(r, kLanes, 1.0, cost, S_T);
    const double ema = 0.95 * p.c_max_floor + 0.05 * 0.02;
    if (scale == CatScale::kEma) {
      EXPECT_NEAR(cat.collisionScale(), ema, 1e-9);
      EXPECT_NEAR(S_T[1], 1.0 - p.p_max_collision, 1e-6);
      EXPECT_NEAR(S_T[2], 1.0 - p.p_max_collision, 1e-6);
    } else {
      EXPECT_NEAR(cat.collisionScale(), 0.02, 1e-9);
      EXPECT_NEAR(S_T[1], 1.0 - 0.5 * p.p_max_collision, 1e-6);
      EXPECT_NEAR(S_T[2], 1.0 - p.p_max_collision, 1e-6);
      EXPECT_LT(cost[2], 0.0);
      EXPECT_GT(cost[2], cost[1]);  // the deeper violation scores worse
    }
    // The guard does not feed the EMA: once the violations stop, both decay alike.
    violate(1, 2, 0.f);
    violate(2, 2, 0.f);
    cat.score(r, kLanes, 1.0, cost);
    EXPECT_NEAR(cat.collisionScale(), std::max(0.95 * ema, p.c_max_floor), 1e-9);
  }
}

TEST_F(ScorerTest, HazardsCombineAsTheProductOfSurvivalsOrTheirMax) {
  violate(3, 0, 0.2f);
  r.limit_violation[r.stageIndex(4, 0)] = 0.1f;
  double cost[kLanes];
  for (const HazardCombination c : {HazardCombination::kProduct, HazardCombination::kMax}) {
    CatParameters p;
    p.p_max_collision = 0.5;
    p.p_max_limits = 0.4;
    p.combination = c;
    CatScorer cat(p);
    cat.score(r, kLanes, 1.0, cost);  // scales: 0.2 m, 0.1 rad (as floats)
    const double d_c = 0.5 * 0.5, d_l = 0.4 * 1.0;  // half the collision scale, the full limit scale
    EXPECT_NEAR(cat.hazard(0.1, 0.1), c == HazardCombination::kMax ? d_l : 1.0 - (1.0 - d_c) * (1.0 - d_l), 1e-7);
    EXPECT_NEAR(cat.hazard(0.1, 0.0), d_c, 1e-7);
    EXPECT_EQ(cat.hazard(0.0, 0.0), 0.0);
  }
}

TEST_F(ScorerTest, FinalStateOnceLeavesTheLastStageTaskCostOutButKeepsItsHazard) {
  r.task_cost[r.stageIndex(1, kT - 1)] = 40.f;  // worse only in the last stage's task cost
  violate(2, kT - 1, 0.3f);                     // a violation in the last stage
  double twice[kLanes], once[kLanes];
  float S_once[kLanes];
  CatScorer(CatParameters{}, false).score(r, kLanes, 1.0, twice);
  CatScorer(CatParameters{}, true).score(r, kLanes, 1.0, once, S_once);
  EXPECT_GT(twice[1], twice[0]);
  EXPECT_DOUBLE_EQ(once[1], once[0]);       // its last stage no longer counts
  EXPECT_GT(once[2], once[0]);              // the hazard still does
  EXPECT_NEAR(S_once[2], 1.0 - 0.5, 1e-6);  // the batch's worst: p_max
  // By hand for rollout 0: b = 40 + eps over 9 stages of cost 1, b_T = 2 + eps, S = 1.
  const double b = 40.0 + 1e-6, b_T = 2.0 + 1e-6;
  EXPECT_NEAR(once[0], -(9.0 * (b - 1.0) + (b_T - 2.0)), 1e-6);
  EXPECT_NEAR(twice[0], -(10.0 * (b - 1.0) + (b_T - 2.0)), 1e-6);
}

TEST_F(ScorerTest, VanillaIsTheDiscountedSumWithPenalties) {
  violate(1, 0, 0.1f);
  r.limit_violation[r.stageIndex(2, 1)] = 0.2f;
  VanillaScorer v;
  v.weights.collision = 10.0;
  v.weights.joint_limit = 100.0;
  double cost[kLanes];
  const double g = 0.9;
  v.score(r, kLanes, g, cost);
  double base = 0.0;
  for (int t = 0; t < kT; ++t) base += std::pow(g, t) * 1.0;
  base += std::pow(g, kT) * 2.0;
  EXPECT_NEAR(cost[0], base, 1e-5);
  EXPECT_NEAR(cost[1], base + 10.0 * 0.1, 1e-5);
  EXPECT_NEAR(cost[2], base + g * 100.0 * 0.2, 1e-5);
}

}  // namespace
}  // namespace cosmik::mppi
