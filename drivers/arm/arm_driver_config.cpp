#include "drivers/arm/arm_driver_config.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <optional>
#include <tuple>
#include <stdexcept>

#include "drivers/arm/arm_io.hpp"
#include "drivers/can/can_frame.hpp"
#include "planner/model/data_dir.hpp"

namespace cosmik::arm {
namespace {

[[noreturn]] void fail(const std::string& key, const std::string& why) {
  throw std::invalid_argument(key + ": " + why);
}

using config::YamlMap;

// A duration in microseconds, > 0 and at most one second: a slower loop is a typo, and the bound
// keeps the conversion to an integer count defined.
std::chrono::microseconds readMicroseconds(const YamlMap& m, const char* key, double fallback) {
  constexpr double kMaxUs = 1e6;
  const double us = m.positive(key, fallback);
  if (us > kMaxUs) {
    char got[32];
    std::snprintf(got, sizeof got, "%g", us);
    m.fail(key, std::string("must be at most 1000000 (1 s), got ") + got);
  }
  return std::chrono::microseconds(static_cast<long>(us));
}

can::MotorModel parseModel(const std::string& s, const std::string& key) {
  static const std::map<std::string, can::MotorModel> models{
      {"AK80-9", can::MotorModel::kAk80_9}, {"AK70-10", can::MotorModel::kAk70_10},
      {"DM4310", can::MotorModel::kDm4310}, {"DM4340", can::MotorModel::kDm4340},
      {"DM8009", can::MotorModel::kDm8009}};
  const auto it = models.find(s);
  if (it == models.end())
    fail(key, "unknown motor model '" + s + "' (AK80-9, AK70-10, DM4310, DM4340, DM8009)");
  return it->second;
}

// `model`: the motor the ranges belong to (nullptr: custom ranges of an unnamed motor). A model's
// PMAX and VMAX registers may be set to other spans, but its torque cannot exceed the factory
// TMAX (the motor's own limit) and its gain spans are fixed in the firmware, not registers: a
// range beyond them would make this side encode values the motor decodes differently.
can::MotorRanges parseRanges(const YamlMap& m, can::MotorRanges r, const can::MotorModel* model) {
  m.rejectUnknown({"p_max_rad", "v_max_rad_s", "t_max_nm", "kp_max", "kd_max"});
  r.p_max_rad = m.positive("p_max_rad", r.p_max_rad);
  r.v_max_rad_s = m.positive("v_max_rad_s", r.v_max_rad_s);
  r.t_max_nm = m.positive("t_max_nm", r.t_max_nm);
  r.kp_max = m.positive("kp_max", r.kp_max);
  r.kd_max = m.positive("kd_max", r.kd_max);
  if (model != nullptr) {
    const can::MotorRanges factory = can::rangesFor(*model);
    const std::string name = can::toString(*model);
    char why[160];
    if (r.t_max_nm > factory.t_max_nm) {
      std::snprintf(why, sizeof why, "%g N m is beyond the %s's own torque limit (TMAX %g N m)", r.t_max_nm,
                    name.c_str(), factory.t_max_nm);
      m.fail("t_max_nm", why);
    }
    for (auto [key, value, fixed] : {std::tuple{"kp_max", r.kp_max, factory.kp_max}, std::tuple{"kd_max", r.kd_max, factory.kd_max}}) {
      if (value == fixed) continue;
      std::snprintf(why, sizeof why, "%g, but the %s's firmware maps this field onto 0..%g (not a register)", value,
                    name.c_str(), fixed);
      m.fail(key, why);
    }
  }
  r.p_min_rad = -r.p_max_rad;
  r.v_min_rad_s = -r.v_max_rad_s;
  r.t_min_nm = -r.t_max_nm;
  return r;
}

std::uint32_t readCanId(const YamlMap& m, const char* key) {
  m.require(key);
  const std::int64_t id = m.integer64(key, 0);
  if (id < 0 || id > static_cast<std::int64_t>(can::kMaxExtendedId))
    m.fail(key, "must be in 0..0x1FFFFFFF, got " + std::to_string(id));
  return static_cast<std::uint32_t>(id);
}

}  // namespace

void validate(const ArmDriverConfig& c, const std::string& where) {
  if (c.buses.empty()) fail(where + ".buses", "at least one bus is needed");
  if (c.motors.empty()) fail(where + ".motors", "at least one motor is needed");
  if (c.motors.size() > static_cast<std::size_t>(kMaxJoints))
    fail(where + ".motors", "at most " + std::to_string(kMaxJoints) + " motors, got " +
                                std::to_string(c.motors.size()));
  for (std::size_t b = 0; b < c.buses.size(); ++b) {
    const std::string key = where + ".buses[" + std::to_string(b) + "]";
    const BusConfig& bus = c.buses[b];
    if (bus.name.empty()) fail(key + ".name", "must not be empty");
    if (!(bus.bitrate_bps > 0.0)) fail(key + ".bitrate", "must be > 0");
    if (!(bus.data_bitrate_bps >= 0.0)) fail(key + ".data_bitrate", "must be >= 0");
    for (std::size_t o = 0; o < b; ++o)
      if (c.buses[o].name == bus.name)
        fail(key + ".name", "duplicated (also buses[" + std::to_string(o) + "])");
  }
  for (std::size_t i = 0; i < c.motors.size(); ++i) {
    const std::string key = where + ".motors[" + std::to_string(i) + "]";
    const MotorConfig& m = c.motors[i];
    if (m.bus < 0 || static_cast<std::size_t>(m.bus) >= c.buses.size()) fail(key + ".bus", "no such bus");
    if (m.command_id > can::kMaxExtendedId) fail(key + ".command_id", "above 0x1FFFFFFF");
    if (m.reply_id > can::kMaxExtendedId) fail(key + ".reply_id", "above 0x1FFFFFFF");
    if (m.reply_id == m.command_id) fail(key + ".reply_id", "equals its command_id");
    if (!can::isValid(m.ranges)) fail(key + ".ranges", "every span must be positive, every limit within +-1e6");
    if (m.direction != 1.0 && m.direction != -1.0) fail(key + ".direction", "must be 1 or -1");
    if (!std::isfinite(m.offset_rad)) fail(key + ".offset_rad", "must be finite");
    if (!std::isfinite(m.gear_ratio) || m.gear_ratio <= 0.0) fail(key + ".gear_ratio", "must be > 0");
    for (std::size_t o = 0; o < i; ++o) {
      const MotorConfig& p = c.motors[o];
      if (p.bus != m.bus) continue;
      const std::string also = " (also motors[" + std::to_string(o) + "])";
      if (p.command_id == m.command_id) fail(key + ".command_id", "duplicated" + also);
      if (p.reply_id == m.reply_id) fail(key + ".reply_id", "duplicated" + also);
      if (p.command_id == m.reply_id) fail(key + ".reply_id", "is the command_id of motors[" + std::to_string(o) + "]");
      if (p.reply_id == m.command_id) fail(key + ".command_id", "is the reply_id of motors[" + std::to_string(o) + "]");
    }
  }
  if (c.period.count() <= 0) fail(where + ".period_us", "must be > 0");
  if (c.reply_deadline.count() <= 0 || c.reply_deadline > c.period)
    fail(where + ".reply_deadline_us", "must be in (0, period_us]");
  if (!(c.bus_load_limit > 0.0)) fail(where + ".bus_load_limit", "must be > 0");
}

ArmDriverConfig loadArmDriverConfig(const YamlMap& arm) {
  arm.rejectUnknown({"period_us", "reply_deadline_us", "bus_load", "bus_load_limit", "brakes", "buses", "motors"});
  ArmDriverConfig c;
  c.brakes = arm.boolean("brakes", c.brakes);
  c.period = readMicroseconds(arm, "period_us", 1000);
  c.reply_deadline = readMicroseconds(arm, "reply_deadline_us", 800);
  c.bus_load_policy = arm.choice("bus_load", "reject", {"reject", "warn"}) == "reject" ? BusLoadPolicy::kReject
                                                                                     : BusLoadPolicy::kWarn;
  c.bus_load_limit = arm.positive("bus_load_limit", 1.0);

  if (!arm.has("buses")) arm.fail("buses", "required (a list of {name, uri, bitrate, data_bitrate})");
  for (const YamlMap& n : arm.maps("buses")) {
    n.rejectUnknown({"name", "uri", "bitrate", "data_bitrate"});
    BusConfig bus;
    bus.name = n.text("name");
    bus.uri = n.text("uri", "socketcan:" + bus.name);
    bus.bitrate_bps = n.positive("bitrate", 1'000'000.0);
    bus.data_bitrate_bps = n.positive("data_bitrate", 0.0, /*allow_zero=*/true);  // 0 = classic CAN
    c.buses.push_back(bus);
  }

  if (!arm.has("motors")) arm.fail("motors", "required (a list of {joint, bus, command_id, reply_id, model})");
  for (const YamlMap& n : arm.maps("motors")) {
    n.rejectUnknown({"joint", "bus", "command_id", "reply_id", "model", "family", "ranges", "direction", "offset_rad",
                     "gear_ratio"});
    MotorConfig m;
    m.joint = n.text("joint", "");
    const std::string bus = n.text("bus");
    m.bus = -1;
    for (std::size_t b = 0; b < c.buses.size(); ++b)
      if (c.buses[b].name == bus) m.bus = static_cast<int>(b);
    if (m.bus < 0) n.fail("bus", "no bus named '" + bus + "' in buses");
    m.command_id = readCanId(n, "command_id");
    m.reply_id = readCanId(n, "reply_id");
    if (!n.has("model") && !n.has("ranges")) n.fail("model", "required (give a model or custom ranges)");
    std::optional<can::MotorModel> model;
    if (n.has("model")) {
      model = parseModel(n.text("model"), n.keyPath("model"));
      m.family = can::familyOf(*model);
      m.ranges = can::rangesFor(*model);
    }
    if (n.has("family")) {  // reply layout; a model implies it, custom ranges default to Damiao
      const std::string f = n.choice("family", "damiao", {"damiao", "cubemars"});
      const can::MotorFamily family = f == "damiao" ? can::MotorFamily::kDamiao : can::MotorFamily::kCubeMars;
      if (n.has("model") && family != m.family) n.fail("family", "contradicts model " + n.text("model"));
      m.family = family;
    }
    if (n.has("ranges")) m.ranges = parseRanges(n.map("ranges"), m.ranges, model ? &*model : nullptr);
    m.direction = n.number("direction", m.direction);
    if (m.direction != 1.0 && m.direction != -1.0) n.fail("direction", "must be 1 or -1");
    m.offset_rad = n.number("offset_rad", m.offset_rad);
    m.gear_ratio = n.positive("gear_ratio", 1.0);
    c.motors.push_back(m);
  }
  validate(c, arm.path());
  return c;
}

ArmDriverConfig loadArmDriverConfigFile(const std::string& path) {
  const YamlMap root = YamlMap::loadFile(path);
  if (!root.has("arm")) root.fail("arm", "required (buses and motors of the arm)");
  return loadArmDriverConfig(root.map("arm"));
}

std::string defaultSimArmYaml() { return model::dataPath("drivers/arm/panda_sim_arm.yaml"); }

}  // namespace cosmik::arm
