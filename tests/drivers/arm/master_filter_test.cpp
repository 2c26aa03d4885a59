#include "drivers/arm/master_filter.hpp"

#include <gtest/gtest.h>

#include <algorithm>

namespace cosmik::arm {
namespace {

bool has(const can::ReceiveFilter& f, std::uint32_t id, bool extended) {
  return std::any_of(f.ids.begin(), f.ids.end(), [&](const can::CanIdFilter& e) {
    return e.id == id && e.extended == extended && e.mask == can::kMaxExtendedId;
  });
}

TEST(MasterFilter, ExactlyTheReplyAndCommandIdsOfTheBusAndTheErrorsAMasterActsOn) {
  ArmDriverConfig c;
  c.buses = {{"can0", "socketcan:can0", 1e6, 0.0}, {"can1", "socketcan:can1", 1e6, 0.0}};
  c.motors.resize(3);
  c.motors[0].command_id = 0x01;
  c.motors[0].reply_id = 0x11;
  c.motors[1].command_id = 0x02;
  c.motors[1].reply_id = 0x1ABC0;  // a 29-bit id
  c.motors[2].bus = 1;
  c.motors[2].command_id = 0x03;
  c.motors[2].reply_id = 0x13;
  const can::ReceiveFilter f0 = masterFilter(c, 0);
  EXPECT_EQ(f0.ids.size(), 4u);
  EXPECT_TRUE(has(f0, 0x11, false));
  EXPECT_TRUE(has(f0, 0x01, false)) << "our command ids, to see another master";
  EXPECT_TRUE(has(f0, 0x02, false));
  EXPECT_TRUE(has(f0, 0x1ABC0, true));
  EXPECT_FALSE(has(f0, 0x13, false)) << "the other bus's motor";
  EXPECT_EQ(f0.error_classes, can::kMasterErrorClasses);
  const can::ReceiveFilter f1 = masterFilter(c, 1);
  EXPECT_EQ(f1.ids.size(), 2u);
  EXPECT_TRUE(has(f1, 0x13, false));
  EXPECT_TRUE(has(f1, 0x03, false));
}

}  // namespace
}  // namespace cosmik::arm
