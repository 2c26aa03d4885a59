#include "tools/simarm/foreign_traffic.hpp"

#include <algorithm>

#include "drivers/motor/mit_codec.hpp"

namespace cosmik::simarm {
namespace {

bool usedOnBus(const arm::ArmDriverConfig& config, int bus, std::uint32_t id) {
  return std::any_of(config.motors.begin(), config.motors.end(), [&](const arm::MotorConfig& m) {
    return m.bus == bus && (m.command_id == id || m.reply_id == id);
  });
}

/// The first id at or after `id` that no motor on the bus uses.
std::uint32_t freeId(const arm::ArmDriverConfig& config, int bus, std::uint32_t id) {
  while (usedOnBus(config, bus, id)) ++id;
  return id;
}

can::CanFrame frameOnBus(const arm::ArmDriverConfig& config, int bus, std::uint32_t id, std::uint8_t len) {
  const bool fd = config.buses[static_cast<std::size_t>(bus)].fd();
  can::CanFrame f;
  f.id = id;
  f.extended = id > can::kMaxStandardId;
  f.fd = fd;
  f.brs = fd;
  f.len = len;
  return f;
}

}  // namespace

can::CanFrame floodFrame(const arm::ArmDriverConfig& config, int bus, std::uint64_t k) {
  std::uint32_t highest_reply = 0;
  std::uint64_t on_bus = 0;
  for (const arm::MotorConfig& m : config.motors) {
    if (m.bus != bus) continue;
    highest_reply = std::max(highest_reply, m.reply_id);
    ++on_bus;
  }
  const auto slot = k % 10;
  can::CanFrame f;
  if (slot < 5) {
    f = frameOnBus(config, bus, freeId(config, bus, 0x200 + static_cast<std::uint32_t>((k * 37) % 0x100)), 8);
  } else if (slot < 9 || on_bus == 0) {
    f = frameOnBus(config, bus, freeId(config, bus, highest_reply + 1 + static_cast<std::uint32_t>(k % 8)), 8);
  } else {
    std::uint64_t pick = (k / 10) % on_bus;  // the motors of the bus in turn
    for (const arm::MotorConfig& m : config.motors)
      if (m.bus == bus && pick-- == 0) f = frameOnBus(config, bus, m.reply_id, 3);
  }
  for (std::size_t i = 0; i < f.len; ++i) f.data[i] = static_cast<std::uint8_t>(0xA5 ^ (k + i));
  return f;
}

can::CanFrame secondMasterFrame(const arm::ArmDriverConfig& config, const arm::MotorConfig& m, double p_motor_rad) {
  can::MitCommand passive;  // zero gains, zero torque
  passive.p_des_rad = p_motor_rad;
  can::CanFrame f = frameOnBus(config, m.bus, m.command_id, 8);
  const auto payload = can::encodeCommand(passive, m.ranges, nullptr);
  std::copy(payload.begin(), payload.end(), f.data.begin());
  return f;
}

}  // namespace cosmik::simarm
