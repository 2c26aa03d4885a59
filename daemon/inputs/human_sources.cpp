#include "daemon/inputs/human_sources.hpp"

namespace cosmik::daemon {

HumanSources::HumanSources(const HumanInputConfig& config)
    : config_(config.sources),
      max_age_ns_(std::chrono::duration_cast<std::chrono::nanoseconds>(config.max_age).count()),
      state_(config.sources.size()) {}

int HumanSources::find(const std::string& name) const {
  for (std::size_t i = 0; i < config_.size(); ++i)
    if (config_[i].name == name) return static_cast<int>(i);
  return -1;
}

std::string HumanSources::accept(int index, std::int64_t utime_us, std::int64_t sequence, std::int64_t capture_ns) {
  State& s = state_[static_cast<std::size_t>(index)];
  // The planner takes the newest frame written: an older one arriving late (a repeat, a
  // reordering relay) would replace where the person is now with where they were.
  if (s.last_utime_us >= 0 && utime_us <= s.last_utime_us)
    return "utime: not newer than the last accepted frame of '" + config_[static_cast<std::size_t>(index)].name + "' (" +
           std::to_string(s.last_utime_us - utime_us) + " us older: repeated or out of order)";
  // A sequence that goes back with a newer capture time is an estimator that restarted.
  if (s.last_sequence >= 0 && sequence > s.last_sequence) gaps_ += static_cast<std::uint64_t>(sequence - s.last_sequence) - 1;
  s.last_utime_us = utime_us;
  s.last_sequence = sequence;
  s.last_capture_ns = capture_ns;
  return "";
}

bool HumanSources::follow(int index, std::int64_t now_ns) {
  for (int i = 0; i < index; ++i) {
    const State& s = state_[static_cast<std::size_t>(i)];
    if (s.last_capture_ns >= 0 && now_ns - s.last_capture_ns <= max_age_ns_) return false;
  }
  followed_ = config_[static_cast<std::size_t>(index)].name;
  return true;
}

}  // namespace cosmik::daemon
