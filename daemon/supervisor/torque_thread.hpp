#pragma once
// The SCHED_FIFO thread that runs the torque loop, with a park/unpark handshake so that the
// supervisor can use the arm driver itself (enable, disable) while the loop is not exchanging:
// the driver is only ever touched by one thread at a time, without a lock in the loop.
#include <atomic>
#include <future>
#include <thread>

#include "daemon/config/daemon_config.hpp"
#include "daemon/torque_loop/torque_loop.hpp"
#include "rt/periodic_loop.hpp"
#include "rt/thread_setup.hpp"

namespace cosmik::daemon {

class TorqueThread {
 public:
  TorqueThread(TorqueLoop& loop, rt::PeriodicLoop& periodic, ThreadPlacement placement, rt::RealtimePolicy policy);
  ~TorqueThread();
  TorqueThread(const TorqueThread&) = delete;
  TorqueThread& operator=(const TorqueThread&) = delete;

  /// Starts the thread parked and returns once its real-time setup is done, with what could not
  /// be applied (RealtimePolicy::kIgnore). Under kEnforce a failed setup is rethrown here and the
  /// loop never runs. unpark() lets the first cycle run within microseconds: enable the motors
  /// between the two, so that their communication timeout cannot pass before the first command.
  rt::SetupWarnings startParked();
  /// Returns once the loop is parked between two cycles. While parked the arm gets no commands:
  /// park only around enabling or disabling the motors.
  void park();
  void unpark();
  /// Parks for good and joins. Idempotent.
  void stop();

 private:
  void body();

  TorqueLoop& loop_;
  rt::PeriodicLoop& periodic_;
  ThreadPlacement placement_;
  rt::RealtimePolicy policy_;
  std::atomic<bool> park_request_{false};
  std::atomic<bool> parked_{false};
  std::atomic<bool> exit_{false};
  std::promise<rt::SetupWarnings> ready_;
  std::thread thread_;
};

}  // namespace cosmik::daemon
