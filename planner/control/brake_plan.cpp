#include "planner/control/brake_plan.hpp"

#include <algorithm>

namespace cosmik::control {

Plan brakePlan(double t_start_s, std::span<const double> q0_rad, std::span<const double> v0_rad_s,
               std::span<const double> a_max_rad_s2, double dt_s, int stages) {
  Plan p;
  p.t_start_s = t_start_s;
  p.dt_s = dt_s;
  p.dof = static_cast<int>(q0_rad.size());
  p.stages = stages;
  std::array<double, kPlanMaxDof> v{};
  for (int j = 0; j < p.dof; ++j) {
    p.q0_rad[j] = q0_rad[j];
    p.v0_rad_s[j] = v[j] = v0_rad_s[j];
  }
  for (int t = 0; t < stages; ++t)
    for (int j = 0; j < p.dof; ++j) {
      const double a = std::clamp(-v[j] / dt_s, -a_max_rad_s2[j], a_max_rad_s2[j]);
      p.a_rad_s2[t][j] = a;
      v[j] += a * dt_s;
    }
  return p;
}

}  // namespace cosmik::control
