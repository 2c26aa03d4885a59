#pragma once
// One cycle of the 1 kHz torque thread: exchange with the arm, publish the measured state, take
// the planner's newest command and the newest human capsules, follow the plan (or the brake plan
// of a stop) at the pace speed and separation monitoring allows, apply limits and safety
// reactions, close the PD law, build the next command, push telemetry. Modes and reactions
// follow DESIGN §5; see TorqueLoop::cycle for the order.
#include <array>
#include <atomic>
#include <cstdint>

#include <Eigen/Core>

#include "daemon/inputs/input_frames.hpp"
#include "daemon/torque_loop/loop_mode.hpp"
#include "daemon/torque_loop/planner_link.hpp"
#include "daemon/torque_loop/speed_separation.hpp"
#include "daemon/torque_loop/telemetry_sample.hpp"
#include "daemon/torque_loop/torque_loop_config.hpp"
#include "drivers/arm/arm_io.hpp"
#include "planner/control/plan.hpp"
#include "planner/control/plan_follower.hpp"
#include "planner/model/dynamics.hpp"
#include "planner/model/robot_description.hpp"
#include "rt/monotonic_clock.hpp"
#include "rt/triple_buffer.hpp"

namespace cosmik::daemon {

/// Everything the loop reads from and writes to other threads. All are owned by the caller and
/// must outlive the loop; the loop reads the planner's commands and heartbeat and the human
/// capsules, and writes the link's states and `telemetry`.
struct TorqueLoopPorts {
  arm::ArmIo& io;
  PlannerLink& planner;
  rt::TripleBuffer<HumanFrame>& humans;  ///< HumanFeed::to_torque_loop
  TelemetryRing& telemetry;
};

class TorqueLoop {
 public:
  /// Sizes everything the cycle touches. Throws std::invalid_argument when the model and the arm
  /// disagree on dof, dof exceeds arm::kMaxJoints, a limit (v_max, a_max, tau_max) is not > 0, or
  /// the config is inconsistent (period <= 0, negative margins, missed_reply_limit == 0, a bad
  /// speed_separation term).
  TorqueLoop(const model::RobotDescription& robot, const control::FollowerGains& gains,
             const TorqueLoopConfig& config, TorqueLoopPorts ports);

  TorqueLoop(const TorqueLoop&) = delete;
  TorqueLoop& operator=(const TorqueLoop&) = delete;

  /// One cycle at `t_ns` (CLOCK_MONOTONIC; the cycle's scheduled release). Torque thread only.
  /// No allocation, locks, logging or exceptions.
  ///
  /// Order: exchange → compute. The cycle opens by sending the command computed in the previous
  /// cycle and collecting the replies to it, so the bus traffic leaves at a fixed offset from the
  /// release (jitter = wake-up latency only, independent of compute time); the feedback of those
  /// replies is the state this cycle computes the next command from. The very first exchange
  /// sends a zero command (kp = kd = tau = 0) to read the arm's position.
  void cycle(std::int64_t t_ns) noexcept;

  // ---- requests from other threads (one atomic store each; acted on at the next cycle) -----

  /// Stop (if moving), hold until the measured arm is at rest (rest_speed_rad_s, at most
  /// disable_settle_timeout), then disable. For DISABLE and SIGTERM.
  void requestDisableFromNonRT() noexcept { disable_request_.store(true, std::memory_order_release); }
  /// Leaves kDisabled (after a fault or a disable) into kHold at the measured position and clears
  /// the latched fault. Call after re-enabling the motors.
  void requestHoldFromNonRT() noexcept { hold_request_.store(true, std::memory_order_release); }
  /// Clears a latched contact (operator RESUME): the loop holds where the arm is and takes plans
  /// again.
  void requestClearContactFromNonRT() noexcept { clear_contact_request_.store(true, std::memory_order_release); }

  // ---- observation --------------------------------------------------------------------------

