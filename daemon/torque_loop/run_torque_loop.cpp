#include "daemon/torque_loop/run_torque_loop.hpp"

namespace cosmik::daemon {

std::uint64_t runTorqueLoop(TorqueLoop& loop, rt::PeriodicLoop& periodic, const std::atomic<bool>& stop_flag) {
  std::uint64_t cycles = 0;
  auto callback = [&](const rt::CycleInfo& info) {
    if (stop_flag.load(std::memory_order_acquire)) {
      periodic.requestStop();
      return;
    }
    loop.cycle(info.scheduled.time_since_epoch().count());
    ++cycles;
  };
  if (!stop_flag.load(std::memory_order_acquire)) periodic.run(callback);
  return cycles;
}

}  // namespace cosmik::daemon
