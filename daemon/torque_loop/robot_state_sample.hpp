#pragma once
// Measured arm state as the torque loop publishes it to the planner every cycle.
#include <array>
#include <cstdint>
#include <type_traits>

#include "daemon/torque_loop/loop_mode.hpp"
#include "drivers/arm/arm_io.hpp"

namespace cosmik::daemon {

struct RobotStateSample {
  std::int64_t t_ns = 0;   ///< cycle time on CLOCK_MONOTONIC (the controller's clock). [ns]
  double t_s = 0.0;        ///< the same instant in seconds, the time base of Plan::t_start_s. [s]
  int dof = 0;
  /// Every joint has been measured: a joint whose reply is missing this cycle carries its last
  /// measurement, at most missed_reply_limit cycles old (more is a fault). The planner plans
  /// from it; waiting for a cycle in which all joints answered would make it plan from states
  /// a planning period old whenever frames are lost.
  bool valid = false;
  LoopMode mode = LoopMode::kHold;
  std::uint64_t plan_sequence = 0;  ///< plan being followed (0 = none)
  std::array<double, arm::kMaxJoints> q_rad{};      ///< measured joint positions. [rad]
  std::array<double, arm::kMaxJoints> v_rad_s{};    ///< measured joint velocities. [rad/s]
  std::array<double, arm::kMaxJoints> tau_Nm{};     ///< measured joint torques. [N m]
};

static_assert(std::is_trivially_copyable_v<RobotStateSample>, "RobotStateSample crosses threads through wait-free copies");

}  // namespace cosmik::daemon
