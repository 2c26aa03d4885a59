#include "daemon/supervisor/cosmikd.hpp"

#include <signal.h>
#include <time.h>

#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "daemon/log/log.hpp"
#include "daemon/supervisor/systemd_notify.hpp"

namespace cosmik::daemon {
namespace {

using Clock = std::chrono::steady_clock;
using std::chrono::milliseconds;

/// Longest the controlled stop on shutdown may take before the motors are disabled anyway.
constexpr milliseconds kShutdownStopTimeout{3000};
/// Supervision tick of the main thread.
constexpr milliseconds kTick{10};

sigset_t terminationSignals() {
  sigset_t s;
  sigemptyset(&s);
  sigaddset(&s, SIGTERM);
  sigaddset(&s, SIGINT);
  return s;
}

void logWarnings(const char* tag, const rt::SetupWarnings& warnings) {
  for (const std::string& w : warnings) logWarning(tag, "%s", w.c_str());
}

}  // namespace

Cosmikd::Cosmikd(DaemonConfig config)
    : config_(std::move(config)), rt_policy_(config_.require_rt ? rt::RealtimePolicy::kEnforce : rt::RealtimePolicy::kIgnore) {}

Cosmikd::~Cosmikd() {
  if (torque_thread_) torque_thread_->stop();
  if (planner_thread_) planner_thread_->stop();
  if (lcm_) lcm_->requestStop();
  if (lcm_thread_.joinable()) lcm_thread_.join();
}

int Cosmikd::run() {
  // Every thread created from here on inherits the mask; only this thread takes the signals.
  const sigset_t signals = terminationSignals();
  pthread_sigmask(SIG_BLOCK, &signals, nullptr);
  if (const int code = startUp(); code != kExitOk) return code;

  const timespec tick{0, std::chrono::nanoseconds(kTick).count()};
  for (;;) {
    siginfo_t info{};
    const int sig = sigtimedwait(&signals, &info, &tick);
    if (sig == SIGTERM || sig == SIGINT) {
      logInfo("main", "%s received: controlled stop, then disabling the motors", sig == SIGTERM ? "SIGTERM" : "SIGINT");
      break;
    }
    OperatorRequest request;
    while (commands_->tryPop(request)) handle(request);
    if (!supervise(Clock::now())) {
      shutDown();
      return kExitPlannerFailed;
    }
  }
  shutDown();
  return kExitOk;
}

int Cosmikd::startUp() {
  const int dof = config_.robot.model.dof();
  logInfo("main", "config %s: robot %s (%d joints), %zu bus(es), torque loop %.0f Hz (FIFO %d), planner %.0f Hz, K=%d (down to %d to keep a step within %.1f ms) T=%d",
          config_.source_path.c_str(), config_.robot_yaml.c_str(), dof, config_.arm.buses.size(),
          1.0 / std::chrono::duration<double>(config_.torque_loop.period).count(), config_.torque_thread.fifo_priority,
          1.0 / config_.planner.dt_s, config_.planner.samples, config_.sample_budget.min_samples,
          1e3 * config_.sample_budget.step_fraction * config_.planner.dt_s, config_.planner.horizon);
  try {
    logWarnings("rt", rt::lockProcessMemory(rt_policy_));
    if (!rt::realtimeSchedulingPermitted()) {
      if (config_.require_rt) throw std::runtime_error("SCHED_FIFO not permitted (needs CAP_SYS_NICE or RLIMIT_RTPRIO) and require_rt is set");
      logWarning("rt", "SCHED_FIFO not permitted: the torque loop runs without real-time priority (set require_rt to make this fatal)");
    }
    // Before the motors: a daemon that could not be commanded must not take the arm.
    const lcmtypes::OperatorKey operator_key = lcmtypes::loadOperatorKey(config_.operator_channel.key_file, /*require_private=*/true);
    driver_ = arm::makeArmDriver(config_.arm);
    for (const std::string& w : driver_->warnings()) logWarning("arm", "%s", w.c_str());
    setUpLastPose();

    planner_link_ = std::make_unique<PlannerLink>();
    humans_ = std::make_unique<HumanFeed>();
    scenes_ = std::make_unique<rt::TripleBuffer<SceneFrame>>();
    goals_ = std::make_unique<rt::TripleBuffer<GoalFrame>>();
    reports_ = std::make_unique<rt::TripleBuffer<PlanReport>>();
    rollouts_ = std::make_unique<rt::TripleBuffer<RolloutSample>>();
    telemetry_ = std::make_unique<TelemetryRing>();
    commands_ = std::make_unique<OperatorQueue>();

    rt::PeriodicLoopConfig pc;
    pc.period = config_.torque_loop.period;
    pc.overrun_policy = rt::OverrunPolicy::kSkip;
    torque_periodic_ = std::make_unique<rt::PeriodicLoop>(pc);
    loop_ = std::make_unique<TorqueLoop>(config_.robot, config_.gains, config_.torque_loop,
                                         TorqueLoopPorts{*pose_tap_, *planner_link_, humans_->to_torque_loop, *telemetry_});
    lcm_ = std::make_unique<LcmBridge>(config_,
                                       LcmBridgePorts{*humans_, *scenes_, *goals_, *commands_, *telemetry_, *reports_,
                                                      *rollouts_, *torque_periodic_, *driver_, phase_},
                                       operator_key);
    lcm_thread_ = std::thread([this] {
      rt::ThreadConfig tc;
      tc.name = "cosmik-lcm";
      static_cast<void>(rt::configureCurrentThread(tc, rt::RealtimePolicy::kIgnore));
      lcm_->run();
    });
    planner_thread_ = std::make_unique<PlannerThread>(
        config_, PlannerPorts{*planner_link_, humans_->to_planner, *scenes_, *goals_, *reports_, rollouts_.get()}, rt_policy_);
    logWarnings("planner", planner_thread_->start());
  } catch (const std::exception& e) {
    logError("main", "start-up failed: %s", e.what());
    return kExitStartupFailed;
  }

  // The torque thread is set up first and waits parked: the motors' communication timeout runs
  // from their enable, so the first cycle must follow it at once (arm_io.hpp).
  torque_thread_ = std::make_unique<TorqueThread>(*loop_, *torque_periodic_, config_.torque_thread, rt_policy_);
  try {
    logWarnings("torque", torque_thread_->startParked());
  } catch (const std::exception& e) {
    logError("torque", "torque thread setup failed: %s", e.what());
    return kExitStartupFailed;
  }
  std::string refused;
  if (config_.enable_on_start) {
    if (!driver_->enableAll(config_.enable_timeout)) {
      refused = driver_->lastError();
    } else {
      const arm::JointFeedback& fb = driver_->latest();
      for (int j = 0; j < dof && refused.empty(); ++j) {
        const model::JointLimits& l = config_.robot.model.joints[static_cast<std::size_t>(j)].limits;
        const double q = fb.q_rad[static_cast<std::size_t>(j)];
        const double m = config_.torque_loop.q_fault_margin_rad;
        if (!std::isfinite(q) || q < l.q_min_rad - m || q > l.q_max_rad + m)
          refused = "joint " + std::to_string(j + 1) + " (" + config_.robot.model.joints[static_cast<std::size_t>(j)].name +
                    ") at " + std::to_string(q) + " rad is outside its limits [" + std::to_string(l.q_min_rad) + ", " +
                    std::to_string(l.q_max_rad) + "]: not starting";
      }
      if (refused.empty()) {
        torque_thread_->unpark();
        motors_enabled_ = true;
      }
    }
    if (!refused.empty()) {
      driver_->disableAll();
      logError("arm", "%s", refused.c_str());
      return kExitStartupFailed;
    }
    logInfo("arm", "all %d motors enabled", dof);
  } else {
    loop_->requestDisableFromNonRT();  // hold nothing until ENABLE
    torque_thread_->unpark();
  }
  return kExitOk;
}

bool Cosmikd::supervise(Clock::time_point now) {
  const std::uint64_t cycles = loop_->cyclesFromAnyThread();
  const LoopMode mode = loop_->modeFromAnyThread();
  const bool torque_alive = cycles != last_cycles_;
  last_cycles_ = cycles;
  const std::int64_t beat = planner_link_->heartbeat.lastBeatNs();
  const bool planner_alive =
      beat != PlannerHeartbeat::kNever &&
      rt::MonotonicClock::now().time_since_epoch().count() - beat <= std::chrono::nanoseconds(config_.torque_loop.heartbeat_timeout).count();

  // Without a planner the arm can only stand still: end with the controlled stop of shutDown()
  // and a failure exit, which makes systemd restart the service with the motors disabled rather
  // than starve its watchdog while holding.
  if (planner_thread_->crashed()) {
    logError("planner", "planner thread ended: %s; controlled stop, then exit %d", planner_thread_->failure().c_str(),
             static_cast<int>(kExitPlannerFailed));
    return false;
  }
  // Faults and disable requests end in kDisabled: then the motors are switched off for real.
  if (mode == LoopMode::kDisabled && motors_enabled_) {
    const FaultReason reason = loop_->faultReasonFromAnyThread();
    const int joint = loop_->faultJointFromAnyThread();
    std::string why = reason == FaultReason::kNone ? std::string("disable requested") : std::string("fault: ") + toString(reason);
    if (joint >= 0 && joint < config_.robot.model.dof())
      why += " on joint " + std::to_string(joint + 1) + " (" + config_.robot.model.joints[static_cast<std::size_t>(joint)].name + ")";
    disableMotors(why.c_str());
    if (reason == FaultReason::kStartPoseMismatch)
      logWarning("arm", "the arm did not start where it was left (%s): check the arm and its encoders; ENABLE goes on from where it is",
                 config_.torque_loop.plausibility.last_pose_file.c_str());
  }

  last_pose_->keepFromMain(now, loop_->faultReasonFromAnyThread() == FaultReason::kStartPoseMismatch);

  if (!ready_notified_ && torque_alive && planner_alive && cycles > 10) {
    ready_notified_ = true;
    phase_.store(DaemonPhase::kRunning, std::memory_order_release);
    notifyReady(std::string("running, motors ") + (motors_enabled_ ? "enabled" : "disabled"));
    logInfo("main", "ready: torque loop and planner running");
  }
  // The watchdog is fed only while both loops beat: a stuck loop gets the service restarted.
  if (torque_alive && planner_alive) {
    if (now - last_watchdog_ >= milliseconds(250)) {
      notifyWatchdog();
      last_watchdog_ = now;
    }
  } else if (ready_notified_) {
    logRateLimited(LogLevel::kError, "watchdog", "%s not beating: watchdog not fed", torque_alive ? "planner" : "torque loop");
  }
  return true;
}

void Cosmikd::handle(const OperatorRequest& r) {
  logInfo("command", "%s #%lld from '%s'", toString(r.command), static_cast<long long>(r.counter), r.client.data());
  switch (r.command) {
    case OperatorCommand::kEnable: enableMotors(); break;
    case OperatorCommand::kDisable:
      planner_thread_->requestAbandon();
      if (!config_.arm.brakes) {  // motors off would drop the arm
        logWarning("command", "DISABLE: the arm has no brakes (arm.brakes: false): stopping and holding instead");
        planner_thread_->requestPause();
        break;
      }
      loop_->requestDisableFromNonRT();
      break;
    case OperatorCommand::kHold:
    case OperatorCommand::kStop: planner_thread_->requestPause(); break;
    case OperatorCommand::kResume:
      if (!motors_enabled_) logWarning("command", "RESUME while the motors are disabled: send ENABLE first");
      loop_->requestClearContactFromNonRT();
      planner_thread_->requestResume();
      break;
  }
}

void Cosmikd::setUpLastPose() {
  std::vector<std::string> joints;
  for (const model::Joint& j : config_.robot.model.joints) joints.push_back(j.name);
  PlausibilityConfig& p = config_.torque_loop.plausibility;
  pose_tap_ = std::make_unique<PoseTap>(*driver_);
  last_pose_ = std::make_unique<LastPoseKeeper>(p.last_pose_file, std::move(joints), *pose_tap_);
  p.expected_start_q_rad = last_pose_->load();
  if (p.last_pose_file.empty())
    logInfo("main", "no last_pose_file: the start pose is not checked");
  else if (p.expected_start_q_rad)
    logInfo("main", "the start pose must be within %.3f rad of the last known pose in %s", p.start_pose_tolerance_rad,
            p.last_pose_file.c_str());
  else
    logInfo("main", "no last known pose yet (%s does not exist): the start pose is not checked", p.last_pose_file.c_str());
}

void Cosmikd::enableMotors() {
  if (motors_enabled_) {
    logInfo("arm", "ENABLE: motors already enabled");
    return;
  }
  torque_thread_->park();
  bool ok = driver_->enableAll(config_.enable_timeout);
  if (ok) loop_->requestHoldFromNonRT();
  torque_thread_->unpark();
  // The loop leaves kDisabled at its next complete feedback; until then supervise() would take
  // the old mode for a new fault.
  const auto give_up = Clock::now() + milliseconds(200);
  while (ok && loop_->modeFromAnyThread() == LoopMode::kDisabled && Clock::now() < give_up) std::this_thread::sleep_for(milliseconds(1));
  std::string why = ok ? "" : driver_->lastError();
  if (ok && loop_->modeFromAnyThread() == LoopMode::kDisabled) {
    ok = false;
    why = "the torque loop got no complete feedback within 200 ms";
  }
  if (!ok) {
    logError("arm", "ENABLE failed: %s", why.c_str());
    torque_thread_->park();
    driver_->disableAll();
    torque_thread_->unpark();
    return;
  }
  motors_enabled_ = true;
  logInfo("arm", "motors enabled; holding");
}

void Cosmikd::disableMotors(const char* why) {
  torque_thread_->park();
  driver_->disableAll();
  torque_thread_->unpark();
  motors_enabled_ = false;
  logWarning("arm", "motors disabled: %s", why);
  // The torque loop repeats the disable to those every cycle (ArmDriver::disableAll).
  if (!driver_->lastError().empty()) logError("arm", "%s", driver_->lastError().c_str());
}

void Cosmikd::shutDown() {
  phase_.store(DaemonPhase::kShuttingDown, std::memory_order_release);
  notifyStopping("controlled stop");
  planner_thread_->requestAbandon();
  loop_->requestDisableFromNonRT();
  const auto give_up = Clock::now() + kShutdownStopTimeout;
  while (loop_->modeFromAnyThread() != LoopMode::kDisabled && Clock::now() < give_up) std::this_thread::sleep_for(kTick);
  if (loop_->modeFromAnyThread() != LoopMode::kDisabled)
    logWarning("main", "the arm did not come to rest within %lld ms: disabling the motors anyway",
               static_cast<long long>(kShutdownStopTimeout.count()));
  if (const FaultReason reason = loop_->faultReasonFromAnyThread(); reason != FaultReason::kNone)
    logWarning("main", "fault during the stop: %s (joint %d)", toString(reason), loop_->faultJointFromAnyThread() + 1);
  torque_thread_->stop();
  if (motors_enabled_) {
    driver_->disableAll();
    if (!driver_->lastError().empty()) logError("arm", "%s: their own communication timeout must switch them off", driver_->lastError().c_str());
  }
  motors_enabled_ = false;
  last_pose_->writeFinal(loop_->faultReasonFromAnyThread() == FaultReason::kStartPoseMismatch);
  planner_thread_->stop();
  lcm_->requestStop();
  if (lcm_thread_.joinable()) lcm_thread_.join();
  lcm_->publishFinal();
  logInfo("main", "stopped: motors disabled");
}

}  // namespace cosmik::daemon
