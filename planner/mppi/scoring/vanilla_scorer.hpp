#pragma once
// Vanilla MPPI (STORM form): L_k = sum_t gamma^t (l_task + w_c v_c + w_lim v_lim) + gamma^T l_T
// (with final_state_once, l_task of the last stage is left out).
// The constraint violations enter as penalty terms; their weights are this scorer's.
#include "planner/mppi/critics/weight_key.hpp"
#include "planner/mppi/rollout_buffers.hpp"

namespace cosmik::mppi {

struct VanillaScorer {
  /// Defaults; each weight's meaning and unit is its kKeys entry's doc.
  struct Weights {
    double collision = 1000.0;
    double joint_limit = 1000.0;
  };
  static constexpr critics::WeightKey<Weights> kKeys[] = {
      {"collision", &Weights::collision, "w_c on the collision violation, vanilla scoring only [1/m]"},
      {"joint_limit", &Weights::joint_limit, "w_lim on the joint-limit violation, vanilla scoring only [1/rad]"},
  };

  Weights weights;
  /// Leave the last stage's task cost out, its state being the terminal one (MppiConfig::final_state_once).
  bool final_state_once = false;

  /// cost[k] for k in [0, samples).
  void score(const RolloutBuffers& r, int samples, double discount, double* cost) const;
};

}  // namespace cosmik::mppi
