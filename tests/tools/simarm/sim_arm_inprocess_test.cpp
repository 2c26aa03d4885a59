// ArmDriver against the simulated arm in the same process: the sim-arm logic runs in its own
// thread on an in-process bus. Driver deadlines here are generous (20 ms; exchange() returns as
// soon as every reply is in) so that a loaded machine does not turn scheduling delays into
// missed replies; the two-process test measures the real 800 us deadline.
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <optional>
#include <vector>
#include <thread>

#include <gtest/gtest.h>

#include "drivers/arm/arm_driver.hpp"
#include "drivers/arm/make_bus.hpp"
#include "drivers/sim/mujoco_arm.hpp"
#include "tests/support/held_off_log.hpp"
#include "tests/tools/simarm/sim_arm_fixture.hpp"
#include "tools/simarm/sim_motor_bus.hpp"

namespace cosmik::simarm {
namespace {

using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;

class SimArmInProcess : public ::testing::Test {
 protected:
  model::RobotDescription desc = model::loadRobotDescription(testing::pandaYaml());
  sim::MujocoArm plant{testing::pandaUrdf(), desc.model};
  arm::ArmDriverConfig config = arm::loadArmDriverConfigFile(testing::simArmYaml());
  std::unique_ptr<SimMotorBus> sim;
  std::thread sim_thread;
  std::unique_ptr<arm::ArmDriver> driver;
  std::string medium;

  void start(SimArmOptions options = {}) {
    medium = std::string("simarm-") + ::testing::UnitTest::GetInstance()->current_test_info()->name();
    config.buses[0].uri = "inprocess:" + medium;
    plant.reset(testing::qReady());
    std::vector<std::unique_ptr<can::CanBus>> buses;
    buses.push_back(arm::makeBus(config.buses[0].uri));
    options.bus_off_media.push_back(arm::inProcessMedium(medium));
    sim = std::make_unique<SimMotorBus>(config, std::move(buses), plant, options);
    sim_thread = std::thread([this] { sim->run(); });
    driver = arm::makeArmDriver(config);
  }

  void TearDown() override {
    if (sim) sim->requestStop();
    if (sim_thread.joinable()) sim_thread.join();
    if (sim) std::printf("%s\n", sim->summary().c_str());
  }

