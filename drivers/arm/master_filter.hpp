#pragma once
// What a master of one bus needs to see: its motors' replies, and its own command ids, which
// never come back to it (no transport returns a node's own frames unless asked) and so, when they
// come, were sent by another master (ArmDriver reports a second master). Foreign frames are left
// out, by the kernel on SocketCAN, so a busy bus costs the torque thread nothing.
#include "drivers/arm/arm_driver_config.hpp"
#include "drivers/can/receive_filter.hpp"

namespace cosmik::arm {

/// Exactly the reply and command ids of the motors on config.buses[bus], and the error classes
/// the driver acts on or counts (can::kMasterErrorClasses).
[[nodiscard]] can::ReceiveFilter masterFilter(const ArmDriverConfig& config, int bus);

}  // namespace cosmik::arm
