#pragma once
// Modes of the torque loop and the reason codes it reports in telemetry.
#include <cstdint>

namespace cosmik::daemon {

enum class LoopMode : std::uint8_t {
  kHold,      ///< gravity-compensated position hold where the hold began
  kTracking,  ///< following the newest plan
  kStopping,  ///< decelerating to rest within the joint acceleration limits, then kHold
  kFault,     ///< damping stop (gravity - kd v) on the healthy joints, then kDisabled
  kDisabled,  ///< zero command; the daemon disables the motors
};

enum class FaultReason : std::uint8_t {
  kNone,
  kMissedReplies,       ///< a motor missed missed_reply_limit replies in a row
  kBusOff,              ///< the bus reported bus-off
  kMotorFault,          ///< a motor reported an error state
  kNonFiniteFeedback,   ///< NaN or inf in a reply
  kExchangeFailed,      ///< ArmIo::exchange could not be attempted for missed_reply_limit cycles
  kPositionLimit,       ///< measured position beyond its limit by more than the fault margin
  kVelocityLimit,       ///< measured |velocity| above its limit by more than the fault margin
  kTorqueLimit,         ///< measured |torque| above its limit by more than the fault margin
  kNonFiniteCommand,    ///< the computed command was not finite (last-line guard, never expected)
  kSecondMaster,        ///< another master sends this arm's command ids on a bus (fault_joint: whose)
  kEncoderJump,         ///< a position step the measured velocity cannot explain (fault_joint: whose)
  kEncoderFrozen,       ///< a position that stays put while the loop drives the joint (fault_joint: whose)
  kStartPoseMismatch,   ///< the first complete feedback disagrees with the last known pose (fault_joint: whose)
  kContact,             ///< the momentum observer saw an external torque above its threshold (fault_joint: whose)
};

enum class PlanRejectReason : std::uint8_t {
  kNone,
  kWrongDof,        ///< plan.dof differs from the robot's
  kBadTiming,       ///< stages outside [1, kPlanMaxStages], dt not > 0, or non-finite t_start
  kNonFinite,       ///< NaN or inf in the start state or the accelerations
  kOutOfRange,      ///< absurd values: |a| > 10 a_max or |v0| > 2 v_max on some joint
  kFarFromState,    ///< the reference at adoption is further than max_plan_deviation from q
};

/// Bits of TelemetrySample::events: what happened in that cycle.
enum LoopEvent : std::uint32_t {
  kEventNone = 0,
  kEventModeChanged = 1u << 0,
  kEventPlanAdopted = 1u << 1,
  kEventPlanRejected = 1u << 2,
  kEventPlanStale = 1u << 3,
  kEventHeartbeatLost = 1u << 4,
  kEventFault = 1u << 5,
  kEventClamped = 1u << 6,
  kEventMissedReply = 1u << 7,
  kEventContact = 1u << 8,        ///< the contact detector fired this cycle
  kEventSpeedScaled = 1u << 9,    ///< speed and separation monitoring slowed the reference (scale < 1)
};

[[nodiscard]] const char* toString(LoopMode mode) noexcept;
[[nodiscard]] const char* toString(FaultReason reason) noexcept;
[[nodiscard]] const char* toString(PlanRejectReason reason) noexcept;

}  // namespace cosmik::daemon
