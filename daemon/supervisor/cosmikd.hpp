#pragma once
// The composition of cosmikd and its main thread: builds every part from the config, enables
// the motors, starts the torque, planner and LCM threads, carries out operator commands,
// supervises the loops (watchdog only while both beat), and shuts down with a controlled stop.
#include <atomic>
#include <chrono>
#include <cstdint>
#include <memory>

#include "daemon/config/daemon_config.hpp"
#include "daemon/lcm_io/lcm_bridge.hpp"
#include "daemon/lcm_io/operator_command.hpp"
#include "daemon/planner_loop/plan_report.hpp"
#include "daemon/planner_loop/rollout_sample.hpp"
#include "daemon/supervisor/last_pose_keeper.hpp"
#include "daemon/supervisor/planner_thread.hpp"
#include "daemon/supervisor/pose_tap.hpp"
#include "daemon/supervisor/torque_thread.hpp"
#include "daemon/torque_loop/torque_loop.hpp"
#include "drivers/arm/arm_driver.hpp"

namespace cosmik::daemon {

/// Process exit codes.
enum ExitCode : int {
  kExitOk = 0,            ///< SIGTERM/SIGINT: controlled stop, motors disabled
  kExitStartupFailed = 1, ///< motors, bus, LCM or real-time setup failed; nothing moved
  kExitBadConfig = 2,     ///< the configuration was refused
  kExitPlannerFailed = 3, ///< the planner thread ended: controlled stop, motors disabled (systemd restarts)
};

class Cosmikd {
 public:
  explicit Cosmikd(DaemonConfig config);
  ~Cosmikd();

  /// Runs until SIGTERM/SIGINT (blocked in every thread and taken by this one) or until the
  /// planner thread ends. Returns the exit code.
  int run();

 private:
  int startUp();
  /// One supervision tick; returns false when the daemon must stop (the planner thread ended).
  [[nodiscard]] bool supervise(std::chrono::steady_clock::time_point now);
  void handle(const OperatorRequest& request);
  /// Puts the pose tap between the driver and the torque loop and gives the loop the last known
  /// pose to check the start pose against. Throws when the file is refused.
  void setUpLastPose();
  void enableMotors();
  void disableMotors(const char* why);
  void shutDown();

  DaemonConfig config_;
  rt::RealtimePolicy rt_policy_;
  std::unique_ptr<arm::ArmDriver> driver_;
  std::unique_ptr<PoseTap> pose_tap_;  ///< the driver as the torque loop sees it, for last_pose_
  std::unique_ptr<LastPoseKeeper> last_pose_;

  // Cross-thread buffers (large: on the heap, created before any thread).
  std::unique_ptr<PlannerLink> planner_link_;
  std::unique_ptr<HumanFeed> humans_;
  std::unique_ptr<rt::TripleBuffer<SceneFrame>> scenes_;
  std::unique_ptr<rt::TripleBuffer<GoalFrame>> goals_;
  std::unique_ptr<rt::TripleBuffer<PlanReport>> reports_;
  std::unique_ptr<rt::TripleBuffer<RolloutSample>> rollouts_;
  std::unique_ptr<TelemetryRing> telemetry_;
  std::unique_ptr<OperatorQueue> commands_;
  std::atomic<DaemonPhase> phase_{DaemonPhase::kStarting};

  std::unique_ptr<rt::PeriodicLoop> torque_periodic_;
  std::unique_ptr<TorqueLoop> loop_;
  std::unique_ptr<TorqueThread> torque_thread_;
  std::unique_ptr<PlannerThread> planner_thread_;
  std::unique_ptr<LcmBridge> lcm_;
  std::thread lcm_thread_;

  bool motors_enabled_ = false;
  bool ready_notified_ = false;
  std::uint64_t last_cycles_ = 0;
  std::chrono::steady_clock::time_point last_watchdog_{};
};

}  // namespace cosmik::daemon
