#include "tests/support/steal_recorder.hpp"

#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>

namespace cosmik::test {
namespace {

/// `steal_ms` as a share of all CPUs' time over `seconds`.
double shareOfCpuTime(double steal_ms, double seconds) {
  const double cpu_ms = 1e3 * seconds * static_cast<double>(std::thread::hardware_concurrency());
  return cpu_ms > 0.0 ? steal_ms / cpu_ms : 0.0;
}

}  // namespace

double stealMs() {
  // "cpu  user nice system idle iowait irq softirq steal ..." in USER_HZ ticks.
  std::ifstream stat("/proc/stat");
  std::string line;
  if (!std::getline(stat, line) || line.rfind("cpu ", 0) != 0) return 0.0;
  std::istringstream fields(line.substr(4));
  unsigned long long v[8] = {};
  for (unsigned long long& x : v)
    if (!(fields >> x)) return 0.0;
  return 1e3 * static_cast<double>(v[7]) / static_cast<double>(::sysconf(_SC_CLK_TCK));
}

double StealRecorder::now() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

bool waitForAQuietHost(double max_share, std::chrono::seconds timeout) {
  const double t0 = StealRecorder::now();
  double share = 0.0;
  for (;;) {
    const double before = stealMs();
    std::this_thread::sleep_for(std::chrono::seconds(1));
    share = shareOfCpuTime(stealMs() - before, 1.0);
    if (share < max_share) break;
    if (StealRecorder::now() - t0 >= static_cast<double>(timeout.count())) {
      std::printf("host: the hypervisor still took %.0f %% of the CPU time after %.0f s of waiting; going ahead\n",
                  100.0 * share, StealRecorder::now() - t0);
      std::fflush(stdout);
      return false;
    }
  }
  if (StealRecorder::now() - t0 > 1.5) {
    std::printf("host: waited %.0f s for a second with under %.0f %% steal\n", StealRecorder::now() - t0, 100.0 * max_share);
    std::fflush(stdout);
  }
  return true;
}

StealRecorder::StealRecorder() {
  samples_.reserve(60'000);
  thread_ = std::thread([this] {
    while (!stop_.load(std::memory_order_relaxed)) {
      const Sample s{StealRecorder::now(), stealMs()};
      {
        const std::lock_guard<std::mutex> lock(mutex_);
        samples_.push_back(s);
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
  });
}

StealRecorder::~StealRecorder() {
  stop_.store(true);
  thread_.join();
}

double StealRecorder::stealMsBetween(double from_s, double to_s) const {
  const std::lock_guard<std::mutex> lock(mutex_);
  // The last sample before `from_s` to the first after `to_s`: steal within a sampling interval
  // is not placed more finely than that.
  double first = -1.0;
  double last = -1.0;
  for (const Sample& s : samples_) {
    if (s.t_s <= from_s || first < 0.0) first = s.steal_ms;
    last = s.steal_ms;
    if (s.t_s >= to_s) break;
  }
  return first < 0.0 ? 0.0 : last - first;
}

double StealRecorder::stealShareBetween(double from_s, double to_s) const {
  return shareOfCpuTime(stealMsBetween(from_s, to_s), to_s - from_s);
}

}  // namespace cosmik::test
