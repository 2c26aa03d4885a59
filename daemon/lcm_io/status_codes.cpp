#include "daemon/lcm_io/status_codes.hpp"

#include <cmath>

#include "cosmik/status_t.hpp"

namespace cosmik::daemon {

std::int32_t faultFlag(FaultReason r) noexcept {
  switch (r) {
    case FaultReason::kNone: return 0;
    case FaultReason::kMissedReplies: return status_t::FAULT_MISSED_REPLIES;
    case FaultReason::kBusOff: return status_t::FAULT_BUS_OFF;
    case FaultReason::kMotorFault: return status_t::FAULT_MOTOR;
    case FaultReason::kNonFiniteFeedback: return status_t::FAULT_NONFINITE_FEEDBACK;
    case FaultReason::kExchangeFailed: return status_t::FAULT_EXCHANGE_FAILED;
    case FaultReason::kPositionLimit: return status_t::FAULT_POSITION_LIMIT;
    case FaultReason::kVelocityLimit: return status_t::FAULT_VELOCITY_LIMIT;
    case FaultReason::kTorqueLimit: return status_t::FAULT_TORQUE_LIMIT;
    case FaultReason::kNonFiniteCommand: return status_t::FAULT_NONFINITE_COMMAND;
    case FaultReason::kSecondMaster: return status_t::FAULT_SECOND_MASTER;
    case FaultReason::kEncoderJump: return status_t::FAULT_ENCODER_JUMP;
    case FaultReason::kEncoderFrozen: return status_t::FAULT_ENCODER_FROZEN;
    case FaultReason::kStartPoseMismatch: return status_t::FAULT_START_POSE;
    case FaultReason::kContact: return status_t::FAULT_CONTACT;
  }
  return 0;
}

double lcmSeparation(double separation_m) noexcept { return std::isinf(separation_m) && separation_m > 0.0 ? -1.0 : separation_m; }

}  // namespace cosmik::daemon
