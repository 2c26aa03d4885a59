#pragma once
// Which frames a bus hands to receive(). One description for every transport: SocketCanBus gives
// it to the kernel (CAN_RAW_FILTER, CAN_RAW_ERR_FILTER), LoopbackBus and InProcessBus apply it in
// user space with the kernel's rules, so a driver sees the same frames on each.

#include <linux/can/error.h>

#include <cstdint>
#include <vector>

#include "drivers/can/can_frame.hpp"

namespace cosmik::can {

/// Acceptance of data frames by identifier: a frame passes if (frame id & mask) == (id & mask)
/// and its format (standard/extended) is `extended`. RTR frames never pass (SocketCAN).
struct CanIdFilter {
  std::uint32_t id = 0;
  std::uint32_t mask = kMaxExtendedId;  // all bits significant: exactly `id`
  bool extended = false;

  [[nodiscard]] bool matches(const CanFrame& frame) const;
};

/// Error classes a master acts on or counts: bus-off (a fault), the controller's state changes
/// (warning, passive, back to active, restarted: BusStats::state) and the two that say our frames
/// do not get out (no ACK, TX timeout). Protocol violations, bus errors, lost arbitration and
/// transceiver reports can come once per bit error or frame; nothing reacts to them, and the
/// controller's state changes sum them up.
inline constexpr std::uint32_t kMasterErrorClasses =
    CAN_ERR_BUSOFF | CAN_ERR_CRTL | CAN_ERR_RESTARTED | CAN_ERR_ACK | CAN_ERR_TX_TIMEOUT;

struct ReceiveFilter {
  /// Data frames that pass: those any entry matches. Empty: every data frame.
  std::vector<CanIdFilter> ids;
  /// Error frames that pass: those with any of these CAN_ERR_* class bits, as the kernel decides
  /// (the frame then keeps all its classes). CAN_ERR_MASK: every error frame, 0: none.
  std::uint32_t error_classes = CAN_ERR_MASK;

  [[nodiscard]] bool passes(const CanFrame& data_frame) const;
  [[nodiscard]] bool passesError(std::uint32_t classes) const { return (classes & error_classes) != 0; }
};

}  // namespace cosmik::can
