#pragma once
// Codes the daemon's LCM messages share: the status_t.FAULT_* bit of a fault reason, and the
// separation published when nobody is seen.
#include <cstdint>

#include "daemon/torque_loop/loop_mode.hpp"

namespace cosmik::daemon {

/// status_t.FAULT_* bit of `reason` (0 for kNone); also black_box_cycle_t.fault_flags.
[[nodiscard]] std::int32_t faultFlag(FaultReason reason) noexcept;

/// A separation as robot_state_t, status_t and black_box_cycle_t carry it: -1 when nobody is
/// seen (the torque loop's +inf). [m]
[[nodiscard]] double lcmSeparation(double separation_m) noexcept;

}  // namespace cosmik::daemon
