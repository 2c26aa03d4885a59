#include "daemon/planner_loop/mppi_joint_planner.hpp"

#include <algorithm>
#include <numeric>
#include <span>

namespace cosmik::daemon {

MppiJointPlanner::MppiJointPlanner(const DaemonConfig& config)
    : planner_(config.robot, config.planner),
      sample_budget_(config.sample_budget, config.planner.samples, config.planner.dt_s),
      rollout_sampler_(config.robot, config.planner.samples),
      cat_scoring_(config.planner.scoring == mppi::Scoring::kCat) {}

void MppiJointPlanner::budgetNextStep(double compute_s) {
  step_samples_ = planner_.samples();
  planner_.setActiveSamples(sample_budget_.next(step_samples_, compute_s));
}

void MppiJointPlanner::reportStep(PlanReport& report) const {
  const std::span<const double> costs = planner_.costs();
  const std::span<const float> survival = planner_.survivals();
  const mppi::StepStats& st = planner_.stats();
  report.cost_min = *std::min_element(costs.begin(), costs.end());
  report.cost_max = *std::max_element(costs.begin(), costs.end());
  report.cost_mean = std::accumulate(costs.begin(), costs.end(), 0.0) / static_cast<double>(costs.size());
  report.cost_plan = st.min_cost;
  report.effective_samples = st.effective_samples;
  report.survival_min = *std::min_element(survival.begin(), survival.end());
  report.survival_max = *std::max_element(survival.begin(), survival.end());
  report.survival_mean = std::accumulate(survival.begin(), survival.end(), 0.0) / static_cast<double>(survival.size());
  report.terminated_fraction = st.colliding_fraction;
  report.predicted_min_clearance_m = st.predicted_min_clearance_m;
  report.rollouts = step_samples_;
  report.cat_scoring = cat_scoring_;
}

bool MppiJointPlanner::sampleRollouts(const mppi::JointState& x0, RolloutSample& out) {
  rollout_sampler_.sample(planner_, x0, out);
  return true;
}

}  // namespace cosmik::daemon
