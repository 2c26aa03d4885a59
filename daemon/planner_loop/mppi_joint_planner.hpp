#pragma once
// The daemon's planner behind the planner loop's JointPlanner interface: MPPI (COSMIK or vanilla
// scoring, planner.mppi) with the sample budget that keeps its steps within the period.
#include "daemon/config/daemon_config.hpp"
#include "daemon/planner_loop/joint_planner.hpp"
#include "daemon/planner_loop/rollout_sampler.hpp"
#include "daemon/planner_loop/sample_budget.hpp"
#include "planner/mppi/mppi_planner.hpp"

namespace cosmik::daemon {

class MppiJointPlanner final : public JointPlanner {
 public:
  /// Its worker threads inherit the calling thread's scheduling.
  explicit MppiJointPlanner(const DaemonConfig& config);

  [[nodiscard]] std::string setScene(const mppi::Scene& scene) override { return planner_.setScene(scene); }
  void setGoal(const mppi::Goal& goal) override { planner_.setGoal(goal); }
  void setJointReference(const Eigen::VectorXd& q_ref_rad) override { planner_.setJointReference(q_ref_rad); }
  void reset() override { planner_.reset(); }
  const control::Plan& optimize(const mppi::JointState& x0) override { return planner_.optimize(x0); }
  void budgetNextStep(double compute_s) override;
  void adoptControls(const control::Plan& plan) override { planner_.adoptControls(plan); }
  void reportStep(PlanReport& report) const override;
  bool sampleRollouts(const mppi::JointState& x0, RolloutSample& out) override;

 private:
  mppi::MppiPlanner planner_;
  SampleBudget sample_budget_;
  RolloutSampler rollout_sampler_;
  bool cat_scoring_;
  int step_samples_ = 0;  ///< rollouts of the last step
};

}  // namespace cosmik::daemon
