#pragma once
// What cosmik-viz has received: one TimedHistory per channel it draws, fed from live LCM or from
// a log file alike. Every datagram passes the wire check before it is decoded; refused ones are
// counted, never drawn. Not thread-safe: the owner serialises access.
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "cosmik/goal_t.hpp"
#include "cosmik/human_capsules_t.hpp"
#include "cosmik/plan_t.hpp"
#include "cosmik/robot_state_t.hpp"
#include "cosmik/rollouts_t.hpp"
#include "cosmik/scene_t.hpp"
#include "cosmik/status_t.hpp"
#include "daemon/config/daemon_config.hpp"
#include "tools/viz/timed_history.hpp"

namespace cosmik::viz {

class ChannelStore {
 public:
  explicit ChannelStore(const daemon::LcmChannels& channels) : channels_(channels) {}

  /// Decodes `data` if `channel` is one the view draws. False for other channels and for
  /// datagrams the wire check refuses (counted in rejected()).
  bool accept(const std::string& channel, std::int64_t t_us, const void* data, int size);

  /// Forgets messages received before `t_us`, keeping each channel's newest one before it.
  void dropBefore(std::int64_t t_us);

  /// The channels accept() decodes, for subscribing.
  [[nodiscard]] std::vector<std::string> channels() const;
  /// Earliest and latest receive time over every channel; {0, 0} when nothing was received. [us]
  [[nodiscard]] std::pair<std::int64_t, std::int64_t> timeSpan() const;
  [[nodiscard]] std::int64_t rejected() const { return rejected_; }

  TimedHistory<robot_state_t> robot_state;
  TimedHistory<plan_t> plan;
  TimedHistory<status_t> status;
  TimedHistory<human_capsules_t> human;
  TimedHistory<scene_t> scene;
  TimedHistory<goal_t> goal;
  TimedHistory<rollouts_t> rollouts;  ///< only while the daemon publishes them (lcm.rollouts_rate_hz)

 private:
  template <class Msg>
  bool decodeInto(TimedHistory<Msg>& history, std::int64_t t_us, const void* data, int size);

  daemon::LcmChannels channels_;
  std::int64_t rejected_ = 0;
};

}  // namespace cosmik::viz
