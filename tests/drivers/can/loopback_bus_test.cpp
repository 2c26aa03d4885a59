#include "drivers/can/loopback_bus.hpp"

#include <gtest/gtest.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <system_error>
#include <thread>
#include <vector>

#include "drivers/can/socket_util.hpp"
#include "tests/drivers/can/test_ports.hpp"

namespace cosmik::can {
namespace {

using Clock = std::chrono::steady_clock;
using namespace std::chrono_literals;

LoopbackOptions node(std::uint16_t base, int index, int count = 2) {
  LoopbackOptions o;
  o.bus_name = "arm";
  o.base_port = base;
  o.node_count = count;
  o.node_index = index;
  return o;
}

/// A plain UDP socket bound to 127.0.0.1:port (a node's port, to impersonate or to listen as
/// it), or -1.
int boundUdpSocket(std::uint16_t port) {
  const int s = ::socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0);
  const sockaddr_in self = detail::loopbackAddress(port);
  if (s >= 0 && ::bind(s, reinterpret_cast<const sockaddr*>(&self), sizeof(self)) != 0) {
    ::close(s);
    return -1;
  }
  return s;
}

CanFrame seqFrame(std::uint32_t id, int seq, bool fd) {
  CanFrame f;
  f.id = id;
  f.fd = fd;
  const int n = fd ? 64 : 8;
  f.len = static_cast<std::uint8_t>(n);
  for (std::size_t i = 0; i < f.data.size(); ++i) {
    f.data[i] = static_cast<int>(i) < n ? static_cast<std::uint8_t>(seq + static_cast<int>(i)) : 0;
  }
  f.data[0] = static_cast<std::uint8_t>(seq);
  return f;
}

// Child process: node 1. Announces itself, checks the parent's frames, answers with its own.
// Exit code 0 = every check passed; otherwise the number of the failed check.
int childMain(std::uint16_t base, int frames) {
  LoopbackBus bus(node(base, 1));
  CanFrame hello;
  hello.id = 0x7F0;
  hello.len = 1;
  // Repeat the hello until the parent's first data frame shows it was heard.
  CanFrame buf[8];
  int got = 0;
  int expect_seq = 0;
  const auto give_up = Clock::now() + 10s;
  while (got == 0 && Clock::now() < give_up) {
    if (!bus.send(hello)) return 2;
    got = bus.receive(buf, 1, Clock::now() + 20ms);
  }
  if (got == 0) return 3;
  int total = 0;
  for (;;) {
    for (int i = 0; i < got; ++i) {
      const CanFrame want = seqFrame(0x200, expect_seq, expect_seq % 2 == 1);
      if (buf[i].id != want.id || buf[i].fd != want.fd || buf[i].len != want.len ||
          buf[i].data != want.data) {
        return 4;
      }
      ++expect_seq;
    }
    total += got;
    if (total >= frames || Clock::now() > give_up) break;
    got = bus.receive(buf, std::min(8, frames - total), give_up);
  }
  if (total != frames) return 5;
  for (int s = 0; s < frames; ++s) {
    if (!bus.send(seqFrame(0x300, s, s % 3 == 0))) return 6;
  }
  return 0;
}

TEST(LoopbackBus, TwoProcessesExchangeFramesInOrder) {
  const std::uint16_t base = test::freshBasePort();
  constexpr int kFrames = 40;
  LoopbackBus parent(node(base, 0));
  const pid_t pid = ::fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) ::_exit(childMain(base, kFrames));

  // Wait for the child's hello, then send our frames.
  CanFrame buf[8];
  int n = 0;
  const auto give_up = Clock::now() + 10s;
  while (n == 0 && Clock::now() < give_up) n = parent.receive(buf, 1, give_up);
  ASSERT_EQ(n, 1);
  ASSERT_EQ(buf[0].id, 0x7F0u);
  for (int s = 0; s < kFrames; ++s) ASSERT_TRUE(parent.send(seqFrame(0x200, s, s % 2 == 1)));

  int expect = 0;
  while (expect < kFrames && Clock::now() < give_up) {
    const int r = parent.receive(buf, std::min(8, kFrames - expect), give_up);
    for (int i = 0; i < r; ++i) {
      if (buf[i].id == 0x7F0u) continue;  // late hellos
      const CanFrame want = seqFrame(0x300, expect, expect % 3 == 0);
      EXPECT_EQ(buf[i].id, want.id);
      EXPECT_EQ(buf[i].fd, want.fd);
      EXPECT_EQ(buf[i].data, want.data) << "frame " << expect;
      ++expect;
    }
  }
  EXPECT_EQ(expect, kFrames) << "rx " << parent.stats().rx << " invalid " << parent.stats().rx_invalid
                             << " dropped " << parent.stats().rx_dropped;
  int status = 0;
  ASSERT_EQ(::waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 0) << "child check failed";
}

