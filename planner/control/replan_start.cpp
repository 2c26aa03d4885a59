#include "planner/control/replan_start.hpp"

#include <cmath>

namespace cosmik::control {

StartState chooseStartState(const Plan& active, std::int64_t plan_clock_ns, double speed_scale, const Eigen::VectorXd& q,
                            const Eigen::VectorXd& v, const ReplanPolicy& policy) {
  StartState s{q, v, false};
  if (policy.mode == ReplanPolicy::Mode::kMeasured || active.dof != q.size()) return s;
  const PlanSample ref = samplePlan(active, plan_clock_ns);
  if (ref.past_end) return s;
  for (int j = 0; j < active.dof; ++j) {
    if (!(std::abs(ref.q_rad[j] - q[j]) <= policy.max_position_error_rad)) return s;
    if (!(std::abs(speed_scale * ref.v_rad_s[j] - v[j]) <= policy.max_velocity_error_rad_s)) return s;
  }
  for (int j = 0; j < active.dof; ++j) {
    s.q_rad[j] = ref.q_rad[j];
    s.v_rad_s[j] = ref.v_rad_s[j];
  }
  s.from_reference = true;
  return s;
}

}  // namespace cosmik::control
