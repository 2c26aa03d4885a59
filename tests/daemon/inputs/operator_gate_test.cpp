// The operator gate: only messages signed with the key pass, each client's counter must rise
// (a replay is refused however often it comes), and publication times outside the window are
// refused; a refusal changes nothing.
#include <gtest/gtest.h>

#include "cosmik/command_t.hpp"
#include "cosmik/goal_t.hpp"
#include "daemon/inputs/operator_gate.hpp"

namespace cosmik::daemon {
namespace {

constexpr std::int64_t kNowUs = 1'800'000'000'000'000;

lcmtypes::OperatorKey key(std::uint8_t fill) {
  lcmtypes::OperatorKey k;
  k.bytes.fill(fill);
  return k;
}

ReceiveTime at(std::int64_t wall_us) { return {5'000'000'000, wall_us}; }

struct Signed {
  command_t msg;
  std::vector<std::uint8_t> bytes;
};

/// A STOP signed by `client` with `counter`, published at `utime_us`.
Signed command(const lcmtypes::OperatorKey& k, const std::string& client, std::int64_t counter, std::int64_t utime_us) {
  Signed s;
  s.msg.utime = utime_us;
  s.msg.command = command_t::COMMAND_STOP;
  s.msg.auth.client = client;
  s.msg.auth.counter = counter;
  s.bytes.resize(static_cast<std::size_t>(s.msg.getEncodedSize()));
  s.msg.encode(s.bytes.data(), 0, static_cast<int>(s.bytes.size()));
  const auto mac = lcmtypes::operatorMac(k, "COSMIK_COMMAND", s.bytes.data(), s.bytes.size());
  std::copy(mac.begin(), mac.end(), s.bytes.end() - 32);
  return s;
}

std::string admit(OperatorGate& gate, const Signed& s, std::int64_t now_us = kNowUs) {
  return gate.admit("COSMIK_COMMAND", s.bytes.data(), s.bytes.size(), s.msg.auth, s.msg.utime, at(now_us));
}

TEST(OperatorGate, SignedFreshMessagesWithRisingCountersPass) {
  OperatorGate gate(OperatorConfig{}, key(7));
  EXPECT_EQ(admit(gate, command(key(7), "cli@a", 10, kNowUs)), "");
  EXPECT_EQ(admit(gate, command(key(7), "cli@a", 11, kNowUs)), "");
  EXPECT_EQ(admit(gate, command(key(7), "cli@b", 3, kNowUs)), "") << "each client counts on its own";
}

TEST(OperatorGate, ReplaysAreRefusedAndRefusalsChangeNothing) {
  OperatorGate gate(OperatorConfig{}, key(7));
  const Signed first = command(key(7), "cli@a", 100, kNowUs);
  ASSERT_EQ(admit(gate, first), "");
  for (int i = 0; i < 3; ++i) EXPECT_NE(admit(gate, first).find("auth.counter: 100 not above 100, the last from 'cli@a': a replay"), std::string::npos);
  EXPECT_NE(admit(gate, command(key(7), "cli@a", 99, kNowUs)).find("a replay"), std::string::npos);
  // A forged message with a higher counter does not move the client's counter either.
  Signed forged = command(key(8), "cli@a", 1'000, kNowUs);
  EXPECT_NE(admit(gate, forged).find("auth.mac: not signed with the operator key (client 'cli@a')"), std::string::npos);
  EXPECT_EQ(admit(gate, command(key(7), "cli@a", 101, kNowUs)), "");
}

TEST(OperatorGate, AnyChangeToASignedMessageIsRefused) {
  OperatorGate gate(OperatorConfig{}, key(7));
  Signed s = command(key(7), "cli@a", 5, kNowUs);
  s.bytes[8 + 8] = command_t::COMMAND_RESUME;  // the command byte, after the hash and utime
  s.msg.command = command_t::COMMAND_RESUME;
  EXPECT_NE(admit(gate, s).find("auth.mac"), std::string::npos);
  const Signed ok = command(key(7), "cli@a", 5, kNowUs);
  EXPECT_NE(gate.admit("COSMIK_GOAL", ok.bytes.data(), ok.bytes.size(), ok.msg.auth, ok.msg.utime, at(kNowUs)).find("auth.mac"),
            std::string::npos)
      << "bound to its channel";
}

TEST(OperatorGate, PublicationTimesOutsideTheWindowAreRefused) {
  OperatorConfig c;
  c.max_age = std::chrono::milliseconds(1000);
  c.max_future = std::chrono::milliseconds(100);
  OperatorGate gate(c, key(7));
  EXPECT_NE(admit(gate, command(key(7), "cli@a", 1, kNowUs - 1'500'000)).find("utime: published 1500 ms ago (operator.max_age_ms 1000)"),
            std::string::npos);
  EXPECT_NE(admit(gate, command(key(7), "cli@a", 2, kNowUs + 200'000)).find("utime: 200 ms in the future (operator.max_future_ms 100)"),
            std::string::npos);
  EXPECT_NE(admit(gate, command(key(7), "cli@a", 3, std::numeric_limits<std::int64_t>::min())).find("ms ago"), std::string::npos);
  EXPECT_EQ(admit(gate, command(key(7), "cli@a", 1, kNowUs - 900'000)), "") << "the refused ones did not count";
}

TEST(OperatorGate, ClientsBeyondTheLimitAreRefused) {
  OperatorGate gate(OperatorConfig{}, key(7));
  for (std::size_t i = 0; i < OperatorGate::kMaxClients; ++i) {
    std::string client = std::to_string(i);  // (not "c" + ...: GCC 12 warns falsely of overlapping memcpy)
    client.insert(0, 1, 'c');
    ASSERT_EQ(admit(gate, command(key(7), client, 1, kNowUs)), "");
  }
  EXPECT_NE(admit(gate, command(key(7), "one-more", 1, kNowUs)).find("one client too many"), std::string::npos);
  EXPECT_EQ(admit(gate, command(key(7), "c0", 2, kNowUs)), "");
  EXPECT_NE(admit(gate, command(key(7), "", 1, kNowUs)).find("auth.client: empty"), std::string::npos);
}

}  // namespace
}  // namespace cosmik::daemon
