// exchange() over the in-process bus: no heap allocation in 10,000 cycles (counted on the
// driver's thread only; the fake motors run in their own thread).
#include <cstdint>
#include <cstdio>
#include <optional>

#include <gtest/gtest.h>

#include "drivers/arm/arm_driver.hpp"
#include "drivers/arm/make_bus.hpp"
#include "tests/drivers/arm/fake_motors.hpp"
#include "tests/support/allocation_counter.hpp"


namespace cosmik::arm {
namespace {

TEST(ArmDriverAllocation, TenThousandExchangesDoNotAllocate) {
  ArmDriverConfig c = testing::fakeConfig(7, "arm-alloc");
  testing::FakeMotors fake(c);
  auto driver = makeArmDriver(c);
  ASSERT_TRUE(driver->enableAll(std::chrono::milliseconds(500))) << driver->lastError();
  JointCommand cmd;
  cmd.tau_ff_Nm[0] = 1.0;
  cmd.q_rad[5] = std::nan("");  // the non-finite path
  JointFeedback fb;
  const auto exchange = [&](std::chrono::microseconds deadline) {
    (void)driver->exchange(cmd, fb, std::chrono::steady_clock::now() + deadline);
    (void)driver->health();
  };
  // Warm-up outside the counted region (first use of thread-local state, lazy bindings).
  for (int k = 0; k < 10; ++k) exchange(std::chrono::milliseconds(50));

  // exchange() returns as soon as all seven replies are in; the deadline only bounds a stall.
  int fresh_cycles = 0;
  std::optional<cosmik::test::AllocationCounter> counter;
  counter.emplace(cosmik::test::AllocationCounter::Scope::kThisThread);
  for (int k = 0; k < 10'000; ++k) {
    exchange(std::chrono::milliseconds(50));
    fresh_cycles += fb.fresh[0] && fb.fresh[6] ? 1 : 0;
  }
  EXPECT_EQ(counter->count(), 0u);
  counter.reset();
  EXPECT_GT(fresh_cycles, 5'000);  // the reply path (decode, routing) really ran
  EXPECT_EQ(driver->counters(5).non_finite_commands, 10'010u);
  std::printf("fresh cycles: %d of 10000\n", fresh_cycles);

  // The missed-reply and fault paths: one motor silent (short deadline), one reporting an error.
  // A host stall past 50 ms in the first part may have cost motor 4 a reply already.
  const std::uint64_t missed_before = driver->counters(3).missed;
  fake.edit(3, [](auto& m) { m.silent = true; });
  fake.edit(2, [](auto& m) { m.fault_code = 0xA; });
  counter.emplace(cosmik::test::AllocationCounter::Scope::kThisThread);
  for (int k = 0; k < 200; ++k) exchange(std::chrono::microseconds(300));
  EXPECT_EQ(counter->count(), 0u);
  counter.reset();
  EXPECT_EQ(driver->counters(3).missed - missed_before, 200u);
  EXPECT_EQ(fb.consecutive_missed[3], 200u);
  EXPECT_FALSE(fb.fault[3]) << "silence is not a motor-reported error";
  EXPECT_TRUE(fb.fault[2]);

  // The hostile-bus paths: frames that belong to no motor and another master's commands, sent
  // from this thread by another node before each exchange.
  can::InProcessBus other(inProcessMedium("arm-alloc"), "other node");
  can::CanFrame unexpected;
  unexpected.id = 0x11;
  unexpected.fd = unexpected.brs = true;
  unexpected.len = 3;
  can::CanFrame command = unexpected;
  command.id = 0x02;
  command.len = 8;
  const std::uint64_t unexpected_before = driver->unexpectedFrames();
  counter.emplace(cosmik::test::AllocationCounter::Scope::kThisThread);
  for (int k = 0; k < 200; ++k) {
    for (int i = 0; i < 20; ++i) (void)other.send(unexpected);
    (void)other.send(command);
    exchange(std::chrono::microseconds(300));
  }
  EXPECT_EQ(counter->count(), 0u);
  counter.reset();
  EXPECT_GT(driver->unexpectedFrames() - unexpected_before, 1000u);
  EXPECT_EQ(driver->health().second_master_joint, 1);
}

}  // namespace
}  // namespace cosmik::arm
