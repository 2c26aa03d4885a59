#pragma once
// LoopbackBus: a development fallback for kernels without a CAN subsystem (no PF_CAN, no vcan).
// It carries CAN frames as UDP datagrams on 127.0.0.1 between processes on this machine, so the
// daemon and a simulated arm (or two test processes) can talk "CAN" without CAN hardware.
// It is not a bus model: no arbitration, no ACK, no bit timing, no error frames. Use SocketCAN
// (can0, or vcan0 in a VM with a CAN kernel) for anything that depends on those.
//
// Design: a bus has `node_count` nodes; node i binds 127.0.0.1:(base_port + i) and sends every
// frame, as one datagram per peer, to the ports of all other nodes (a burst of frames,
// sendBurst(), as one datagram of several). This gives
//  - every frame reaches every other node that is up (there is no hub process to start or
//    to lose; a node that is not up yet simply misses the frame, as an unpowered CAN node does);
//  - a node does not see its own frames unless `receive_own` (like CAN_RAW_RECV_OWN_MSGS), in
//    which case it also sends the datagram to its own port;
//  - per-sender order is kept: loopback UDP between two sockets is delivered in order;
//  - classic and FD frames travel alike (10-byte header + up to 64 data bytes);
//  - the receive filter is applied on arrival, with SocketCAN's rules (receive_filter.hpp): by
//    the kernel, as a socket filter (classic BPF) on the datagram's id, so frames it refuses
//    never queue and a flood of them cannot delay a reply, as on SocketCAN; and in receive(),
//    which alone judges the frames of a burst;
//  - a burst wakes its receiver once: a process answering each frame (a simulated motor) at a
//    higher priority on the sender's CPU does not preempt the sender once per frame.
// Only 127.0.0.1 is ever bound or addressed, and datagrams from any other address or from a
// port outside this bus are discarded, so nothing leaves the machine and strays are ignored.
// Multicast is deliberately not used (it can leave the host if the routes allow it).
//
// Datagram: records "C" "K" version(1) flags(bit0 extended, bit1 FD, bit2 BRS) sender_index len
//           id(4 bytes, little-endian) data[len], one per frame (loopback_datagram.hpp).

#include <array>
#include <cstdint>
#include <string>
#include <string_view>

#include "drivers/can/bus_counters.hpp"
#include "drivers/can/can_bus.hpp"
#include "drivers/can/loopback_datagram.hpp"
#include "drivers/can/receive_filter.hpp"

namespace cosmik::can {

inline constexpr int kLoopbackMaxNodes = 16;

struct LoopbackOptions {
  std::string bus_name = "can0";  // shown in name(); also picks the ports when base_port == 0
  std::uint16_t base_port = 0;    // node i uses 127.0.0.1:(base_port + i); 0: loopbackBasePort()
  int node_count = 2;             // nodes on this bus, 2..kLoopbackMaxNodes
  int node_index = 0;             // this node, 0..node_count-1
  bool receive_own = false;       // also receive the frames this node sends
  int receive_buffer_bytes = 0;   // SO_RCVBUF (0: kernel default)
  // What reaches receive(): applied on arrival as SocketCAN's kernel filter would (this bus
  // carries no error frames). Default: every frame.
  ReceiveFilter filter;
};

// Deterministic base port for a bus name: FNV-1a hash onto 20000 + 16·k, k in [0, 512), i.e.
// below the kernel's ephemeral port range so outgoing connections never occupy it.
[[nodiscard]] std::uint16_t loopbackBasePort(std::string_view bus_name);

class LoopbackBus final : public CanBus {
 public:
  // Binds this node's port. Throws std::system_error naming the bus and port on failure
  // (e.g. the port is taken by another node using the same index).
  explicit LoopbackBus(LoopbackOptions options);
  ~LoopbackBus() override;

  [[nodiscard]] bool send(const CanFrame& frame) override;
  /// One datagram per peer for each kLoopbackMaxFramesPerDatagram frames: a peer wakes once.
  [[nodiscard]] int sendBurst(std::span<const CanFrame> frames, std::span<bool> accepted) override;
  [[nodiscard]] int receive(CanFrame* out, int max,
                            std::chrono::steady_clock::time_point deadline) override;
  [[nodiscard]] int takeErrorEvents(CanErrorEvent* out, int max) override;
  [[nodiscard]] BusStats stats() const override { return counters_.snapshot(); }
  [[nodiscard]] std::string_view name() const override { return name_; }

  [[nodiscard]] std::uint16_t port() const { return static_cast<std::uint16_t>(base_port_ + options_.node_index); }

 private:
  LoopbackOptions options_;
  std::uint16_t base_port_ = 0;
  std::string name_;
  int fd_ = -1;
  detail::BusCounters counters_;
  /// The frames of a datagram receive() read and has not returned yet (its `max` was reached
  /// first): the next call returns them before it reads another datagram.
  std::array<CanFrame, kLoopbackMaxFramesPerDatagram> unread_;
  int unread_head_ = 0, unread_count_ = 0;
};

}  // namespace cosmik::can
