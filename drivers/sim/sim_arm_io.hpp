#pragma once
// The arm as the torque loop sees it, in process and in simulated time: every exchange applies
// the command's MIT law kp (q_des - q) + kd (v_des - v) + tau_ff at the MuJoCo plant's current
// state for one step, and replies with the state after the step, as a motor that answers at
// once would. What cosmik-bench runs the daemon's torque loop on, and the torque loop's tests;
// faults are injected through the public knobs.
#include <array>
#include <cstdint>
#include <limits>

#include <Eigen/Core>

#include "drivers/arm/arm_io.hpp"
#include "drivers/sim/mujoco_arm.hpp"

namespace cosmik::sim {

class SimArmIo final : public arm::ArmIo {
 public:
  explicit SimArmIo(MujocoArm& arm);

  [[nodiscard]] int dof() const override { return arm_.dof(); }
  [[nodiscard]] bool exchange(const arm::JointCommand& command, arm::JointFeedback& feedback,
                              std::chrono::steady_clock::time_point deadline) override;
  bool enableAll(std::chrono::milliseconds) override {
    enabled = true;
    return true;
  }
  void disableAll() override { enabled = false; }
  [[nodiscard]] arm::BusHealth health() const override { return health_state; }

  // ---- injection knobs (the exchanging thread only) ----------------------------------------------------
  std::array<bool, arm::kMaxJoints> drop_reply{};     ///< the command arrives, the reply is lost
  std::array<bool, arm::kMaxJoints> motor_fault{};    ///< the motor reports an error state
  std::array<bool, arm::kMaxJoints> nan_velocity{};   ///< the reply carries v = NaN
  std::array<double, arm::kMaxJoints> q_bias_rad{};   ///< added to the reported position
  std::array<double, arm::kMaxJoints> v_bias_rad_s{}; ///< added to the reported velocity
  std::array<double, arm::kMaxJoints> tau_bias_Nm{};  ///< added to the reported torque
  bool fail_exchange = false;                         ///< exchange() returns false, plant not stepped
  arm::BusHealth health_state{};
  bool enabled = true;

  // ---- observation ----------------------------------------------------------------------------
  std::uint64_t exchanges = 0;
  arm::JointCommand last_command{};
  const Eigen::VectorXd& appliedTorque() const { return arm_.appliedTorque(); }
  MujocoArm& plant() { return arm_; }

 private:
  MujocoArm& arm_;
  Eigen::VectorXd tau_;
  arm::JointFeedback held_{};  ///< what each motor reported last
};

}  // namespace cosmik::sim
