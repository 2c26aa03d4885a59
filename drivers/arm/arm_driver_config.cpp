#include "drivers/arm/arm_driver_config.hpp"

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <stdexcept>

#include "drivers/arm/arm_io.hpp"
#include "drivers/can/can_frame.hpp"
#include "planner/model/data_dir.hpp"

namespace cosmik::arm {
namespace {

[[noreturn]] void fail(const std::string& key, const std::string& why) {
  throw std::invalid_argument(key + ": " + why);
}

template <class T>
T read(const YAML::Node& node, const std::string& key, const std::string& name) {
  try {
    return node.as<T>();
  } catch (const YAML::Exception&) {
    fail(key, "cannot read '" + YAML::Dump(node) + "' as " + name);
  }
}

double readPositive(const YAML::Node& map, const char* field, const std::string& key, double fallback) {
  const YAML::Node n = map[field];
  if (!n) return fallback;
  const double x = read<double>(n, key + "." + field, "a number");
  if (!std::isfinite(x) || x <= 0.0) fail(key + "." + field, "must be > 0, got " + YAML::Dump(n));
  return x;
}

// A duration in microseconds, > 0 and at most one second: a slower loop is a typo, and the bound
// keeps the conversion to an integer count defined.
std::chrono::microseconds readMicroseconds(const YAML::Node& map, const char* field, const std::string& key,
                                           double fallback) {
  constexpr double kMaxUs = 1e6;
  const double us = readPositive(map, field, key, fallback);
  if (us > kMaxUs) fail(key + "." + field, "must be at most 1000000 (1 s), got " + YAML::Dump(map[field]));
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

void checkKeys(const YAML::Node& map, const std::string& key, std::initializer_list<const char*> known) {
  for (const auto& kv : map) {
    const std::string k = kv.first.as<std::string>();
    bool ok = false;
    for (const char* n : known) ok = ok || k == n;
    if (!ok) fail(key + "." + k, "unknown key");
  }
}

can::MotorRanges parseRanges(const YAML::Node& n, can::MotorRanges r, const std::string& key) {
  if (!n.IsMap()) fail(key, "must be a map");
  checkKeys(n, key, {"p_max_rad", "v_max_rad_s", "t_max_nm", "kp_max", "kd_max"});
  r.p_max_rad = readPositive(n, "p_max_rad", key, r.p_max_rad);
  r.v_max_rad_s = readPositive(n, "v_max_rad_s", key, r.v_max_rad_s);
  r.t_max_nm = readPositive(n, "t_max_nm", key, r.t_max_nm);
  r.kp_max = readPositive(n, "kp_max", key, r.kp_max);
  r.kd_max = readPositive(n, "kd_max", key, r.kd_max);
  r.p_min_rad = -r.p_max_rad;
  r.v_min_rad_s = -r.v_max_rad_s;
  r.t_min_nm = -r.t_max_nm;
  return r;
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

ArmDriverConfig loadArmDriverConfig(const YAML::Node& arm, const std::string& where) {
  if (!arm || !arm.IsMap()) fail(where, "must be a map");
  checkKeys(arm, where, {"period_us", "reply_deadline_us", "bus_load", "bus_load_limit", "brakes", "buses", "motors"});
  ArmDriverConfig c;
  if (arm["brakes"]) c.brakes = read<bool>(arm["brakes"], where + ".brakes", "true or false");
  c.period = readMicroseconds(arm, "period_us", where, 1000);
  c.reply_deadline = readMicroseconds(arm, "reply_deadline_us", where, 800);
  if (arm["bus_load"]) {
    const std::string p = read<std::string>(arm["bus_load"], where + ".bus_load", "a string");
    if (p == "reject") c.bus_load_policy = BusLoadPolicy::kReject;
    else if (p == "warn") c.bus_load_policy = BusLoadPolicy::kWarn;
    else fail(where + ".bus_load", "must be 'reject' or 'warn', got '" + p + "'");
  }
  c.bus_load_limit = readPositive(arm, "bus_load_limit", where, 1.0);

  const YAML::Node buses = arm["buses"];
  if (!buses) fail(where + ".buses", "required (a list of {name, uri, bitrate, data_bitrate})");
  if (!buses.IsSequence()) fail(where + ".buses", "must be a list");
  for (std::size_t b = 0; b < buses.size(); ++b) {
    const std::string key = where + ".buses[" + std::to_string(b) + "]";
    const YAML::Node n = buses[b];
    if (!n.IsMap()) fail(key, "must be a map");
    checkKeys(n, key, {"name", "uri", "bitrate", "data_bitrate"});
    BusConfig bus;
    if (!n["name"]) fail(key + ".name", "missing");
    bus.name = read<std::string>(n["name"], key + ".name", "a string");
    bus.uri = n["uri"] ? read<std::string>(n["uri"], key + ".uri", "a string") : "socketcan:" + bus.name;
    bus.bitrate_bps = readPositive(n, "bitrate", key, 1'000'000.0);
    if (n["data_bitrate"]) {  // 0 = classic CAN
      bus.data_bitrate_bps = read<double>(n["data_bitrate"], key + ".data_bitrate", "a number");
      if (!std::isfinite(bus.data_bitrate_bps) || bus.data_bitrate_bps < 0.0)
        fail(key + ".data_bitrate", "must be >= 0 (0: classic CAN), got " + YAML::Dump(n["data_bitrate"]));
    }
    c.buses.push_back(bus);
  }

  const YAML::Node motors = arm["motors"];
  if (!motors) fail(where + ".motors", "required (a list of {joint, bus, command_id, reply_id, model})");
  if (!motors.IsSequence()) fail(where + ".motors", "must be a list");
  for (std::size_t i = 0; i < motors.size(); ++i) {
    const std::string key = where + ".motors[" + std::to_string(i) + "]";
    const YAML::Node n = motors[i];
    if (!n.IsMap()) fail(key, "must be a map");
    checkKeys(n, key, {"joint", "bus", "command_id", "reply_id", "model", "family", "ranges", "direction",
                       "offset_rad", "gear_ratio"});
    MotorConfig m;
    if (n["joint"]) m.joint = read<std::string>(n["joint"], key + ".joint", "a string");
    if (!n["bus"]) fail(key + ".bus", "missing");
    const std::string bus = read<std::string>(n["bus"], key + ".bus", "a bus name");
    m.bus = -1;
    for (std::size_t b = 0; b < c.buses.size(); ++b)
      if (c.buses[b].name == bus) m.bus = static_cast<int>(b);
    if (m.bus < 0) fail(key + ".bus", "no bus named '" + bus + "' in " + where + ".buses");
    for (const char* f : {"command_id", "reply_id"}) {
      if (!n[f]) fail(key + "." + f, "missing");
      const long id = read<long>(n[f], key + "." + f, "an integer");
      if (id < 0 || id > static_cast<long>(can::kMaxExtendedId))
        fail(key + "." + f, "must be in 0..0x1FFFFFFF, got " + std::to_string(id));
      (std::string(f) == "command_id" ? m.command_id : m.reply_id) = static_cast<std::uint32_t>(id);
    }
    if (!n["model"] && !n["ranges"]) fail(key + ".model", "missing (give a model or custom ranges)");
    if (n["model"]) {
      const can::MotorModel model = parseModel(read<std::string>(n["model"], key + ".model", "a string"), key + ".model");
      m.family = can::familyOf(model);
      m.ranges = can::rangesFor(model);
    }
    if (n["family"]) {  // reply layout; a model implies it, custom ranges default to Damiao
      const std::string f = read<std::string>(n["family"], key + ".family", "a string");
      if (f == "damiao") m.family = can::MotorFamily::kDamiao;
      else if (f == "cubemars") m.family = can::MotorFamily::kCubeMars;
      else fail(key + ".family", "must be 'damiao' or 'cubemars', got '" + f + "'");
      if (n["model"] && m.family != can::familyOf(parseModel(n["model"].as<std::string>(), key + ".model")))
        fail(key + ".family", "contradicts model " + n["model"].as<std::string>());
    }
    if (n["ranges"]) m.ranges = parseRanges(n["ranges"], m.ranges, key + ".ranges");
    if (n["direction"]) {
      m.direction = read<double>(n["direction"], key + ".direction", "a number");
      if (m.direction != 1.0 && m.direction != -1.0) fail(key + ".direction", "must be 1 or -1");
    }
    if (n["offset_rad"]) m.offset_rad = read<double>(n["offset_rad"], key + ".offset_rad", "a number");
    m.gear_ratio = readPositive(n, "gear_ratio", key, 1.0);
    c.motors.push_back(m);
  }
  validate(c, where);
  return c;
}

ArmDriverConfig loadArmDriverConfigFile(const std::string& path) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::Exception& e) {
    throw std::invalid_argument(path + ": " + e.what());
  }
  return loadArmDriverConfig(root["arm"], path + ": arm");
}

std::string defaultSimArmYaml() { return model::dataPath("drivers/arm/panda_sim_arm.yaml"); }

}  // namespace cosmik::arm
