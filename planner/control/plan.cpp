#include "planner/control/plan.hpp"

#include <algorithm>
#include <cmath>

namespace cosmik::control {
namespace {

/// Whole stages elapsed at t_ns (clamped to the plan) and the time into the next one.
int fullStages(const Plan& plan, std::int64_t t_ns, double& into_stage_s) {
  const double tau = std::max(0.0, plan.secondsInto(t_ns));
  const int full = std::min(plan.stages, static_cast<int>(std::floor(tau / plan.dt_s)));
  into_stage_s = tau - full * plan.dt_s;
  return full;
}

/// One stage of the zero-order hold from (q, v). Shared by every integration of a plan so they
/// agree to the bit.
void stepStage(const Plan& plan, int stage, std::array<double, kPlanMaxDof>& q, std::array<double, kPlanMaxDof>& v) {
  for (int j = 0; j < plan.dof; ++j) {
    const double a = plan.a_rad_s2[stage][j];
    q[j] += v[j] * plan.dt_s + 0.5 * a * plan.dt_s * plan.dt_s;
    v[j] += a * plan.dt_s;
  }
}

/// Completes a sample from the state at the boundary of stage `full`.
PlanSample finish(const Plan& plan, int full, double s, PlanSample out) {
  out.past_end = full >= plan.stages;
  for (int j = 0; j < plan.dof; ++j) {
    const double a = out.past_end ? 0.0 : plan.a_rad_s2[full][j];
    out.q_rad[j] += out.v_rad_s[j] * s + 0.5 * a * s * s;
    out.v_rad_s[j] += a * s;
    out.a_rad_s2[j] = a;
  }
  return out;
}

}  // namespace

void PlanBoundaries::build(const Plan& plan) {
  sequence = plan.sequence;
  t_start_ns = plan.t_start_ns;
  stages = plan.stages;
  q_rad[0] = plan.q0_rad;
  v_rad_s[0] = plan.v0_rad_s;
  for (int i = 0; i < plan.stages; ++i) {
    q_rad[i + 1] = q_rad[i];
    v_rad_s[i + 1] = v_rad_s[i];
    stepStage(plan, i, q_rad[i + 1], v_rad_s[i + 1]);
  }
}

PlanSample samplePlan(const Plan& plan, std::int64_t t_ns) {
  PlanSample out;
  out.q_rad = plan.q0_rad;
  out.v_rad_s = plan.v0_rad_s;
  double s = 0.0;
  const int full = fullStages(plan, t_ns, s);
  for (int i = 0; i < full; ++i) stepStage(plan, i, out.q_rad, out.v_rad_s);
  return finish(plan, full, s, out);
}

PlanSample samplePlan(const Plan& plan, std::int64_t t_ns, const PlanBoundaries& boundaries) {
  PlanSample out;
  double s = 0.0;
  const int full = fullStages(plan, t_ns, s);
  out.q_rad = boundaries.q_rad[static_cast<std::size_t>(full)];
  out.v_rad_s = boundaries.v_rad_s[static_cast<std::size_t>(full)];
  return finish(plan, full, s, out);
}

}  // namespace cosmik::control
