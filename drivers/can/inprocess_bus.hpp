#pragma once
// In-memory CAN medium for unit tests: several InProcessBus endpoints attached to one
// InProcessMedium see each other's frames with the same semantics as the other buses (every
// frame reaches every other endpoint, not the sender unless receive_own, per-sender order kept,
// the receive filter applied with SocketCAN's rules).
// The medium can inject error frames and a full transmit buffer, so the layers above can be
// tested against bus-off, ACK errors and ENOBUFS. Uses a mutex and condition variables; it is
// a test fixture, not a real-time transport.

#include <linux/can.h>

#include <condition_variable>
#include <cstddef>
#include <memory>
#include <mutex>
#include <string>
#include <string_view>
#include <vector>

#include "drivers/can/bus_counters.hpp"
#include "drivers/can/can_bus.hpp"
#include "drivers/can/receive_filter.hpp"

namespace cosmik::can {

class InProcessBus;

class InProcessMedium {
 public:
  // `queue_capacity`: frames each endpoint can hold before new ones are dropped (rx_dropped).
  explicit InProcessMedium(std::size_t queue_capacity = 1024) : capacity_(queue_capacity) {}
  InProcessMedium(const InProcessMedium&) = delete;
  InProcessMedium& operator=(const InProcessMedium&) = delete;

  // Delivers a SocketCAN error frame (CAN_ERR_FLAG set by this call) to every endpoint, as a
  // controller would report it; endpoints decode it in receive().
  void injectErrorFrame(const ::can_frame& error_frame);
  // While set, every send() fails as on a full transmit queue (ENOBUFS).
  void setTransmitBufferFull(bool full);

  [[nodiscard]] std::size_t queueCapacity() const { return capacity_; }

 private:
  friend class InProcessBus;
  struct Entry {
    CanFrame frame;
    bool error = false;  // frame.id holds the kernel can_id, data[0..7] the error bytes
  };
  void attach(InProcessBus* ep);
  void detach(InProcessBus* ep);
  // Caller holds mutex_.
  void deliverLocked(InProcessBus& to, const Entry& e);

  const std::size_t capacity_;
  std::mutex mutex_;
  std::vector<InProcessBus*> endpoints_;
  bool tx_full_ = false;
};

class InProcessBus final : public CanBus {
 public:
  // `filter`: what reaches receive(), applied as SocketCAN's kernel filter would.
  InProcessBus(std::shared_ptr<InProcessMedium> medium, std::string name, bool receive_own = false,
               ReceiveFilter filter = {});
  ~InProcessBus() override;

  [[nodiscard]] bool send(const CanFrame& frame) override;
  [[nodiscard]] int receive(CanFrame* out, int max,
                            std::chrono::steady_clock::time_point deadline) override;
  [[nodiscard]] int takeErrorEvents(CanErrorEvent* out, int max) override;
  [[nodiscard]] BusStats stats() const override { return counters_.snapshot(); }
  [[nodiscard]] std::string_view name() const override { return name_; }

 private:
  friend class InProcessMedium;
  std::shared_ptr<InProcessMedium> medium_;
  std::string name_;
  bool receive_own_;
  ReceiveFilter filter_;
  // Ring of pending entries, guarded by medium_->mutex_; sized once at construction.
  std::vector<InProcessMedium::Entry> queue_;
  std::size_t head_ = 0;
  std::size_t size_ = 0;
  std::condition_variable cv_;
  detail::BusCounters counters_;
};

}  // namespace cosmik::can
