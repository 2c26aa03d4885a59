#pragma once
// Opens a CAN transport from a short URI:
//   socketcan:IFACE                     SocketCAN raw socket on IFACE (can0, vcan0)
//   loopback:NAME:NODE_INDEX/NODE_COUNT UDP loopback bus NAME (127.0.0.1 only), this node's index
//   inprocess:NAME                      endpoint on the in-process medium NAME (tests)
#include <memory>
#include <string>
#include <vector>

#include "drivers/arm/arm_driver_config.hpp"
#include "drivers/can/bus_master_lock.hpp"
#include "drivers/can/can_bus.hpp"
#include "drivers/can/inprocess_bus.hpp"
#include "drivers/can/receive_filter.hpp"

namespace cosmik::arm {

/// `fd` enables CAN FD frames where the transport needs it (SocketCAN); `filter` is what the bus
/// hands to receive() (default: everything). Throws std::invalid_argument for a malformed URI,
/// std::system_error when the transport fails to open.
[[nodiscard]] std::unique_ptr<can::CanBus> makeBus(const std::string& uri, bool fd = false,
                                                   const can::ReceiveFilter& filter = {});

/// The medium a URI reaches, as the master lock names it: "can0" for socketcan:can0,
/// "loopback:NAME" for every node of loopback:NAME:I/N. Empty for in-process media (they live in
/// one process, a test's) and for URIs it does not know.
[[nodiscard]] std::string busMedium(const std::string& uri);

/// The master lock of every bus of `config` another process can reach (can::BusMasterLock).
/// Throws can::BusLockedError naming the configured bus, its medium and the holder.
[[nodiscard]] std::vector<can::BusMasterLock> lockBuses(const ArmDriverConfig& config);

/// The in-process medium registered under `name`, created on first use. Every `inprocess:NAME`
/// endpoint attaches to it; tests use it to inject error frames. Thread-safe.
[[nodiscard]] std::shared_ptr<can::InProcessMedium> inProcessMedium(const std::string& name);

}  // namespace cosmik::arm
