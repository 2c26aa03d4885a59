#pragma once
// Percentiles of a cumulative LatencyHistogram over the time since the previous sample() call:
// the status message reports the last window, not the whole run, so a stall shows up in the
// window it happened in and then leaves.
#include <chrono>
#include <cstdint>
#include <vector>

#include "rt/latency_histogram.hpp"

namespace cosmik::daemon {

struct LatencyWindowStats {
  std::uint64_t count = 0;
  double mean_s = 0.0, p50_s = 0.0, p99_s = 0.0;
  double max_s = 0.0;  ///< upper edge of the highest occupied bin (exact max for the first window)
};

class LatencyWindow {
 public:
  /// Reads `histogram` from any thread (its counters are relaxed atomics).
  explicit LatencyWindow(const rt::LatencyHistogram& histogram);
  /// Statistics of the samples recorded since the last call (since construction for the first).
  LatencyWindowStats sample();

 private:
  const rt::LatencyHistogram& histogram_;
  std::vector<std::uint64_t> previous_;
  std::vector<std::uint64_t> diff_;
};

}  // namespace cosmik::daemon
