#pragma once
// Checks a recording of an arm's CAN traffic (candump) against the MIT-mode protocol as the arm
// driver speaks it: which ids appear, one command per motor per cycle, every reply matched to
// the command before it, every motor enabled, and after a bus-off the motors disabled and then
// commanded passive only. Decoding uses the project's codec (drivers/motor), so a frame the
// driver or the simulated motors encoded wrongly fails here too.
#include <cstdint>
#include <string>
#include <vector>

#include "drivers/arm/arm_driver_config.hpp"
#include "tests/hil/candump_log.hpp"

namespace cosmik::hil {

struct BusTraceReport {
  std::int64_t frames_seen = 0;        ///< data and error frames on the arm's interfaces
  std::int64_t commands = 0;           ///< frames to a motor's command id (MIT and special)
  std::int64_t replies = 0;            ///< frames on a motor's reply id
  std::int64_t cycles = 0;             ///< rounds of one command to every motor (MIT or special)
  std::int64_t incomplete_cycles = 0;  ///< rounds short of a motor (missed, sent twice or out of joint order)
  std::int64_t disable_retry_cycles = 0;  ///< partial rounds of disables to motors that had not confirmed off
  std::int64_t mixed_cycles = 0;       ///< rounds mixing MIT commands and special frames
  std::int64_t missed_replies = 0;     ///< commands never answered (replies match the oldest waiting command)
  std::int64_t late_replies = 0;       ///< commands sent while the motor still owed a reply (emulation stalls)
  std::int64_t unmatched_replies = 0;  ///< replies with no command waiting for them
  std::int64_t undecodable = 0;        ///< frames on a motor id the codec refuses (length, motor id nibble)
  std::int64_t unknown_frames = 0;     ///< data frames on no configured id, or on an unconfigured interface
  std::int64_t zeroing_frames = 0;     ///< set-zero commands (never sent automatically)
  int motors_enabled = 0;              ///< motors that answered an enable frame with status "enabled"
  std::int64_t error_frames = 0;
  std::int64_t bus_off_frames = 0;
  bool disabled_after_bus_off = false;  ///< a full disable round followed the first bus-off
  std::int64_t cycles_bus_off_to_disable = -1;
  std::int64_t active_commands_while_disabled = 0;  ///< non-passive MIT commands between a disable and the next enable
  std::vector<std::string> notes;       ///< first examples of each problem, for the log

  /// Every protocol check passed; with `expect_bus_off`, also the bus-off reaction.
  [[nodiscard]] bool protocolOk(int dof) const;
  [[nodiscard]] bool busOffOk() const { return bus_off_frames > 0 && disabled_after_bus_off; }
};

/// Analyses `frames` (in time order) for the motors and buses of `config`; a bus whose uri
/// is "socketcan:IFACE" is matched by interface name, otherwise by its `name`.
[[nodiscard]] BusTraceReport checkBusTrace(const std::vector<LoggedFrame>& frames, const arm::ArmDriverConfig& config);

}  // namespace cosmik::hil