TEST(LoopbackBus, DatagramsFromOutsideTheBusAreDiscarded) {
  const std::uint16_t base = test::freshBasePort();
  LoopbackBus a(node(base, 0));
  // A stranger on 127.0.0.1 with an unrelated port sends a well-formed datagram to node 0.
  const int s = ::socket(AF_INET, SOCK_DGRAM, 0);
  ASSERT_GE(s, 0);
  const sockaddr_in to = detail::loopbackAddress(a.port());
  const std::uint8_t dgram[11] = {'C', 'K', 1, 0, 1, 1, 0x10, 0, 0, 0, 0xAB};
  ASSERT_EQ(::sendto(s, dgram, sizeof(dgram), 0, reinterpret_cast<const sockaddr*>(&to), sizeof(to)),
            static_cast<ssize_t>(sizeof(dgram)));
  ::close(s);
  CanFrame buf[2];
  EXPECT_EQ(a.receive(buf, 2, Clock::now() + 50ms), 0);
  EXPECT_EQ(a.stats().rx_invalid, 1u);
}

TEST(LoopbackBus, MalformedDatagramFromPeerPortIsDiscarded) {
  const std::uint16_t base = test::freshBasePort();
  LoopbackBus a(node(base, 0));
  // Impersonate node 1 with a wrong length byte.
  const int s = boundUdpSocket(static_cast<std::uint16_t>(base + 1));
  ASSERT_GE(s, 0);
  const sockaddr_in to = detail::loopbackAddress(a.port());
  const std::uint8_t dgram[11] = {'C', 'K', 1, 0, 1, 5, 0x10, 0, 0, 0, 0xAB};  // says 5, has 1
  ASSERT_GT(::sendto(s, dgram, sizeof(dgram), 0, reinterpret_cast<const sockaddr*>(&to), sizeof(to)), 0);
  ::close(s);
  CanFrame buf[2];
  EXPECT_EQ(a.receive(buf, 2, Clock::now() + 50ms), 0);
  EXPECT_EQ(a.stats().rx_invalid, 1u);
}

TEST(LoopbackBus, RefusedFramesNeverQueueAndStraysAreReadThroughABatchAtATime) {
  // The kernel applies the filter (a socket filter on the id), so refused frames never reach
  // the socket: a flood of them cannot stand between a reply and its reader, as on SocketCAN.
  const std::uint16_t base = test::freshBasePort();
  LoopbackOptions filtered = node(base, 0);
  filtered.filter.ids = {{0x11, kMaxExtendedId, false}};
  LoopbackBus a(filtered);
  LoopbackBus b(node(base, 1));
  for (int k = 0; k < 10; ++k) ASSERT_TRUE(b.send(seqFrame(0x200, k, false)));
  ASSERT_TRUE(b.send(seqFrame(0x11 | 0x100, 7, false)));  // differs in a high id bit only
  ASSERT_TRUE(b.send(seqFrame(0x11, 98, false)));
  std::this_thread::sleep_for(20ms);  // all sent
  CanFrame buf[4];
  EXPECT_EQ(a.receive(buf, 4, Clock::now() - 1s), 1) << "past its deadline, the passing frame is the first in the socket";
  EXPECT_EQ(buf[0].data[0], 98);
  EXPECT_EQ(a.stats().rx_invalid, 0u) << "refused is not malformed";

  // What the kernel cannot judge (datagrams from outside the bus) goes up and is counted; a
  // call past its deadline reads at most `max` of them before it returns, the next goes on.
  const int stray = ::socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0);
  ASSERT_GE(stray, 0);
  const sockaddr_in to = detail::loopbackAddress(base);
  const std::uint8_t junk[3] = {1, 2, 3};
  for (int k = 0; k < 10; ++k)
    ASSERT_EQ(::sendto(stray, junk, sizeof junk, 0, reinterpret_cast<const sockaddr*>(&to), sizeof to), 3);
  ::close(stray);
  ASSERT_TRUE(b.send(seqFrame(0x11, 97, false)));
  std::this_thread::sleep_for(20ms);
  EXPECT_EQ(a.receive(buf, 4, Clock::now() - 1s), 0) << "4 strays read, then it returned";
  EXPECT_EQ(a.receive(buf, 4, Clock::now() - 1s), 0);
  EXPECT_EQ(a.receive(buf, 4, Clock::now() - 1s), 1) << "the last 2 strays, then the passing frame";
  EXPECT_EQ(buf[0].data[0], 97);
  EXPECT_EQ(a.stats().rx_invalid, 10u);
}

