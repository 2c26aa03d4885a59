#pragma once
// The fastest stop along the path the arm is on: every joint decelerates at its acceleration
// limit until it rests, then holds. The one stop of the controller: what the planner loop
// publishes instead of a plan that would carry the arm into contact (planner/mppi/contact_guard.hpp),
// and what the torque loop follows when it stops on its own (a stale plan, a lost planner, a
// stop command). The rollouts' brake lane (planner/mppi/rollout.cpp) is the same law on float lanes.
#include <span>

#include "planner/control/plan.hpp"

namespace cosmik::control {

/// Fills `out` (sequence untouched) with a plan from (q0, v0) at t_start_ns with stage
/// accelerations a_t = clamp(-v_t / dt, +-a_max), integrated like the rollouts (plan.hpp): each
/// joint's speed falls by a_max dt per stage and ends at zero. `a_max_rad_s2` has one positive
/// entry per joint [rad/s^2]; `stages` is at most kPlanMaxStages. Returns the number of stages
/// after which every joint rests (the plan's accelerations are zero from there on; `stages` when
/// that is later than the plan). Allocation-free.
int brakePlan(Plan& out, std::int64_t t_start_ns, std::span<const double> q0_rad, std::span<const double> v0_rad_s,
              std::span<const double> a_max_rad_s2, double dt_s, int stages) noexcept;

}  // namespace cosmik::control
