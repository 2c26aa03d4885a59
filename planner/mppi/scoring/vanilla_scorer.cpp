#include "planner/mppi/scoring/vanilla_scorer.hpp"

namespace cosmik::mppi {

void VanillaScorer::score(const RolloutBuffers& r, int samples, double discount, double* cost) const {
  const int task_stages = final_state_once ? r.horizon - 1 : r.horizon;
  for (int k = 0; k < samples; ++k) {
    double L = 0.0, g = 1.0;
    for (int t = 0; t < r.horizon; ++t) {
      const std::size_t i = r.stageIndex(k, t);
      L += g * ((t < task_stages ? r.task_cost[i] : 0.f) + weights.collision * r.collision_violation[i] +
                weights.joint_limit * r.limit_violation[i]);
      g *= discount;
    }
    cost[k] = L + g * r.terminal_cost[k];
  }
}

}  // namespace cosmik::mppi
