#include "drivers/arm/arm_driver.hpp"

#include <linux/can/error.h>

#include <unistd.h>

#include <atomic>
#include <cmath>
#include <thread>

#include <gtest/gtest.h>

#include "drivers/arm/make_bus.hpp"
#include "drivers/motor/mit_codec.hpp"
#include "tests/drivers/arm/fake_motors.hpp"

namespace cosmik::arm {
namespace {

using testing::FakeMotors;
using testing::fakeConfig;
using namespace std::chrono_literals;

// Half a code step of each field (the codec rounds to the nearest code).
double halfStep(double lo, double hi, int bits) { return 0.5 * (hi - lo) / ((1 << bits) - 1) + 1e-12; }

std::unique_ptr<ArmDriver> driverFor(const ArmDriverConfig& c) { return makeArmDriver(c); }

TEST(ArmDriver, JointSideValuesRoundTripThroughDirectionOffsetAndGear) {
  ArmDriverConfig c = fakeConfig(2, "arm-roundtrip");
  c.motors[0].direction = -1.0;
  c.motors[0].offset_rad = 0.3;
  c.motors[0].gear_ratio = 2.0;
  c.motors[0].ranges = can::rangesFor(can::MotorModel::kDm8009);
  FakeMotors fake(c);
  fake.edit(0, [](auto& m) { m.p_rad = 1.0; m.v_rad_s = 0.5; m.t_nm = 10.0; });
  fake.edit(1, [](auto& m) { m.p_rad = -0.7; m.v_rad_s = -0.2; m.t_nm = 3.0; });
  auto driver = driverFor(c);
  ASSERT_TRUE(driver->enableAll(500ms)) << driver->lastError();

  JointCommand cmd;
  cmd.q_rad[0] = 0.8;  cmd.v_rad_s[0] = 0.4;  cmd.kp_Nm_rad[0] = 40.0; cmd.kd_Nms_rad[0] = 2.0; cmd.tau_ff_Nm[0] = 20.0;
  cmd.q_rad[1] = -0.2; cmd.v_rad_s[1] = 0.1;  cmd.kp_Nm_rad[1] = 10.0; cmd.kd_Nms_rad[1] = 1.0; cmd.tau_ff_Nm[1] = -5.0;
  JointFeedback fb;
  ASSERT_TRUE(driver->exchange(cmd, fb, std::chrono::steady_clock::now() + 200ms));
  ASSERT_TRUE(fb.fresh[0] && fb.fresh[1]);

  // Joint 0: q = -p/2 + 0.3, v = -v/2, tau = -2 t (motor side p = 1, v = 0.5, t = 10).
  const can::MotorRanges r0 = c.motors[0].ranges, r1 = c.motors[1].ranges;
  EXPECT_NEAR(fb.q_rad[0], -0.5 + 0.3, halfStep(r0.p_min_rad, r0.p_max_rad, 16) / 2);
  EXPECT_NEAR(fb.v_rad_s[0], -0.25, halfStep(r0.v_min_rad_s, r0.v_max_rad_s, 12) / 2);
  EXPECT_NEAR(fb.tau_Nm[0], -20.0, 2 * halfStep(r0.t_min_nm, r0.t_max_nm, 12));
  EXPECT_NEAR(fb.q_rad[1], -0.7, halfStep(r1.p_min_rad, r1.p_max_rad, 16));
  EXPECT_NEAR(fb.v_rad_s[1], -0.2, halfStep(r1.v_min_rad_s, r1.v_max_rad_s, 12));
  EXPECT_NEAR(fb.tau_Nm[1], 3.0, halfStep(r1.t_min_nm, r1.t_max_nm, 12));
  EXPECT_EQ(fb.status[0], 1);
  EXPECT_FALSE(fb.fault[0] || fb.fault[1]);

  // Motor side of joint 0: p = -2 (0.8 - 0.3) = -1, v = -0.8, kp = 40 / 4, kd = 2 / 4, t = -20 / 2.
  const auto m0 = fake.get(0).last_command;
  EXPECT_NEAR(m0.p_des_rad, -1.0, halfStep(r0.p_min_rad, r0.p_max_rad, 16));
  EXPECT_NEAR(m0.v_des_rad_s, -0.8, halfStep(r0.v_min_rad_s, r0.v_max_rad_s, 12));
  EXPECT_NEAR(m0.kp_nm_per_rad, 10.0, halfStep(r0.kp_min, r0.kp_max, 12));
  EXPECT_NEAR(m0.kd_nm_s_per_rad, 0.5, halfStep(r0.kd_min, r0.kd_max, 12));
  EXPECT_NEAR(m0.t_ff_nm, -10.0, halfStep(r0.t_min_nm, r0.t_max_nm, 12));
  const auto m1 = fake.get(1).last_command;
  EXPECT_NEAR(m1.p_des_rad, -0.2, halfStep(r1.p_min_rad, r1.p_max_rad, 16));
  EXPECT_NEAR(m1.t_ff_nm, -5.0, halfStep(r1.t_min_nm, r1.t_max_nm, 12));
  EXPECT_EQ(driver->counters(0).replies, 2u);  // enable + one exchange
}

TEST(ArmDriver, SilentMotorIsCountedButNotReportedAsAFault) {
  ArmDriverConfig c = fakeConfig(3, "arm-silent");
  FakeMotors fake(c);
  auto driver = driverFor(c);
  ASSERT_TRUE(driver->enableAll(500ms)) << driver->lastError();
  fake.edit(1, [](auto& m) { m.silent = true; });
  JointCommand cmd;
  JointFeedback fb;
  // Silence shows in fresh and consecutive_missed only; the caller picks the limit.
  for (std::uint32_t k = 1; k <= 10; ++k) {
    ASSERT_TRUE(driver->exchange(cmd, fb, std::chrono::steady_clock::now() + 20ms));
    EXPECT_FALSE(fb.fresh[1]);
    EXPECT_EQ(fb.consecutive_missed[1], k);
    EXPECT_FALSE(fb.fault[1]) << "cycle " << k;
    EXPECT_TRUE(fb.fresh[0] && fb.fresh[2]);
    EXPECT_EQ(fb.consecutive_missed[0], 0u);
    EXPECT_FALSE(fb.fault[0] || fb.fault[2]);
  }
  EXPECT_EQ(driver->counters(1).missed, 10u);
  EXPECT_EQ(driver->counters(0).missed, 0u);
  fake.edit(1, [](auto& m) { m.silent = false; });
  ASSERT_TRUE(driver->exchange(cmd, fb, std::chrono::steady_clock::now() + 20ms));
  EXPECT_TRUE(fb.fresh[1]);
  EXPECT_EQ(fb.consecutive_missed[1], 0u);
  EXPECT_FALSE(fb.fault[1]);
}

TEST(ArmDriver, MotorErrorStaysLatchedUntilTheNextEnable) {
  ArmDriverConfig c = fakeConfig(2, "arm-latch");
  FakeMotors fake(c);
  auto driver = driverFor(c);
  ASSERT_TRUE(driver->enableAll(500ms)) << driver->lastError();
  JointCommand cmd;
  JointFeedback fb;
  fake.edit(1, [](auto& m) { m.fault_code = 0x8; });  // over-voltage, for one cycle
  ASSERT_TRUE(driver->exchange(cmd, fb, std::chrono::steady_clock::now() + 20ms));
  EXPECT_TRUE(fb.fault[1]);
  fake.edit(1, [](auto& m) { m.fault_code = 0; });
  ASSERT_TRUE(driver->exchange(cmd, fb, std::chrono::steady_clock::now() + 20ms));
  EXPECT_TRUE(fb.fresh[1]);
  EXPECT_EQ(fb.status[1], 1);
  EXPECT_TRUE(fb.fault[1]) << "a reported error is latched, not forgotten with the next good reply";
  EXPECT_FALSE(fb.fault[0]);
  ASSERT_TRUE(driver->enableAll(500ms)) << driver->lastError();
  ASSERT_TRUE(driver->exchange(cmd, fb, std::chrono::steady_clock::now() + 20ms));
  EXPECT_FALSE(fb.fault[1]);
}

TEST(ArmDriver, EnableKeepsAnsweringMotorsAliveWhileWaitingForASlowOne) {
  ArmDriverConfig c = fakeConfig(3, "arm-enable-slow");
  FakeMotors fake(c);
  fake.edit(2, [](auto& m) { m.silent = true; });
  auto driver = driverFor(c);
  std::atomic<std::int64_t> woke_ns{0};
  std::thread late([&] {
    std::this_thread::sleep_for(70ms);  // beyond a 50 ms motor communication timeout
    woke_ns.store(std::chrono::steady_clock::now().time_since_epoch().count());
    fake.edit(2, [](auto& m) { m.silent = false; });
  });
  const bool enabled = driver->enableAll(500ms);
  late.join();
  ASSERT_TRUE(enabled) << driver->lastError();
  // Joints 1 and 2 answered the first round; they got enable frames again until joint 3 answered,
  // so their communication timeout restarted after joint 3 came up.
  for (int j = 0; j < 2; ++j) {
    const FakeMotors::Motor m = fake.get(j);
    EXPECT_GE(m.enable_frames, 3u) << "joint " << j + 1;
    EXPECT_GE(m.last_frame.time_since_epoch().count(), woke_ns.load()) << "joint " << j + 1;
  }
  EXPECT_GE(fake.get(2).enable_frames, 1u);
}

TEST(ArmDriver, EnableNamesTheSilentMotors) {
  ArmDriverConfig c = fakeConfig(4, "arm-enable-silent");
  FakeMotors fake(c);
  fake.edit(2, [](auto& m) { m.silent = true; });
  auto driver = driverFor(c);
  EXPECT_FALSE(driver->enableAll(100ms));
  EXPECT_NE(driver->lastError().find("no reply from joint3 (motor 0x003 on fake0)"), std::string::npos) << driver->lastError();
  EXPECT_EQ(driver->lastError().find("joint1"), std::string::npos) << driver->lastError();
}

TEST(ArmDriver, DamiaoErrorNibbleSetsFault) {
  ArmDriverConfig c = fakeConfig(3, "arm-fault");
  FakeMotors fake(c);
  auto driver = driverFor(c);
  ASSERT_TRUE(driver->enableAll(500ms));
  fake.edit(2, [](auto& m) { m.fault_code = 0xA; });  // over-current
  JointCommand cmd;
  JointFeedback fb;
  ASSERT_TRUE(driver->exchange(cmd, fb, std::chrono::steady_clock::now() + 20ms));
  EXPECT_TRUE(fb.fresh[2]);
  EXPECT_EQ(fb.status[2], 0xA);
  EXPECT_TRUE(fb.fault[2]);
  EXPECT_FALSE(fb.fault[0] || fb.fault[1]);
  // Enabling again does not clear the motor's error: the report names it.
  EXPECT_FALSE(driver->enableAll(60ms));
  EXPECT_NE(driver->lastError().find("joint3 (motor 0x003 on fake0): over-current"), std::string::npos) << driver->lastError();
}

TEST(ArmDriver, DisableIsRepeatedUntilEveryMotorConfirmsIt) {
  ArmDriverConfig c = fakeConfig(3, "arm-disable-lost");
  FakeMotors fake(c);
  auto driver = driverFor(c);
  ASSERT_TRUE(driver->enableAll(500ms));
  fake.edit(1, [](auto& m) { m.lose_frames = 3; });  // the first disable frames to joint 2 are lost
  driver->disableAll();
  EXPECT_TRUE(driver->lastError().empty()) << driver->lastError();
  for (int j = 0; j < 3; ++j) EXPECT_FALSE(fake.get(j).enabled) << "joint " << j + 1 << " still enabled";
}

TEST(ArmDriver, AnUnconfirmedDisableIsNamedAndRepeatedByEveryExchange) {
  ArmDriverConfig c = fakeConfig(3, "arm-disable-silent");
  FakeMotors fake(c);
  auto driver = driverFor(c);
  ASSERT_TRUE(driver->enableAll(500ms));
  fake.edit(2, [](auto& m) { m.silent = true; });
  driver->disableAll();
  EXPECT_NE(driver->lastError().find("disable not confirmed within 100 ms by joint3"), std::string::npos) << driver->lastError();
  EXPECT_TRUE(fake.get(2).enabled);
  // The motor answers again: the next exchange sends it a disable frame, not a command.
  fake.edit(2, [](auto& m) { m.silent = false; });
  const std::uint64_t commands = fake.get(2).commands;
  JointCommand cmd;
  JointFeedback fb;
  ASSERT_TRUE(driver->exchange(cmd, fb, std::chrono::steady_clock::now() + 20ms));
  EXPECT_FALSE(fake.get(2).enabled);
  EXPECT_EQ(fake.get(2).commands, commands) << "a command went to a motor that should be off";
  EXPECT_TRUE(fb.fresh[2]);
  EXPECT_FALSE(fb.fault[2]) << "disabled is what is expected now";
}

TEST(ArmDriver, UnexpectedlyDisabledMotorIsAFault) {
  ArmDriverConfig c = fakeConfig(2, "arm-disabled");
  FakeMotors fake(c);
  auto driver = driverFor(c);
  ASSERT_TRUE(driver->enableAll(500ms));
  fake.edit(0, [](auto& m) { m.enabled = false; });
  JointCommand cmd;
  JointFeedback fb;
  ASSERT_TRUE(driver->exchange(cmd, fb, std::chrono::steady_clock::now() + 20ms));
  EXPECT_EQ(fb.status[0], 0);
  EXPECT_TRUE(fb.fault[0]);
  EXPECT_FALSE(fb.fault[1]);
}

TEST(ArmDriver, NonFiniteCommandBecomesPassiveFrameAndIsCounted) {
  ArmDriverConfig c = fakeConfig(2, "arm-nan");
  FakeMotors fake(c);
  auto driver = driverFor(c);
  ASSERT_TRUE(driver->enableAll(500ms));
  JointCommand cmd;
  cmd.kp_Nm_rad = {50, 50};
  cmd.kd_Nms_rad = {2, 2};
  cmd.tau_ff_Nm = {5, 5};
  cmd.q_rad[0] = std::nan("");
  cmd.tau_ff_Nm[1] = 4.0;
  JointFeedback fb;
  ASSERT_TRUE(driver->exchange(cmd, fb, std::chrono::steady_clock::now() + 20ms));
  const can::MotorRanges r = c.motors[0].ranges;
  const auto passive = can::encodeCommand(can::MitCommand{}, r);
  EXPECT_EQ(fake.get(0).last_data, passive);
  EXPECT_EQ(fake.get(0).last_command.kp_nm_per_rad, 0.0);
  EXPECT_EQ(fake.get(0).last_command.kd_nm_s_per_rad, 0.0);
  EXPECT_NEAR(fake.get(0).last_command.t_ff_nm, 0.0, halfStep(r.t_min_nm, r.t_max_nm, 12));
  EXPECT_NEAR(fake.get(1).last_command.kp_nm_per_rad, 50.0, halfStep(r.kp_min, r.kp_max, 12));
  EXPECT_NEAR(fake.get(1).last_command.t_ff_nm, 4.0, halfStep(r.t_min_nm, r.t_max_nm, 12));
  EXPECT_EQ(driver->counters(0).non_finite_commands, 1u);
  EXPECT_EQ(driver->counters(1).non_finite_commands, 0u);
  cmd.tau_ff_Nm[1] = 1e9;  // clamped, not passive
  ASSERT_TRUE(driver->exchange(cmd, fb, std::chrono::steady_clock::now() + 20ms));
  EXPECT_EQ(driver->counters(1).clamped_commands, 1u);
  EXPECT_NEAR(fake.get(1).last_command.t_ff_nm, r.t_max_nm, 1e-9);
}

TEST(ArmDriver, NeverSendsSetZero) {
  ArmDriverConfig c = fakeConfig(3, "arm-nozero");
  FakeMotors fake(c);
  auto driver = driverFor(c);
  ASSERT_TRUE(driver->enableAll(500ms));
  JointCommand cmd;
  JointFeedback fb;
  // Everything at its maximum would encode as all-ones, which reads as a special frame.
  const can::MotorRanges r = c.motors[0].ranges;
  for (int j = 0; j < 3; ++j) {
    cmd.q_rad[j] = r.p_max_rad; cmd.v_rad_s[j] = r.v_max_rad_s; cmd.kp_Nm_rad[j] = r.kp_max;
    cmd.kd_Nms_rad[j] = r.kd_max; cmd.tau_ff_Nm[j] = r.t_max_nm;
  }
  for (int k = 0; k < 20; ++k) ASSERT_TRUE(driver->exchange(cmd, fb, std::chrono::steady_clock::now() + 20ms));
  driver->disableAll();
  for (int j = 0; j < 3; ++j) {
    EXPECT_EQ(fake.get(j).set_zero, 0u);
    EXPECT_EQ(fake.get(j).commands, 20u);
    EXPECT_FALSE(fake.get(j).enabled);
  }
}

TEST(ArmDriver, BusOffErrorFrameShowsInHealth) {
  ArmDriverConfig c = fakeConfig(2, "arm-busoff");
  FakeMotors fake(c);
  auto driver = driverFor(c);
  ASSERT_TRUE(driver->enableAll(500ms));
  EXPECT_FALSE(driver->health().bus_off);
  ::can_frame ef{};
  ef.can_id = CAN_ERR_BUSOFF;
  ef.len = CAN_ERR_DLC;
  inProcessMedium("arm-busoff")->injectErrorFrame(ef);
  JointCommand cmd;
  JointFeedback fb;
  (void)driver->exchange(cmd, fb, std::chrono::steady_clock::now() + 20ms);
  EXPECT_TRUE(driver->health().bus_off);
  EXPECT_GE(driver->health().error_frames, 1u);
}

TEST(ArmDriver, RejectsWrongBusCountAndOverloadedBus) {
  ArmDriverConfig c = fakeConfig(2, "arm-wrong");
  EXPECT_THROW(ArmDriver(c, {}), std::invalid_argument);
  ArmDriverConfig classic = fakeConfig(7, "arm-overload");
  classic.buses[0].data_bitrate_bps = 0.0;
  try {
    (void)makeArmDriver(classic);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("bus fake0: worst-case load 189.0 %"), std::string::npos) << e.what();
  }
  classic.bus_load_policy = BusLoadPolicy::kWarn;
  const auto d = makeArmDriver(classic);
  ASSERT_EQ(d->warnings().size(), 1u);
}

// ---- the bus as a hostile place: foreign frames, a second master, a second driver ---------------

/// A frame another node puts on the fake bus: `len` bytes under `id`.
can::CanFrame foreign(std::uint32_t id, std::uint8_t len = 8) {
  can::CanFrame f;
  f.id = id;
  f.fd = true;
  f.brs = true;
  f.len = len;
  return f;
}

TEST(ArmDriver, FramesThatBelongToNoMotorAreCountedWithTheLastId) {
  ArmDriverConfig c = fakeConfig(2, "arm-unexpected");
  FakeMotors fake(c);
  auto driver = driverFor(c);
  ASSERT_TRUE(driver->enableAll(500ms)) << driver->lastError();
  EXPECT_EQ(driver->health().unexpected_frames, 0u);
  EXPECT_EQ(driver->health().last_unexpected_id, -1);
  can::InProcessBus other(inProcessMedium("arm-unexpected"), "other");
  ASSERT_TRUE(other.send(foreign(0x11, 3)));   // motor 1's reply id, a length no reply has: counted
  ASSERT_TRUE(other.send(foreign(0x300)));     // no motor's id: the driver's filter keeps it out
  ASSERT_TRUE(other.send(foreign(0x12, 2)));   // counted, and the last
  JointCommand cmd;
  JointFeedback fb;
  for (int k = 0; k < 5; ++k) ASSERT_TRUE(driver->exchange(cmd, fb, std::chrono::steady_clock::now() + 20ms));
  EXPECT_TRUE(fb.fresh[0] && fb.fresh[1]) << "the motors' own replies still count";
  const BusHealth h = driver->health();
  EXPECT_EQ(h.unexpected_frames, 2u);
  EXPECT_EQ(driver->unexpectedFrames(), 2u);
  EXPECT_EQ(h.last_unexpected_id, 0x12);
  EXPECT_EQ(h.second_master_joint, -1) << "foreign frames are no second master";
}

TEST(ArmDriver, AFrameWithOurCommandIdIsASecondMasterAndBlocksTheEnable) {
  ArmDriverConfig c = fakeConfig(3, "arm-second-master");
  FakeMotors fake(c);
  auto driver = driverFor(c);
  ASSERT_TRUE(driver->enableAll(500ms)) << driver->lastError();
  JointCommand cmd;
  JointFeedback fb;
  ASSERT_TRUE(driver->exchange(cmd, fb, std::chrono::steady_clock::now() + 20ms));
  EXPECT_EQ(driver->health().second_master_joint, -1) << "our own commands never come back to us";

  // Another master commands motor 2 (command id 0x02).
  can::InProcessBus other(inProcessMedium("arm-second-master"), "other master");
  ASSERT_TRUE(other.send(foreign(0x02)));
  ASSERT_TRUE(driver->exchange(cmd, fb, std::chrono::steady_clock::now() + 20ms));
  BusHealth h = driver->health();
  EXPECT_EQ(h.second_master_joint, 1);
  EXPECT_EQ(h.second_master_bus, 0);
  EXPECT_EQ(h.second_master_id, 0x02u);
  EXPECT_EQ(h.unexpected_frames, 0u);
  ASSERT_TRUE(driver->exchange(cmd, fb, std::chrono::steady_clock::now() + 20ms));
  EXPECT_EQ(driver->health().second_master_joint, 1) << "latched until the next enable";

  // While the other master keeps talking, the enable is refused naming the bus and the id.
  ASSERT_TRUE(other.send(foreign(0x03)));
  EXPECT_FALSE(driver->enableAll(500ms));
  const std::string err = driver->lastError();
  EXPECT_NE(err.find("another master sends command id 0x003"), std::string::npos) << err;
  EXPECT_NE(err.find("on bus fake0"), std::string::npos) << err;
  EXPECT_EQ(driver->health().second_master_joint, 2);
  // Once it is quiet, ENABLE clears it.
  ASSERT_TRUE(driver->enableAll(500ms)) << driver->lastError();
  EXPECT_EQ(driver->health().second_master_joint, -1);
}

TEST(ArmDriver, ExchangeTakesAtMostABatchPerPhaseWhenItsDeadlineHasPassed) {
  // 1000 frames that pass the filter (a motor's reply id, a wrong length) wait on the bus. An
  // exchange whose deadline is already due takes one batch (32) while draining and one while
  // collecting, and returns: the rest waits for later cycles. Counted in frames, not time: before
  // this bound the drain read until the queue ran dry, however long a flood kept it full.
  ArmDriverConfig c = fakeConfig(7, "arm-flood-bound");
  auto driver = driverFor(c);
  can::InProcessBus flood(inProcessMedium("arm-flood-bound"), "flood");
  for (int k = 0; k < 1000; ++k) ASSERT_TRUE(flood.send(foreign(0x11, 3)));
  JointCommand cmd;
  JointFeedback fb;
  ASSERT_TRUE(driver->exchange(cmd, fb, std::chrono::steady_clock::now()));
  EXPECT_GE(driver->unexpectedFrames(), 1u);
  EXPECT_LE(driver->unexpectedFrames(), 64u) << "the exchange read on past its deadline";
  // The next cycles work the backlog off, each taking a bounded share.
  std::uint64_t before = driver->unexpectedFrames();
  int exchanges = 1;
  while (driver->unexpectedFrames() < 1000 && exchanges < 200) {
    ASSERT_TRUE(driver->exchange(cmd, fb, std::chrono::steady_clock::now()));
    EXPECT_LE(driver->unexpectedFrames() - before, 64u);
    before = driver->unexpectedFrames();
    ++exchanges;
  }
  EXPECT_EQ(driver->unexpectedFrames(), 1000u);
  EXPECT_GE(exchanges, 1000 / 64);
}

TEST(ArmDriver, ExchangeReturnsByItsDeadlineUnderALiveFlood) {
  // Another node floods the bus as fast as it can, with frames the filter refuses and frames it
  // passes; no motor answers. Every exchange must return about its deadline (generous bound:
  // a hang check on a shared 2-core machine, not a timing test).
  ArmDriverConfig c = fakeConfig(7, "arm-live-flood");
  auto driver = driverFor(c);
  can::InProcessBus flood(inProcessMedium("arm-live-flood"), "flood");
  std::atomic<bool> stop{false};
  std::thread flooder([&] {
    for (std::uint32_t k = 0; !stop.load(std::memory_order_relaxed); ++k)
      (void)flood.send(k % 4 == 0 ? foreign(0x11 + k % 7, 3) : foreign(0x200 + k % 0x100));
  });
  JointCommand cmd;
  JointFeedback fb;
  std::chrono::steady_clock::duration worst{0};
  for (int k = 0; k < 200; ++k) {
    const auto deadline = std::chrono::steady_clock::now() + 1ms;
    ASSERT_TRUE(driver->exchange(cmd, fb, deadline));
    worst = std::max(worst, std::chrono::steady_clock::now() - deadline);
  }
  stop = true;
  flooder.join();
  EXPECT_LT(worst, 100ms);
  EXPECT_GT(driver->unexpectedFrames(), 100u) << "no flood reached the driver";
  std::printf("200 exchanges under a flood: at most %.3f ms past the deadline, %llu unexpected frames\n",
              std::chrono::duration<double, std::milli>(worst).count(),
              static_cast<unsigned long long>(driver->unexpectedFrames()));
}

TEST(ArmDriver, ASecondDriverOfTheSameBusIsRefusedNamingTheFirst) {
  // Two drivers on one loopback bus (nodes 0 and 1), in one process here; across processes the
  // same lock holds (tests/drivers/can/bus_master_lock_test, and the fault matrix's second cosmikd).
  const std::string bus = "arm-lock-" + std::to_string(::getpid());
  ArmDriverConfig first = fakeConfig(2, "unused");
  first.buses[0].uri = "loopback:" + bus + ":0/3";
  ArmDriverConfig second = first;
  second.buses[0].uri = "loopback:" + bus + ":2/3";
  auto driver = makeArmDriver(first);
  try {
    (void)makeArmDriver(second);
    FAIL() << "a second driver of " << bus << " was built";
  } catch (const can::BusLockedError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("bus fake0: CAN bus loopback:" + bus + " already has a master: pid " + std::to_string(::getpid())),
              std::string::npos)
        << what;
    EXPECT_EQ(e.holderPid(), ::getpid());
  }
  // The constructor that takes open buses holds the lock too.
  std::vector<std::unique_ptr<can::CanBus>> buses;
  buses.push_back(makeBus("inprocess:arm-lock-direct"));
  EXPECT_THROW(ArmDriver(second, std::move(buses)), can::BusLockedError);
  driver.reset();
  EXPECT_NO_THROW((void)makeArmDriver(second)) << "the lock goes with the driver";
}

