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
