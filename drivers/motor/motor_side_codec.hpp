#pragma once
// The motor's half of the MIT protocol, for simulated motors and bus-trace checks: decode a
// command frame, encode a Damiao reply. Built on the field helpers of mit_codec.hpp (same bit layout).
#include <array>
#include <cstdint>
#include <optional>
#include <span>

#include "drivers/motor/mit_codec.hpp"

namespace cosmik::can {

/// Decodes an 8-byte MIT command (not a special frame). std::nullopt for other lengths or
/// special frames.
[[nodiscard]] std::optional<MitCommand> decodeMitCommand(std::span<const std::uint8_t> data,
                                                              const MotorRanges& ranges);

/// Damiao reply: byte 0 = status << 4 | (motor_id & 0xF), p16, v12, t12, T_mos, T_rotor.
[[nodiscard]] std::array<std::uint8_t, 8> encodeDamiaoReply(std::uint8_t motor_id, std::uint8_t status,
                                                            double p_rad, double v_rad_s, double t_nm,
                                                            const MotorRanges& ranges,
                                                            std::uint8_t temp_mos_c = 30,
                                                            std::uint8_t temp_rotor_c = 30);

}  // namespace cosmik::can
