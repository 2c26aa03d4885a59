#pragma once
// CAN channel on a Linux SocketCAN raw socket (can0, vcan0, ...).
// Non-blocking: send() never waits; receive() waits with ppoll until its deadline.

#include <cstdint>
#include <string>
#include <string_view>

#include "drivers/can/bus_counters.hpp"
#include "drivers/can/can_bus.hpp"
#include "drivers/can/receive_filter.hpp"

namespace cosmik::can {

struct SocketCanOptions {
  std::string interface = "can0";
  // Enable CAN_RAW_FD_FRAMES. The constructor throws if the interface's MTU is not CANFD_MTU.
  bool fd = false;
  // What reaches receive(), applied by the kernel (CAN_RAW_FILTER and CAN_RAW_ERR_FILTER): foreign
  // frames then cost this process nothing. Default: every data frame, every error class.
  ReceiveFilter filter;
  // CAN_RAW_RECV_OWN_MSGS: also receive the frames this socket sent.
  bool receive_own = false;
  // SO_SNDBUF in bytes (0: kernel default). A small buffer makes a dead bus show up as
  // tx_dropped quickly instead of queueing stale commands.
  int send_buffer_bytes = 0;
};

class SocketCanBus final : public CanBus {
 public:
  // Opens, configures and binds the socket. Throws std::system_error naming the interface,
  // e.g. "socketcan: can0: socket(PF_CAN) failed (this kernel has no CAN support; use the
  // loopback bus): Address family not supported by protocol".
  explicit SocketCanBus(SocketCanOptions options);
  ~SocketCanBus() override;

  [[nodiscard]] bool send(const CanFrame& frame) override;
  [[nodiscard]] int receive(CanFrame* out, int max,
                            std::chrono::steady_clock::time_point deadline) override;
  [[nodiscard]] int takeErrorEvents(CanErrorEvent* out, int max) override;
  [[nodiscard]] BusStats stats() const override { return counters_.snapshot(); }
  [[nodiscard]] std::string_view name() const override { return options_.interface; }

  [[nodiscard]] int fd() const { return fd_; }

 private:
  SocketCanOptions options_;
  int fd_ = -1;
  detail::BusCounters counters_;
};

}  // namespace cosmik::can
