#pragma once
// How many rollouts the next planning step samples, so that a step fits its share of the
// planning period on whatever machine runs it: K_next = budget / (seconds per rollout, smoothed
// over the last steps), in whole lane blocks, between min_samples and planner.mppi.samples. A
// step that runs long lowers K at once; K grows back by at most an eighth per step. A slower
// machine (or a more crowded scene) then plans with fewer rollouts at the planning rate instead
// of with all of them at a fraction of it, which would leave the arm following plans made for a
// person who has moved on.

namespace cosmik::daemon {

struct SampleBudgetConfig {
  double step_fraction = 0.75;  ///< share of the planning period a step may take, in (0, 1]
  int min_samples = 64;         ///< K never goes below this (== mppi.samples: a fixed K)
};

class SampleBudget {
 public:
  SampleBudget(const SampleBudgetConfig& config, int max_samples, double period_s);

  /// After a step of `samples` rollouts that took `compute_s`: the rollouts of the next step.
  [[nodiscard]] int next(int samples, double compute_s);

  [[nodiscard]] double budgetSeconds() const { return budget_s_; }

 private:
  double budget_s_;
  int min_samples_, max_samples_;
  double per_rollout_s_ = -1.0;  ///< smoothed step time per rollout; < 0: no step yet. [s]
};

}  // namespace cosmik::daemon
