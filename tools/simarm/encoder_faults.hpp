#pragma once
// Encoder faults cosmik-simarm can inject: the plant moves on as before, only the position a
// motor reports is wrong. For the torque loop's plausibility checks (encoder jump, frozen encoder).
#include <string>

namespace cosmik::simarm {

/// From `at_s` on, joint `joint`'s reported position is offset by `offset_rad`.
struct EncoderJump {
  int joint = -1;           ///< 0-based
  double at_s = 0.0;        ///< after the faults' start (run start, or armFaults()). [s]
  double offset_rad = 0.0;  ///< joint side. [rad]
};

/// From `at_s` on, joint `joint` reports the position it had then; velocity and torque go on.
struct EncoderFreeze {
  int joint = -1;     ///< 0-based
  double at_s = 0.0;  ///< after the faults' start. [s]
};

/// "J:AT_S:RAD", J the 1-based joint number. Throws std::invalid_argument("--encoder-jump TEXT: why").
[[nodiscard]] EncoderJump parseEncoderJump(const std::string& text);
/// "J:AT_S", J the 1-based joint number. Throws std::invalid_argument("--encoder-freeze TEXT: why").
[[nodiscard]] EncoderFreeze parseEncoderFreeze(const std::string& text);

}  // namespace cosmik::simarm
