#include "drivers/can/inprocess_bus.hpp"

#include <gtest/gtest.h>
#include <linux/can/error.h>

#include <chrono>
#include <thread>

namespace cosmik::can {
namespace {

using Clock = std::chrono::steady_clock;
using namespace std::chrono_literals;

CanFrame frame(std::uint32_t id) {
  CanFrame f;
  f.id = id;
  f.len = 2;
  f.data[0] = 0x12;
  f.data[1] = 0x34;
  return f;
}

TEST(InProcessBus, InjectedBusOffIsCountedQueuedAndChangesState) {
  auto medium = std::make_shared<InProcessMedium>();
  InProcessBus a(medium, "a"), b(medium, "b");
  ::can_frame ef{};
  ef.can_id = CAN_ERR_BUSOFF | CAN_ERR_CRTL;
  ef.data[1] = CAN_ERR_CRTL_TX_PASSIVE;
  medium->injectErrorFrame(ef);
  ASSERT_TRUE(b.send(frame(0x11)));

  CanFrame buf[4];
  EXPECT_EQ(a.receive(buf, 4, Clock::now() + 50ms), 1) << "error frames are not returned as data";
  EXPECT_EQ(buf[0].id, 0x11u);
  const BusStats s = a.stats();
  EXPECT_EQ(s.error_frames, 1u);
  EXPECT_EQ(s.err_bus_off, 1u);
  EXPECT_EQ(s.err_controller, 1u);
  EXPECT_EQ(s.state, BusState::kBusOff);
  CanErrorEvent ev[4];
  ASSERT_EQ(a.takeErrorEvents(ev, 4), 1);
  EXPECT_EQ(ev[0].state, BusState::kBusOff);
  EXPECT_GT(ev[0].timestamp.count(), 0);
  EXPECT_EQ(a.takeErrorEvents(ev, 4), 0);

  ::can_frame restart{};
  restart.can_id = CAN_ERR_RESTARTED;
  medium->injectErrorFrame(restart);
  EXPECT_EQ(a.receive(buf, 4, Clock::now() - 1s), 0);
  EXPECT_EQ(a.stats().state, BusState::kActive);
  EXPECT_EQ(a.stats().err_other, 1u);
}

TEST(InProcessBus, AckErrorCountsWithoutStateChange) {
  auto medium = std::make_shared<InProcessMedium>();
  InProcessBus a(medium, "a");
  ::can_frame ef{};
  ef.can_id = CAN_ERR_ACK;
  medium->injectErrorFrame(ef);
  CanFrame buf[1];
  EXPECT_EQ(a.receive(buf, 1, Clock::now() - 1s), 0);
  EXPECT_EQ(a.stats().err_ack, 1u);
  EXPECT_EQ(a.stats().state, BusState::kActive);
}

TEST(InProcessBus, TheFilterWorksOnDeliveryAsTheKernelDoes) {
  // A refused frame takes no room in the receiver's queue, and error frames pass by class.
  auto medium = std::make_shared<InProcessMedium>(4);
  ReceiveFilter filter;
  filter.ids = {{0x11, kMaxExtendedId, false}};
  filter.error_classes = kMasterErrorClasses;
  InProcessBus a(medium, "a", false, filter), b(medium, "b");
  for (int k = 0; k < 100; ++k) ASSERT_TRUE(b.send(frame(0x200)));
  ASSERT_TRUE(b.send(frame(0x11)));
  ::can_frame prot{};
  prot.can_id = CAN_ERR_PROT | CAN_ERR_BUSERROR;
  medium->injectErrorFrame(prot);
  ::can_frame bus_off{};
  bus_off.can_id = CAN_ERR_BUSOFF;
  medium->injectErrorFrame(bus_off);
  CanFrame buf[4];
  EXPECT_EQ(a.receive(buf, 4, Clock::now() - 1s), 1);
  EXPECT_EQ(buf[0].id, 0x11u);
  const BusStats s = a.stats();
  EXPECT_EQ(s.rx_dropped, 0u) << "refused frames filled the queue";
  EXPECT_EQ(s.error_frames, 1u) << "the protocol error was not asked for";
  EXPECT_EQ(s.err_protocol, 0u);
  EXPECT_EQ(s.state, BusState::kBusOff);
}

TEST(InProcessBus, FullTransmitBufferRefusesAndCounts) {
  auto medium = std::make_shared<InProcessMedium>();
  InProcessBus a(medium, "a"), b(medium, "b");
  medium->setTransmitBufferFull(true);
  EXPECT_FALSE(a.send(frame(1)));
  EXPECT_FALSE(a.send(frame(2)));
  EXPECT_EQ(a.stats().tx_dropped, 2u);
  EXPECT_EQ(a.stats().tx, 0u);
  medium->setTransmitBufferFull(false);
  EXPECT_TRUE(a.send(frame(3)));
  CanFrame buf[4];
  ASSERT_EQ(b.receive(buf, 4, Clock::now() + 50ms), 1);
  EXPECT_EQ(buf[0].id, 3u);
}

TEST(InProcessBus, ReceiverOverrunDropsNewestAndCounts) {
  auto medium = std::make_shared<InProcessMedium>(4);
  InProcessBus a(medium, "a"), b(medium, "b");
  for (std::uint32_t i = 0; i < 6; ++i) ASSERT_TRUE(a.send(frame(i)));
  CanFrame buf[8];
  ASSERT_EQ(b.receive(buf, 8, Clock::now() - 1s), 4);
  for (std::uint32_t i = 0; i < 4; ++i) EXPECT_EQ(buf[i].id, i);
  EXPECT_EQ(b.stats().rx_dropped, 2u);
}

TEST(InProcessBus, ReceiveWakesWhenAFrameArrivesFromAnotherThread) {
  auto medium = std::make_shared<InProcessMedium>();
  InProcessBus a(medium, "a"), b(medium, "b");
  std::thread sender([&] {
    std::this_thread::sleep_for(20ms);
    (void)a.send(frame(0x42));
  });
  CanFrame buf[1];
  const int n = b.receive(buf, 1, Clock::now() + 5s);
  sender.join();
  ASSERT_EQ(n, 1);
  EXPECT_EQ(buf[0].id, 0x42u);
}

TEST(InProcessBus, DetachedEndpointNoLongerReceives) {
  auto medium = std::make_shared<InProcessMedium>();
  InProcessBus a(medium, "a");
  {
    InProcessBus gone(medium, "gone");
  }
  EXPECT_TRUE(a.send(frame(1)));  // must not touch the destroyed endpoint
  EXPECT_EQ(a.name(), "a");
}

}  // namespace
}  // namespace cosmik::can
