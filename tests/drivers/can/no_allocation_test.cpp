// send()/sendBurst()/receive()/takeErrorEvents() and the motor codec must not allocate: they run in the
// torque thread. Counts global operator new calls around the hot path.
#include <gtest/gtest.h>

#include <array>
#include <chrono>
#include <span>
#include <string>

#include "drivers/can/inprocess_bus.hpp"
#include "drivers/can/loopback_bus.hpp"
#include "drivers/motor/mit_codec.hpp"
#include "tests/drivers/can/test_ports.hpp"
#include "tests/support/allocation_counter.hpp"


namespace cosmik::can {
namespace {

using Clock = std::chrono::steady_clock;
using namespace std::chrono_literals;

/// How the cycles hand their frames over: send() each, or sendBurst() for all 7 with every
/// receive() taking one frame, so bursts are also read across calls.
enum class Handover { kFrameByFrame, kBurst };

/// Sends `frames` as `how` says; false if any was refused.
bool sendAll(CanBus& bus, std::span<const CanFrame> frames, Handover how) {
  if (how == Handover::kBurst) {
    std::array<bool, 8> accepted{};
    return bus.sendBurst(frames, std::span<bool>(accepted).first(frames.size())) == static_cast<int>(frames.size());
  }
  for (const CanFrame& f : frames)
    if (!bus.send(f)) return false;
  return true;
}

// One simulated control cycle: 7 commands out, 7 replies back, error events drained.
long allocationsInCycles(CanBus& controller, CanBus& motors, Handover how = Handover::kFrameByFrame) {
  const MotorRanges r = rangesFor(MotorModel::kDm4340);
  const auto batch = [how](int got) { return how == Handover::kBurst ? 1 : 7 - got; };
  CanFrame tx[7];
  CanFrame rx[8];
  CanErrorEvent ev[4];
  const cosmik::test::AllocationCounter counter;
  for (int cycle = 0; cycle < 50; ++cycle) {
    for (std::uint32_t j = 0; j < 7; ++j) {
      CanFrame& f = tx[j];
      f = CanFrame{};
      f.id = 0x01 + j;
      f.len = 8;
      const auto bytes = encodeCommand(MitCommand{0.1 * j, 0.0, 20.0, 1.0, 0.5}, r);
      for (int i = 0; i < 8; ++i) f.data[i] = bytes[i];
    }
    if (!sendAll(controller, tx, how)) return -1;
    int got = 0;
    const auto deadline = Clock::now() + 1s;
    while (got < 7 && Clock::now() < deadline) got += motors.receive(rx + got, batch(got), deadline);
    if (got != 7) return -2;
    for (int j = 0; j < 7; ++j) {
      tx[j] = rx[j];
      tx[j].id = 0x11 + static_cast<std::uint32_t>(j);
    }
    if (!sendAll(motors, tx, how)) return -3;
    got = 0;
    while (got < 7 && Clock::now() < deadline) got += controller.receive(rx + got, batch(got), deadline);
    if (got != 7) return -4;
    for (int j = 0; j < 7; ++j) {
      const auto d = decodeReply(std::span<const std::uint8_t>(rx[j].data.data(), 8), MotorFamily::kDamiao, r);
      if (!d) return -5;
    }
    (void)controller.takeErrorEvents(ev, 4);
    (void)controller.stats();
  }
  return static_cast<long>(counter.count());
}

TEST(NoAllocation, CounterSeesAllocations) {
  std::size_t size = 0;
  std::uint64_t seen = 0;
  {
    const cosmik::test::AllocationCounter counter;
    std::string s(100, 'x');  // beyond the small-string buffer
    size = s.size();
    seen = counter.count();
  }
  EXPECT_GT(seen, 0u) << size;
}

TEST(NoAllocation, LoopbackBusCycle) {
  const std::uint16_t base = test::freshBasePort();
  LoopbackOptions a;
  a.base_port = base;
  LoopbackOptions b = a;
  b.node_index = 1;
  LoopbackBus controller(a), motors(b);
  EXPECT_EQ(allocationsInCycles(controller, motors), 0);
}

TEST(NoAllocation, InProcessBusCycle) {
  auto medium = std::make_shared<InProcessMedium>(64);
  InProcessBus controller(medium, "ctl"), motors(medium, "motors");
  EXPECT_EQ(allocationsInCycles(controller, motors), 0);
}

// A master's filter (the seven reply ids) applied on the way in, in user space on these buses.
ReceiveFilter replyIds() {
  ReceiveFilter f;
  f.error_classes = kMasterErrorClasses;
  for (std::uint32_t j = 0; j < 7; ++j) f.ids.push_back({0x11 + j, kMaxExtendedId, false});
  return f;
}

/// Cycles between a filtering loopback controller and its motors' node.
long filteredLoopbackAllocations(Handover how) {
  const std::uint16_t base = test::freshBasePort();
  LoopbackOptions a;
  a.base_port = base;
  a.filter = replyIds();
  LoopbackOptions b;
  b.base_port = base;
  b.node_index = 1;
  LoopbackBus controller(a), motors(b);
  return allocationsInCycles(controller, motors, how);
}

TEST(NoAllocation, FilteredLoopbackBusCycle) { EXPECT_EQ(filteredLoopbackAllocations(Handover::kFrameByFrame), 0); }

TEST(NoAllocation, FilteredLoopbackBusBurstCycle) { EXPECT_EQ(filteredLoopbackAllocations(Handover::kBurst), 0); }

TEST(NoAllocation, FilteredInProcessBusCycle) {
  auto medium = std::make_shared<InProcessMedium>(64);
  InProcessBus controller(medium, "ctl", false, replyIds()), motors(medium, "motors");
  EXPECT_EQ(allocationsInCycles(controller, motors), 0);
}

}  // namespace
}  // namespace cosmik::can
