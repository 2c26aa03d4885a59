#include "tests/support/cpu_staller.hpp"

#include <pthread.h>
#include <sched.h>

#include <cstring>
#include <stdexcept>
#include <utility>

namespace cosmik::test {

CpuStaller::CpuStaller(int cpu, StallPattern pattern) : pattern_(std::move(pattern)) {
  if (pattern_.bursts_ms.empty() || pattern_.gaps_ms.empty())
    throw std::invalid_argument("CpuStaller: the pattern needs at least one burst and one gap");
  thread_ = std::thread([this, cpu] { run(cpu); });
  while (!started_.load()) std::this_thread::yield();
}

CpuStaller::~CpuStaller() { stop(); }

void CpuStaller::stop() {
  stop_.store(true);
  if (thread_.joinable()) thread_.join();
}

std::string CpuStaller::error() const {
  if (realtime()) return "";
  return std::string("SCHED_FIFO 99 on the CPU refused: ") + std::strerror(setup_errno_.load());
}

void CpuStaller::run(int cpu) {
  cpu_set_t set;
  CPU_ZERO(&set);
  CPU_SET(cpu, &set);
  sched_param sp{};
  sp.sched_priority = 99;
  int res = pthread_setaffinity_np(pthread_self(), sizeof set, &set);
  if (res == 0) res = pthread_setschedparam(pthread_self(), SCHED_FIFO, &sp);
  setup_errno_.store(res);
  started_.store(true);
  if (res != 0) return;
  using Clock = std::chrono::steady_clock;
  for (std::size_t k = 0; !stop_.load(std::memory_order_relaxed); ++k) {
    const Clock::time_point start = Clock::now();
    const Clock::time_point end = start + std::chrono::milliseconds(pattern_.bursts_ms[k % pattern_.bursts_ms.size()]);
    Clock::time_point now = start;
    while (now < end && !stop_.load(std::memory_order_relaxed)) now = Clock::now();  // the CPU is "taken away"
    busy_ns_.fetch_add(std::chrono::duration_cast<std::chrono::nanoseconds>(now - start).count());
    bursts_.fetch_add(1);
    std::this_thread::sleep_for(std::chrono::milliseconds(pattern_.gaps_ms[k % pattern_.gaps_ms.size()]));
  }
}

}  // namespace cosmik::test
