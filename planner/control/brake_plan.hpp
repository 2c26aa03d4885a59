#pragma once
// The fastest stop along the path the arm is on: every joint decelerates at its acceleration
// limit until it rests, then holds. What the planner loop publishes instead of a plan that
// would carry the arm into contact (planner/mppi/contact_guard.hpp).
#include <span>

#include "planner/control/plan.hpp"

namespace cosmik::control {

/// A plan from (q0, v0) at t_start_s with stage accelerations a_t = clamp(-v_t / dt, +-a_max),
/// integrated like the rollouts (plan.hpp): each joint's speed falls by a_max dt per stage and
/// ends at exactly zero. `a_max_rad_s2` has one positive entry per joint. [rad/s^2]
Plan brakePlan(double t_start_s, std::span<const double> q0_rad, std::span<const double> v0_rad_s,
               std::span<const double> a_max_rad_s2, double dt_s, int stages);

}  // namespace cosmik::control
