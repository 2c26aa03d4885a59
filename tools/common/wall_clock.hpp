#pragma once
// The wall clock as LCM messages carry it (utime): microseconds since the Unix epoch.
#include <chrono>
#include <cstdint>

namespace cosmik::tools {

[[nodiscard]] inline std::int64_t wallClockUs() {
  return std::chrono::duration_cast<std::chrono::microseconds>(std::chrono::system_clock::now().time_since_epoch())
      .count();
}

}  // namespace cosmik::tools
