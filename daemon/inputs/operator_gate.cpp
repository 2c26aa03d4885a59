#include "daemon/inputs/operator_gate.hpp"

#include <chrono>

namespace cosmik::daemon {

OperatorGate::OperatorGate(const OperatorConfig& config, const lcmtypes::OperatorKey& key) : config_(config), key_(key) {}

std::string OperatorGate::admit(std::string_view channel, const std::uint8_t* encoded, std::size_t size,
                                const operator_auth_t& auth, std::int64_t utime_us, ReceiveTime now) {
  if (!lcmtypes::operatorMacValid(key_, channel, encoded, size))
    return "auth.mac: not signed with the operator key (client '" + auth.client + "')";
  if (auth.client.empty()) return "auth.client: empty";
  const auto it = last_counter_.find(auth.client);
  if (it != last_counter_.end() && auth.counter <= it->second)
    return "auth.counter: " + std::to_string(auth.counter) + " not above " + std::to_string(it->second) + ", the last from '" +
           auth.client + "': a replay";
  const std::int64_t age_us = saturatingSub(now.wall_us, utime_us);
  const auto max_age_us = std::chrono::duration_cast<std::chrono::microseconds>(config_.max_age).count();
  const auto max_future_us = std::chrono::duration_cast<std::chrono::microseconds>(config_.max_future).count();
  if (age_us > max_age_us)
    return "utime: published " + std::to_string(age_us / 1000) + " ms ago (operator.max_age_ms " +
           std::to_string(config_.max_age.count()) + "): a replay or a slow clock";
  if (-age_us > max_future_us)
    return "utime: " + std::to_string(-age_us / 1000) + " ms in the future (operator.max_future_ms " +
           std::to_string(config_.max_future.count()) + ")";
  if (it == last_counter_.end()) {
    if (last_counter_.size() >= kMaxClients) return "auth.client: '" + auth.client + "' is one client too many";
    last_counter_.emplace(auth.client, auth.counter);
  } else {
    it->second = auth.counter;
  }
  return "";
}

}  // namespace cosmik::daemon
