#pragma once
// How long a receive() call goes on reading frames it does not return (error frames, frames its
// filter refuses, malformed ones): they never end a call by themselves, but once its deadline has
// passed it reads at most `max` more of them. A flood of foreign frames cannot hold the caller
// past its deadline, and a drain (a deadline in the past) still reads through a batch of them.
// Shared by every CanBus transport so they all end a call alike.

#include <chrono>

namespace cosmik::can::detail {

class SkippedFrames {
 public:
  SkippedFrames(int max, std::chrono::steady_clock::time_point deadline) : max_(max), deadline_(deadline) {}

  /// Counts one frame read and not returned; true when the call must return now.
  [[nodiscard]] bool endCall() { return std::chrono::steady_clock::now() >= deadline_ && ++after_deadline_ >= max_; }

 private:
  int max_;
  std::chrono::steady_clock::time_point deadline_;
  int after_deadline_ = 0;
};

}  // namespace cosmik::can::detail
