#include "tools/bench/gbmpc_joint_planner.hpp"

namespace cosmik::bench {

const control::Plan& GbmpcJointPlanner::optimize(const mppi::JointState& x0) {
  const control::Plan& plan = planner_.optimize(x0);
  const gbmpc::SolveStats& s = planner_.stats();
  ++tally_.solves;
  tally_.iterations += s.iterations;
  switch (s.status) {
    case gbmpc::SolveStatus::kConverged: ++tally_.converged; break;
    case gbmpc::SolveStatus::kIterationLimit: ++tally_.iteration_limit; break;
    case gbmpc::SolveStatus::kTimeLimit: ++tally_.time_limit; break;
    case gbmpc::SolveStatus::kInfeasible: ++tally_.infeasible; break;
    case gbmpc::SolveStatus::kFailed: ++tally_.failed; break;
  }
  return plan;
}

void GbmpcJointPlanner::reportStep(daemon::PlanReport& report) const {
  const gbmpc::SolveStats& s = planner_.stats();
  // One solution, no samples: every cost statistic is its objective.
  report.cost_min = report.cost_mean = report.cost_max = report.cost_plan = s.objective;
  report.effective_samples = 0.0;
  report.survival_min = report.survival_mean = report.survival_max = 1.0;
  report.terminated_fraction = 0.0;
  report.predicted_min_clearance_m = s.predicted_min_clearance_m;
  report.rollouts = 0;
  report.cat_scoring = false;
}

}  // namespace cosmik::bench
