#pragma once
// The door of the operator channel (goal_t, command_t, scene_t): a message passes only with a
// valid MAC from the operator key, a counter above the last one its client got through with and
// a publication time within the configured window. So a host that cannot read the key cannot
// command the arm, and a recorded message cannot be played again: not while cosmikd runs (the
// counter), nor after a restart (the age).
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <unordered_map>

#include "cosmik/operator_auth_t.hpp"
#include "daemon/config/daemon_config.hpp"
#include "daemon/inputs/input_validation.hpp"
#include "lcmtypes/operator_mac.hpp"

namespace cosmik::daemon {

class OperatorGate {
 public:
  /// Clients remembered at once; a new client beyond them is refused (only key holders get here).
  static constexpr std::size_t kMaxClients = 256;

  OperatorGate(const OperatorConfig& config, const lcmtypes::OperatorKey& key);

  /// "" when the message decoded into `auth` and `utime_us` from the bytes `encoded` received
  /// on `channel` may pass; then its counter becomes the client's last. Else why not (the
  /// client's state unchanged).
  [[nodiscard]] std::string admit(std::string_view channel, const std::uint8_t* encoded, std::size_t size,
                                  const operator_auth_t& auth, std::int64_t utime_us, ReceiveTime now);

 private:
  OperatorConfig config_;
  lcmtypes::OperatorKey key_;
  std::unordered_map<std::string, std::int64_t> last_counter_;  ///< per client
};

}  // namespace cosmik::daemon
