#pragma once
// The transport seam: one CAN channel as the arm driver sees it. Implemented by SocketCanBus
// (real hardware), LoopbackBus (UDP on 127.0.0.1, for kernels without CAN) and InProcessBus
// (unit tests).

#include <chrono>
#include <cstdint>
#include <span>
#include <string_view>

#include "drivers/can/can_error.hpp"
#include "drivers/can/can_frame.hpp"

namespace cosmik::can {

// Counters since construction. Error-frame counters count frames carrying that class bit
// (one frame may count in several classes).
struct BusStats {
  std::uint64_t tx = 0;              // frames handed to the transport
  std::uint64_t rx = 0;              // data frames returned by receive()
  std::uint64_t tx_dropped = 0;      // send() refused: transmit buffer full (ENOBUFS/EAGAIN)
  std::uint64_t tx_invalid = 0;      // send() refused: frame fails isValid() or FD not enabled
  std::uint64_t tx_errors = 0;       // send() failed for another reason (errno kept in last_errno)
  std::uint64_t rx_dropped = 0;      // frames lost before we read them (socket overflow, full queue)
  std::uint64_t rx_invalid = 0;      // malformed datagrams/frames discarded
  std::uint64_t error_frames = 0;    // error frames seen
  std::uint64_t err_bus_off = 0;     // CAN_ERR_BUSOFF
  std::uint64_t err_controller = 0;  // CAN_ERR_CRTL (warning/passive/overflow/back to active)
  std::uint64_t err_ack = 0;         // CAN_ERR_ACK: nobody acknowledged our frame
  std::uint64_t err_tx_timeout = 0;  // CAN_ERR_TX_TIMEOUT
  std::uint64_t err_protocol = 0;    // CAN_ERR_PROT
  std::uint64_t err_other = 0;       // lost arbitration, transceiver, bus error, restarted
  std::uint64_t error_events_lost = 0;  // error events dropped because nobody drained them
  int last_errno = 0;                // errno of the last tx/rx failure other than a full buffer
  BusState state = BusState::kActive;
};

class CanBus {
 public:
  virtual ~CanBus() = default;
  CanBus() = default;
  CanBus(const CanBus&) = delete;
  CanBus& operator=(const CanBus&) = delete;

  // Queues one frame without blocking. False (and counted in stats) if the transmit buffer is
  // full or the frame is invalid for this bus. No allocation, no exception.
  [[nodiscard]] virtual bool send(const CanFrame& frame) = 0;

  // Queues frames[i] as send() would, in order, and sets accepted[i] (accepted.size() ==
  // frames.size()); returns how many were accepted. A transport may hand them over together,
  // so that a receiver wakes once for the lot, as a controller's transmit FIFO takes a burst
  // without the sender waiting on the bus (the loopback bus: one datagram). No allocation, no
  // exception.
  [[nodiscard]] virtual int sendBurst(std::span<const CanFrame> frames, std::span<bool> accepted) {
    int n = 0;
    for (std::size_t i = 0; i < frames.size(); ++i) n += (accepted[i] = send(frames[i])) ? 1 : 0;
    return n;
  }

  // Collects data frames that pass the bus's receive filter (receive_filter.hpp) into
  // out[0..max) until `max` have arrived or `deadline` passes, and returns how many. A deadline
  // in the past drains what is already queued without waiting. Error frames met on the way are
  // decoded into stats() and the error-event queue, not returned. Frames it reads and does not
  // return end a call only by the clock: past the deadline it reads at most `max` more of them
  // (skipped_frames.hpp), so a flood cannot hold the caller. No allocation, no exception.
  [[nodiscard]] virtual int receive(CanFrame* out, int max,
                                    std::chrono::steady_clock::time_point deadline) = 0;

  // Moves up to `max` pending error events (oldest first) into `out`. Call from the thread
  // that calls receive(). Events that overflowed the queue are counted in error_events_lost.
  [[nodiscard]] virtual int takeErrorEvents(CanErrorEvent* out, int max) = 0;

  // Snapshot of the counters; safe to call from any thread.
  [[nodiscard]] virtual BusStats stats() const = 0;

  // Human-readable channel name for reports ("can0", "loopback:arm/1", ...).
  [[nodiscard]] virtual std::string_view name() const = 0;
};

}  // namespace cosmik::can
