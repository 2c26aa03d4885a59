#include "planner/mppi/scoring/cat_scorer.hpp"

#include <algorithm>

namespace cosmik::mppi {
namespace {

double ema(double previous, double batch, double tau, bool initialised) {
  return initialised ? tau * previous + (1.0 - tau) * batch : batch;
}

}  // namespace

double CatScorer::hazard(double v_c, double v_lim) const {
  const double d_c = params_.p_max_collision * std::clamp(v_c / c_max_collision_, 0.0, 1.0);
  const double d_l = params_.p_max_limits * std::clamp(v_lim / c_max_limits_, 0.0, 1.0);
  return params_.combination == HazardCombination::kMax ? std::max(d_c, d_l) : 1.0 - (1.0 - d_c) * (1.0 - d_l);
}

void CatScorer::score(const RolloutBuffers& r, int samples, double discount, double* cost, float* survival_T) {
  // Batch statistics over every valid rollout and stage.
  double max_vc = 0.0, max_vl = 0.0, max_task = 0.0, max_term = 0.0;
  for (int k = 0; k < samples; ++k) {
    for (int t = 0; t < r.horizon; ++t) {
      const std::size_t i = r.stageIndex(k, t);
      max_vc = std::max(max_vc, static_cast<double>(r.collision_violation[i]));
      max_vl = std::max(max_vl, static_cast<double>(r.limit_violation[i]));
      max_task = std::max(max_task, static_cast<double>(r.task_cost[i]));
    }
    max_term = std::max(max_term, static_cast<double>(r.terminal_cost[k]));
  }
  // c_max: EMA of the worst violation, floored so a violation-free batch cannot make it zero.
  // When the EMA lags below the batch maximum, clip() saturates those hazards at p_max; the
  // batch-max guard keeps them graded instead. The EMA itself never sees the guard.
  ema_collision_ = std::max(ema(ema_collision_, max_vc, params_.tau_c, initialised_), params_.c_max_floor);
  ema_limits_ = std::max(ema(ema_limits_, max_vl, params_.tau_c, initialised_), params_.c_max_floor);
  const bool guard = params_.scale == CatScale::kEmaOrBatchMax;
  c_max_collision_ = guard ? std::max(ema_collision_, max_vc) : ema_collision_;
  c_max_limits_ = guard ? std::max(ema_limits_, max_vl) : ema_limits_;
  // Baselines: upper envelope, so b >= every stage cost of this batch and r >= epsilon.
  b_ = std::max(ema(b_, max_task, params_.tau_b, initialised_), max_task) + params_.epsilon;
  b_T_ = std::max(ema(b_T_, max_term, params_.tau_b, initialised_), max_term) + params_.epsilon;
  initialised_ = true;

  const int task_stages = final_state_once_ ? r.horizon - 1 : r.horizon;
  for (int k = 0; k < samples; ++k) {
    double L = 0.0, g = 1.0, S = 1.0;
    for (int t = 0; t < r.horizon; ++t) {
      const std::size_t i = r.stageIndex(k, t);
      S *= 1.0 - hazard(r.collision_violation[i], r.limit_violation[i]);
      if (t < task_stages) L -= g * S * (b_ - r.task_cost[i]);
      g *= discount;
    }
    L -= g * S * (b_T_ - r.terminal_cost[k]);
    cost[k] = L;
    if (survival_T) survival_T[k] = static_cast<float>(S);
  }
}

}  // namespace cosmik::mppi
