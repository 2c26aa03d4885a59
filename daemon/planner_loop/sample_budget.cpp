#include "daemon/planner_loop/sample_budget.hpp"

#include <algorithm>
#include <cmath>

#include "planner/mppi/lanes.hpp"

namespace cosmik::daemon {

SampleBudget::SampleBudget(const SampleBudgetConfig& config, int max_samples, double period_s)
    : budget_s_(config.step_fraction * period_s),
      min_samples_(std::min(config.min_samples, max_samples)),
      max_samples_(max_samples) {}

int SampleBudget::next(int samples, double compute_s) {
  if (!(compute_s > 0.0) || samples < 1 || !std::isfinite(compute_s)) return samples;
  // Smoothed, so that one step held off the CPU does not throw most rollouts away.
  constexpr double kNewWeight = 0.3;
  const double per_rollout_s = compute_s / samples;
  per_rollout_s_ = per_rollout_s_ < 0.0 ? per_rollout_s : (1.0 - kNewWeight) * per_rollout_s_ + kNewWeight * per_rollout_s;
  const double fit = budget_s_ / per_rollout_s_;
  const int grow_limit = samples + std::max(mppi::kLanes, samples / 8);
  int k = static_cast<int>(std::min(fit, static_cast<double>(grow_limit)));
  k -= k % mppi::kLanes;  // whole lane blocks: a partial block costs as much as a full one
  return std::clamp(k, min_samples_, max_samples_);
}

}  // namespace cosmik::daemon
