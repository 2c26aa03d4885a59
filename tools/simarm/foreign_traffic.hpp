#pragma once
// Frames of other nodes on the arm's bus, for fault injection: a flood of foreign traffic, and a
// second master commanding the motors. Pure functions of the config, so a test can predict them.
#include <cstdint>

#include "drivers/arm/arm_driver_config.hpp"
#include "drivers/can/can_frame.hpp"

namespace cosmik::simarm {

/// Frame k of a flood on config.buses[bus]. Of every ten: five carry ids unrelated to the arm
/// (0x200..0x2FF), four the reply ids of motors that do not exist (just past the highest reply id
/// on the bus), so a master's filter keeps all nine out; the tenth carries a real motor's reply id
/// with 3 bytes, which passes every filter and which the master must count as unexpected and
/// otherwise ignore. Never a command id of the arm.
[[nodiscard]] can::CanFrame floodFrame(const arm::ArmDriverConfig& config, int bus, std::uint64_t k);

/// What a second master sends motor `m`: a passive MIT command (hold p_motor_rad with zero gains
/// and zero torque) under the arm's command id.
[[nodiscard]] can::CanFrame secondMasterFrame(const arm::ArmDriverConfig& config, const arm::MotorConfig& m,
                                              double p_motor_rad);

}  // namespace cosmik::simarm
