#pragma once
// Reading candump's log format (`candump -L`): one frame per line,
//   (1797083227.093175) vcan0 011#0123456789ABCDEF     classic frame, 3-digit id: standard
//   (1797083227.093175) vcan0 12345678##5001122        CAN FD: "##", flags nibble, then data
//   (1797083227.093175) vcan0 20000040#0000000000000000  error frame: CAN_ERR_FLAG in the id
// Eight-digit ids are extended, or error frames when they carry CAN_ERR_FLAG (0x20000000).
#include <linux/can.h>

#include <optional>
#include <string>
#include <string_view>

#include "drivers/can/can_frame.hpp"

namespace cosmik::hil {

struct LoggedFrame {
  double t_s = 0.0;          ///< candump's receive time, CLOCK_REALTIME. [s]
  std::string interface;     ///< "vcan0"
  bool is_error = false;     ///< an error frame: `error` holds it, `frame` is unused
  can::CanFrame frame;       ///< data frame
  ::can_frame error{};       ///< error frame as the kernel delivered it (can_id with CAN_ERR_FLAG)
};

/// Parses one line. std::nullopt (with `why` set) for anything that is not a well-formed
/// candump -L frame line, e.g. "field 3: data has an odd number of hex digits".
[[nodiscard]] std::optional<LoggedFrame> parseCandumpLine(std::string_view line, std::string* why = nullptr);

}  // namespace cosmik::hil
