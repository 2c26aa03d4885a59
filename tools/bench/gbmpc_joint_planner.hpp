#pragma once
// GB-MPC (planner/gbmpc/) behind the planner loop's JointPlanner interface, so the benchmark runs
// it in cosmikd's own closed loop: the daemon's costs, limits, horizon and safety margin
// (planner.mppi), its scene and goal handling, its contact guard on every plan.
#include "daemon/config/daemon_config.hpp"
#include "daemon/planner_loop/joint_planner.hpp"
#include "planner/gbmpc/gbmpc_planner.hpp"

namespace cosmik::bench {

/// How the solves of one episode ended.
struct GbmpcTally {
  int solves = 0;
  int converged = 0, iteration_limit = 0, time_limit = 0, infeasible = 0, failed = 0;
  long iterations = 0;  ///< Ipopt iterations over all solves
};

class GbmpcJointPlanner final : public daemon::JointPlanner {
 public:
  GbmpcJointPlanner(const daemon::DaemonConfig& config, const gbmpc::GbmpcOptions& options)
      : planner_(config.robot, config.planner, options) {}

  [[nodiscard]] std::string setScene(const mppi::Scene& scene) override { return planner_.setScene(scene); }
  void setGoal(const mppi::Goal& goal) override { planner_.setGoal(goal); }
  void setJointReference(const Eigen::VectorXd& q_ref_rad) override { planner_.setJointReference(q_ref_rad); }
  void reset() override { planner_.reset(); }
  const control::Plan& optimize(const mppi::JointState& x0) override;
  /// Its effort per step is capped by GbmpcOptions (iterations, wall time) instead.
  void budgetNextStep(double) override {}
  void adoptControls(const control::Plan& plan) override { planner_.adoptControls(plan); }
  void reportStep(daemon::PlanReport& report) const override;

  [[nodiscard]] const GbmpcTally& tally() const { return tally_; }

 private:
  gbmpc::GbmpcPlanner planner_;
  GbmpcTally tally_;
};

}  // namespace cosmik::bench
