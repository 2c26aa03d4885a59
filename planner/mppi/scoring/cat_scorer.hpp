#pragma once
// COSMIK-MPPI scoring (Constraints-as-Terminations, shared/DESIGN.md §2):
//   delta_t = p_max clip(v_t / c_max, 0, 1) per constraint, S_t = prod_{m<=t} (1 - delta_m),
//   r_t = b - l_task_t, r_T = b_T - l_T, L_k = -sum_t gamma^t S_t r_t - gamma^T S_T r_T,
// with c_max an EMA of the batch's worst violation (or, with CatScale::kEmaOrBatchMax, at least the
// batch's worst) and b, b_T upper-envelope EMAs of the batch's worst task costs, so that every
// reward is >= epsilon > 0. The two constraints' hazards combine as CatParameters::combination.
#include "planner/mppi/mppi_config.hpp"
#include "planner/mppi/rollout_buffers.hpp"

namespace cosmik::mppi {

class CatScorer {
 public:
  /// final_state_once: the last stage's task cost is left out (MppiConfig::final_state_once).
  explicit CatScorer(const CatParameters& params = {}, bool final_state_once = false)
      : params_(params), final_state_once_(final_state_once) {}

  /// Forget the EMA state (new goal or new episode).
  void reset() { initialised_ = false; }

  /// cost[k] for k in [0, samples); survival_T[k] (optional) receives S_T.
  void score(const RolloutBuffers& r, int samples, double discount, double* cost, float* survival_T = nullptr);

  [[nodiscard]] double collisionScale() const { return c_max_collision_; }  ///< c_max. [m]
  [[nodiscard]] double limitScale() const { return c_max_limits_; }        ///< [rad]
  [[nodiscard]] double stageBaseline() const { return b_; }                ///< b. [cost]
  [[nodiscard]] double terminalBaseline() const { return b_T_; }           ///< b_T. [cost]

  /// Hazard of one stage from its two violations with the current scales (exposed for tests).
  [[nodiscard]] double hazard(double collision_violation, double limit_violation) const;

 private:
  CatParameters params_;
  bool final_state_once_ = false;
  bool initialised_ = false;
  double ema_collision_ = 0.0;    ///< the EMA of the batch maxima, floored. [m]
  double ema_limits_ = 0.0;       ///< [rad]
  double c_max_collision_ = 0.0;  ///< the scale in use: the EMA, or the batch max when larger
  double c_max_limits_ = 0.0;
  double b_ = 0.0;
  double b_T_ = 0.0;
};

}  // namespace cosmik::mppi
