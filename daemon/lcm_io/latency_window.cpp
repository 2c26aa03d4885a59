#include "daemon/lcm_io/latency_window.hpp"

#include <cmath>

namespace cosmik::daemon {

LatencyWindow::LatencyWindow(const rt::LatencyHistogram& histogram)
    : histogram_(histogram), previous_(histogram.binCount() + 1, 0), diff_(histogram.binCount() + 1, 0) {}

LatencyWindowStats LatencyWindow::sample() {
  LatencyWindowStats s;
  const std::size_t bins = previous_.size();
  double sum_us = 0.0;
  for (std::size_t i = 0; i < bins; ++i) {
    const std::uint64_t now = histogram_.binValue(i);
    diff_[i] = now >= previous_[i] ? now - previous_[i] : 0;
    previous_[i] = now;
    s.count += diff_[i];
    sum_us += static_cast<double>(diff_[i]) * (static_cast<double>(i) + 0.5);
  }
  if (s.count == 0) return s;
  s.mean_s = sum_us / static_cast<double>(s.count) * 1e-6;
  const auto rankEdge = [&](double fraction) {
    const auto rank = static_cast<std::uint64_t>(std::ceil(fraction * static_cast<double>(s.count)));
    std::uint64_t seen = 0;
    for (std::size_t i = 0; i < bins; ++i) {
      seen += diff_[i];
      if (seen >= rank && diff_[i] > 0) return i + 1 == bins ? histogram_.max().count() * 1e-9 : static_cast<double>(i + 1) * 1e-6;
    }
    return histogram_.max().count() * 1e-9;
  };
  s.p50_s = rankEdge(0.5);
  s.p99_s = rankEdge(0.99);
  s.max_s = rankEdge(1.0);
  return s;
}

}  // namespace cosmik::daemon
