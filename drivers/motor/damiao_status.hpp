#pragma once
// Damiao status/error code: the high nibble of byte 0 of every DM-series MIT reply.
// Codes per Damiao's DM-J series manuals, as also used by enactic/openarm_can
// (dm_motor_constants.hpp): 0 disabled, 1 enabled, 8..E faults; 2..7 and F are unassigned.

#include <cstdint>

namespace cosmik::can {

enum class DamiaoStatus : std::uint8_t {
  kDisabled = 0x0,
  kEnabled = 0x1,
  kOverVoltage = 0x8,
  kUnderVoltage = 0x9,
  kOverCurrent = 0xA,
  kMosOverTemperature = 0xB,
  kRotorOverTemperature = 0xC,  // "coil" over-temperature
  kCommunicationLoss = 0xD,     // no command within the motor's CAN timeout
  kOverload = 0xE,
};

// True for the named codes 0, 1, 8..E.
[[nodiscard]] constexpr bool isKnownDamiaoStatus(std::uint8_t nibble) {
  return nibble == 0x0 || nibble == 0x1 || (nibble >= 0x8 && nibble <= 0xE);
}

// Faults are 8 and above; unassigned codes count as faults too, to fail safe.
[[nodiscard]] constexpr bool isDamiaoFault(std::uint8_t nibble) {
  return nibble != 0x0 && nibble != 0x1;
}

// Disabled or in a fault state: either way the motor gives no torque (what a disable waits for).
[[nodiscard]] constexpr bool isDamiaoOff(std::uint8_t nibble) {
  return nibble == static_cast<std::uint8_t>(DamiaoStatus::kDisabled) || isDamiaoFault(nibble);
}

[[nodiscard]] const char* damiaoStatusName(std::uint8_t nibble);

}  // namespace cosmik::can