  /// Runs `cycles` 1 kHz cycles holding the ready pose; returns the largest |q - q_ready|.
  double hold(int cycles, arm::JointFeedback& fb, std::uint64_t* missed_cycles = nullptr) {
    testing::GravityHold law{desc.model, testing::qReady()};
    arm::JointCommand cmd;
    fb = driver->latest();
    double drift = 0.0;
    auto next = Clock::now();
    for (int k = 0; k < cycles; ++k) {
      next += 1ms;
      std::this_thread::sleep_until(next);
      law.command(fb, cmd);
      EXPECT_TRUE(driver->exchange(cmd, fb, Clock::now() + 20ms));
      bool all = true;
      for (int j = 0; j < 7; ++j) {
        drift = std::max(drift, std::abs(fb.q_rad[static_cast<std::size_t>(j)] - testing::qReady()[j]));
        all = all && fb.fresh[static_cast<std::size_t>(j)];
      }
      if (!all && missed_cycles != nullptr) ++*missed_cycles;
    }
    return drift;
  }
};

TEST_F(SimArmInProcess, HoldsReadyPoseWithGravityCompensation) {
  // The holding loop is an ordinary thread that a loaded machine (ctest -j2, sanitizers) holds
  // off for tens of milliseconds; the motors' timeout is the next test's subject, not this one's.
  SimArmOptions o;
  o.comm_timeout = 1s;
  start(o);
  ASSERT_TRUE(driver->enableAll(2s)) << driver->lastError();
  arm::JointFeedback fb;
  std::uint64_t missed_cycles = 0;
  const double drift = hold(2000, fb, &missed_cycles);
  std::printf("hold 2 s: max |q - q_ready| = %.5f rad, missed cycles %llu\n", drift,
              static_cast<unsigned long long>(missed_cycles));
  // The sim arm runs (motors disabled, arm sagging) until the enable frames arrive; the PD then
  // catches it, within the dead band dry friction leaves: 0.3 N m / 40 N m/rad = 0.0075 rad on
  // joints 1-4, 0.15 / 20 = 0.0075 rad on the wrist; the bound is twice that.
  EXPECT_LT(drift, 0.015);
  EXPECT_EQ(missed_cycles, 0u);
  for (int j = 0; j < 7; ++j) {
    EXPECT_EQ(driver->counters(j).missed, 0u) << j;
    EXPECT_FALSE(fb.fault[static_cast<std::size_t>(j)]) << j;
    EXPECT_EQ(fb.status[static_cast<std::size_t>(j)], 1) << j;
    EXPECT_TRUE(sim->motor(j).enabled.load());
    EXPECT_EQ(sim->motor(j).set_zero_frames.load(), 0u);
  }
  // The arm is really held by the motors: the plant moved less than the bound too.
  for (int j = 0; j < 7; ++j) EXPECT_NEAR(plant.q()[j], testing::qReady()[j], 0.015) << j;
}

TEST_F(SimArmInProcess, CommunicationLossDisablesMotorsAndTheArmFalls) {
  SimArmOptions o;
  o.comm_timeout = 50ms;
  start(o);
  ASSERT_TRUE(driver->enableAll(2s)) << driver->lastError();
  arm::JointFeedback fb;
  (void)hold(200, fb);
  std::this_thread::sleep_for(300ms);  // the host goes silent
  arm::JointCommand cmd;
  testing::GravityHold law{desc.model, testing::qReady()};
  law.command(fb, cmd);
  ASSERT_TRUE(driver->exchange(cmd, fb, Clock::now() + 20ms));
  double fall = 0.0;
  for (int j = 0; j < 7; ++j) {
    const auto s = static_cast<std::size_t>(j);
    EXPECT_TRUE(fb.fresh[s]) << j;
    EXPECT_EQ(fb.status[s], 0) << j;  // disabled
    EXPECT_TRUE(fb.fault[s]) << j;    // the driver expected it enabled
    EXPECT_FALSE(sim->motor(j).enabled.load()) << j;
    EXPECT_EQ(sim->motor(j).comm_losses.load(), 1u) << j;
    fall = std::max(fall, std::abs(fb.q_rad[s] - testing::qReady()[j]));
  }
  EXPECT_GT(fall, 0.05);  // no torque: gravity pulls the arm down
  // Disabled motors answer enable frames.
  EXPECT_TRUE(driver->enableAll(2s)) << driver->lastError();
}

TEST_F(SimArmInProcess, DeadMotorIsReportedMissing) {
  SimArmOptions o;
  o.dead_motor = 3;
  start(o);
  EXPECT_FALSE(driver->enableAll(200ms));
  EXPECT_NE(driver->lastError().find("no reply from panda_joint4 (motor 0x004 on arm0)"), std::string::npos)
      << driver->lastError();
  arm::JointCommand cmd;
  arm::JointFeedback fb;
  for (int k = 0; k < 4; ++k) ASSERT_TRUE(driver->exchange(cmd, fb, Clock::now() + 20ms));
  EXPECT_EQ(fb.consecutive_missed[3], 4u);
  EXPECT_FALSE(fb.fault[3]) << "silence shows as missed replies; the torque loop decides when it is a fault";
  EXPECT_TRUE(fb.fresh[2]);
  EXPECT_EQ(fb.consecutive_missed[2], 0u);
}

TEST_F(SimArmInProcess, FaultCodeIsReported) {
  SimArmOptions o;
  o.fault_codes = {{2, 0xA}};
  start(o);
  EXPECT_FALSE(driver->enableAll(200ms));
  EXPECT_NE(driver->lastError().find("panda_joint3 (motor 0x003 on arm0): over-current"), std::string::npos)
      << driver->lastError();
  arm::JointCommand cmd;
  arm::JointFeedback fb;
  ASSERT_TRUE(driver->exchange(cmd, fb, Clock::now() + 20ms));
  EXPECT_EQ(fb.status[2], 0xA);
  EXPECT_TRUE(fb.fault[2]);
  EXPECT_TRUE(fb.fresh[2]);
  EXPECT_FALSE(sim->motor(2).enabled.load());
}

TEST_F(SimArmInProcess, BusOffStopsTrafficAndShowsInHealth) {
  SimArmOptions o;
  o.bus_off_after_s = 0.3;
  start(o);
  ASSERT_TRUE(driver->enableAll(2s)) << driver->lastError();
  arm::JointFeedback fb;
  arm::JointCommand cmd;
  testing::GravityHold law{desc.model, testing::qReady()};
  const auto until = Clock::now() + 600ms;
  while (Clock::now() < until && !driver->health().bus_off) {
    law.command(fb, cmd);
    (void)driver->exchange(cmd, fb, Clock::now() + 2ms);
  }
  EXPECT_TRUE(driver->health().bus_off);
  for (int k = 0; k < 3; ++k) (void)driver->exchange(cmd, fb, Clock::now() + 2ms);
  EXPECT_TRUE(sim->trafficStopped());
  // The bus reports bus-off; the motors themselves reported no error, they just fell silent.
  for (int j = 0; j < 7; ++j) {
    EXPECT_FALSE(fb.fresh[static_cast<std::size_t>(j)]) << j;
    EXPECT_GE(fb.consecutive_missed[static_cast<std::size_t>(j)], 3u) << j;
    EXPECT_FALSE(fb.fault[static_cast<std::size_t>(j)]) << j;
  }
}

TEST_F(SimArmInProcess, HeldOffLogIsWrittenOnRequestWhileTheMotorsGoOn) {
  const std::filesystem::path log = std::filesystem::temp_directory_path() /
                                    ("simarm_held_off_" + std::to_string(::getpid()) + ".log");
  std::filesystem::remove(log);
  SimArmOptions o;
  o.held_off_log_path = log.string();
  start(o);
  std::this_thread::sleep_for(100ms);
  EXPECT_FALSE(std::filesystem::exists(log)) << "written before it was asked for";
  sim->requestHeldOffLog();
  const auto until = Clock::now() + 2s;
  while (Clock::now() < until && !std::filesystem::exists(log)) std::this_thread::sleep_for(5ms);
  ASSERT_TRUE(std::filesystem::exists(log)) << "no log 2 s after the request";
  EXPECT_FALSE(std::filesystem::exists(log.string() + ".partial"));
  const std::vector<test::HeldOff> entries = test::readHeldOffLog(log.string());
  EXPECT_LE(entries.size(), sim->heldOff());
  for (const test::HeldOff& h : entries) EXPECT_GT(h.length_us, 0);
  // The motors go on after writing it: the plant keeps stepping and the driver is answered.
  const std::uint64_t steps = sim->plantSteps();
  ASSERT_TRUE(driver->enableAll(2s)) << driver->lastError();
  std::this_thread::sleep_for(50ms);
  EXPECT_GT(sim->plantSteps(), steps + 10);
  std::filesystem::remove(log);
}

TEST_F(SimArmInProcess, DroppedFramesAreCountedAsMissedReplies) {
  SimArmOptions o;
  o.drop_rate = 0.05;
  o.seed = 7;
  start(o);
  ASSERT_TRUE(driver->enableAll(2s)) << driver->lastError();
  arm::JointFeedback fb;
  testing::GravityHold law{desc.model, testing::qReady()};
  arm::JointCommand cmd;
  for (int k = 0; k < 300; ++k) {
    law.command(fb, cmd);
    (void)driver->exchange(cmd, fb, Clock::now() + 3ms);
  }
  std::uint64_t missed = 0;
  for (int j = 0; j < 7; ++j) missed += driver->counters(j).missed;
  // Each reply needs two frames through: P(miss) = 1 - 0.95^2 = 9.75 %, 2100 replies.
  const double rate = static_cast<double>(missed) / 2100.0;
  std::printf("drop 5 %% each way: %.2f %% of replies missed\n", 100.0 * rate);
  EXPECT_GT(rate, 0.05);
  EXPECT_LT(rate, 0.16);
  EXPECT_GT(sim->framesDropped(), 0u);
}

TEST_F(SimArmInProcess, DelayedRepliesMissTheDeadlineAndArriveLate) {
  SimArmOptions o;
  o.reply_delay = 3ms;
  start(o);
  ASSERT_TRUE(driver->enableAll(2s)) << driver->lastError();
  arm::JointCommand cmd;
  arm::JointFeedback fb;
  testing::GravityHold law{desc.model, testing::qReady()};
  law.command(driver->latest(), cmd);
  // A 30 ms deadline covers the 3 ms delay: every reply is fresh.
  for (int k = 0; k < 5; ++k) ASSERT_TRUE(driver->exchange(cmd, fb, Clock::now() + 30ms));
  for (int j = 0; j < 7; ++j) EXPECT_TRUE(fb.fresh[static_cast<std::size_t>(j)]) << j;
  // A deadline shorter than the delay can never be met; the replies come in late and are
  // counted as such at the start of the next exchange, not taken as fresh.
  for (int k = 0; k < 5; ++k) {
    ASSERT_TRUE(driver->exchange(cmd, fb, Clock::now() + 500us));
    std::this_thread::sleep_for(20ms);  // well past the delay, inside the 50 ms comm timeout
  }
  for (int j = 0; j < 7; ++j) {
    EXPECT_FALSE(fb.fresh[static_cast<std::size_t>(j)]) << j;
    EXPECT_EQ(fb.consecutive_missed[static_cast<std::size_t>(j)], 5u) << j;
    EXPECT_GE(driver->counters(j).late_replies, 4u) << j;
  }
}

/// One exchange of an encoder-fault test, with when its command left and its replies were in.
struct Exchanged {
  Clock::time_point sent, received;
  arm::JointFeedback fb;
};

/// Exchanges zero commands (the motors stay disabled) for `span`, every millisecond.
std::vector<Exchanged> exchangeFor(arm::ArmDriver& driver, std::chrono::milliseconds span) {
  std::vector<Exchanged> out;
  const arm::JointCommand cmd;
  const auto until = Clock::now() + span;
  while (Clock::now() < until) {
    Exchanged e;
    e.sent = Clock::now();
    (void)driver.exchange(cmd, e.fb, e.sent + 20ms);
    e.received = Clock::now();
    if (e.fb.fresh[0]) out.push_back(e);
    std::this_thread::sleep_for(1ms);
  }
  return out;
}

TEST_F(SimArmInProcess, AnEncoderJumpOffsetsTheReportedPositionFromItsTimeOn) {
  SimArmOptions o;
  o.brakes = true;  // the arm stands still: only the jump moves the reported position
  o.encoder_jumps = {{2, 0.4, 0.05}};
  const Clock::time_point t0 = Clock::now();  // before the motors' clock starts
  start(o);
  const std::vector<Exchanged> seen = exchangeFor(*driver, 800ms);
  ASSERT_FALSE(seen.empty());
  // The motors started before the first reply came in: a command sent 0.4 s after that is
  // answered after the jump; a reply in before t0 + 0.4 s was made before it.
  const Clock::time_point started_by = seen.front().received;
  int before = 0, after = 0;
  for (const Exchanged& e : seen) {
    const double q = e.fb.q_rad[2];
    if (e.received < t0 + 400ms) {
      EXPECT_NEAR(q, testing::qReady()[2], 0.01);
      ++before;
    } else if (e.sent >= started_by + 400ms) {
      EXPECT_NEAR(q, testing::qReady()[2] + 0.05, 0.01);
      ++after;
    }
    EXPECT_NEAR(e.fb.q_rad[3], testing::qReady()[3], 0.05) << "the other joints report as before";
  }
  EXPECT_GT(before, 0);
  EXPECT_GT(after, 0);
}

TEST_F(SimArmInProcess, AFrozenEncoderKeepsReportingItsPositionWhileTheArmMovesOn) {
  SimArmOptions o;  // no brakes: the disabled arm falls, the shoulder with it
  o.encoder_freezes = {{1, 0.2}};
  start(o);
  const std::vector<Exchanged> seen = exchangeFor(*driver, 600ms);
  ASSERT_FALSE(seen.empty());
  const Clock::time_point started_by = seen.front().received;
  std::optional<double> frozen;
  int after = 0;
  for (const Exchanged& e : seen) {
    if (e.sent < started_by + 200ms) continue;
    if (!frozen) frozen = e.fb.q_rad[1];
    EXPECT_EQ(e.fb.q_rad[1], *frozen);
    ++after;
  }
  ASSERT_GT(after, 10);
  // Velocity goes on as measured: the shoulder is falling.
  EXPECT_GT(std::abs(seen.back().fb.v_rad_s[1]), 0.05);
}

TEST_F(SimArmInProcess, EncoderFaultsWaitForTheFaultsToBeArmed) {
  SimArmOptions o;
  o.brakes = true;
  o.faults_on_request = true;
  o.encoder_jumps = {{4, 0.0, -0.1}};
  start(o);
  for (const Exchanged& e : exchangeFor(*driver, 100ms)) EXPECT_NEAR(e.fb.q_rad[4], testing::qReady()[4], 0.01);
  sim->armFaults();
  const std::vector<Exchanged> seen = exchangeFor(*driver, 100ms);
  ASSERT_FALSE(seen.empty());
  EXPECT_NEAR(seen.back().fb.q_rad[4], testing::qReady()[4] - 0.1, 0.01);
}

TEST_F(SimArmInProcess, EncoderFaultsOnJointsThatDoNotExistAreRefused) {
  SimArmOptions o;
  o.encoder_freezes = {{7, 1.0}};
  EXPECT_THROW(start(o), std::invalid_argument);
  SimArmOptions twice;
  twice.encoder_jumps = {{1, 1.0, 0.1}, {1, 2.0, 0.1}};
  EXPECT_THROW(start(twice), std::invalid_argument);
}

TEST_F(SimArmInProcess, APushDeflectsTheHeldArmWhichReturnsWhenItEnds) {
  // 30 N sideways on the wrist for 0.4 s from 0.5 s after the faults' start (armFaults): against
  // the soft hold (40 N m/rad on the shoulder) the arm gives way by a tenth of a radian or more,
  // then the hold brings it back to within the friction's dead band.
  SimArmOptions o;
  o.comm_timeout = 1s;
  o.faults_on_request = true;
  o.pushes = {{"panda_link7", Eigen::Vector3d(0.0, 30.0, 0.0), 0.5, 0.4}};
  start(o);
  ASSERT_TRUE(driver->enableAll(2s)) << driver->lastError();
  arm::JointFeedback fb;
  EXPECT_LT(hold(500, fb), 0.015) << "settled before the push";
  sim->armFaults();
  EXPECT_LT(hold(400, fb), 0.015) << "no push before its time";
  const double deflection = hold(600, fb);  // 0.4-1.0 s: the push and just after it
  std::printf("push 30 N on panda_link7: largest |q - q_ready| %.3f rad\n", deflection);
  EXPECT_GT(deflection, 0.1);
  EXPECT_EQ(sim->pushesBegun(), 1u);
  (void)hold(2000, fb);  // the hold pulls the arm back
  double back = 0.0;
  for (int j = 0; j < 7; ++j) back = std::max(back, std::abs(plant.q()[j] - testing::qReady()[j]));
  EXPECT_LT(back, 0.015);
  EXPECT_LT(hold(200, fb), 0.015) << "and it stays back: the push has ended";
}

TEST_F(SimArmInProcess, PushesOnLinksThatDoNotExistOrOverlappingOnOneLinkAreRefused) {
  SimArmOptions o;
  o.pushes = {{"panda_link99", Eigen::Vector3d(0.0, 30.0, 0.0), 0.5, 0.4}};
  EXPECT_THROW(start(o), std::invalid_argument);
  SimArmOptions overlap;
  overlap.pushes = {{"panda_link5", Eigen::Vector3d(0.0, 30.0, 0.0), 0.5, 0.4},
                    {"panda_link5", Eigen::Vector3d(0.0, 0.0, 30.0), 0.8, 0.4}};
  EXPECT_THROW(start(overlap), std::invalid_argument);
  SimArmOptions apart = overlap;
  apart.pushes[1].at_s = 0.9;
  start(apart);
}

}  // namespace
}  // namespace cosmik::simarm