TEST(MakeBus, NamesTheMediumEveryNodeOfABusShares) {
  EXPECT_EQ(busMedium("socketcan:can0"), "can0");
  EXPECT_EQ(busMedium("loopback:cosmik-arm:0/2"), "loopback:cosmik-arm");
  EXPECT_EQ(busMedium("loopback:cosmik-arm:1/2"), "loopback:cosmik-arm");
  EXPECT_EQ(busMedium("inprocess:x"), "") << "one process's medium needs no lock";
  EXPECT_EQ(busMedium("fake0"), "");
}

TEST(MakeBus, ParsesUris) {
  EXPECT_THROW((void)makeBus("nothing"), std::invalid_argument);
  EXPECT_THROW((void)makeBus("loopback:x:3/2"), std::invalid_argument);
  EXPECT_THROW((void)makeBus("loopback:x"), std::invalid_argument);
  EXPECT_THROW((void)makeBus("udp:x"), std::invalid_argument);
  auto a = makeBus("inprocess:makebus");
  auto b = makeBus("inprocess:makebus");
  can::CanFrame f;
  f.id = 0x42;
  f.len = 1;
  ASSERT_TRUE(a->send(f));
  can::CanFrame got;
  ASSERT_EQ(b->receive(&got, 1, std::chrono::steady_clock::now() + 100ms), 1);
  EXPECT_EQ(got.id, 0x42u);
}

}  // namespace
}  // namespace cosmik::arm
