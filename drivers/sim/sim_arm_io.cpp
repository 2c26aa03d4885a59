#include "drivers/sim/sim_arm_io.hpp"

namespace cosmik::sim {

SimArmIo::SimArmIo(MujocoArm& arm) : arm_(arm), tau_(Eigen::VectorXd::Zero(arm.dof())) {}

bool SimArmIo::exchange(const arm::JointCommand& command, arm::JointFeedback& feedback,
                        std::chrono::steady_clock::time_point) {
  if (fail_exchange) return false;
  ++exchanges;
  last_command = command;
  const int n = arm_.dof();
  const Eigen::VectorXd& q = arm_.q();
  const Eigen::VectorXd& v = arm_.v();
  for (int j = 0; j < n; ++j)
    tau_[j] = command.kp_Nm_rad[j] * (command.q_rad[j] - q[j]) + command.kd_Nms_rad[j] * (command.v_rad_s[j] - v[j]) +
              command.tau_ff_Nm[j];
  arm_.step(tau_);
  for (int j = 0; j < n; ++j) {
    if (drop_reply[j]) {
      held_.fresh[j] = false;
      ++held_.consecutive_missed[j];
      continue;
    }
    held_.q_rad[j] = arm_.q()[j] + q_bias_rad[j];
    held_.v_rad_s[j] = nan_velocity[j] ? std::numeric_limits<double>::quiet_NaN() : arm_.v()[j] + v_bias_rad_s[j];
    held_.tau_Nm[j] = arm_.appliedTorque()[j] + tau_bias_Nm[j];
    held_.fresh[j] = true;
    held_.consecutive_missed[j] = 0;
    held_.fault[j] = motor_fault[j];
    held_.status[j] = motor_fault[j] ? 1 : 0;
  }
  held_.t_ns = static_cast<std::int64_t>(arm_.time_s() * 1e9);
  feedback = held_;
  return true;
}

}  // namespace cosmik::sim
