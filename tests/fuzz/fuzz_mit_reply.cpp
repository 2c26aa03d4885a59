// MIT-mode reply decode (CubeMars and Damiao layouts) and the Damiao status nibble.
// Input: byte 0 picks the ranges (0..4: a factory model; 5, 6: CubeMars or Damiao layout with
// 10 doubles of custom ranges that pass isValid()), the rest is the CAN payload. Replies of the right length decode to
// finite values inside the ranges, every raw field survives, and factory-range fields re-quantize
// to the codes they came from.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <optional>
#include <span>

#include "drivers/motor/damiao_status.hpp"
#include "drivers/motor/mit_codec.hpp"
#include "tests/fuzz/fuzz_check.hpp"

namespace {

using namespace cosmik::can;

constexpr MotorModel kModels[] = {MotorModel::kAk80_9, MotorModel::kAk70_10, MotorModel::kDm4310,
                                  MotorModel::kDm4340, MotorModel::kDm8009};
// Selector byte: 0..4 index kModels, these two read custom ranges from the next 80 bytes.
constexpr std::uint8_t kCustomCubeMars = 5, kCustomDamiao = 6;
constexpr std::size_t kCustomRangeBytes = 10 * sizeof(double);

bool within(double x, double lo, double hi) {
  const double slack = 1e-9 * std::max({hi - lo, std::abs(lo), std::abs(hi)});  // rounding of lo + span
  return std::isfinite(x) && x >= lo - slack && x <= hi + slack;
}

void checkStatusNibble(std::uint8_t nibble) {
  const char* name = damiaoStatusName(nibble);
  FUZZ_CHECK(name != nullptr && *name != '\0');
  FUZZ_CHECK(isDamiaoFault(nibble) == (nibble != 0x0 && nibble != 0x1));
  FUZZ_CHECK(isKnownDamiaoStatus(nibble) == (std::strcmp(name, "unknown status") != 0));
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return -1;
  const std::uint8_t selector = data[0];
  if (selector > kCustomDamiao) return -1;
  std::span<const std::uint8_t> in(data + 1, size - 1);
  MotorRanges ranges;
  MotorFamily family;
  const bool factory = selector < kCustomCubeMars;
  if (factory) {
    const MotorModel model = kModels[selector];
    ranges = rangesFor(model);
    family = familyOf(model);
  } else {
    if (in.size() < kCustomRangeBytes) return -1;
    double v[10];
    std::memcpy(v, in.data(), kCustomRangeBytes);
    in = in.subspan(kCustomRangeBytes);
    ranges = MotorRanges{v[0], v[1], v[2], v[3], v[4], v[5], v[6], v[7], v[8], v[9]};
    if (!isValid(ranges)) return -1;  // the codec's precondition
    family = selector == kCustomDamiao ? MotorFamily::kDamiao : MotorFamily::kCubeMars;
  }

  const std::optional<MitReply> reply = decodeReply(in, family, ranges);
  const std::size_t n = in.size();
  const bool length_ok = family == MotorFamily::kDamiao ? n == 8 : (n >= 6 && n <= 8);
  FUZZ_CHECK(reply.has_value() == length_ok);
  if (!reply) return 0;

  FUZZ_CHECK(within(reply->p_rad, ranges.p_min_rad, ranges.p_max_rad));
  FUZZ_CHECK(within(reply->v_rad_s, ranges.v_min_rad_s, ranges.v_max_rad_s));
  FUZZ_CHECK(within(reply->t_nm, ranges.t_min_nm, ranges.t_max_nm));
  if (family == MotorFamily::kDamiao) {
    FUZZ_CHECK(reply->motor_id == (in[0] & 0x0F) && reply->has_status && reply->status == in[0] >> 4);
    FUZZ_CHECK(reply->has_temp_mos && reply->temp_mos_c == in[6]);
    FUZZ_CHECK(reply->has_temp_rotor && reply->temp_rotor_c == in[7]);
    checkStatusNibble(reply->status);
  } else {
    FUZZ_CHECK(reply->motor_id == in[0] && !reply->has_temp_mos);
    FUZZ_CHECK(reply->has_temp_rotor == (n >= 7) && reply->has_status == (n == 8));
    if (n >= 7) FUZZ_CHECK(reply->temp_rotor_c == static_cast<std::int8_t>(in[6]));
    if (n == 8) FUZZ_CHECK(reply->status == in[7]);
  }
  if (factory) {
    const std::uint32_t p = (static_cast<std::uint32_t>(in[1]) << 8) | in[2];
    const std::uint32_t v = (static_cast<std::uint32_t>(in[3]) << 4) | (in[4] >> 4);
    const std::uint32_t t = (static_cast<std::uint32_t>(in[4] & 0x0F) << 8) | in[5];
    FUZZ_CHECK(quantize(reply->p_rad, ranges.p_min_rad, ranges.p_max_rad, kPositionBits) == p);
    FUZZ_CHECK(quantize(reply->v_rad_s, ranges.v_min_rad_s, ranges.v_max_rad_s, kFieldBits) == v);
    FUZZ_CHECK(quantize(reply->t_nm, ranges.t_min_nm, ranges.t_max_nm, kFieldBits) == t);
  }
  return 0;
}
