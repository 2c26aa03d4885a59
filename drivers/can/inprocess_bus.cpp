#include "drivers/can/inprocess_bus.hpp"

#include <algorithm>
#include <cstring>

#include "drivers/can/skipped_frames.hpp"
#include "drivers/can/socket_util.hpp"

namespace cosmik::can {

void InProcessMedium::attach(InProcessBus* ep) {
  std::lock_guard lock(mutex_);
  endpoints_.push_back(ep);
}

void InProcessMedium::detach(InProcessBus* ep) {
  std::lock_guard lock(mutex_);
  endpoints_.erase(std::remove(endpoints_.begin(), endpoints_.end(), ep), endpoints_.end());
}

void InProcessMedium::deliverLocked(InProcessBus& to, const Entry& e) {
  // Filtered on delivery, as the kernel does: a refused frame takes no room in the queue.
  if (e.error ? !to.filter_.passesError(e.frame.id & CAN_ERR_MASK) : !to.filter_.passes(e.frame)) return;
  if (to.size_ == to.queue_.size()) {
    to.counters_.addRxDropped();  // receiver overrun, as a full socket queue would drop
    return;
  }
  to.queue_[(to.head_ + to.size_) % to.queue_.size()] = e;
  ++to.size_;
  to.cv_.notify_one();
}

void InProcessMedium::injectErrorFrame(const ::can_frame& error_frame) {
  Entry e;
  e.error = true;
  e.frame.id = error_frame.can_id | CAN_ERR_FLAG;
  e.frame.len = CAN_ERR_DLC;
  std::memcpy(e.frame.data.data(), error_frame.data, CAN_ERR_DLC);
  e.frame.rx_timestamp = detail::realtimeNow();
  std::lock_guard lock(mutex_);
  for (InProcessBus* ep : endpoints_) deliverLocked(*ep, e);
}

void InProcessMedium::setTransmitBufferFull(bool full) {
  std::lock_guard lock(mutex_);
  tx_full_ = full;
}

InProcessBus::InProcessBus(std::shared_ptr<InProcessMedium> medium, std::string name,
                           bool receive_own, ReceiveFilter filter)
    : medium_(std::move(medium)),
      name_(std::move(name)),
      receive_own_(receive_own),
      filter_(std::move(filter)),
      queue_(std::max<std::size_t>(1, medium_->queueCapacity())) {
  medium_->attach(this);
}

InProcessBus::~InProcessBus() { medium_->detach(this); }

bool InProcessBus::send(const CanFrame& frame) {
  if (!isValid(frame)) {
    counters_.addTxInvalid();
    return false;
  }
  InProcessMedium::Entry e;
  e.frame = frame;
  e.frame.esi = false;
  e.frame.rx_timestamp = detail::realtimeNow();
  std::lock_guard lock(medium_->mutex_);
  if (medium_->tx_full_) {
    counters_.addTxDropped();
    return false;
  }
  for (InProcessBus* ep : medium_->endpoints_) {
    if (ep == this && !receive_own_) continue;
    medium_->deliverLocked(*ep, e);
  }
  counters_.addTx();
  return true;
}

int InProcessBus::receive(CanFrame* out, int max, std::chrono::steady_clock::time_point deadline) {
  int count = 0;
  detail::SkippedFrames skipped(max, deadline);
  std::unique_lock lock(medium_->mutex_);
  while (count < max) {
    if (size_ == 0) {
      if (cv_.wait_until(lock, deadline) == std::cv_status::timeout && size_ == 0) break;
      continue;
    }
    const InProcessMedium::Entry& e = queue_[head_];
    head_ = (head_ + 1) % queue_.size();
    --size_;
    if (e.error) {
      ::can_frame ef{};
      ef.can_id = e.frame.id;
      ef.len = CAN_ERR_DLC;
      std::memcpy(ef.data, e.frame.data.data(), CAN_ERR_DLC);
      CanErrorEvent ev = decodeErrorFrame(ef);
      ev.timestamp = e.frame.rx_timestamp;
      counters_.onErrorEvent(ev);
      if (skipped.endCall()) break;
      continue;
    }
    out[count++] = e.frame;
  }
  lock.unlock();
  counters_.addRx(static_cast<std::uint64_t>(count));
  return count;
}

int InProcessBus::takeErrorEvents(CanErrorEvent* out, int max) {
  return counters_.takeErrorEvents(out, max);
}

}  // namespace cosmik::can
