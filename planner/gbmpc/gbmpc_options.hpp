#pragma once
// Settings of the gradient-based MPC baseline (the paper's GB-MPC) that the MPPI planner has no
// counterpart for: how hard Ipopt works on each planning step. Its costs, bounds, horizon, step
// and safety margin are the MPPI planner's (mppi::MppiConfig), so both methods solve one problem.
#include <string>

namespace cosmik::gbmpc {

struct GbmpcOptions {
  /// Ipopt iterations per planning step at most (the paper ran 10 SQP iterations per step).
  int max_iterations = 50;
  /// Wall time one solve may take at most; Ipopt stops before an iteration that would end past
  /// it (judged by the iteration before). [s]
  double max_solve_time_s = 0.3;
  /// Ipopt's `tol`: the scaled KKT error accepted as converged. [cost]
  double tolerance = 1e-3;
  /// Ipopt's `constr_viol_tol`: distance and dynamics residual accepted at a solution. [m]
  double constraint_tolerance = 1e-4;
  /// w_rate on |a_t - a_{t-1}|^2, the one cost term the MPPI planner does not have. MPPI's mean
  /// changes smoothly by construction (correlated noise, a step size below 1); an exact optimum
  /// of the same costs starts bang-bang at the acceleration limits, and each replan steps the
  /// acceleration, so the feed-forward torque jumps by tens of N m, which the torque loop's
  /// momentum observer takes for a contact. Discounted like the stage costs. [s^4/rad^2]
  double control_rate_weight = 1.0;
  /// Plan for the solve's own latency: the first stages, as many as the arm will execute before
  /// the plan arrives, keep the accelerations it executes meanwhile (the previous plan's, or rest
  /// after a reset), so the new plan joins the arm where it will be instead of where it was when
  /// the solve began. They are 1.5 x the previous solve's wall time rounded up to stages (at most
  /// max_solve_time_s), and the solve must end within them (less the step's other work).
  bool compensate_latency = true;
  /// Ipopt's `print_level` (0: silent, 5: Ipopt's default log).
  int print_level = 0;

  /// Empty when valid, else "field: reason" for the first offending field.
  [[nodiscard]] std::string validate() const;
};

}  // namespace cosmik::gbmpc
