// SocketCAN needs a kernel with CAN (and vcan for the live part). Where PF_CAN is missing the
// live tests skip, and what is checked instead is the constructor's explanation.
// Live run: a VM with vcan0 (ip link add dev vcan0 type vcan; ip link set vcan0 mtu 72 up);
// COSMIK_VCAN names another interface.
#include "drivers/can/socketcan_bus.hpp"

#include <gtest/gtest.h>
#include <linux/can/error.h>
#include <net/if.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <string>
#include <system_error>

namespace cosmik::can {
namespace {

using Clock = std::chrono::steady_clock;
using namespace std::chrono_literals;

// errno of socket(PF_CAN, SOCK_RAW, CAN_RAW), 0 if it works.
int canSocketErrno() {
  const int fd = ::socket(PF_CAN, SOCK_RAW, CAN_RAW);
  if (fd < 0) return errno;
  ::close(fd);
  return 0;
}

std::string vcanName() {
  const char* env = std::getenv("COSMIK_VCAN");
  return env ? env : "vcan0";
}

constexpr const char* kNoCan =
    "this kernel has no CAN support (socket(PF_CAN) fails with EAFNOSUPPORT); use the loopback bus";

TEST(SocketCanBus, ConstructorExplainsMissingCanSupport) {
  if (canSocketErrno() != EAFNOSUPPORT) GTEST_SKIP() << "this kernel has CAN support";
  SocketCanOptions o;
  o.interface = "can0";
  try {
    SocketCanBus bus(o);
    FAIL() << "constructor must throw without PF_CAN";
  } catch (const std::system_error& e) {
    EXPECT_EQ(e.code().value(), EAFNOSUPPORT);
    const std::string what = e.what();
    EXPECT_NE(what.find("socketcan: can0: socket(PF_CAN) failed"), std::string::npos) << what;
    EXPECT_NE(what.find("use the loopback bus"), std::string::npos) << what;
  }
}

TEST(SocketCanBus, RejectsOverlongInterfaceName) {
  SocketCanOptions o;
  o.interface = "an_interface_name_longer_than_ifnamsiz";
  EXPECT_THROW(SocketCanBus{o}, std::system_error);
}

class SocketCanLive : public ::testing::Test {
 protected:
  void SetUp() override {
    if (canSocketErrno() == EAFNOSUPPORT) GTEST_SKIP() << kNoCan;
  }
};

TEST_F(SocketCanLive, UnknownInterfaceIsNamedInTheError) {
  SocketCanOptions o;
  o.interface = "nocan9";
  try {
    SocketCanBus bus(o);
    FAIL();
  } catch (const std::system_error& e) {
    EXPECT_EQ(e.code().value(), ENODEV);
    EXPECT_NE(std::string(e.what()).find("nocan9"), std::string::npos);
  }
}

TEST_F(SocketCanLive, TwoSocketsOnVcanExchangeFilteredFramesWithTimestamps) {
  SocketCanOptions tx_opt;
  tx_opt.interface = vcanName();
  SocketCanOptions rx_opt = tx_opt;
  rx_opt.filter.ids = {CanIdFilter{0x581, kMaxExtendedId, false}, CanIdFilter{0x1000, kMaxExtendedId, true}};
  std::unique_ptr<SocketCanBus> tx, rx;
  try {
    tx = std::make_unique<SocketCanBus>(tx_opt);
    rx = std::make_unique<SocketCanBus>(rx_opt);
  } catch (const std::system_error& e) {
    GTEST_SKIP() << e.what();
  }
  CanFrame want;
  want.id = 0x581;
  want.len = 8;
  for (int i = 0; i < 8; ++i) want.data[i] = static_cast<std::uint8_t>(i * 3);
  CanFrame other = want;
  other.id = 0x582;  // filtered out
  CanFrame ext = want;
  ext.id = 0x1000;
  ext.extended = true;
  CanFrame std_same_number = want;
  std_same_number.id = 0x100;  // neither filter
  const auto before = std::chrono::system_clock::now().time_since_epoch();
  ASSERT_TRUE(tx->send(other));
  ASSERT_TRUE(tx->send(want));
  ASSERT_TRUE(tx->send(std_same_number));
  ASSERT_TRUE(tx->send(ext));
  CanFrame buf[8];
  int n = 0;
  const auto deadline = Clock::now() + 1s;
  while (n < 2 && Clock::now() < deadline) n += rx->receive(buf + n, 8 - n, deadline);
  ASSERT_EQ(n, 2);
  EXPECT_EQ(buf[0].id, 0x581u);
  EXPECT_EQ(buf[0].data, want.data);
  EXPECT_GE(buf[0].rx_timestamp, before);
  EXPECT_TRUE(buf[1].extended);
  EXPECT_EQ(buf[1].id, 0x1000u);
  EXPECT_EQ(rx->receive(buf, 8, Clock::now() + 20ms), 0);
  EXPECT_EQ(tx->receive(buf, 8, Clock::now() + 20ms), 0) << "own frames need receive_own";
}

TEST_F(SocketCanLive, FdFramesOnFdCapableVcan) {
  SocketCanOptions o;
  o.interface = vcanName();
  o.fd = true;
  o.receive_own = true;
  std::unique_ptr<SocketCanBus> bus;
  try {
    bus = std::make_unique<SocketCanBus>(o);
  } catch (const std::system_error& e) {
    GTEST_SKIP() << e.what();
  }
  CanFrame f;
  f.id = 0x123;
  f.fd = true;
  f.brs = true;
  f.len = 64;
  for (int i = 0; i < 64; ++i) f.data[i] = static_cast<std::uint8_t>(i);
  ASSERT_TRUE(bus->send(f));
  CanFrame buf[2];
  ASSERT_EQ(bus->receive(buf, 1, Clock::now() + 1s), 1);
  EXPECT_TRUE(buf[0].fd);
  EXPECT_EQ(buf[0].len, 64);
  EXPECT_EQ(buf[0].data, f.data);
}

TEST_F(SocketCanLive, TheKernelPassesErrorFramesByClassAsTheFilterAsks) {
  // A master's filter (receive_filter.hpp: kMasterErrorClasses) against one that takes every
  // class. vcan has no controller; a raw socket may send error frames, which the kernel delivers
  // like a controller's to every socket whose error filter asks for one of their classes.
  SocketCanOptions master;
  master.interface = vcanName();
  master.filter.ids = {CanIdFilter{0x11, kMaxExtendedId, false}};
  master.filter.error_classes = kMasterErrorClasses;
  SocketCanOptions everything;
  everything.interface = vcanName();
  std::unique_ptr<SocketCanBus> rx, all;
  try {
    rx = std::make_unique<SocketCanBus>(master);
    all = std::make_unique<SocketCanBus>(everything);
  } catch (const std::system_error& e) {
    GTEST_SKIP() << e.what();
  }
  const int raw = ::socket(PF_CAN, SOCK_RAW, CAN_RAW);
  ASSERT_GE(raw, 0);
  ifreq ifr{};
  std::strncpy(ifr.ifr_name, vcanName().c_str(), IFNAMSIZ - 1);
  ASSERT_EQ(::ioctl(raw, SIOCGIFINDEX, &ifr), 0);
  sockaddr_can addr{};
  addr.can_family = AF_CAN;
  addr.can_ifindex = ifr.ifr_ifindex;
  ASSERT_EQ(::bind(raw, reinterpret_cast<sockaddr*>(&addr), sizeof(addr)), 0);
  for (const canid_t cls : {canid_t{CAN_ERR_PROT | CAN_ERR_BUSERROR}, canid_t{CAN_ERR_LOSTARB}, canid_t{CAN_ERR_BUSOFF}}) {
    can_frame ef{};
    ef.can_id = CAN_ERR_FLAG | cls;
    ef.len = CAN_ERR_DLC;
    ASSERT_EQ(::write(raw, &ef, sizeof(ef)), static_cast<ssize_t>(sizeof(ef)));
  }
  ::close(raw);
  CanFrame buf[4];
  EXPECT_EQ(rx->receive(buf, 4, Clock::now() + 100ms), 0);
  EXPECT_EQ(all->receive(buf, 4, Clock::now() + 100ms), 0);
  EXPECT_EQ(rx->stats().error_frames, 1u) << "only bus-off is a class a master asks for";
  EXPECT_EQ(rx->stats().err_bus_off, 1u);
  EXPECT_EQ(rx->stats().err_protocol, 0u);
  EXPECT_EQ(rx->stats().state, BusState::kBusOff);
  EXPECT_EQ(all->stats().error_frames, 3u);
}

}  // namespace
}  // namespace cosmik::can
