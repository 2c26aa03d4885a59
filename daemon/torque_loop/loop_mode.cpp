#include "daemon/torque_loop/loop_mode.hpp"

namespace cosmik::daemon {

const char* toString(LoopMode mode) noexcept {
  switch (mode) {
    case LoopMode::kHold: return "hold";
    case LoopMode::kTracking: return "tracking";
    case LoopMode::kStopping: return "stopping";
    case LoopMode::kFault: return "fault";
    case LoopMode::kDisabled: return "disabled";
  }
  return "unknown";
}

const char* toString(FaultReason reason) noexcept {
  switch (reason) {
    case FaultReason::kNone: return "none";
    case FaultReason::kMissedReplies: return "missed_replies";
    case FaultReason::kBusOff: return "bus_off";
    case FaultReason::kMotorFault: return "motor_fault";
    case FaultReason::kNonFiniteFeedback: return "non_finite_feedback";
    case FaultReason::kExchangeFailed: return "exchange_failed";
    case FaultReason::kPositionLimit: return "position_limit";
    case FaultReason::kVelocityLimit: return "velocity_limit";
    case FaultReason::kTorqueLimit: return "torque_limit";
    case FaultReason::kNonFiniteCommand: return "non_finite_command";
    case FaultReason::kSecondMaster: return "second_master";
    case FaultReason::kEncoderJump: return "encoder_jump";
    case FaultReason::kEncoderFrozen: return "encoder_frozen";
    case FaultReason::kStartPoseMismatch: return "start_pose_mismatch";
    case FaultReason::kContact: return "contact";
  }
  return "unknown";
}

const char* toString(PlanRejectReason reason) noexcept {
  switch (reason) {
    case PlanRejectReason::kNone: return "none";
    case PlanRejectReason::kWrongDof: return "wrong_dof";
    case PlanRejectReason::kBadTiming: return "bad_timing";
    case PlanRejectReason::kNonFinite: return "non_finite";
    case PlanRejectReason::kOutOfRange: return "out_of_range";
    case PlanRejectReason::kFarFromState: return "far_from_state";
  }
  return "unknown";
}

}  // namespace cosmik::daemon
