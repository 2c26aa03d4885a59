#pragma once
// A motion script that waits: until `started` is set (cosmik-human --start-on-sigusr1: SIGUSR1)
// the person keeps the script's first pose; the first frame captured after it is the script's
// time 0. So a run can start the person's moves when its arm reaches the point they are staged for.
#include <atomic>
#include <memory>
#include <vector>

#include "tools/human/motion_script.hpp"

namespace cosmik::human {

class StartOnSignal final : public MotionScript {
 public:
  StartOnSignal(std::unique_ptr<MotionScript> script, const std::atomic<bool>& started)
      : script_(std::move(script)), started_(started) {}

  /// Frames are evaluated in the order of their capture times (frame_source.hpp).
  void evaluate(double t_s, std::vector<ScriptedPerson>& out) const override {
    if (start_s_ < 0.0 && started_.load(std::memory_order_relaxed)) start_s_ = t_s;
    script_->evaluate(start_s_ < 0.0 || t_s < start_s_ ? 0.0 : t_s - start_s_, out);
  }

 private:
  std::unique_ptr<MotionScript> script_;
  const std::atomic<bool>& started_;
  mutable double start_s_ = -1.0;  ///< capture time the script began at (< 0: not yet) [s]
};

}  // namespace cosmik::human
