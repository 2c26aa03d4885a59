#pragma once
// Steal time: how long the hypervisor kept this VM's CPUs from running it (/proc/stat's steal
// column, summed over CPUs). A robot PC has none; on a shared VM it is the one cause of a stall
// that nothing inside the machine can avoid, so tests that judge 1 kHz timing use it as evidence.
#include <atomic>
#include <chrono>
#include <mutex>
#include <thread>
#include <vector>

namespace cosmik::test {

/// Total steal time so far, all CPUs. [ms] (0 where /proc/stat has no steal column)
double stealMs();

/// Waits, up to `timeout`, for a second in which the hypervisor took less than `max_share` of
/// this VM's CPU time, and says how long it waited and what it saw (stdout). Returns whether
/// such a second came: tests that judge 1 kHz timing start their attempts in one.
bool waitForAQuietHost(double max_share, std::chrono::seconds timeout);

/// Samples stealMs() every 10 ms in a thread of its own from construction to destruction.
class StealRecorder {
 public:
  StealRecorder();
  ~StealRecorder();
  StealRecorder(const StealRecorder&) = delete;
  StealRecorder& operator=(const StealRecorder&) = delete;

  /// The clock of the times below: std::chrono::steady_clock (CLOCK_MONOTONIC). [s]
  [[nodiscard]] static double now();
  /// Steal time between two steady-clock times, as far as the 10 ms samples tell. [ms]
  [[nodiscard]] double stealMsBetween(double from_s, double to_s) const;
  /// The share of this VM's CPU time (all CPUs) the hypervisor took between two times. [0, 1]
  [[nodiscard]] double stealShareBetween(double from_s, double to_s) const;

 private:
  struct Sample {
    double t_s;       ///< steady clock. [s]
    double steal_ms;  ///< stealMs() then. [ms]
  };
  mutable std::mutex mutex_;
  std::vector<Sample> samples_;
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

}  // namespace cosmik::test
