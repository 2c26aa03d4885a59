#include "tools/viz/channel_store.hpp"

#include <algorithm>

#include "lcmtypes/wire_check.hpp"

namespace cosmik::viz {

template <class Msg>
bool ChannelStore::decodeInto(TimedHistory<Msg>& history, std::int64_t t_us, const void* data, int size) {
  Msg msg;
  if (!lcmtypes::decodeChecked(data, size, msg).ok) {
    ++rejected_;
    return false;
  }
  history.push(t_us, std::move(msg));
  return true;
}

bool ChannelStore::accept(const std::string& channel, std::int64_t t_us, const void* data, int size) {
  if (channel == channels_.robot_state) return decodeInto(robot_state, t_us, data, size);
  if (channel == channels_.plan) return decodeInto(plan, t_us, data, size);
  if (channel == channels_.status) return decodeInto(status, t_us, data, size);
  if (channel == channels_.human_capsules) return decodeInto(human, t_us, data, size);
  if (channel == channels_.scene) return decodeInto(scene, t_us, data, size);
  if (channel == channels_.goal) return decodeInto(goal, t_us, data, size);
  if (channel == channels_.rollouts) return decodeInto(rollouts, t_us, data, size);
  return false;
}

void ChannelStore::dropBefore(std::int64_t t_us) {
  robot_state.dropBefore(t_us);
  plan.dropBefore(t_us);
  status.dropBefore(t_us);
  human.dropBefore(t_us);
  scene.dropBefore(t_us);
  goal.dropBefore(t_us);
  rollouts.dropBefore(t_us);
}

std::vector<std::string> ChannelStore::channels() const {
  return {channels_.robot_state, channels_.plan, channels_.status, channels_.human_capsules, channels_.scene,
          channels_.goal,       channels_.rollouts};
}

std::pair<std::int64_t, std::int64_t> ChannelStore::timeSpan() const {
  bool any = false;
  std::int64_t first = 0, last = 0;
  const auto widen = [&](const auto& history) {
    if (history.empty()) return;
    first = any ? std::min(first, history.front().t_us) : history.front().t_us;
    last = any ? std::max(last, history.back().t_us) : history.back().t_us;
    any = true;
  };
  widen(robot_state);
  widen(plan);
  widen(status);
  widen(human);
  widen(scene);
  widen(goal);
  widen(rollouts);
  return {first, last};
}

}  // namespace cosmik::viz
