#pragma once
// Configuration of the torque loop: period, where the PD runs, limit margins, staleness and fault
// thresholds. Defaults suit the Panda at 1 kHz.
#include <chrono>
#include <cstdint>

#include "daemon/torque_loop/contact_detector.hpp"
#include "daemon/torque_loop/feedback_plausibility.hpp"
#include "daemon/torque_loop/speed_separation.hpp"
#include "planner/control/plan_follower.hpp"

namespace cosmik::daemon {

/// Where the position/velocity feedback of the law runs.
enum class PdLocation : std::uint8_t {
  kHost,   ///< the loop computes the full torque; motors get kp = kd = 0, tau_ff = tau
  kMotor,  ///< motors get (q_ref, v_ref, kp, kd, tau_ff = RNEA(q*, v*, a*)) in MIT mode
};

struct TorqueLoopConfig {
  std::chrono::nanoseconds period{std::chrono::milliseconds(1)};
  PdLocation pd_location = PdLocation::kHost;
  /// Which instant of a tracked plan is the reference (stops always follow theirs continuously).
  control::ReferenceTiming reference_timing = control::ReferenceTiming::kContinuous;
  /// Replies are collected until cycle start + reply_budget.
  std::chrono::nanoseconds reply_budget{std::chrono::microseconds(500)};

  // ---- limits -----------------------------------------------------------------------------
  /// The position reference is clamped to [q_min + margin, q_max - margin]. [rad]
  double q_clamp_margin_rad = 0.0;
  /// Fault when a measured position is beyond its limit by more than this. [rad]
  double q_fault_margin_rad = 0.05;
  /// Fault when |v| > (1 + fraction) v_max.
  double v_fault_fraction = 0.2;
  /// Fault when |tau measured| > (1 + fraction) tau_max.
  double tau_fault_fraction = 0.2;
  /// Deceleration of a stop as a fraction of each joint's a_max (leaves room for tracking error).
  double stop_accel_fraction = 0.8;

  // ---- staleness --------------------------------------------------------------------------
  /// A plan is stale once t > t_start + its horizon, or t > t_start + max_plan_age (0 = horizon only).
  std::chrono::nanoseconds max_plan_age{0};
  /// The planner is lost when its last heartbeat is older than this.
  std::chrono::nanoseconds heartbeat_timeout{std::chrono::milliseconds(100)};
  /// A new plan whose reference at adoption is further than this from the measured q is refused. [rad]
  double max_plan_deviation_rad = 0.1;
  /// A plan that starts from rest where the arm holds, at most this old, is followed from its start
  /// rather than from its age: no step in the reference. Its stages then run up to this much later
  /// than planned, and the person may have moved on by as much. 0: never. Off by default: with a
  /// person by the arm, 50 ms cost clearance in the simulated flood row (see the config's notes).
  std::chrono::nanoseconds max_retime{0};

  // ---- faults -----------------------------------------------------------------------------
  /// Consecutive missed replies of one motor (or failed exchanges) that make a fault. The only
  /// silence threshold: the driver reports misses (JointFeedback::consecutive_missed) and faults
  /// only on what a motor itself reports. 5 at 1 kHz: meanwhile the motor applies its last
  /// command, and 5 ms of that move a joint by at most v_max * 5 ms (13 mrad at the Panda's
  /// 2.6 rad/s) before the damping stop; and with independent frame loss p per direction a
  /// healthy motor misses 5 in a row with probability ~(2p)^5 per cycle: at p = 1 % once in
  /// ~90 h per motor, where a limit of 3 would fault once in ~2 min.
  std::uint32_t missed_reply_limit = 5;
  /// A disable waits in kHold until every measured joint speed is below this ... [rad/s]
  double rest_speed_rad_s = 0.05;
  /// ... or this long after the hold began.
  std::chrono::nanoseconds disable_settle_timeout{std::chrono::milliseconds(500)};
  /// Duration of the damping stop before the loop disables.
  std::chrono::nanoseconds fault_damping_time{std::chrono::milliseconds(300)};

  // ---- the safety layer (README.md, "Safety layer") ------------------------------------------
  SpeedSeparationConfig speed_separation;
  ContactDetectorConfig contact;
  PlausibilityConfig plausibility;
};

}  // namespace cosmik::daemon
