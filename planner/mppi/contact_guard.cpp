#include "planner/mppi/contact_guard.hpp"

#include <algorithm>
#include <cmath>

namespace cosmik::mppi {

ContactVerdict ContactGuard::check(const control::Plan& plan, const Scene& scene) {
  ContactVerdict v;
  if (!enabled() || plan.dof <= 0) return v;
  Eigen::VectorXd q(plan.dof);
  for (int j = 0; j < plan.dof; ++j) q[j] = plan.q0_rad[j];
  v.start_clearance_m = probe_.evaluate(q, scene).scene_m;
  const int stages = std::min(plan.stages, static_cast<int>(std::ceil(config_.window_s / plan.dt_s - 1e-9)));
  const int executed = std::min(stages, static_cast<int>(std::ceil(config_.executed_s / plan.dt_s - 1e-9)));
  const bool in_contact = v.start_clearance_m < 0.0;
  for (int s = 1; s <= stages; ++s) {
    const control::PlanSample p = control::samplePlan(plan, plan.t_start_s + s * plan.dt_s);
    for (int j = 0; j < plan.dof; ++j) q[j] = p.q_rad[j];
    const double c = probe_.evaluate(q, scene).scene_m;
    if (c < v.least_clearance_m) {
      v.least_clearance_m = c;
      v.least_at_s = s * plan.dt_s;
    }
    if (in_contact && s <= executed && c < v.start_clearance_m) v.into_contact = true;
  }
  v.into_contact = v.into_contact || v.least_clearance_m < std::min(v.start_clearance_m, 0.0) - config_.min_deepening_m;
  return v;
}

}  // namespace cosmik::mppi
