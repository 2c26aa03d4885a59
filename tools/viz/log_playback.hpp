#pragma once
// `cosmik-viz --log FILE`: an LCM log (lcm-logger's, or a black box) read whole into the store,
// then played on a clock the page steers with its time slider: {"seek_s": S}, {"play": true|false},
// {"speed": X}. Positions are seconds from the log's first event.
#include <chrono>
#include <cstdint>
#include <mutex>
#include <string>

#include <nlohmann/json.hpp>

#include "tools/viz/channel_store.hpp"

namespace cosmik::viz {

/// Reads every event of `path` into `store` (other channels are skipped); returns how many were
/// taken. Throws std::runtime_error naming the file when it cannot be read or holds no drawable
/// message.
int loadLog(const std::string& path, ChannelStore& store);

class LogPlayback {
 public:
  using Clock = std::chrono::steady_clock;

  /// Plays [start_us, end_us] of event time from the start, at speed 1.
  LogPlayback(std::int64_t start_us, std::int64_t end_us, Clock::time_point now);

  /// The event time to draw at `now`; stops (pauses) at the end. [us]
  std::int64_t position(Clock::time_point now);
  /// A page's request; false (and nothing changes) for text that is none of the three forms.
  bool onPageText(const std::string& text, Clock::time_point now);
  /// {"position_s", "duration_s", "playing", "speed"} for the page's slider.
  [[nodiscard]] nlohmann::json state(Clock::time_point now);

 private:
  std::int64_t positionLocked(Clock::time_point now);

  std::mutex mutex_;
  std::int64_t start_us_, end_us_;
  std::int64_t anchor_us_;          ///< event time at anchor_time_
  Clock::time_point anchor_time_;
  bool playing_ = true;
  double speed_ = 1.0;
};

}  // namespace cosmik::viz
