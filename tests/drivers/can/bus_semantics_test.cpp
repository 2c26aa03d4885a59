// The behaviour every CanBus transport must share, run against the UDP loopback bus and the
// in-process bus.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cstring>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "drivers/can/inprocess_bus.hpp"
#include "drivers/can/loopback_bus.hpp"
#include "tests/drivers/can/test_ports.hpp"

namespace cosmik::can {
namespace {

using Clock = std::chrono::steady_clock;
using namespace std::chrono_literals;

// Builds `n` nodes of one bus; node `own_node` (if >= 0) receives its own frames; node 1 applies
// `filter_of_node_1`.
using Nodes = std::vector<std::unique_ptr<CanBus>>;

Nodes makeNodes(const std::string& kind, int n, int own_node = -1, const ReceiveFilter& filter_of_node_1 = {}) {
  Nodes nodes;
  if (kind == "loopback") {
    const std::uint16_t base = test::freshBasePort();
    for (int i = 0; i < n; ++i) {
      LoopbackOptions o;
      o.bus_name = "test";
      o.base_port = base;
      o.node_count = n;
      o.node_index = i;
      o.receive_own = (i == own_node);
      if (i == 1) o.filter = filter_of_node_1;
      nodes.push_back(std::make_unique<LoopbackBus>(o));
    }
  } else {
    auto medium = std::make_shared<InProcessMedium>(256);
    for (int i = 0; i < n; ++i) {
      nodes.push_back(std::make_unique<InProcessBus>(medium, "mem" + std::to_string(i), i == own_node,
                                                     i == 1 ? filter_of_node_1 : ReceiveFilter{}));
    }
  }
  return nodes;
}

// Frame whose payload names its sender and sequence number.
CanFrame tagged(int sender, int seq, std::uint8_t len = 8) {
  CanFrame f;
  f.id = static_cast<std::uint32_t>(0x100 + sender);
  f.len = len;
  f.data[0] = static_cast<std::uint8_t>(sender);
  f.data[1] = static_cast<std::uint8_t>(seq);
  for (int i = 2; i < len; ++i) f.data[i] = static_cast<std::uint8_t>(sender * 31 + seq + i);
  return f;
}

// Receives until `want` frames have arrived (or a generous 2 s passed, to never hang).
std::vector<CanFrame> receiveN(CanBus& bus, int want) {
  std::vector<CanFrame> got(static_cast<std::size_t>(want) + 8);
  int n = 0;
  const auto give_up = Clock::now() + 2s;
  while (n < want && Clock::now() < give_up) n += bus.receive(got.data() + n, want - n, give_up);
  got.resize(static_cast<std::size_t>(n));
  return got;
}

// Drains whatever else is pending after a short grace period.
int drainExtra(CanBus& bus) {
  CanFrame buf[16];
  int total = 0;
  for (int r; (r = bus.receive(buf, 16, Clock::now() + 20ms)) > 0;) total += r;
  return total;
}

class BusSemantics : public ::testing::TestWithParam<std::string> {};

TEST_P(BusSemantics, TwoNodesEveryFrameArrivesInOrderNotAtSender) {
  Nodes nodes = makeNodes(GetParam(), 2);
  constexpr int kFrames = 50;
  for (int s = 0; s < kFrames; ++s) ASSERT_TRUE(nodes[0]->send(tagged(0, s)));
  const auto got = receiveN(*nodes[1], kFrames);
  ASSERT_EQ(got.size(), static_cast<std::size_t>(kFrames));
  for (int s = 0; s < kFrames; ++s) {
    const CanFrame want = tagged(0, s);
    EXPECT_EQ(got[s].id, want.id);
    EXPECT_EQ(got[s].len, want.len);
    EXPECT_EQ(got[s].data, want.data) << "frame " << s;
    EXPECT_FALSE(got[s].fd);
  }
  EXPECT_EQ(drainExtra(*nodes[0]), 0) << "sender must not receive its own frames";
  EXPECT_EQ(drainExtra(*nodes[1]), 0);
  EXPECT_EQ(nodes[0]->stats().tx, static_cast<std::uint64_t>(kFrames));
  EXPECT_EQ(nodes[1]->stats().rx, static_cast<std::uint64_t>(kFrames));
}

TEST_P(BusSemantics, ThreeNodesEachGetsAllOthersFramesPerSenderOrder) {
  Nodes nodes = makeNodes(GetParam(), 3);
  constexpr int kPerSender = 20;
  for (int s = 0; s < kPerSender; ++s) {
    for (int i = 0; i < 3; ++i) ASSERT_TRUE(nodes[i]->send(tagged(i, s)));
  }
  for (int me = 0; me < 3; ++me) {
    const auto got = receiveN(*nodes[me], 2 * kPerSender);
    ASSERT_EQ(got.size(), static_cast<std::size_t>(2 * kPerSender)) << "node " << me;
    int next_seq[3] = {0, 0, 0};
    for (const CanFrame& f : got) {
      const int sender = f.data[0];
      ASSERT_NE(sender, me) << "node " << me << " received its own frame";
      ASSERT_LT(sender, 3);
      EXPECT_EQ(f.data[1], next_seq[sender]) << "order from sender " << sender << " at node " << me;
      EXPECT_EQ(f.data, tagged(sender, next_seq[sender]).data);
      ++next_seq[sender];
    }
    EXPECT_EQ(drainExtra(*nodes[me]), 0);
  }
}

TEST_P(BusSemantics, ReceiveOwnDeliversOwnFramesToo) {
  Nodes nodes = makeNodes(GetParam(), 2, /*own_node=*/0);
  ASSERT_TRUE(nodes[0]->send(tagged(0, 1)));
  const auto own = receiveN(*nodes[0], 1);
  ASSERT_EQ(own.size(), 1u);
  EXPECT_EQ(own[0].data, tagged(0, 1).data);
  ASSERT_EQ(receiveN(*nodes[1], 1).size(), 1u);
}

TEST_P(BusSemantics, FdFramesWith64BytesAndExtendedIdsTravel) {
  Nodes nodes = makeNodes(GetParam(), 2);
  CanFrame fd;
  fd.id = 0x1ABCDEF1;
  fd.extended = true;
  fd.fd = true;
  fd.brs = true;
  fd.len = 64;
  for (int i = 0; i < 64; ++i) fd.data[i] = static_cast<std::uint8_t>(255 - i);
  CanFrame fd12 = fd;
  fd12.len = 12;
  fd12.brs = false;
  fd12.extended = false;
  fd12.id = 0x7FF;
  const CanFrame empty = tagged(1, 0, 0);
  ASSERT_TRUE(nodes[1]->send(fd));
  ASSERT_TRUE(nodes[1]->send(fd12));
  ASSERT_TRUE(nodes[1]->send(empty));
  const auto got = receiveN(*nodes[0], 3);
  ASSERT_EQ(got.size(), 3u);
  EXPECT_TRUE(got[0].fd);
  EXPECT_TRUE(got[0].brs);
  EXPECT_TRUE(got[0].extended);
  EXPECT_EQ(got[0].id, 0x1ABCDEF1u);
  EXPECT_EQ(got[0].len, 64);
  EXPECT_EQ(got[0].data, fd.data);
  EXPECT_TRUE(got[1].fd);
  EXPECT_FALSE(got[1].brs);
  EXPECT_EQ(got[1].len, 12);
  EXPECT_EQ(0, std::memcmp(got[1].data.data(), fd.data.data(), 12));
  EXPECT_FALSE(got[2].fd);
  EXPECT_EQ(got[2].len, 0);
}

TEST_P(BusSemantics, InvalidFramesAreRefusedAndCounted) {
  Nodes nodes = makeNodes(GetParam(), 2);
  CanFrame bad = tagged(0, 0);
  bad.len = 9;
  EXPECT_FALSE(nodes[0]->send(bad));
  CanFrame bad_id = tagged(0, 0);
  bad_id.id = 0x800;
  EXPECT_FALSE(nodes[0]->send(bad_id));
  EXPECT_EQ(nodes[0]->stats().tx_invalid, 2u);
  EXPECT_EQ(nodes[0]->stats().tx, 0u);
  EXPECT_EQ(drainExtra(*nodes[1]), 0);
}

TEST_P(BusSemantics, ReceiveReturnsAtDeadlineWhenNothingArrives) {
  Nodes nodes = makeNodes(GetParam(), 2);
  CanFrame buf[4];
  const auto t0 = Clock::now();
  const auto deadline = t0 + 30ms;
  EXPECT_EQ(nodes[0]->receive(buf, 4, deadline), 0);
  const auto t1 = Clock::now();
  EXPECT_GE(t1, deadline) << "returned before the deadline";
  EXPECT_LT(t1 - deadline, 1s) << "far past the deadline (hang check, not a timing test)";

  // A deadline in the past drains without waiting.
  EXPECT_EQ(nodes[0]->receive(buf, 4, Clock::now() - 1s), 0);
}

TEST_P(BusSemantics, ReceiveStopsAtMaxAndKeepsTheRest) {
  Nodes nodes = makeNodes(GetParam(), 2);
  for (int s = 0; s < 5; ++s) ASSERT_TRUE(nodes[0]->send(tagged(0, s)));
  const auto first = receiveN(*nodes[1], 3);
  ASSERT_EQ(first.size(), 3u);
  const auto rest = receiveN(*nodes[1], 2);
  ASSERT_EQ(rest.size(), 2u);
  EXPECT_EQ(rest[0].data[1], 3);
  EXPECT_EQ(rest[1].data[1], 4);
}

TEST_P(BusSemantics, ReceivedFramesCarryARealtimeTimestamp) {
  Nodes nodes = makeNodes(GetParam(), 2);
  const auto before = std::chrono::system_clock::now().time_since_epoch();
  ASSERT_TRUE(nodes[0]->send(tagged(0, 0)));
  const auto got = receiveN(*nodes[1], 1);
  const auto after = std::chrono::system_clock::now().time_since_epoch();
  ASSERT_EQ(got.size(), 1u);
  EXPECT_GE(got[0].rx_timestamp, before);
  EXPECT_LE(got[0].rx_timestamp, after);
}

// A master's filter: two reply ids, one 29-bit id, a masked range.
ReceiveFilter replyFilter() {
  ReceiveFilter f;
  f.ids = {{0x11, kMaxExtendedId, false}, {0x12, kMaxExtendedId, false}, {0x1000, kMaxExtendedId, true},
           {0x300, 0x7F0, false}};
  return f;
}

CanFrame withId(std::uint32_t id, bool extended, int seq) {
  CanFrame f = tagged(0, seq);
  f.id = id;
  f.extended = extended;
  return f;
}

TEST_P(BusSemantics, AFilteredNodeGetsExactlyTheFramesItsFilterPassesInOrder) {
  Nodes nodes = makeNodes(GetParam(), 3, -1, replyFilter());
  struct Case {
    std::uint32_t id;
    bool extended;
    bool passes;
  };
  const Case cases[] = {{0x11, false, true},  {0x13, false, false}, {0x12, false, true},  {0x11, true, false},
                        {0x1000, true, true}, {0x1001, true, false}, {0x30A, false, true}, {0x310, false, false},
                        {0x7FF, false, false}, {0x12, false, true}};
  int passing = 0;
  for (int k = 0; k < static_cast<int>(std::size(cases)); ++k) {
    ASSERT_TRUE(nodes[0]->send(withId(cases[k].id, cases[k].extended, k)));
    passing += cases[k].passes ? 1 : 0;
  }
  const auto got = receiveN(*nodes[1], passing);
  ASSERT_EQ(got.size(), static_cast<std::size_t>(passing));
  std::size_t next = 0;
  for (int k = 0; k < static_cast<int>(std::size(cases)); ++k) {
    if (!cases[k].passes) continue;
    EXPECT_EQ(got[next].id, cases[k].id) << "case " << k;
    EXPECT_EQ(got[next].extended, cases[k].extended) << "case " << k;
    EXPECT_EQ(got[next].data[1], k) << "order";
    ++next;
  }
  EXPECT_EQ(drainExtra(*nodes[1]), 0) << "a refused frame came through";
  EXPECT_EQ(nodes[1]->stats().rx, static_cast<std::uint64_t>(passing)) << "refused frames are not received ones";
  EXPECT_EQ(drainExtra(*nodes[2]), static_cast<int>(std::size(cases))) << "an unfiltered node gets everything";
}

TEST_P(BusSemantics, ReceiveEndsAtItsDeadlineUnderAFloodOfRefusedFrames) {
  // Another node sends refused frames as fast as it can. Each call must end at its deadline
  // (generous bounds: this is a hang check on a shared machine, not a timing test). A frame the
  // filter passes gets through afterwards (during the flood the loopback bus's socket may
  // overflow and lose it, as any socket would: which is why SocketCAN filters in the kernel).
  Nodes nodes = makeNodes(GetParam(), 2, -1, replyFilter());
  std::atomic<bool> stop{false};
  std::atomic<std::uint64_t> flooded{0};
  std::thread flood([&] {
    for (int k = 0; !stop.load(std::memory_order_relaxed); ++k)
      if (nodes[0]->send(withId(0x200 + static_cast<std::uint32_t>(k % 0x100), false, k))) flooded.fetch_add(1);
  });
  CanFrame buf[4];
  int passed = 0;
  for (int call = 0; call < 20; ++call) {
    const auto deadline = Clock::now() + 5ms;
    passed += nodes[1]->receive(buf, 4, deadline);
    EXPECT_LT(Clock::now() - deadline, 500ms) << "call " << call << " ran far past its deadline";
  }
  // A drain (a deadline in the past) returns too.
  const auto t0 = Clock::now();
  passed += nodes[1]->receive(buf, 4, Clock::now() - 1s);
  EXPECT_LT(Clock::now() - t0, 500ms);
  stop = true;
  flood.join();
  EXPECT_EQ(passed, 0) << "a refused frame came through";
  EXPECT_GT(flooded.load(), 1000u) << "no flood to speak of";
  ASSERT_TRUE(nodes[0]->send(withId(0x11, false, 0)));
  const auto got = receiveN(*nodes[1], 1);
  ASSERT_EQ(got.size(), 1u);
  EXPECT_EQ(got[0].id, 0x11u);
}

INSTANTIATE_TEST_SUITE_P(Transports, BusSemantics, ::testing::Values("loopback", "inprocess"),
                         [](const auto& info) { return info.param; });

}  // namespace
}  // namespace cosmik::can
