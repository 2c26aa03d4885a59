#pragma once
// The newest human frame, for both of its readers: the planner plans around the person, and the
// torque loop's speed and separation monitoring bounds what any plan may do near them. A triple
// buffer has one reader, so each reader has its own; the LCM thread (or the benchmark's
// estimator) writes both with the same frame.
#include "daemon/inputs/input_frames.hpp"
#include "rt/triple_buffer.hpp"

namespace cosmik::daemon {

struct HumanFeed {
  rt::TripleBuffer<HumanFrame> to_planner;
  rt::TripleBuffer<HumanFrame> to_torque_loop;

  /// Writer thread only.
  void publish(const HumanFrame& frame) noexcept {
    to_planner.writeFromWriter(frame);
    to_torque_loop.writeFromWriter(frame);
  }
};

}  // namespace cosmik::daemon
