#include "drivers/motor/motor_side_codec.hpp"

namespace cosmik::can {

std::optional<MitCommand> decodeMitCommand(std::span<const std::uint8_t> d, const MotorRanges& r) {
  if (d.size() != 8 || isSpecialFrame(d)) return std::nullopt;
  const std::uint32_t p = (static_cast<std::uint32_t>(d[0]) << 8) | d[1];
  const std::uint32_t v = (static_cast<std::uint32_t>(d[2]) << 4) | (d[3] >> 4);
  const std::uint32_t kp = (static_cast<std::uint32_t>(d[3] & 0x0F) << 8) | d[4];
  const std::uint32_t kd = (static_cast<std::uint32_t>(d[5]) << 4) | (d[6] >> 4);
  const std::uint32_t t = (static_cast<std::uint32_t>(d[6] & 0x0F) << 8) | d[7];
  MitCommand c;
  c.p_des_rad = dequantize(p, r.p_min_rad, r.p_max_rad, kPositionBits);
  c.v_des_rad_s = dequantize(v, r.v_min_rad_s, r.v_max_rad_s, kFieldBits);
  c.kp_nm_per_rad = dequantize(kp, r.kp_min, r.kp_max, kFieldBits);
  c.kd_nm_s_per_rad = dequantize(kd, r.kd_min, r.kd_max, kFieldBits);
  c.t_ff_nm = dequantize(t, r.t_min_nm, r.t_max_nm, kFieldBits);
  return c;
}

std::array<std::uint8_t, 8> encodeDamiaoReply(std::uint8_t motor_id, std::uint8_t status, double p_rad,
                                              double v_rad_s, double t_nm, const MotorRanges& r,
                                              std::uint8_t temp_mos_c, std::uint8_t temp_rotor_c) {
  const std::uint32_t p = quantize(p_rad, r.p_min_rad, r.p_max_rad, kPositionBits);
  const std::uint32_t v = quantize(v_rad_s, r.v_min_rad_s, r.v_max_rad_s, kFieldBits);
  const std::uint32_t t = quantize(t_nm, r.t_min_nm, r.t_max_nm, kFieldBits);
  return {static_cast<std::uint8_t>(((status & 0x0F) << 4) | (motor_id & 0x0F)),
          static_cast<std::uint8_t>(p >> 8),
          static_cast<std::uint8_t>(p & 0xFF),
          static_cast<std::uint8_t>(v >> 4),
          static_cast<std::uint8_t>(((v & 0x0F) << 4) | (t >> 8)),
          static_cast<std::uint8_t>(t & 0xFF),
          temp_mos_c,
          temp_rotor_c};
}

}  // namespace cosmik::can
