#include "tests/hil/candump_log.hpp"

#include <gtest/gtest.h>
#include <linux/can/error.h>

namespace cosmik::hil {
namespace {

TEST(CandumpLog, ClassicStandardFrame) {
  const auto f = parseCandumpLine("(1797083227.093175) vcan0 011#0123456789ABCDEF\n");
  ASSERT_TRUE(f.has_value());
  EXPECT_DOUBLE_EQ(f->t_s, 1797083227.093175);
  EXPECT_EQ(f->interface, "vcan0");
  EXPECT_FALSE(f->is_error);
  EXPECT_EQ(f->frame.id, 0x011u);
  EXPECT_FALSE(f->frame.extended);
  EXPECT_FALSE(f->frame.fd);
  ASSERT_EQ(f->frame.len, 8);
  EXPECT_EQ(f->frame.data[0], 0x01);
  EXPECT_EQ(f->frame.data[7], 0xEF);
}

TEST(CandumpLog, FdFrameWithBitRateSwitch) {
  const auto f = parseCandumpLine("(1.5) can1 001##5FFFFFFFFFFFFFFFC");
  ASSERT_TRUE(f.has_value());
  EXPECT_TRUE(f->frame.fd);
  EXPECT_TRUE(f->frame.brs);
  EXPECT_FALSE(f->frame.esi);
  ASSERT_EQ(f->frame.len, 8);
  EXPECT_EQ(f->frame.data[7], 0xFC);
}

TEST(CandumpLog, EightDigitIdsAreExtendedOrErrorFrames) {
  const auto ext = parseCandumpLine("(2.0) vcan0 12345678#00");
  ASSERT_TRUE(ext.has_value());
  EXPECT_TRUE(ext->frame.extended);
  EXPECT_EQ(ext->frame.id, 0x12345678u);
  const auto err = parseCandumpLine("(2.0) vcan0 20000040#0000000000000000");
  ASSERT_TRUE(err.has_value());
  EXPECT_TRUE(err->is_error);
  EXPECT_EQ(err->error.can_id, CAN_ERR_FLAG | CAN_ERR_BUSOFF);
  EXPECT_EQ(err->error.len, 8);
}

TEST(CandumpLog, MalformedLinesAreRefusedWithAReason) {
  std::string why;
  EXPECT_FALSE(parseCandumpLine("vcan0 011#00", &why));
  EXPECT_NE(why.find("field 1"), std::string::npos) << why;
  EXPECT_FALSE(parseCandumpLine("(1.0) vcan0 11#00", &why));
  EXPECT_NE(why.find("3 or 8 hex digits"), std::string::npos) << why;
  EXPECT_FALSE(parseCandumpLine("(1.0) vcan0 011#0", &why));
  EXPECT_NE(why.find("pairs of hex digits"), std::string::npos) << why;
  EXPECT_FALSE(parseCandumpLine("(1.0) vcan0 011#00112233445566778899", &why)) << "9 bytes in a classic frame";
  EXPECT_FALSE(parseCandumpLine("(1.0) vcan0 011##5" + std::string(18, 'A'), &why)) << "9 bytes is no FD length";
  EXPECT_FALSE(parseCandumpLine("(1.0) vcan0 9FF#00", &why)) << "standard ids end at 0x7FF";
  EXPECT_FALSE(parseCandumpLine("(1.0) vcan0 011#R", &why));
}

}  // namespace
}  // namespace cosmik::hil
