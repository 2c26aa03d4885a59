#include "tests/hil/bus_trace_check.hpp"

#include <gtest/gtest.h>
#include <linux/can/error.h>

#include <algorithm>

#include "drivers/motor/damiao_status.hpp"
#include "drivers/motor/mit_codec.hpp"
#include "drivers/motor/motor_side_codec.hpp"

namespace cosmik::hil {
namespace {

// Two Damiao motors on vcan0: enough for rounds, ordering and matching.
arm::ArmDriverConfig twoMotors() {
  return arm::loadArmDriverConfig(config::YamlMap::parse(R"(
    buses: [{name: vcan0, uri: "socketcan:vcan0", bitrate: 1000000, data_bitrate: 5000000}]
    motors:
      - {joint: j1, bus: vcan0, command_id: 0x01, reply_id: 0x11, model: DM4340}
      - {joint: j2, bus: vcan0, command_id: 0x02, reply_id: 0x12, model: DM4340}
  )", "arm"));
}

/// Builds recordings the way the driver and the motors fill the bus.
class Trace {
 public:
  explicit Trace(arm::ArmDriverConfig c) : config_(std::move(c)) {}

  Trace& command(int j, const std::array<std::uint8_t, 8>& payload) {
    return frame(config_.motors[static_cast<std::size_t>(j)].command_id, payload);
  }
  Trace& mit(int j, double kp, double t_ff_Nm) {
    can::MitCommand c;
    c.kp_nm_per_rad = kp;
    c.t_ff_nm = t_ff_Nm;
    return command(j, can::encodeCommand(c, config_.motors[static_cast<std::size_t>(j)].ranges));
  }
  Trace& reply(int j, can::DamiaoStatus status = can::DamiaoStatus::kEnabled, int motor_id = -1) {
    const arm::MotorConfig& m = config_.motors[static_cast<std::size_t>(j)];
    const auto id = static_cast<std::uint8_t>(motor_id >= 0 ? motor_id : static_cast<int>(m.command_id & 0x0F));
    return frame(m.reply_id, can::encodeDamiaoReply(id, static_cast<std::uint8_t>(status), 0.1, 0.0, 0.0, m.ranges));
  }
  /// One round: a command to every motor, each answered.
  Trace& round(const std::array<std::uint8_t, 8>& payload, can::DamiaoStatus status = can::DamiaoStatus::kEnabled) {
    for (int j = 0; j < motors(); ++j) command(j, payload).reply(j, status);
    return *this;
  }
  Trace& mitRound(double kp, double t_ff_Nm) {
    for (int j = 0; j < motors(); ++j) mit(j, kp, t_ff_Nm).reply(j);
    return *this;
  }
  /// Bus time of the frames that follow. [s]
  Trace& at(double t_s) {
    t_s_ = t_s;
    return *this;
  }
  Trace& errorFrame(canid_t classes) {
    LoggedFrame f;
    f.t_s = t_s_;
    f.interface = "vcan0";
    f.is_error = true;
    f.error.can_id = CAN_ERR_FLAG | classes;
    f.error.len = CAN_ERR_DLC;
    frames_.push_back(f);
    return *this;
  }
  Trace& frame(std::uint32_t id, const std::array<std::uint8_t, 8>& payload) {
    LoggedFrame f;
    f.t_s = t_s_;
    f.interface = "vcan0";
    f.frame.id = id;
    f.frame.fd = true;
    f.frame.brs = true;
    f.frame.len = 8;
    std::copy(payload.begin(), payload.end(), f.frame.data.begin());
    frames_.push_back(f);
    return *this;
  }
  [[nodiscard]] BusTraceReport check() const { return checkBusTrace(frames_, config_); }
  [[nodiscard]] int motors() const { return static_cast<int>(config_.motors.size()); }

 private:
  arm::ArmDriverConfig config_;
  std::vector<LoggedFrame> frames_;
  double t_s_ = 0.0;
};

/// Enable round, holding rounds, a disable round: what a clean start and stop put on the bus.
Trace cleanRun() {
  Trace t(twoMotors());
  t.round(can::enableFrame()).mitRound(0.0, 1.5).mitRound(0.0, 1.4).mitRound(0.0, 1.3);
  t.round(can::disableFrame(), can::DamiaoStatus::kDisabled).mitRound(0.0, 0.0);
  return t;
}

TEST(BusTraceCheck, CleanRunPasses) {
  const BusTraceReport r = cleanRun().check();
  EXPECT_TRUE(r.protocolOk(2));
  EXPECT_EQ(r.frames_seen, 24);
  EXPECT_EQ(r.commands, 12);
  EXPECT_EQ(r.replies, 12);
  EXPECT_EQ(r.cycles, 6);
  EXPECT_EQ(r.motors_enabled, 2);
  EXPECT_EQ(r.missed_replies, 0);
  EXPECT_FALSE(r.busOffOk()) << "no bus-off in this recording";
}

// OpenArm's bus as tests/hil/vcan-vm --robot openarm records it: commands on 0x01-0x07, replies
// on 0x11-0x17, each decoded with its own model's ranges (DM8009, DM4340, DM4310).
TEST(BusTraceCheck, OpenArmsIdsAndModelsDecode) {
  const arm::ArmDriverConfig openarm =
      arm::loadArmDriverConfigFile(std::string(COSMIK_SOURCE_DIR) + "/tests/hil/cosmikd_vcan_openarm.yaml");
  ASSERT_EQ(openarm.motors.size(), 7u);
  EXPECT_EQ(openarm.motors[0].command_id, 0x01u);
  EXPECT_EQ(openarm.motors[6].reply_id, 0x17u);
  Trace t(openarm);
  t.round(can::enableFrame()).mitRound(0.0, 5.0).mitRound(0.0, -5.0);
  t.round(can::disableFrame(), can::DamiaoStatus::kDisabled).mitRound(0.0, 0.0);
  const BusTraceReport r = t.check();
  EXPECT_TRUE(r.protocolOk(7));
  EXPECT_EQ(r.frames_seen, 70);
  EXPECT_EQ(r.commands, 35);
  EXPECT_EQ(r.replies, 35);
  EXPECT_EQ(r.cycles, 5);
  EXPECT_EQ(r.motors_enabled, 7);
  EXPECT_EQ(r.missed_replies, 0);
  EXPECT_EQ(r.unknown_frames, 0);
  EXPECT_EQ(r.undecodable, 0);

  // A frame on 0x18 (OpenArm's gripper reply id) is no motor of this arm: counted, not decoded.
  Trace stray(openarm);
  stray.round(can::enableFrame()).frame(0x18, can::enableFrame());
  EXPECT_EQ(stray.check().unknown_frames, 1);
}

TEST(BusTraceCheck, ARoundWithoutOneMotorFails) {
  Trace t(twoMotors());
  t.round(can::enableFrame()).mitRound(0.0, 1.0);
  t.mit(1, 0.0, 1.0).reply(1);  // joint 1's command is missing from this round
  t.mitRound(0.0, 1.0);
  const BusTraceReport r = t.check();
  EXPECT_EQ(r.incomplete_cycles, 1);
  EXPECT_FALSE(r.protocolOk(2));
}

TEST(BusTraceCheck, OutOfOrderRoundFails) {
  Trace t(twoMotors());
  t.round(can::enableFrame());
  t.mit(1, 0.0, 1.0).reply(1).mit(0, 0.0, 1.0).reply(0);
  EXPECT_EQ(t.check().incomplete_cycles, 1);
}

TEST(BusTraceCheck, OneFrameTooManyCostsOneRoundOnly) {
  Trace t(twoMotors());
  t.round(can::enableFrame()).mitRound(0.0, 1.0);
  t.mit(1, 0.0, 1.0).reply(1);  // joint 2 commanded twice in a row
  t.mitRound(0.0, 1.0).mitRound(0.0, 1.0).mitRound(0.0, 1.0);
  const BusTraceReport r = t.check();
  EXPECT_EQ(r.incomplete_cycles, 1) << "the rounds after the extra frame are whole again";
  EXPECT_EQ(r.cycles, 6);
}

// disableAll sends a second disable only to the motors that did not confirm within its round.
TEST(BusTraceCheck, DisableRetryToAnUnconfirmedMotorIsAPartialRoundThatConforms) {
  Trace t(twoMotors());
  t.round(can::enableFrame()).mitRound(0.0, 1.0);
  t.command(0, can::disableFrame()).reply(0, can::DamiaoStatus::kDisabled);
  t.command(1, can::disableFrame());  // its answer comes late: after the retry
  t.command(1, can::disableFrame()).reply(1, can::DamiaoStatus::kDisabled).reply(1, can::DamiaoStatus::kDisabled);
  t.round(can::disableFrame(), can::DamiaoStatus::kDisabled);
  const BusTraceReport r = t.check();
  EXPECT_EQ(r.disable_retry_cycles, 1);
  EXPECT_EQ(r.incomplete_cycles, 0);
  EXPECT_TRUE(r.protocolOk(2));
}

/// A disable round at t = 1 s whose second motor says "off" `answer_after_s` after the round's
/// first frame, but before the driver's retry to it (5.1 ms in), and a full round after that.
BusTraceReport retryAfterAnAnswerAt(double answer_after_s) {
  Trace t(twoMotors());
  t.round(can::enableFrame()).mitRound(0.0, 1.0);
  t.at(1.0).command(0, can::disableFrame()).reply(0, can::DamiaoStatus::kDisabled).command(1, can::disableFrame());
  t.at(1.0 + answer_after_s).reply(1, can::DamiaoStatus::kDisabled);
  t.at(1.0 + 0.0051).command(1, can::disableFrame()).reply(1, can::DamiaoStatus::kDisabled);
  t.round(can::disableFrame(), can::DamiaoStatus::kDisabled);
  return t.check();
}

// The "off" came after the driver's round had ended: it could not have seen it in time, so the
// retry conforms.
TEST(BusTraceCheck, DisableRetryAfterAnAnswerTooLateForItsRoundConforms) {
  const BusTraceReport r = retryAfterAnAnswerAt(0.0049);
  EXPECT_EQ(r.disable_retry_cycles, 1);
  EXPECT_EQ(r.incomplete_cycles, 0);
  EXPECT_TRUE(r.protocolOk(2));
}

// An "off" well inside its round: the driver had it, and a retry to that motor is not due.
TEST(BusTraceCheck, DisableRetryAfterAnAnswerInsideItsRoundIsIncomplete) {
  const BusTraceReport r = retryAfterAnAnswerAt(0.0010);
  EXPECT_EQ(r.disable_retry_cycles, 0);
  EXPECT_EQ(r.incomplete_cycles, 1);
  EXPECT_FALSE(r.protocolOk(2));
}

TEST(BusTraceCheck, ALoneDisableToAConfirmedMotorIsIncomplete) {
  Trace t(twoMotors());
  t.round(can::enableFrame()).round(can::disableFrame(), can::DamiaoStatus::kDisabled);
  t.command(1, can::disableFrame()).reply(1, can::DamiaoStatus::kDisabled);  // joint 2 had said "disabled"
  t.round(can::disableFrame(), can::DamiaoStatus::kDisabled);
  const BusTraceReport r = t.check();
  EXPECT_EQ(r.disable_retry_cycles, 0);
  EXPECT_EQ(r.incomplete_cycles, 1);
  EXPECT_FALSE(r.protocolOk(2));
}

TEST(BusTraceCheck, UnansweredCommandAndStrayReplyAreCounted) {
  Trace missed(twoMotors());
  missed.round(can::enableFrame()).mit(0, 0.0, 1.0).mit(1, 0.0, 1.0).reply(1);
  EXPECT_EQ(missed.check().missed_replies, 1);
  EXPECT_FALSE(missed.check().protocolOk(2));

  Trace stray(twoMotors());
  stray.round(can::enableFrame()).reply(0);
  EXPECT_EQ(stray.check().unmatched_replies, 1);
  EXPECT_FALSE(stray.check().protocolOk(2));
}

TEST(BusTraceCheck, LateRepliesStillMatchTheirCommands) {
  // A stalled motor answers two commands at once: both matched, nothing missed.
  Trace t(twoMotors());
  t.round(can::enableFrame());
  t.mit(0, 0.0, 1.0).mit(1, 0.0, 1.0).mit(0, 0.0, 1.0).mit(1, 0.0, 1.0);
  t.reply(0).reply(1).reply(0).reply(1);
  const BusTraceReport r = t.check();
  EXPECT_EQ(r.late_replies, 2);
  EXPECT_EQ(r.missed_replies, 0);
  EXPECT_TRUE(r.protocolOk(2));
}

TEST(BusTraceCheck, WrongIdsAndMotorNibblesFail) {
  Trace unknown = cleanRun();
  unknown.frame(0x33, can::disableFrame());
  EXPECT_EQ(unknown.check().unknown_frames, 1);
  EXPECT_FALSE(unknown.check().protocolOk(2));

  Trace nibble(twoMotors());
  nibble.round(can::enableFrame()).mit(0, 0.0, 1.0).reply(0, can::DamiaoStatus::kEnabled, 5);
  EXPECT_EQ(nibble.check().undecodable, 1);
}

TEST(BusTraceCheck, MotorThatNeverReportsEnabledFails) {
  Trace t(twoMotors());
  t.command(0, can::enableFrame()).reply(0).command(1, can::enableFrame()).reply(1, can::DamiaoStatus::kOverCurrent);
  t.mitRound(0.0, 1.0);
  const BusTraceReport r = t.check();
  EXPECT_EQ(r.motors_enabled, 1);
  EXPECT_FALSE(r.protocolOk(2));
}

TEST(BusTraceCheck, SetZeroIsNeverAccepted) {
  Trace t = cleanRun();
  t.round(can::setZeroFrame());
  EXPECT_EQ(t.check().zeroing_frames, 2);
  EXPECT_FALSE(t.check().protocolOk(2));
}

TEST(BusTraceCheck, BusOffFollowedByDampingDisableAndPassiveCommandsPasses) {
  Trace t(twoMotors());
  t.round(can::enableFrame()).mitRound(0.0, 1.0).errorFrame(CAN_ERR_BUSOFF);
  t.mitRound(0.0, 0.5).mitRound(0.0, 0.2);  // damping stop
  t.round(can::disableFrame(), can::DamiaoStatus::kDisabled).mitRound(0.0, 0.0).mitRound(0.0, 0.0);
  const BusTraceReport r = t.check();
  EXPECT_EQ(r.error_frames, 1);
  EXPECT_EQ(r.bus_off_frames, 1);
  EXPECT_TRUE(r.busOffOk());
  EXPECT_EQ(r.cycles_bus_off_to_disable, 3);
  EXPECT_TRUE(r.protocolOk(2));
}

TEST(BusTraceCheck, BusOffWithoutDisableFails) {
  Trace t(twoMotors());
  t.round(can::enableFrame()).errorFrame(CAN_ERR_BUSOFF).mitRound(0.0, 1.0).mitRound(0.0, 1.0);
  EXPECT_FALSE(t.check().busOffOk());
  // Other error classes are counted, but are no bus-off.
  Trace warning(twoMotors());
  warning.round(can::enableFrame()).errorFrame(CAN_ERR_CRTL).round(can::disableFrame(), can::DamiaoStatus::kDisabled);
  EXPECT_EQ(warning.check().error_frames, 1);
  EXPECT_FALSE(warning.check().busOffOk());
}

TEST(BusTraceCheck, TorqueOrGainsToADisabledMotorFail) {
  Trace t(twoMotors());
  t.round(can::enableFrame()).round(can::disableFrame(), can::DamiaoStatus::kDisabled).mitRound(0.0, 2.0);
  EXPECT_EQ(t.check().active_commands_while_disabled, 2);
  EXPECT_FALSE(t.check().protocolOk(2));
  Trace gains(twoMotors());
  gains.round(can::enableFrame()).round(can::disableFrame(), can::DamiaoStatus::kDisabled).mitRound(5.0, 0.0);
  EXPECT_EQ(gains.check().active_commands_while_disabled, 2);
  Trace reenabled(twoMotors());
  reenabled.round(can::enableFrame()).round(can::disableFrame(), can::DamiaoStatus::kDisabled);
  reenabled.round(can::enableFrame()).mitRound(5.0, 2.0);
  EXPECT_EQ(reenabled.check().active_commands_while_disabled, 0);
}

TEST(BusTraceCheck, MixedRoundFails) {
  Trace t(twoMotors());
  t.round(can::enableFrame());
  t.command(0, can::disableFrame()).reply(0, can::DamiaoStatus::kDisabled).mit(1, 0.0, 1.0).reply(1);
  EXPECT_EQ(t.check().mixed_cycles, 1);
}

}  // namespace
}  // namespace cosmik::hil
