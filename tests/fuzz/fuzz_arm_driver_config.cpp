// The arm driver configuration loader (loadArmDriverConfig) on arbitrary YAML text. Bad input may
// throw std::invalid_argument (the config reader turns yaml-cpp's errors into it); anything else
// escapes and fails. An accepted configuration passes validate() again and keeps every documented
// bound.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>

#include "drivers/arm/arm_driver_config.hpp"
#include "tests/fuzz/fuzz_check.hpp"

namespace {

bool finiteSpan(double lo, double hi) { return std::isfinite(hi - lo) && hi > lo; }

void checkAccepted(const cosmik::arm::ArmDriverConfig& c) {
  cosmik::arm::validate(c, "arm");  // throws (and fails the run) if the loader let something through
  FUZZ_CHECK(!c.buses.empty() && !c.motors.empty());
  FUZZ_CHECK(c.period.count() > 0 && c.reply_deadline.count() > 0 && c.reply_deadline <= c.period);
  FUZZ_CHECK(std::isfinite(c.bus_load_limit) && c.bus_load_limit > 0.0);
  for (const auto& b : c.buses) {
    FUZZ_CHECK(std::isfinite(b.bitrate_bps) && b.bitrate_bps > 0.0 && std::isfinite(b.data_bitrate_bps));
  }
  for (const auto& m : c.motors) {
    FUZZ_CHECK(m.bus >= 0 && m.bus < static_cast<int>(c.buses.size()));
    FUZZ_CHECK(m.direction == 1.0 || m.direction == -1.0);
    FUZZ_CHECK(std::isfinite(m.gear_ratio) && m.gear_ratio > 0.0 && std::isfinite(m.offset_rad));
    // isValid(MotorRanges) promises finite, positive spans: the codec divides by them.
    const auto& r = m.ranges;
    FUZZ_CHECK(finiteSpan(r.p_min_rad, r.p_max_rad) && finiteSpan(r.v_min_rad_s, r.v_max_rad_s) &&
               finiteSpan(r.t_min_nm, r.t_max_nm) && finiteSpan(r.kp_min, r.kp_max) &&
               finiteSpan(r.kd_min, r.kd_max));
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  cosmik::arm::ArmDriverConfig config;
  try {
    config = cosmik::arm::loadArmDriverConfig(cosmik::config::YamlMap::parse(text, "arm.yaml").map("arm"));
  } catch (const std::invalid_argument& e) {
    FUZZ_CHECK(std::string(e.what()).rfind("arm.yaml:", 0) == 0);  // errors name the file and key
    return 0;
  }
  checkAccepted(config);
  return 0;
}