TEST(LoopbackBus, ABurstIsOneDatagramWhoseFramesAreFilteredAndReturnedInOrderAcrossCalls) {
  const std::uint16_t base = test::freshBasePort();
  // On the wire: one datagram per peer for the whole burst, so the peer wakes once.
  {
    const int peer = boundUdpSocket(static_cast<std::uint16_t>(base + 1));
    ASSERT_GE(peer, 0);
    LoopbackBus a(node(base, 0));
    std::vector<CanFrame> burst;
    for (int k = 0; k < 7; ++k) burst.push_back(seqFrame(0x11 + static_cast<std::uint32_t>(k), k, k == 3));
    std::array<bool, 7> accepted{};
    ASSERT_EQ(a.sendBurst(burst, accepted), 7);
    EXPECT_TRUE(std::all_of(accepted.begin(), accepted.end(), [](bool b) { return b; }));
    EXPECT_EQ(a.stats().tx, 7u);
    std::array<std::uint8_t, kLoopbackMaxDatagramBytes + 1> buf{};
    const ssize_t n = ::recv(peer, buf.data(), buf.size(), MSG_DONTWAIT);
    EXPECT_EQ(n, static_cast<ssize_t>(6 * (kLoopbackHeaderBytes + 8) + kLoopbackHeaderBytes + 64));
    EXPECT_LT(::recv(peer, buf.data(), buf.size(), MSG_DONTWAIT), 0) << "a second datagram";
    ::close(peer);
  }
  // Through the bus: the kernel's filter passes a burst up whole; receive() drops the frames its
  // filter refuses and returns the others in order, across calls when `max` is smaller.
  LoopbackOptions filtered = node(base, 0);
  filtered.filter.ids = {{0x10, 0x7F0, false}};  // 0x10..0x1F
  LoopbackBus a(filtered);
  LoopbackBus b(node(base, 1));
  std::vector<CanFrame> burst;
  for (int k = 0; k < 6; ++k) burst.push_back(seqFrame(k == 2 ? 0x200 : 0x11 + static_cast<std::uint32_t>(k), k, false));
  std::array<bool, 6> accepted{};
  ASSERT_EQ(b.sendBurst(burst, accepted), 6);
  CanFrame got[8];
  ASSERT_EQ(a.receive(got, 1, Clock::now() + 1s), 1);
  EXPECT_EQ(got[0].id, 0x11u);
  EXPECT_GT(got[0].rx_timestamp.count(), 0);
  ASSERT_EQ(a.receive(got, 8, Clock::now() - 1s), 4) << "the rest of the burst, the refused frame left out";
  const std::uint32_t want[4] = {0x12, 0x14, 0x15, 0x16};
  for (int i = 0; i < 4; ++i) {
    EXPECT_EQ(got[i].id, want[i]) << i;
    EXPECT_EQ(got[i].data[0], i == 0 ? 1 : i + 2) << i;
  }
  EXPECT_EQ(a.stats().rx, 5u);
  EXPECT_EQ(a.stats().rx_invalid, 0u);

  // An invalid frame in a burst is refused alone; the others go.
  std::vector<CanFrame> mixed = {seqFrame(0x11, 0, false), seqFrame(0x12, 1, false)};
  mixed[0].len = 9;  // not a classic length
  std::array<bool, 2> ok{};
  EXPECT_EQ(b.sendBurst(mixed, ok), 1);
  EXPECT_FALSE(ok[0]);
  EXPECT_TRUE(ok[1]);
  EXPECT_EQ(b.stats().tx_invalid, 1u);
  ASSERT_EQ(a.receive(got, 8, Clock::now() + 1s), 1);
  EXPECT_EQ(got[0].id, 0x12u);
}

TEST(LoopbackBus, PeerThatIsNotUpJustMissesFrames) {
  const std::uint16_t base = test::freshBasePort();
  LoopbackBus a(node(base, 0, 3));
  LoopbackBus b(node(base, 1, 3));  // node 2 never starts
  EXPECT_TRUE(a.send(seqFrame(0x10, 1, false)));
  CanFrame buf[2];
  EXPECT_EQ(b.receive(buf, 1, Clock::now() + 1s), 1);
  EXPECT_EQ(a.stats().tx_errors, 0u);
}

TEST(LoopbackBus, RejectsBadConfigurationAndTakenPortWithClearErrors) {
  const std::uint16_t base = test::freshBasePort();
  EXPECT_THROW(LoopbackBus(node(base, 2, 2)), std::system_error);
  EXPECT_THROW(LoopbackBus(node(base, 0, 1)), std::system_error);
  LoopbackBus first(node(base, 0));
  try {
    LoopbackBus second(node(base, 0));
    FAIL() << "binding the same node twice must fail";
  } catch (const std::system_error& e) {
    EXPECT_EQ(e.code().value(), EADDRINUSE);
    EXPECT_NE(std::string(e.what()).find("loopback:arm/0"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("127.0.0.1:" + std::to_string(base)), std::string::npos);
  }
}

TEST(LoopbackBus, BasePortFromNameIsStableAndInRange) {
  const std::uint16_t p = loopbackBasePort("can0");
  EXPECT_EQ(p, loopbackBasePort("can0"));
  EXPECT_NE(p, loopbackBasePort("can1"));
  for (const char* n : {"can0", "can1", "arm", "gripper", ""}) {
    const std::uint16_t q = loopbackBasePort(n);
    EXPECT_GE(q, 20000);
    EXPECT_LT(q + kLoopbackMaxNodes, 32768) << "must stay below the ephemeral range";
    EXPECT_EQ((q - 20000) % 16, 0);
  }
  LoopbackOptions o;
  o.bus_name = "can7";
  LoopbackBus b(o);
  EXPECT_EQ(b.port(), loopbackBasePort("can7"));
  EXPECT_EQ(b.name(), "loopback:can7/0");
}

}  // namespace
}  // namespace cosmik::can
