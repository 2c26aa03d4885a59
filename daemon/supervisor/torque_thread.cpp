#include "daemon/supervisor/torque_thread.hpp"

#include "daemon/supervisor/thread_start.hpp"
#include "daemon/torque_loop/run_torque_loop.hpp"

namespace cosmik::daemon {

TorqueThread::TorqueThread(TorqueLoop& loop, rt::PeriodicLoop& periodic, ThreadPlacement placement,
                           rt::RealtimePolicy policy)
    : loop_(loop), periodic_(periodic), placement_(std::move(placement)), policy_(policy) {}

TorqueThread::~TorqueThread() { stop(); }

rt::SetupWarnings TorqueThread::startParked() {
  park_request_.store(true, std::memory_order_release);
  return startAndAwaitSetup(thread_, ready_, [this] { body(); });
}

void TorqueThread::body() {
  try {
    rt::ThreadConfig tc;
    tc.name = "cosmik-torque";
    tc.fifo_priority = placement_.fifo_priority;
    tc.cpu_affinity = placement_.cpus;
    tc.stack_prefault_bytes = 256 * 1024;
    ready_.set_value(rt::configureCurrentThread(tc, policy_));
  } catch (...) {
    ready_.set_exception(std::current_exception());
    return;
  }
  for (;;) {
    if (!park_request_.load(std::memory_order_acquire)) runTorqueLoop(loop_, periodic_, park_request_);
    periodic_.clearStop();
    parked_.store(true, std::memory_order_release);
    parked_.notify_all();
    park_request_.wait(true, std::memory_order_acquire);
    parked_.store(false, std::memory_order_release);
    if (exit_.load(std::memory_order_acquire)) break;
  }
}

void TorqueThread::park() {
  if (!thread_.joinable()) return;
  park_request_.store(true, std::memory_order_release);
  parked_.wait(false, std::memory_order_acquire);
}

void TorqueThread::unpark() {
  park_request_.store(false, std::memory_order_release);
  park_request_.notify_all();
}

void TorqueThread::stop() {
  if (!thread_.joinable()) return;
  park();
  exit_.store(true, std::memory_order_release);
  unpark();
  thread_.join();
}

}  // namespace cosmik::daemon
