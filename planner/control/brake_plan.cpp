#include "planner/control/brake_plan.hpp"

#include <algorithm>

namespace cosmik::control {

int brakePlan(Plan& out, std::int64_t t_start_ns, std::span<const double> q0_rad, std::span<const double> v0_rad_s,
              std::span<const double> a_max_rad_s2, double dt_s, int stages) noexcept {
  out.t_start_ns = t_start_ns;
  out.dt_s = dt_s;
  out.dof = static_cast<int>(q0_rad.size());
  out.stages = stages;
  std::array<double, kPlanMaxDof> v{};
  for (int j = 0; j < out.dof; ++j) {
    out.q0_rad[j] = q0_rad[j];
    out.v0_rad_s[j] = v[j] = v0_rad_s[j];
  }
  int rest_after = 0;
  for (int t = 0; t < stages; ++t)
    for (int j = 0; j < out.dof; ++j) {
      const double a_lands = -v[j] / dt_s;
      const double a = std::clamp(a_lands, -a_max_rad_s2[j], a_max_rad_s2[j]);
      out.a_rad_s2[t][j] = a;
      // A stage that lands rests: its rounding residue would keep the next stages braking.
      v[j] = a == a_lands ? 0.0 : v[j] + a * dt_s;
      if (a != 0.0) rest_after = t + 1;
    }
  return rest_after;
}

}  // namespace cosmik::control
