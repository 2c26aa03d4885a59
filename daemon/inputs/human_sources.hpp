#pragma once
// The named estimators (human.sources) and what cosmikd knows of each: its newest capture time
// (a frame must be newer: repeats, replays and reorderings are refused per source, so one
// source's clock cannot shut out another's frames), its sequence gaps and its freshness; and
// which of them the planner follows: the first listed one whose data is fresh. A frame of any
// other listed source is checked and counted, then left out: two estimators are never mixed
// frame by frame.
#include <chrono>
#include <cstdint>
#include <string>
#include <vector>

#include "daemon/config/daemon_config.hpp"

namespace cosmik::daemon {

class HumanSources {
 public:
  explicit HumanSources(const HumanInputConfig& config);

  /// Index of the source named `name` in human.sources, or -1.
  [[nodiscard]] int find(const std::string& name) const;
  [[nodiscard]] const HumanSource& source(int index) const { return config_[static_cast<std::size_t>(index)]; }

  /// "" when a valid frame of source `index`, captured at `utime_us` (this host's clock) and
  /// numbered `sequence`, is newer than the source's last; then it becomes its last (arrived at
  /// `capture_ns`, CLOCK_MONOTONIC). Else why not.
  [[nodiscard]] std::string accept(int index, std::int64_t utime_us, std::int64_t sequence, std::int64_t capture_ns);

  /// Whether the planner follows source `index` at `now_ns`: no source listed before it is fresh.
  /// Call after accept(); remembers the answer for followedName().
  [[nodiscard]] bool follow(int index, std::int64_t now_ns);

  /// The source followed last ("" before the first frame).
  [[nodiscard]] const std::string& followedName() const { return followed_; }
  /// Frames missing from the sources' sequence numbers since start.
  [[nodiscard]] std::uint64_t sequenceGaps() const { return gaps_; }

 private:
  struct State {
    std::int64_t last_utime_us = -1;
    std::int64_t last_sequence = -1;
    std::int64_t last_capture_ns = -1;
  };

  std::vector<HumanSource> config_;
  std::int64_t max_age_ns_;
  std::vector<State> state_;
  std::string followed_;
  std::uint64_t gaps_ = 0;
};

}  // namespace cosmik::daemon
