#pragma once
// l_u = ||a||^2_Qu. With acceleration control the paper's u - u_grav is the acceleration itself.
#include "planner/mppi/critics/critic.hpp"

namespace cosmik::mppi::critics {

struct ControlCost {
  /// Defaults; each weight's meaning and unit is its kKeys entry's doc.
  struct Weights {
    double control = 0.002;
  };
  static constexpr WeightKey<Weights> kKeys[] = {
      {"control", &Weights::control, "Q_u on the acceleration, stage [s^4/rad^2]"},
  };
  struct Params {
    float w_u = 0.f;  ///< [s^4/rad^2]
  };

  [[nodiscard]] static Params params(const Weights& w) { return {static_cast<float>(w.control)}; }

  static void addStage(const Params& p, const StageLanes& s, float* cost) {
    for (int j = 0; j < s.dof; ++j)
#pragma GCC ivdep
      for (int l = 0; l < kLanes; ++l) cost[l] += p.w_u * s.a_rad_s2[j][l] * s.a_rad_s2[j][l];
  }
  /// The final state has no control.
  static void addTerminal(const Params&, const StageLanes&, float*) {}
};

}  // namespace cosmik::mppi::critics