  /// Mode as of the last completed cycle. Any thread.
  [[nodiscard]] LoopMode modeFromAnyThread() const noexcept { return mode_mirror_.load(std::memory_order_acquire); }
  /// Latched fault reason and joint (-1: not joint specific) as of the last completed cycle. Any thread.
  [[nodiscard]] FaultReason faultReasonFromAnyThread() const noexcept { return fault_mirror_.load(std::memory_order_acquire); }
  [[nodiscard]] int faultJointFromAnyThread() const noexcept { return fault_joint_mirror_.load(std::memory_order_acquire); }
  /// Cycles completed. Any thread (the torque thread's heartbeat for the watchdog).
  [[nodiscard]] std::uint64_t cyclesFromAnyThread() const noexcept { return cycles_mirror_.load(std::memory_order_acquire); }
  /// The record of the last cycle. Torque thread (or after it has stopped).
  [[nodiscard]] const TelemetrySample& lastSample() const noexcept { return sample_; }
  /// The command the next exchange will send. Torque thread (or after it has stopped).
  [[nodiscard]] const arm::JointCommand& pendingCommand() const noexcept { return command_; }
  [[nodiscard]] const TorqueLoopConfig& config() const noexcept { return config_; }

 private:
  // The named steps of cycle(), in order.
  void exchangeAndReadFeedback(std::int64_t t_ns) noexcept;
  /// Planned time moves on by the time since the last cycle, at the last pace while tracking.
  void advancePlanClock() noexcept;
  void publishState() noexcept;
  void readPlannerCommand() noexcept;
  void readHumans() noexcept;
  void checkFaults() noexcept;
  void checkStaleness() noexcept;
  /// The momentum observer; on a contact, the configured reaction, latched until cleared.
  void detectContact() noexcept;
  void updateMode() noexcept;
  void computeReference() noexcept;
  /// Speed and separation monitoring: the scale this cycle follows the plan at, and the reading.
  void monitorSeparation() noexcept;
  /// Scales the followed plan's reference (path velocity v*, acceleration a*) to the pace `s`:
  /// v = s v*, a = s^2 a* + ds/dt v*.
  void scaleReference() noexcept;
  void limitReference() noexcept;
  void closeLaw() noexcept;
  void buildCommand() noexcept;
  void pushTelemetry() noexcept;

  // Used by the steps.
  [[nodiscard]] PlanRejectReason validatePlan(const control::Plan& plan) const noexcept;
  /// Past its horizon, or older than max_plan_age, on the planned-time clock.
  [[nodiscard]] bool planStale(const control::Plan& plan) const noexcept;
  [[nodiscard]] bool heartbeatFresh() const noexcept;
  /// Every measured joint speed at most rest_speed_rad_s.
  [[nodiscard]] bool armAtRest() const noexcept;
  /// Held at rest, the plan starts at rest (|v0| <= rest_speed_rad_s) within max_plan_deviation_rad
  /// of the measured q, is at most max_retime old and not stale: it may be followed from its start.
  [[nodiscard]] bool retimable(const control::Plan& plan) const noexcept;
  /// The plan's reference now is within max_plan_deviation_rad of the measured q.
  [[nodiscard]] bool nearState(const control::Plan& plan) const noexcept;
  void setMode(LoopMode mode) noexcept;
  void enterHold(const Eigen::VectorXd& q_hold_rad) noexcept;
  /// Follows the brake plan (control::brakePlan) from the reference being followed now.
  void enterStopping() noexcept;
  void enterFault(FaultReason reason, int joint) noexcept;
  void buildDampingCommand() noexcept;
  void buildZeroCommand() noexcept;

  const model::RobotModel& model_;
  SpeedSeparationMonitor separation_;
  const int n_;
  TorqueLoopConfig config_;
  arm::ArmIo& io_;
  PlannerLink& planner_;
  rt::TripleBuffer<HumanFrame>& humans_;
  TelemetryRing& telemetry_;
  control::PlanFollower follower_;
  control::FollowerGains gains_;
  ContactDetector contact_;
  FeedbackPlausibility plausibility_;  ///< built after the limits (a_max_) are copied
  model::RneaWorkspace ws_;

  // Per-joint limits copied out of the model (the cycle touches only fixed arrays).
  std::array<double, arm::kMaxJoints> q_min_{}, q_max_{}, v_max_{}, a_max_{}, tau_max_{};
  std::array<double, arm::kMaxJoints> stop_a_max_{};  ///< stop_accel_fraction * a_max. [rad/s^2]

