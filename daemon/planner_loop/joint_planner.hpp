#pragma once
// What the planner loop plans with: one planning step from a joint state to a control::Plan,
// against the obstacles and the goal it was given. COSMIK-MPPI / vanilla MPPI, the daemon's
// planner (mppi_joint_planner.hpp), implement it, and so does the benchmark's gradient-based
// baseline (tools/bench/gbmpc_joint_planner.hpp), which then runs in the same closed loop.
#include <string>

#include <Eigen/Core>

#include "daemon/planner_loop/plan_report.hpp"
#include "daemon/planner_loop/rollout_sample.hpp"
#include "planner/control/plan.hpp"
#include "planner/mppi/mppi_planner.hpp"
#include "planner/mppi/scene.hpp"

namespace cosmik::daemon {

class JointPlanner {
 public:
  virtual ~JointPlanner() = default;

  /// Replaces the obstacles. Returns "" or why the scene was refused (the old one is kept).
  [[nodiscard]] virtual std::string setScene(const mppi::Scene& scene) = 0;
  virtual void setGoal(const mppi::Goal& goal) = 0;
  /// Posture the state cost pulls toward.
  virtual void setJointReference(const Eigen::VectorXd& q_ref_rad) = 0;
  /// Forget the previous steps (the arm starts from rest with nothing planned).
  virtual void reset() = 0;
  /// One planning step from x0. The returned plan starts at x0.
  virtual const control::Plan& optimize(const mppi::JointState& x0) = 0;
  /// Right after optimize, with its wall time: a planner that fits its effort to the planning
  /// period adapts it here. [s]
  virtual void budgetNextStep(double compute_s) = 0;
  /// `plan` went out instead of the one optimize returned: the next step starts from it.
  virtual void adoptControls(const control::Plan& plan) = 0;
  /// The last step's statistics (costs, samples, survival, predicted clearance) into `report`.
  virtual void reportStep(PlanReport& report) const = 0;
  /// A handful of the last step's rollouts, which started from `x0`, into `out` (all but
  /// plan_sequence and state_ns) for the optional rollouts_t; false when the planner samples none.
  virtual bool sampleRollouts(const mppi::JointState& /*x0*/, RolloutSample& /*out*/) { return false; }
};

}  // namespace cosmik::daemon
