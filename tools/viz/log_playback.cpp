#include "tools/viz/log_playback.hpp"

#include <lcm/lcm-cpp.hpp>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace cosmik::viz {

int loadLog(const std::string& path, ChannelStore& store) {
  lcm::LogFile log(path, "r");
  if (!log.good()) throw std::runtime_error("--log: cannot read '" + path + "' as an LCM log");
  int taken = 0;
  while (const lcm::LogEvent* e = log.readNextEvent()) {
    if (store.accept(e->channel, e->timestamp, e->data, e->datalen)) ++taken;
  }
  if (taken == 0)
    throw std::runtime_error("--log: '" + path + "' holds no message on the channels the view draws");
  return taken;
}

LogPlayback::LogPlayback(std::int64_t start_us, std::int64_t end_us, Clock::time_point now)
    : start_us_(start_us), end_us_(end_us), anchor_us_(start_us), anchor_time_(now) {}

std::int64_t LogPlayback::positionLocked(Clock::time_point now) {
  if (!playing_) return anchor_us_;
  const auto elapsed_us = std::chrono::duration_cast<std::chrono::microseconds>(now - anchor_time_).count();
  const auto t_us = anchor_us_ + static_cast<std::int64_t>(static_cast<double>(elapsed_us) * speed_);
  if (t_us < end_us_) return t_us;
  playing_ = false;
  anchor_us_ = end_us_;
  return end_us_;
}

std::int64_t LogPlayback::position(Clock::time_point now) {
  std::lock_guard lock(mutex_);
  return positionLocked(now);
}

bool LogPlayback::onPageText(const std::string& text, Clock::time_point now) {
  const nlohmann::json msg = nlohmann::json::parse(text, nullptr, /*allow_exceptions=*/false);
  if (!msg.is_object()) return false;
  std::lock_guard lock(mutex_);
  anchor_us_ = positionLocked(now);
  anchor_time_ = now;
  if (const auto it = msg.find("seek_s"); it != msg.end() && it->is_number() && std::isfinite(it->get<double>())) {
    anchor_us_ = std::clamp(start_us_ + static_cast<std::int64_t>(it->get<double>() * 1e6), start_us_, end_us_);
    return true;
  }
  if (const auto it = msg.find("play"); it != msg.end() && it->is_boolean()) {
    playing_ = it->get<bool>();
    if (playing_ && anchor_us_ >= end_us_) anchor_us_ = start_us_;  // play at the end starts over
    return true;
  }
  if (const auto it = msg.find("speed"); it != msg.end() && it->is_number()) {
    const double speed = it->get<double>();
    if (!(speed > 0.0 && speed <= 100.0)) return false;
    speed_ = speed;
    return true;
  }
  return false;
}

nlohmann::json LogPlayback::state(Clock::time_point now) {
  std::lock_guard lock(mutex_);
  const std::int64_t t_us = positionLocked(now);
  return {{"position_s", static_cast<double>(t_us - start_us_) * 1e-6},
          {"duration_s", static_cast<double>(end_us_ - start_us_) * 1e-6},
          {"playing", playing_},
          {"speed", speed_}};
}

}  // namespace cosmik::viz
