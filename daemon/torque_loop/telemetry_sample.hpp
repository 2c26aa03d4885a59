#pragma once
// One record per torque-loop cycle, pushed into an SPSC ring for the LCM thread. Mode changes,
// faults and rejected plans appear as event bits and reason codes here: the loop never logs.
#include <array>
#include <cstdint>
#include <type_traits>

#include "daemon/torque_loop/loop_mode.hpp"
#include "drivers/arm/arm_io.hpp"
#include "rt/spsc_ring.hpp"

namespace cosmik::daemon {

/// Monotonic counters since construction.
struct LoopCounters {
  std::uint64_t cycles = 0;
  std::uint64_t stale_plans = 0;        ///< plans that ran out (or exceeded max_plan_age) while followed
  std::uint64_t heartbeat_losses = 0;   ///< times the planner heartbeat went stale while tracking
  std::uint64_t rejected_plans = 0;     ///< plans refused by validation (see last_reject_reason)
  std::uint64_t retimed_plans = 0;      ///< plans followed from their start (TorqueLoopConfig::max_retime)
  std::uint64_t clamps = 0;             ///< command entries clamped to a position/velocity/torque limit
  std::uint64_t missed_replies = 0;     ///< joint replies that did not arrive, summed over joints
  std::uint64_t failed_exchanges = 0;   ///< ArmIo::exchange returned false
  std::uint64_t faults = 0;
  std::uint64_t contacts = 0;           ///< contacts the momentum observer detected
  std::uint64_t scaled_cycles = 0;      ///< cycles in which speed and separation monitoring slowed the reference
};

/// What the safety layer saw in one cycle (daemon/torque_loop/speed_separation.hpp,
/// contact_detector.hpp).
struct SafetySample {
  /// Smallest surface distance between the robot's capsules at the measured q and the newest
  /// human capsules, less how far the person can have moved since their capture (age x v_h);
  /// +inf when nobody is seen. [m]
  double separation_m = 0.0;
  /// ISO/TS 15066 protective separation S_p at this cycle's approach speed. [m]
  double protective_separation_m = 0.0;
  /// Measured speed of the closest robot point towards the person (negative: moving away). [m/s]
  double approach_speed_m_s = 0.0;
  /// Time scaling of the followed plan: 1 at planned speed, 0 at a standstill (category-2 stop).
  double speed_scale = 1.0;
  /// Largest speed of a robot point within collaborative_distance_m of a person, measured. [m/s]
  double near_person_speed_m_s = 0.0;
  /// Momentum-observer estimate of the external joint torque. [N m]
  std::array<double, arm::kMaxJoints> external_torque_Nm{};
  std::int8_t contact_joint = -1;   ///< joint whose threshold the estimate crossed, latched until cleared (-1: none)
  double contact_torque_Nm = 0.0;   ///< that joint's estimate at detection. [N m]
};

struct TelemetrySample {
  std::int64_t t_ns = 0;          ///< cycle time, CLOCK_MONOTONIC. [ns]
  LoopMode mode = LoopMode::kHold;
  FaultReason fault_reason = FaultReason::kNone;  ///< latched until the fault is cleared
  std::int8_t fault_joint = -1;   ///< joint that caused the fault, -1 = not joint specific
  PlanRejectReason last_reject_reason = PlanRejectReason::kNone;
  std::uint32_t events = kEventNone;  ///< LoopEvent bits of this cycle
  int dof = 0;
  /// A complete feedback has been seen: every joint of q, v, tau was measured. Before it, a joint
  /// never heard reads 0, which is no measurement and must not be published as one.
  bool pose_known = false;
  std::array<double, arm::kMaxJoints> q_rad{};            ///< measured. [rad]
  std::array<double, arm::kMaxJoints> v_rad_s{};          ///< measured. [rad/s]
  std::array<double, arm::kMaxJoints> tau_measured_Nm{};  ///< measured. [N m]
  /// Joint torque commanded: host PD: the torque sent; motor PD: tau_ff plus the motor's PD
  /// evaluated at this cycle's feedback. [N m]
  std::array<double, arm::kMaxJoints> tau_cmd_Nm{};
  std::array<double, arm::kMaxJoints> q_ref_rad{};        ///< reference after limits. [rad]
  std::array<double, arm::kMaxJoints> v_ref_rad_s{};      ///< [rad/s]
  std::array<double, arm::kMaxJoints> a_ref_rad_s2{};     ///< [rad/s^2]
  std::uint64_t plan_sequence = 0;  ///< plan followed in this cycle (0 = none)
  double plan_age_s = 0.0;          ///< planned time - plan.t_start_ns of that plan. [s]
  SafetySample safety;
  LoopCounters counters;
};

static_assert(std::is_trivially_copyable_v<TelemetrySample>, "TelemetrySample crosses threads through wait-free copies");

/// 2 s of 1 kHz telemetry; the consumer drains it at LCM rate.
inline constexpr std::size_t kTelemetryRingCapacity = 2048;
using TelemetryRing = rt::SpscRing<TelemetrySample, kTelemetryRingCapacity>;

}  // namespace cosmik::daemon
