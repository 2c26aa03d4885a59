#include "daemon/supervisor/planner_thread.hpp"

#include <chrono>

#include "daemon/supervisor/thread_start.hpp"

namespace cosmik::daemon {
namespace {

rt::PeriodicLoopConfig plannerPeriod(const DaemonConfig& config) {
  rt::PeriodicLoopConfig c;
  c.period = std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::duration<double>(config.planner.dt_s));
  c.overrun_policy = rt::OverrunPolicy::kSkip;  // a late step plans from the newest state, never a backlog
  c.histogram_bins_us = 200'000;
  return c;
}

}  // namespace

PlannerThread::PlannerThread(const DaemonConfig& config, PlannerPorts ports, rt::RealtimePolicy policy)
    : config_(config), ports_(ports), policy_(policy), periodic_(plannerPeriod(config)) {}

PlannerThread::~PlannerThread() { stop(); }

rt::SetupWarnings PlannerThread::start() {
  return startAndAwaitSetup(thread_, ready_, [this] { body(); });
}

void PlannerThread::body() {
  try {
    rt::ThreadConfig tc;
    tc.name = "cosmik-planner";
    tc.fifo_priority = config_.planner_thread.fifo_priority;
    tc.cpu_affinity = config_.planner_thread.cpus;
    rt::SetupWarnings warnings = rt::configureCurrentThread(tc, policy_);
    loop_ = std::make_unique<PlannerLoop>(config_, ports_);
    running_.store(loop_.get(), std::memory_order_release);
    ready_.set_value(std::move(warnings));
  } catch (...) {
    ready_.set_exception(std::current_exception());
    return;
  }
  try {
    periodic_.run([this](const rt::CycleInfo&) { loop_->iterate(rt::MonotonicClock::now().time_since_epoch().count()); });
  } catch (const std::exception& e) {
    failure_ = e.what();
    crashed_.store(true, std::memory_order_release);
  } catch (...) {
    failure_ = "unknown exception";
    crashed_.store(true, std::memory_order_release);
  }
}

void PlannerThread::stop() {
  periodic_.requestStop();
  if (thread_.joinable()) thread_.join();
}

void PlannerThread::requestPause() noexcept {
  if (PlannerLoop* l = running_.load(std::memory_order_acquire)) l->requestPause();
}
void PlannerThread::requestResume() noexcept {
  if (PlannerLoop* l = running_.load(std::memory_order_acquire)) l->requestResume();
}
void PlannerThread::requestAbandon() noexcept {
  if (PlannerLoop* l = running_.load(std::memory_order_acquire)) l->requestAbandon();
}

std::string PlannerThread::failure() const { return crashed() ? failure_ : std::string(); }

}  // namespace cosmik::daemon
