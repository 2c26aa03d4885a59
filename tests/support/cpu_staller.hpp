#pragma once
// A stall of one CPU, as a VM's host makes by taking the CPU away (steal time): a SCHED_FIFO 99
// thread pinned to the CPU spins for a burst, sleeps for a gap, and so on, so that nothing else
// scheduled on that CPU runs during a burst. Tests use it to show what such stalls do to the
// processes placed there.
#include <atomic>
#include <chrono>
#include <string>
#include <thread>
#include <vector>

namespace cosmik::test {

struct StallPattern {
  /// Burst lengths, used in turn. [ms]
  std::vector<int> bursts_ms{3, 5, 8, 10};
  /// Gaps after each burst, used in turn. [ms]
  std::vector<int> gaps_ms{100, 70, 130, 90};
};

class CpuStaller {
 public:
  /// Starts stalling `cpu` at once. realtime() says whether the thread got SCHED_FIFO 99 on it
  /// (root or CAP_SYS_NICE); without it a burst holds off nothing of real-time priority.
  CpuStaller(int cpu, StallPattern pattern);
  ~CpuStaller();
  CpuStaller(const CpuStaller&) = delete;
  CpuStaller& operator=(const CpuStaller&) = delete;

  /// Ends the current burst and joins the thread.
  void stop();
  [[nodiscard]] bool realtime() const { return setup_errno_.load() == 0; }
  /// Why realtime() is false ("" when it is true).
  [[nodiscard]] std::string error() const;
  [[nodiscard]] int bursts() const { return bursts_.load(); }
  /// Time spent spinning. [ms]
  [[nodiscard]] double busyMs() const { return 1e-6 * static_cast<double>(busy_ns_.load()); }

 private:
  void run(int cpu);

  StallPattern pattern_;
  std::atomic<bool> stop_{false};
  std::atomic<bool> started_{false};
  std::atomic<int> setup_errno_{0};
  std::atomic<int> bursts_{0};
  std::atomic<long long> busy_ns_{0};
  std::thread thread_;
};

}  // namespace cosmik::test
