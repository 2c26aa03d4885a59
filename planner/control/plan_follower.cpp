#include "planner/control/plan_follower.hpp"

namespace cosmik::control {

FollowerGains followerGains(const model::RobotDescription& robot) {
  FollowerGains g;
  const std::size_t n = robot.follower_gains.kp_Nm_rad.size();
  if (n > g.kp_Nm_rad.size() || robot.follower_gains.kd_Nms_rad.size() != n)
    throw model::ModelError("follower_gains: " + std::to_string(n) + " joints, at most " +
                            std::to_string(g.kp_Nm_rad.size()) + " (kp and kd alike) fit a plan");
  for (std::size_t j = 0; j < n; ++j) {
    g.kp_Nm_rad[j] = robot.follower_gains.kp_Nm_rad[j];
    g.kd_Nms_rad[j] = robot.follower_gains.kd_Nms_rad[j];
  }
  return g;
}

PlanFollower::PlanFollower(const model::RobotModel& model) : model_(model), ws_(model.dof()) {
  const int n = model.dof();
  out_.q_ref_rad.setZero(n);
  out_.v_ref_rad_s.setZero(n);
  out_.a_ref_rad_s2.setZero(n);
  out_.tau_ff_Nm.setZero(n);
}

const PlanReference& PlanFollower::reference(const Plan& plan, std::int64_t t_ns, ReferenceTiming timing) {
  const int n = model_.dof();
  if (!boundaries_.matches(plan)) boundaries_.build(plan);
  PlanSample s = samplePlan(plan, t_ns, boundaries_);
  if (timing == ReferenceTiming::kHoldFirstStage && plan.stages > 0) {
    for (int j = 0; j < n; ++j) {
      s.q_rad[j] = boundaries_.q_rad[1][j];
      s.v_rad_s[j] = boundaries_.v_rad_s[1][j];
      s.a_rad_s2[j] = plan.a_rad_s2[0][j];
    }
  }
  out_.past_end = s.past_end;
  for (int j = 0; j < n; ++j) {
    out_.q_ref_rad[j] = s.q_rad[j];
    out_.v_ref_rad_s[j] = s.v_rad_s[j];
    out_.a_ref_rad_s2[j] = s.a_rad_s2[j];
  }
  model::inverseDynamics(model_, out_.q_ref_rad, out_.v_ref_rad_s, out_.a_ref_rad_s2, out_.tau_ff_Nm, ws_);
  return out_;
}

}  // namespace cosmik::control
