#include "drivers/arm/arm_driver_config.hpp"

#include <gtest/gtest.h>

#include "drivers/arm/bus_load.hpp"

namespace cosmik::arm {
namespace {

const char* kBase = R"(
arm:
  period_us: 1000
  reply_deadline_us: 700
  bus_load: warn
  buses:
    - {name: can0, bitrate: 1000000, data_bitrate: 5000000}
    - {name: can1, uri: "loopback:x:0/2"}
  motors:
    - {joint: j1, bus: can0, command_id: 0x01, reply_id: 0x11, model: DM8009, gear_ratio: 2.0, direction: -1, offset_rad: 0.25}
    - {joint: j2, bus: can0, command_id: 0x02, reply_id: 0x12, model: DM4340}
    - {joint: j3, bus: can1, command_id: 0x01, reply_id: 0x11, ranges: {p_max_rad: 6.0, v_max_rad_s: 20, t_max_nm: 40}}
    - {joint: j4, bus: can1, command_id: 0x04, reply_id: 0x14, model: AK80-9}
)";

ArmDriverConfig load(const std::string& text) { return loadArmDriverConfig(config::YamlMap::parse(text, "arm.yaml").map("arm")); }

std::string errorOf(const std::string& text) {
  try {
    (void)load(text);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "(no error)";
}

std::string replaced(std::string s, const std::string& from, const std::string& to) {
  const auto pos = s.find(from);
  EXPECT_NE(pos, std::string::npos) << from;
  return s.replace(pos, from.size(), to);
}

TEST(ArmDriverConfig, ReadsEveryField) {
  const ArmDriverConfig c = load(kBase);
  EXPECT_EQ(c.period.count(), 1000);
  EXPECT_EQ(c.reply_deadline.count(), 700);
  EXPECT_EQ(c.bus_load_policy, BusLoadPolicy::kWarn);
  ASSERT_EQ(c.buses.size(), 2u);
  EXPECT_TRUE(c.buses[0].fd());
  EXPECT_EQ(c.buses[0].uri, "socketcan:can0");
  EXPECT_FALSE(c.buses[1].fd());
  EXPECT_EQ(c.buses[1].uri, "loopback:x:0/2");
  ASSERT_EQ(c.motors.size(), 4u);
  EXPECT_EQ(c.motors[0].direction, -1.0);
  EXPECT_EQ(c.motors[0].offset_rad, 0.25);
  EXPECT_EQ(c.motors[0].gear_ratio, 2.0);
  EXPECT_EQ(c.motors[0].ranges.t_max_nm, 54.0);
  EXPECT_EQ(c.motors[1].ranges.t_max_nm, 28.0);
  EXPECT_EQ(c.motors[2].bus, 1);
  EXPECT_EQ(c.motors[2].ranges.p_min_rad, -6.0);
  EXPECT_EQ(c.motors[2].ranges.t_max_nm, 40.0);
  EXPECT_EQ(c.motors[2].ranges.kp_max, 500.0);
  EXPECT_EQ(c.motors[3].family, can::MotorFamily::kCubeMars);
}

TEST(ArmDriverConfig, ErrorsNameTheKey) {
  EXPECT_EQ(errorOf(replaced(kBase, "command_id: 0x04, reply_id: 0x14", "command_id: 0x04, reply_id: 0x11")),
            "arm.yaml: arm.motors[3].reply_id: duplicated (also motors[2])");
  EXPECT_EQ(errorOf(replaced(kBase, "command_id: 0x02, reply_id: 0x12", "command_id: 0x01, reply_id: 0x12")),
            "arm.yaml: arm.motors[1].command_id: duplicated (also motors[0])");
  EXPECT_EQ(errorOf(replaced(kBase, "model: DM4340", "model: DM9999")).rfind("arm.yaml: arm.motors[1].model: unknown motor model 'DM9999'", 0), 0u);
  EXPECT_EQ(errorOf(replaced(kBase, "bus: can1, command_id: 0x04", "bus: can7, command_id: 0x04")),
            "arm.yaml: arm.motors[3].bus: no bus named 'can7' in buses");
  EXPECT_EQ(errorOf(replaced(kBase, "gear_ratio: 2.0", "gear_ratio: -2.0")), "arm.yaml: arm.motors[0].gear_ratio: must be > 0, got -2");
  EXPECT_EQ(errorOf(replaced(kBase, "direction: -1", "direction: 2")), "arm.yaml: arm.motors[0].direction: must be 1 or -1");
  EXPECT_EQ(errorOf(replaced(kBase, "reply_deadline_us: 700", "reply_deadline_us: 1700")),
            "arm.yaml: arm.reply_deadline_us: must be in (0, period_us]");
  EXPECT_EQ(errorOf(replaced(kBase, "period_us: 1000", "period_us: 1e300")),
            "arm.yaml: arm.period_us: must be at most 1000000 (1 s), got 1e+300");
  EXPECT_EQ(errorOf(replaced(kBase, "bus_load: warn", "bus_load: maybe")), "arm.yaml: arm.bus_load: expected one of reject, warn, got 'maybe'");
  // The miss limit is the torque loop's (one threshold): an old driver key is refused, not ignored.
  EXPECT_EQ(errorOf(replaced(kBase, "bus_load: warn", "bus_load: warn\n  missed_replies_fault: 3")),
            "arm.yaml: arm.missed_replies_fault: unknown key (known: period_us, reply_deadline_us, bus_load, "
            "bus_load_limit, brakes, buses, motors)");
  EXPECT_EQ(errorOf(replaced(kBase, "t_max_nm: 40", "t_max_nm: 40, tmax: 3")),
            "arm.yaml: arm.motors[2].ranges.tmax: unknown key (known: p_max_rad, v_max_rad_s, t_max_nm, kp_max, kd_max)");
  EXPECT_EQ(errorOf(replaced(kBase, "t_max_nm: 40", "t_max_nm: 1e305")),
            "arm.yaml: arm.motors[2].ranges: every span must be positive, every limit within +-1e6");
  EXPECT_EQ(errorOf(replaced(kBase, "model: AK80-9", "model: AK80-9, reply_id2: 1")),
            "arm.yaml: arm.motors[3].reply_id2: unknown key (known: joint, bus, command_id, reply_id, model, family, ranges, "
            "direction, offset_rad, gear_ratio)");
  EXPECT_EQ(errorOf(replaced(kBase, "command_id: 0x04, reply_id: 0x14, model: AK80-9", "command_id: 0x04, reply_id: 0x04, model: AK80-9")),
            "arm.yaml: arm.motors[3].reply_id: equals its command_id");
  EXPECT_EQ(errorOf(replaced(kBase, "command_id: 0x04, reply_id: 0x14", "command_id: 0x11, reply_id: 0x14")),
            "arm.yaml: arm.motors[3].command_id: is the reply_id of motors[2]");
  EXPECT_EQ(errorOf(replaced(kBase, "{joint: j2, bus: can0, command_id: 0x02, reply_id: 0x12, model: DM4340}",
                             "{joint: j2, bus: can0, command_id: 0x02, reply_id: 0x12}")),
            "arm.yaml: arm.motors[1].model: required (give a model or custom ranges)");
  EXPECT_EQ(errorOf(replaced(kBase, "command_id: 0x02", "command_id: abc")).rfind("arm.yaml: arm.motors[1].command_id: expected a whole number, got 'abc'", 0), 0u);
  EXPECT_EQ(errorOf("arm: {buses: [], motors: []}"), "arm.yaml: arm.buses: at least one bus is needed");
  EXPECT_EQ(errorOf(replaced(kBase, "model: AK80-9", "model: AK80-9, family: damiao")),
            "arm.yaml: arm.motors[3].family: contradicts model AK80-9");
  EXPECT_EQ(errorOf(replaced(kBase, "ranges: {", "family: cubemars, ranges: {")), "(no error)");
  EXPECT_EQ(load(replaced(kBase, "ranges: {", "family: cubemars, ranges: {")).motors[2].family, can::MotorFamily::kCubeMars);
}

// A named model's ranges: PMAX/VMAX are registers (other spans allowed), TMAX is the motor's own
// limit and the gain spans are fixed in its firmware.
TEST(ArmDriverConfig, AModelsRangeBeyondWhatTheMotorHasIsRefused) {
  const std::string dm4340 = "{joint: j2, bus: can0, command_id: 0x02, reply_id: 0x12, model: DM4340}";
  const auto with = [&](const std::string& ranges) {
    return replaced(kBase, dm4340, "{joint: j2, bus: can0, command_id: 0x02, reply_id: 0x12, model: DM4340, ranges: " + ranges + "}");
  };
  EXPECT_EQ(errorOf(with("{t_max_nm: 40}")),
            "arm.yaml: arm.motors[1].ranges.t_max_nm: 40 N m is beyond the DM4340's own torque limit (TMAX 28 N m)");
  EXPECT_EQ(errorOf(with("{kd_max: 10}")),
            "arm.yaml: arm.motors[1].ranges.kd_max: 10, but the DM4340's firmware maps this field onto 0..5 (not a register)");
  EXPECT_EQ(errorOf(with("{kp_max: 250}")),
            "arm.yaml: arm.motors[1].ranges.kp_max: 250, but the DM4340's firmware maps this field onto 0..500 (not a register)");
  // Registers the motor may hold otherwise, and a lower torque span, are taken as given.
  const ArmDriverConfig c = load(with("{p_max_rad: 3.14, v_max_rad_s: 8, t_max_nm: 20}"));
  EXPECT_EQ(c.motors[1].ranges.p_max_rad, 3.14);
  EXPECT_EQ(c.motors[1].ranges.v_min_rad_s, -8.0);
  EXPECT_EQ(c.motors[1].ranges.t_max_nm, 20.0);
  EXPECT_EQ(c.motors[1].ranges.kd_max, 5.0);
}

TEST(ArmDriverConfig, AKeyGivenTwiceIsRefusedWithItsFullPath) {
  EXPECT_EQ(errorOf(replaced(kBase, "bus_load: warn", "bus_load: warn\n  bus_load: reject")), "arm.yaml: arm.bus_load: given twice");
  EXPECT_EQ(errorOf(replaced(kBase, "model: AK80-9", "model: AK80-9, model: DM4340")), "arm.yaml: arm.motors[3].model: given twice");
  EXPECT_EQ(errorOf(replaced(kBase, "t_max_nm: 40", "t_max_nm: 40, t_max_nm: 30")), "arm.yaml: arm.motors[2].ranges.t_max_nm: given twice");
}

TEST(ArmDriverConfig, ShippedPandaSimConfigLoadsAndFitsItsBus) {
  const ArmDriverConfig c = loadArmDriverConfigFile(std::string(COSMIK_SOURCE_DIR) + "/drivers/arm/panda_sim_arm.yaml");
  ASSERT_EQ(c.motors.size(), 7u);
  ASSERT_EQ(c.buses.size(), 1u);
  EXPECT_TRUE(c.buses[0].fd());
  EXPECT_EQ(c.bus_load_policy, BusLoadPolicy::kReject);
  EXPECT_TRUE(checkBusLoad(c).empty());
  // Panda effort limits: 87 N m on joints 1-4, 12 N m on 5-7 (joint side = motor TMAX * gear).
  for (int j = 0; j < 7; ++j) {
    const MotorConfig& m = c.motors[static_cast<std::size_t>(j)];
    EXPECT_GE(m.ranges.t_max_nm * m.gear_ratio, j < 4 ? 87.0 : 12.0) << j;
    EXPECT_GE(m.ranges.v_max_rad_s / m.gear_ratio, 2.61) << j;
    EXPECT_GE(m.ranges.p_max_rad / m.gear_ratio, 3.1) << j;
  }
}

// OpenArm on one CAN FD bus at 1/5 Mbit/s: 14 frames of 56.8 us in a 1 ms period. The
// frame time is bus_load.hpp's own count, checked here against its independent sum: nominal
// phase 17 + 4 stuff + 13 = 34 bits at 1 Mbit/s, data phase 69 + 18 + 4 + 17 + 5 + 1 = 114 bits
// at 5 Mbit/s (ISO 11898-1:2015 frame layout).
TEST(ArmDriverConfig, ShippedOpenArmConfigUsesItsIdsAndFitsOneFdBus) {
  const ArmDriverConfig c = loadArmDriverConfigFile(std::string(COSMIK_SOURCE_DIR) + "/drivers/arm/openarm.yaml");
  ASSERT_EQ(c.motors.size(), 7u);
  ASSERT_EQ(c.buses.size(), 1u);
  EXPECT_EQ(c.buses[0].bitrate_bps, 1e6);
  EXPECT_EQ(c.buses[0].data_bitrate_bps, 5e6);
  const can::MotorModel models[7] = {can::MotorModel::kDm8009, can::MotorModel::kDm8009, can::MotorModel::kDm4340,
                                     can::MotorModel::kDm4340, can::MotorModel::kDm4310, can::MotorModel::kDm4310,
                                     can::MotorModel::kDm4310};
  for (std::size_t j = 0; j < 7; ++j) {
    const MotorConfig& m = c.motors[j];
    EXPECT_EQ(m.command_id, 0x01 + j) << j;
    EXPECT_EQ(m.reply_id, 0x11 + j) << j;
    EXPECT_EQ(m.joint, "openarm_joint" + std::to_string(j + 1));
    EXPECT_EQ(m.family, can::MotorFamily::kDamiao);
    EXPECT_EQ(m.gear_ratio, 1.0);
    EXPECT_EQ(m.direction, 1.0);
    EXPECT_EQ(m.offset_rad, 0.0);
    EXPECT_EQ(m.ranges.t_max_nm, can::rangesFor(models[j]).t_max_nm) << j;
    EXPECT_EQ(m.ranges.v_max_rad_s, can::rangesFor(models[j]).v_max_rad_s) << j;
  }
  const std::vector<BusLoad> loads = computeBusLoads(c);
  ASSERT_EQ(loads.size(), 1u);
  EXPECT_EQ(loads[0].frames_per_cycle, 14);
  EXPECT_NEAR(loads[0].busy_s, 14 * (34 / 1e6 + 114 / 5e6), 1e-12);
  EXPECT_NEAR(loads[0].load, 0.7952, 1e-4);
  EXPECT_TRUE(checkBusLoad(c).empty());
  // The same 14 frames on classic CAN at 1 Mbit/s (135 bits each) do not fit: refused.
  ArmDriverConfig classic = c;
  classic.buses[0].data_bitrate_bps = 0.0;
  EXPECT_NEAR(computeBusLoads(classic)[0].load, 14 * 135e-6 / 1e-3, 1e-9);
  EXPECT_THROW((void)checkBusLoad(classic), std::invalid_argument);
}

TEST(ArmDriverConfig, FileErrorsNameThePath) {
  try {
    (void)loadArmDriverConfigFile("/nonexistent/arm.yaml");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()).rfind("/nonexistent/arm.yaml: ", 0), 0u);
  }
}

}  // namespace
}  // namespace cosmik::arm
