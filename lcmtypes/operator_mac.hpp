#pragma once
// Signing and checking of the messages that can move, stop or reconfigure the arm (goal_t,
// command_t, scene_t; their last field is an operator_auth_t). The MAC is HMAC-SHA256 with the
// operator key over the channel name, a NUL and every encoded byte before the MAC itself, so it
// binds the message to its channel and covers the client name and counter (replays are the
// receiver's check: lcmtypes/operator_auth_t.lcm).
#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace cosmik::lcmtypes {

inline constexpr std::size_t kOperatorMacBytes = 32;

/// The shared secret of cosmikd and its authorised clients: 32 bytes.
struct OperatorKey {
  std::array<std::uint8_t, 32> bytes{};
};

/// Reads a key file: 64 hexadecimal digits, optionally followed by a newline. With
/// `require_private` (the daemon), a file that users outside its owner and group may read or
/// write is refused. Throws std::runtime_error naming the file and the reason.
[[nodiscard]] OperatorKey loadOperatorKey(const std::string& path, bool require_private);

/// The MAC the last kOperatorMacBytes of `encoded` must hold (size must exceed them).
[[nodiscard]] std::array<std::uint8_t, kOperatorMacBytes> operatorMac(const OperatorKey& key, std::string_view channel,
                                                                      const std::uint8_t* encoded, std::size_t size);

/// Whether the last kOperatorMacBytes of `encoded` are its MAC (compared in constant time).
[[nodiscard]] bool operatorMacValid(const OperatorKey& key, std::string_view channel, const std::uint8_t* encoded,
                                    std::size_t size);

/// A client's signer: its name, the key, and a counter that only grows (the wall clock in
/// microseconds, or one more than the last when the clock has not advanced), so every message
/// of every run of a client on one host counts up.
class OperatorSigner {
 public:
  OperatorSigner(const OperatorKey& key, std::string client);

  /// Fills msg.auth (client, next counter, MAC) and returns the bytes to publish on `channel`.
  template <class Msg>
  std::vector<std::uint8_t> sign(Msg& msg, std::string_view channel) {
    msg.auth.client = client_;
    msg.auth.counter = nextCounter();
    for (auto& b : msg.auth.mac) b = 0;
    std::vector<std::uint8_t> buf(static_cast<std::size_t>(msg.getEncodedSize()));
    msg.encode(buf.data(), 0, static_cast<int>(buf.size()));
    const auto mac = operatorMac(key_, channel, buf.data(), buf.size());
    for (std::size_t i = 0; i < kOperatorMacBytes; ++i) {
      buf[buf.size() - kOperatorMacBytes + i] = mac[i];
      msg.auth.mac[i] = static_cast<std::int8_t>(mac[i]);
    }
    return buf;
  }

  [[nodiscard]] const std::string& client() const { return client_; }

 private:
  std::int64_t nextCounter();

  OperatorKey key_;
  std::string client_;
  std::int64_t last_counter_ = 0;
};

}  // namespace cosmik::lcmtypes
