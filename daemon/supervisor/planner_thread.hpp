#pragma once
// The planner thread: sets its own scheduling (below the torque thread), builds the PlannerLoop
// there so the MPPI worker threads inherit that scheduling, and iterates it every planning
// period. An exception ends the thread with the reason kept for the supervisor; the torque loop
// notices the silent heartbeat and brings the arm to rest by itself.
#include <atomic>
#include <future>
#include <memory>
#include <string>
#include <thread>

#include "daemon/config/daemon_config.hpp"
#include "daemon/planner_loop/planner_loop.hpp"
#include "rt/periodic_loop.hpp"
#include "rt/thread_setup.hpp"

namespace cosmik::daemon {

class PlannerThread {
 public:
  PlannerThread(const DaemonConfig& config, PlannerPorts ports, rt::RealtimePolicy policy);
  ~PlannerThread();
  PlannerThread(const PlannerThread&) = delete;
  PlannerThread& operator=(const PlannerThread&) = delete;

  /// Starts the thread; returns once the planner is built, with the setup warnings. Rethrows a
  /// setup or construction failure.
  rt::SetupWarnings start();
  void stop();

  /// Commands for the running planner (no effect before start()).
  void requestPause() noexcept;
  void requestResume() noexcept;
  void requestAbandon() noexcept;

  /// True once the thread has ended without being asked to (an exception); then failure() says why.
  [[nodiscard]] bool crashed() const noexcept { return crashed_.load(std::memory_order_acquire); }
  [[nodiscard]] std::string failure() const;
  /// Planning-step statistics of the periodic loop (missed periods).
  [[nodiscard]] const rt::PeriodicLoop& periodic() const { return periodic_; }

 private:
  void body();

  const DaemonConfig& config_;
  PlannerPorts ports_;
  rt::RealtimePolicy policy_;
  rt::PeriodicLoop periodic_;
  std::unique_ptr<PlannerLoop> loop_;
  std::atomic<PlannerLoop*> running_{nullptr};
  std::atomic<bool> crashed_{false};
  std::string failure_;  ///< written before crashed_ is set
  std::promise<rt::SetupWarnings> ready_;
  std::thread thread_;
};

}  // namespace cosmik::daemon
