// Frames worked out by hand from the protocol definition (see mit_codec.hpp):
//   code = (x - min) * (2^bits - 1) / (max - min), nearest code, ties to the lower code;
//   bytes: p[15:8] p[7:0] v[11:4] v[3:0]|kp[11:8] kp[7:0] kd[11:4] kd[3:0]|t[11:8] t[7:0].
#include "drivers/motor/mit_codec.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "drivers/motor/damiao_status.hpp"

namespace cosmik::can {
namespace {

using Bytes = std::array<std::uint8_t, 8>;

TEST(MitCodec, ZeroCommandOnDm4310) {
  // DM4310: p ±12.5, v ±30, t ±10, kp 0..500, kd 0..5.
  // p = 0:  (0 + 12.5) * 65535 / 25 = 32767.5 -> tie, lower -> 32767 = 0x7FFF
  // v = 0:  (0 + 30) * 4095 / 60    = 2047.5  -> 2047 = 0x7FF
  // kp = 0, kd = 0 -> 0x000
  // t = 0:  (0 + 10) * 4095 / 20    = 2047.5  -> 2047 = 0x7FF
  // bytes: 7F FF | 7F | F<<4|0 = F0 | 00 | 00 | 0<<4|7 = 07 | FF
  ClampReport rep;
  const Bytes got = encodeCommand(MitCommand{}, rangesFor(MotorModel::kDm4310), &rep);
  EXPECT_EQ(got, (Bytes{0x7F, 0xFF, 0x7F, 0xF0, 0x00, 0x00, 0x07, 0xFF}));
  EXPECT_FALSE(rep.any());
}

TEST(MitCodec, RangeEndsOnDm4310) {
  // p = +12.5 -> 65535 = 0xFFFF; v = -30 -> 0; kp = 500 -> 4095 = 0xFFF; kd = 5 -> 0xFFF;
  // t = -10 -> 0.
  // bytes: FF FF | 00 | 0<<4|F = 0F | FF | FF | F<<4|0 = F0 | 00
  const MitCommand c{12.5, -30.0, 500.0, 5.0, -10.0};
  ClampReport rep;
  EXPECT_EQ(encodeCommand(c, rangesFor(MotorModel::kDm4310), &rep),
            (Bytes{0xFF, 0xFF, 0x00, 0x0F, 0xFF, 0xFF, 0xF0, 0x00}));
  EXPECT_FALSE(rep.any()) << "range ends are inside the range";
}

TEST(MitCodec, TypicalCommandOnAk80_9) {
  // AK80-9: p ±12.5, v ±50, t ±18.
  // p = 1.0:   13.5 * 65535 / 25 = 35388.9  -> 35389 = 0x8A3D  (truncation would give 0x8A3C)
  // v = 2.5:   52.5 * 4095 / 100 = 2149.875 -> 2150  = 0x866
  // kp = 50:   50 * 4095 / 500   = 409.5    -> tie, lower -> 409 = 0x199
  // kd = 1.0:  1 * 4095 / 5      = 819      -> 0x333
  // t = -3.0:  15 * 4095 / 36    = 1706.25  -> 1706  = 0x6AA
  // bytes: 8A 3D | 86 | 6<<4|1 = 61 | 99 | 33 | 3<<4|6 = 36 | AA
  const MitCommand c{1.0, 2.5, 50.0, 1.0, -3.0};
  EXPECT_EQ(encodeCommand(c, rangesFor(MotorModel::kAk80_9)),
            (Bytes{0x8A, 0x3D, 0x86, 0x61, 0x99, 0x33, 0x36, 0xAA}));
}

TEST(MitCodec, HostSideTorqueOnlyCommandOnDm8009) {
  // DM8009: t ±54. kp = kd = 0, t = 20 N·m: (20 + 54) * 4095 / 108 = 2805.83 -> 2806 = 0xAF6.
  // p = 0 -> 0x7FFF, v = 0 on ±45: 45 * 4095 / 90 = 2047.5 -> 0x7FF.
  // bytes: 7F FF | 7F | F0 | 00 | 00 | 0<<4|A = 0A | F6
  const MitCommand c{0.0, 0.0, 0.0, 0.0, 20.0};
  EXPECT_EQ(encodeCommand(c, rangesFor(MotorModel::kDm8009)),
            (Bytes{0x7F, 0xFF, 0x7F, 0xF0, 0x00, 0x00, 0x0A, 0xF6}));
}

TEST(MitCodec, OutOfRangeValuesAreClampedAndReported) {
  // DM8009: p 20 -> 12.5 (0xFFFF), v -100 -> -45 (0), kp -1 -> 0, kd 10 -> 5 (0xFFF),
  // t 60 -> 54 (0xFFF). bytes: FF FF | 00 | 00 | 00 | FF | F<<4|F = FF | FF
  ClampReport rep;
  const Bytes got =
      encodeCommand(MitCommand{20.0, -100.0, -1.0, 10.0, 60.0}, rangesFor(MotorModel::kDm8009), &rep);
  EXPECT_EQ(got, (Bytes{0xFF, 0xFF, 0x00, 0x00, 0x00, 0xFF, 0xFF, 0xFF}));
  EXPECT_TRUE(rep.p);
  EXPECT_TRUE(rep.v);
  EXPECT_TRUE(rep.kp);
  EXPECT_TRUE(rep.kd);
  EXPECT_TRUE(rep.t_ff);
  EXPECT_FALSE(rep.non_finite);

  ClampReport one;
  (void)encodeCommand(MitCommand{0.0, 0.0, 0.0, 0.0, -10.5}, rangesFor(MotorModel::kDm4310), &one);
  EXPECT_TRUE(one.t_ff);
  EXPECT_FALSE(one.p || one.v || one.kp || one.kd);
}

TEST(MitCodec, NonFiniteCommandBecomesPassive) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  for (const MitCommand& c : {MitCommand{nan, 0, 10, 1, 0}, MitCommand{0, 0, 10, 1, inf},
                              MitCommand{0, 0, nan, 1, 0}}) {
    ClampReport rep;
    const Bytes got = encodeCommand(c, rangesFor(MotorModel::kDm4310), &rep);
    EXPECT_TRUE(rep.non_finite);
    // Same frame as the zero command: kp = kd = 0, t = mid code, p and v mid-range.
    EXPECT_EQ(got, (Bytes{0x7F, 0xFF, 0x7F, 0xF0, 0x00, 0x00, 0x07, 0xFF}));
  }
}

TEST(MitCodec, CommandNeverAliasesASpecialFrame) {
  // Everything at its maximum would encode as FF FF FF FF FF FF FF FF; with t just below max
  // it could read FF..FE (set zero) or FF..FD (disable).
  const MotorRanges r = rangesFor(MotorModel::kDm4310);
  for (double t : {10.0, 9.999, 9.995, 9.99}) {
    ClampReport rep;
    const Bytes got = encodeCommand(MitCommand{12.5, 30.0, 500.0, 5.0, t}, r, &rep);
    EXPECT_FALSE(isSpecialFrame(got)) << t;
    EXPECT_EQ(got[7], 0xFA) << t;
    EXPECT_TRUE(rep.t_ff);
  }
  EXPECT_TRUE(isSpecialFrame(setZeroFrame()));
  EXPECT_FALSE(isSpecialFrame(encodeCommand(MitCommand{}, r)));
}

TEST(MitCodec, SpecialFrames) {
  EXPECT_EQ(enableFrame(), (Bytes{0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFC}));
  EXPECT_EQ(disableFrame(), (Bytes{0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFD}));
  EXPECT_EQ(setZeroFrame(), (Bytes{0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFE}));
  EXPECT_EQ(clearErrorFrame(), (Bytes{0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFB}));
}

// Decodes the command frame's fields back (the motor's view), for round trips.
MitCommand decodeCommandFields(const Bytes& b, const MotorRanges& r) {
  const std::uint32_t p = (b[0] << 8) | b[1];
  const std::uint32_t v = (b[2] << 4) | (b[3] >> 4);
  const std::uint32_t kp = ((b[3] & 0xF) << 8) | b[4];
  const std::uint32_t kd = (b[5] << 4) | (b[6] >> 4);
  const std::uint32_t t = ((b[6] & 0xF) << 8) | b[7];
  return {dequantize(p, r.p_min_rad, r.p_max_rad, 16), dequantize(v, r.v_min_rad_s, r.v_max_rad_s, 12),
          dequantize(kp, r.kp_min, r.kp_max, 12), dequantize(kd, r.kd_min, r.kd_max, 12),
          dequantize(t, r.t_min_nm, r.t_max_nm, 12)};
}

TEST(MitCodec, RoundTripWithinHalfAStepOverTheWholeRange) {
  for (MotorModel m : {MotorModel::kAk80_9, MotorModel::kAk70_10, MotorModel::kDm4310,
                       MotorModel::kDm4340, MotorModel::kDm8009}) {
    const MotorRanges r = rangesFor(m);
    const double step_p = (r.p_max_rad - r.p_min_rad) / 65535.0;
    const double step_v = (r.v_max_rad_s - r.v_min_rad_s) / 4095.0;
    const double step_kp = (r.kp_max - r.kp_min) / 4095.0;
    const double step_kd = (r.kd_max - r.kd_min) / 4095.0;
    const double step_t = (r.t_max_nm - r.t_min_nm) / 4095.0;
    constexpr int kSamples = 20011;  // not a divisor of any code count: hits codes off-grid
    double worst = 0.0;
    for (int i = 0; i <= kSamples; ++i) {
      const double u = static_cast<double>(i) / kSamples;
      const MitCommand c{r.p_min_rad + u * (r.p_max_rad - r.p_min_rad),
                         r.v_min_rad_s + u * (r.v_max_rad_s - r.v_min_rad_s),
                         r.kp_min + (1.0 - u) * (r.kp_max - r.kp_min),
                         r.kd_min + u * (r.kd_max - r.kd_min),
                         r.t_min_nm + (1.0 - u) * (r.t_max_nm - r.t_min_nm)};
      ClampReport rep;
      const Bytes b = encodeCommand(c, r, &rep);
      ASSERT_FALSE(rep.p || rep.v || rep.kp || rep.kd) << toString(m) << " u=" << u;
      if (rep.t_ff) continue;  // the one all-max sample moved off the special-frame code
      const MitCommand back = decodeCommandFields(b, r);
      const double tol = 1e-9;
      ASSERT_LE(std::abs(back.p_des_rad - c.p_des_rad), 0.5 * step_p + tol) << toString(m) << " u=" << u;
      ASSERT_LE(std::abs(back.v_des_rad_s - c.v_des_rad_s), 0.5 * step_v + tol);
      ASSERT_LE(std::abs(back.kp_nm_per_rad - c.kp_nm_per_rad), 0.5 * step_kp + tol);
      ASSERT_LE(std::abs(back.kd_nm_s_per_rad - c.kd_nm_s_per_rad), 0.5 * step_kd + tol);
      ASSERT_LE(std::abs(back.t_ff_nm - c.t_ff_nm), 0.5 * step_t + tol);
      worst = std::max(worst, std::abs(back.p_des_rad - c.p_des_rad) / step_p);
    }
    EXPECT_GT(worst, 0.45) << "samples should reach nearly half a step";
  }
}

TEST(MitCodec, QuantizeEveryCodeIsAFixedPoint) {
  const MotorRanges r = rangesFor(MotorModel::kDm4340);
  for (std::uint32_t code = 0; code <= 4095; ++code) {
    const double x = dequantize(code, r.t_min_nm, r.t_max_nm, 12);
    ASSERT_EQ(quantize(x, r.t_min_nm, r.t_max_nm, 12), code);
  }
  EXPECT_EQ(quantize(0.0, -12.5, 12.5, 16), 0x7FFFu);
  EXPECT_EQ(quantize(-1e9, -12.5, 12.5, 16), 0u);
  EXPECT_EQ(quantize(1e9, -12.5, 12.5, 16), 0xFFFFu);
}

TEST(MitReplyDecode, DamiaoEnabledWithTemperatures) {
  // byte0 = 1 << 4 | 3: status 1 (enabled), id 3.
  // p = 0x8000: -12.5 + 32768 * 25 / 65535 = +0.000190737 rad
  // v = 0x800:  -30 + 2048 * 60 / 4095     = +0.007326 rad/s
  // t = 0x7FF:  -10 + 2047 * 20 / 4095     = -0.002442 N·m
  // T_mos = 0x28 = 40 °C, T_rotor = 0x2D = 45 °C
  const std::uint8_t f[8] = {0x13, 0x80, 0x00, 0x80, 0x07, 0xFF, 0x28, 0x2D};
  const auto r = decodeReply(f, MotorFamily::kDamiao, rangesFor(MotorModel::kDm4310));
  ASSERT_TRUE(r.has_value());
  EXPECT_EQ(r->motor_id, 3);
  EXPECT_TRUE(r->has_status);
  EXPECT_EQ(r->status, 0x1);
  EXPECT_FALSE(isDamiaoFault(r->status));
  EXPECT_STREQ(damiaoStatusName(r->status), "enabled");
  EXPECT_NEAR(r->p_rad, 25.0 / 65535.0 / 2.0, 1e-12);
  EXPECT_NEAR(r->v_rad_s, -30.0 + 2048.0 * 60.0 / 4095.0, 1e-12);
  EXPECT_NEAR(r->t_nm, -10.0 + 2047.0 * 20.0 / 4095.0, 1e-12);
  EXPECT_TRUE(r->has_temp_mos);
  EXPECT_TRUE(r->has_temp_rotor);
  EXPECT_EQ(r->temp_mos_c, 40);
  EXPECT_EQ(r->temp_rotor_c, 45);
}

TEST(MitReplyDecode, DamiaoFullScaleAndErrorNibbles) {
  // DM4340 (v ±10, t ±28): all-ones fields decode to the range maxima.
  const std::uint8_t f[8] = {0xA5, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0x64, 0x78};
  const auto r = decodeReply(f, MotorFamily::kDamiao, rangesFor(MotorModel::kDm4340));
  ASSERT_TRUE(r.has_value());
  EXPECT_EQ(r->motor_id, 5);
  EXPECT_EQ(r->status, 0xA);
  EXPECT_TRUE(isDamiaoFault(r->status));
  EXPECT_STREQ(damiaoStatusName(r->status), "over-current");
  EXPECT_DOUBLE_EQ(r->p_rad, 12.5);
  EXPECT_DOUBLE_EQ(r->v_rad_s, 10.0);
  EXPECT_DOUBLE_EQ(r->t_nm, 28.0);
  EXPECT_EQ(r->temp_mos_c, 100);
  EXPECT_EQ(r->temp_rotor_c, 120);

  struct Case {
    std::uint8_t nibble;
    const char* name;
    bool fault;
  };
  for (const Case& c : {Case{0x0, "disabled", false}, Case{0x1, "enabled", false},
                        Case{0x8, "over-voltage", true}, Case{0x9, "under-voltage", true},
                        Case{0xA, "over-current", true}, Case{0xB, "MOS over-temperature", true},
                        Case{0xC, "rotor over-temperature", true},
                        Case{0xD, "communication loss", true}, Case{0xE, "overload", true},
                        Case{0x3, "unknown status", true}, Case{0xF, "unknown status", true}}) {
    const std::uint8_t g[8] = {static_cast<std::uint8_t>(c.nibble << 4 | 0x1), 0, 0, 0, 0, 0, 0, 0};
    const auto d = decodeReply(g, MotorFamily::kDamiao, rangesFor(MotorModel::kDm4310));
    ASSERT_TRUE(d.has_value());
    EXPECT_EQ(d->status, c.nibble);
    EXPECT_EQ(d->motor_id, 1);
    EXPECT_STREQ(damiaoStatusName(d->status), c.name);
    EXPECT_EQ(isDamiaoFault(d->status), c.fault) << int(c.nibble);
    EXPECT_EQ(isKnownDamiaoStatus(c.nibble), std::string(c.name) != "unknown status");
    EXPECT_DOUBLE_EQ(d->p_rad, -12.5);
  }
}

// OpenArm's shoulder motor. Damiao's MIT feedback frame (DM-J series manuals; OpenArm's CAN
// library decodes it the same way): D0 = ERR << 4 | ESC_ID[3:0], D1-D2 POS[15:0], D3 VEL[11:4],
// D4 = VEL[3:0] << 4 | T[11:8], D5 T[7:0], D6 T_MOS and D7 T_Rotor in whole degrees Celsius.
// Motor 7 (ESC_ID 0x07), MOS over-temperature (0xB), p = 0x0000 -> -12.5 rad, v = 0xFFF -> +45
// rad/s, t = 0x800 -> -54 + 2048 * 108 / 4095 N m, 0x7D = 125 C on the MOSFETs, 0x5A = 90 C in
// the coil: bytes above 127 are not negative (0xC8 = 200 C reads as 200).
TEST(MitReplyDecode, DamiaoDm8009ReplyInTheDocumentedLayout) {
  const can::MotorRanges r = rangesFor(MotorModel::kDm8009);
  const std::uint8_t f[8] = {0xB7, 0x00, 0x00, 0xFF, 0xF8, 0x00, 0x7D, 0x5A};
  const auto d = decodeReply(f, MotorFamily::kDamiao, r);
  ASSERT_TRUE(d.has_value());
  EXPECT_EQ(d->motor_id, 7);
  EXPECT_EQ(d->status, 0xB);
  EXPECT_STREQ(damiaoStatusName(d->status), "MOS over-temperature");
  EXPECT_TRUE(isDamiaoFault(d->status));
  EXPECT_DOUBLE_EQ(d->p_rad, -12.5);
  EXPECT_DOUBLE_EQ(d->v_rad_s, 45.0);
  EXPECT_NEAR(d->t_nm, -54.0 + 2048.0 * 108.0 / 4095.0, 1e-12);
  EXPECT_EQ(d->temp_mos_c, 125);
  EXPECT_EQ(d->temp_rotor_c, 90);
  const std::uint8_t hot[8] = {0xC7, 0, 0, 0, 0, 0, 0xC8, 0xC8};
  const auto h = decodeReply(hot, MotorFamily::kDamiao, r);
  ASSERT_TRUE(h.has_value());
  EXPECT_STREQ(damiaoStatusName(h->status), "rotor over-temperature");
  EXPECT_EQ(h->temp_mos_c, 200);
  EXPECT_EQ(h->temp_rotor_c, 200);
}

TEST(MitReplyDecode, CubeMarsSixByteReply) {
  // AK80-9: id 1, p 0x7FFF, v 0x7FF, t 0x7FF:
  // p = -12.5 + 32767 * 25 / 65535 = -0.000190737 rad
  // v = -50 + 2047 * 100 / 4095    = -0.012210 rad/s
  // t = -18 + 2047 * 36 / 4095     = -0.008791 N·m
  const std::uint8_t f[6] = {0x01, 0x7F, 0xFF, 0x7F, 0xF7, 0xFF};
  const auto r = decodeReply(f, MotorFamily::kCubeMars, rangesFor(MotorModel::kAk80_9));
  ASSERT_TRUE(r.has_value());
  EXPECT_EQ(r->motor_id, 1);
  EXPECT_NEAR(r->p_rad, -12.5 + 32767.0 * 25.0 / 65535.0, 1e-12);
  EXPECT_NEAR(r->v_rad_s, -50.0 + 2047.0 * 100.0 / 4095.0, 1e-12);
  EXPECT_NEAR(r->t_nm, -18.0 + 2047.0 * 36.0 / 4095.0, 1e-12);
  EXPECT_FALSE(r->has_status);
  EXPECT_FALSE(r->has_temp_mos);
  EXPECT_FALSE(r->has_temp_rotor);
}

TEST(MitReplyDecode, CubeMarsEightByteReplyWithTemperatureAndError) {
  // AK70-10 (v ±50, t ±25): id 0x20, p 0x0000 -> -12.5, v 0xFFF -> +50, t 0x000 -> -25,
  // temperature 0x1E = 30 °C, error code 2.
  const std::uint8_t f[8] = {0x20, 0x00, 0x00, 0xFF, 0xF0, 0x00, 0x1E, 0x02};
  const auto r = decodeReply(f, MotorFamily::kCubeMars, rangesFor(MotorModel::kAk70_10));
  ASSERT_TRUE(r.has_value());
  EXPECT_EQ(r->motor_id, 0x20);
  EXPECT_DOUBLE_EQ(r->p_rad, -12.5);
  EXPECT_DOUBLE_EQ(r->v_rad_s, 50.0);
  EXPECT_DOUBLE_EQ(r->t_nm, -25.0);
  EXPECT_TRUE(r->has_temp_rotor);
  EXPECT_EQ(r->temp_rotor_c, 30);
  EXPECT_TRUE(r->has_status);
  EXPECT_EQ(r->status, 2);

  const std::uint8_t cold[7] = {0x20, 0x00, 0x00, 0xFF, 0xF0, 0x00, 0xF6};  // -10 °C
  const auto c = decodeReply(cold, MotorFamily::kCubeMars, rangesFor(MotorModel::kAk70_10));
  ASSERT_TRUE(c.has_value());
  EXPECT_EQ(c->temp_rotor_c, -10);
  EXPECT_FALSE(c->has_status);
}

TEST(MitReplyDecode, WrongLengthsAreRejected) {
  const std::uint8_t buf[12] = {};
  const MotorRanges r = rangesFor(MotorModel::kDm4310);
  for (std::size_t n = 0; n <= 12; ++n) {
    const std::span<const std::uint8_t> s(buf, n);
    EXPECT_EQ(decodeReply(s, MotorFamily::kDamiao, r).has_value(), n == 8) << n;
    EXPECT_EQ(decodeReply(s, MotorFamily::kCubeMars, r).has_value(), n >= 6 && n <= 8) << n;
  }
}

TEST(MitReplyDecode, EncodeThenDecodeTheMotorsEchoedFields) {
  // A motor holding exactly the commanded p, v and producing t_ff would report the same codes.
  const MotorRanges r = rangesFor(MotorModel::kDm4340);
  const MitCommand c{-2.0, 3.3, 0.0, 0.0, 7.5};
  const Bytes cmd = encodeCommand(c, r);
  const std::uint8_t reply[8] = {0x11, cmd[0], cmd[1], cmd[2],
                                 static_cast<std::uint8_t>((cmd[3] & 0xF0) | (cmd[6] & 0x0F)), cmd[7],
                                 25, 30};
  const auto d = decodeReply(reply, MotorFamily::kDamiao, r);
  ASSERT_TRUE(d.has_value());
  EXPECT_NEAR(d->p_rad, c.p_des_rad, 0.5 * 25.0 / 65535.0 + 1e-12);
  EXPECT_NEAR(d->v_rad_s, c.v_des_rad_s, 0.5 * 20.0 / 4095.0 + 1e-12);
  EXPECT_NEAR(d->t_nm, c.t_ff_nm, 0.5 * 56.0 / 4095.0 + 1e-12);
}

}  // namespace
}  // namespace cosmik::can
