// The receive filter's rules, which SocketCAN's kernel filter applies and the loopback and
// in-process buses copy (bus_semantics_test runs them on those buses).
#include "drivers/can/receive_filter.hpp"

#include <gtest/gtest.h>
#include <linux/can/error.h>

namespace cosmik::can {
namespace {

CanFrame frame(std::uint32_t id, bool extended = false) {
  CanFrame f;
  f.id = id;
  f.extended = extended;
  f.len = 8;
  return f;
}

TEST(CanIdFilter, ExactIdMatchesThatIdInItsFormatOnly) {
  const CanIdFilter f{0x11, kMaxExtendedId, false};
  EXPECT_TRUE(f.matches(frame(0x11)));
  EXPECT_FALSE(f.matches(frame(0x12)));
  EXPECT_FALSE(f.matches(frame(0x11, true))) << "a 29-bit id with the same number is another id";
  const CanIdFilter ext{0x1000, kMaxExtendedId, true};
  EXPECT_TRUE(ext.matches(frame(0x1000, true)));
  EXPECT_FALSE(ext.matches(frame(0x1001, true)));
}

TEST(CanIdFilter, MaskLeavesOutTheBitsItClears) {
  const CanIdFilter f{0x300, 0x7F0, false};  // 0x300..0x30F
  EXPECT_TRUE(f.matches(frame(0x300)));
  EXPECT_TRUE(f.matches(frame(0x30F)));
  EXPECT_FALSE(f.matches(frame(0x310)));
  EXPECT_FALSE(f.matches(frame(0x2FF)));
  const CanIdFilter any_standard{0, 0, false};
  EXPECT_TRUE(any_standard.matches(frame(0x7FF)));
  EXPECT_FALSE(any_standard.matches(frame(0x7FF, true)));
}

TEST(ReceiveFilter, EmptyIdListPassesEveryDataFrame) {
  const ReceiveFilter all;
  EXPECT_TRUE(all.passes(frame(0x123)));
  EXPECT_TRUE(all.passes(frame(0x1ABCDEF, true)));
  EXPECT_TRUE(all.passesError(CAN_ERR_PROT)) << "and every error class by default";
}

TEST(ReceiveFilter, PassesWhatAnyEntryMatches) {
  ReceiveFilter f;
  f.ids = {{0x11, kMaxExtendedId, false}, {0x01, kMaxExtendedId, false}, {0x1000, kMaxExtendedId, true}};
  EXPECT_TRUE(f.passes(frame(0x11)));
  EXPECT_TRUE(f.passes(frame(0x01)));
  EXPECT_TRUE(f.passes(frame(0x1000, true)));
  EXPECT_FALSE(f.passes(frame(0x12)));
  EXPECT_FALSE(f.passes(frame(0x1000)));
}

TEST(ReceiveFilter, ErrorFramesPassOnAnyRequestedClassAsTheKernelDecides) {
  ReceiveFilter f;
  f.error_classes = kMasterErrorClasses;
  EXPECT_TRUE(f.passesError(CAN_ERR_BUSOFF));
  EXPECT_TRUE(f.passesError(CAN_ERR_CRTL));
  EXPECT_TRUE(f.passesError(CAN_ERR_RESTARTED));
  EXPECT_TRUE(f.passesError(CAN_ERR_ACK | CAN_ERR_PROT | CAN_ERR_BUSERROR)) << "one requested class is enough";
  EXPECT_FALSE(f.passesError(CAN_ERR_PROT));
  EXPECT_FALSE(f.passesError(CAN_ERR_BUSERROR));
  EXPECT_FALSE(f.passesError(CAN_ERR_LOSTARB));
  EXPECT_FALSE(f.passesError(CAN_ERR_TRX));
  f.error_classes = 0;
  EXPECT_FALSE(f.passesError(CAN_ERR_BUSOFF));
}

}  // namespace
}  // namespace cosmik::can