  // This cycle.
  std::int64_t t_ns_ = 0;
  std::uint32_t events_ = kEventNone;
  arm::JointFeedback feedback_{};
  arm::BusHealth health_{};
  bool exchange_ok_ = false;
  bool feedback_valid_ = false;   ///< every joint fresh and finite
  bool have_feedback_ = false;    ///< at least one complete, finite feedback seen
  std::array<bool, arm::kMaxJoints> joint_lost_{};   ///< no usable reply this cycle
  std::array<std::uint32_t, arm::kMaxJoints> missed_in_row_{};
  std::uint32_t failed_exchanges_in_row_ = 0;
  Eigen::VectorXd q_;        ///< last finite measured position per joint. [rad]
  Eigen::VectorXd v_;        ///< last finite measured velocity per joint. [rad/s]
  Eigen::VectorXd tau_meas_; ///< [N m]

  // Mode state.
  LoopMode mode_ = LoopMode::kHold;
  bool hold_latched_ = false;     ///< hold_q_ holds a position (false until the first complete feedback)
  Eigen::VectorXd hold_q_;        ///< [rad]
  control::Plan stop_plan_{};     ///< the brake plan kStopping follows
  std::int64_t stop_rest_at_ns_ = 0;  ///< when it has every joint at rest, in planned time. [ns]
  std::int64_t fault_start_ns_ = 0;
  std::int64_t hold_since_ns_ = 0;  ///< when the current kHold began
  FaultReason fault_reason_ = FaultReason::kNone;
  int fault_joint_ = -1;
  bool disable_pending_ = false;

  // Contact.
  bool observing_ = false;        ///< the observer runs
  std::int64_t driving_since_ns_ = -1;  ///< the loop has driven the arm since (-1: it does not)
  std::int64_t observed_at_ns_ = 0;     ///< the cycle the observer last saw
  bool contact_latched_ = false;  ///< a contact was detected and not cleared: no plan is followed
  int contact_joint_ = -1;
  double contact_torque_Nm_ = 0.0;

  // Plans.
  control::Plan plan_{};          ///< the accepted plan (valid when plan_accepted_)
  /// Planned time: the instant of the plans the loop follows. It runs with CLOCK_MONOTONIC but
  /// at speed_scale_ while tracking, so a plan's path stays the planned one while its timing
  /// stretches; it lags CLOCK_MONOTONIC by the time slowed down. Plans, the brake plan and
  /// their staleness live on it; the planner plans from it (RobotStateSample::plan_clock_ns). [ns]
  std::int64_t plan_clock_ns_ = 0;
  std::int64_t clock_wall_ns_ = 0;  ///< the cycle plan_clock_ns_ was last advanced in. [ns]
  double speed_scale_ = 1.0;        ///< the pace, in [0, 1]
  double speed_scale_rate_ = 0.0;   ///< its change this cycle. [1/s]
  bool plan_accepted_ = false;
  std::uint64_t last_seen_sequence_ = 0;
  std::uint64_t stopped_on_sequence_ = 0;  ///< resume only with a newer plan (a stop's number included)
  PlanRejectReason last_reject_ = PlanRejectReason::kNone;

  // Reference and command.
  Eigen::VectorXd q_ref_, v_ref_, a_ref_, tau_ff_, tau_;
  Eigen::VectorXd v_path_;  ///< the followed plan's velocity at pace 1 (zero when none). [rad/s]
  bool reference_scaled_ = false;  ///< the reference differs from the plan's (its feed-forward is recomputed)
  bool reference_active_ = false;  ///< mode produced a reference this cycle
  bool reference_clamped_ = false;
  arm::JointCommand command_{};

  LoopCounters counters_{};
  TelemetrySample sample_{};

  std::atomic<bool> disable_request_{false};
  std::atomic<bool> hold_request_{false};
  std::atomic<bool> clear_contact_request_{false};
  std::atomic<LoopMode> mode_mirror_{LoopMode::kHold};
  std::atomic<std::uint64_t> cycles_mirror_{0};
  std::atomic<FaultReason> fault_mirror_{FaultReason::kNone};
  std::atomic<int> fault_joint_mirror_{-1};
};

}  // namespace cosmik::daemon
