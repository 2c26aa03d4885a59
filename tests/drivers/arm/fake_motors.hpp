#pragma once
// A set of scripted MIT motors on an in-process medium, speaking the motor side of the protocol
// (drivers/motor/motor_side_codec): each answers every frame to its command id with its scripted
// motor-side state and records what it was sent. Runs in its own thread; a test fixture.
#include <array>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <mutex>
#include <string>
#include <thread>

#include "drivers/arm/arm_driver_config.hpp"
#include "drivers/arm/arm_io.hpp"
#include "drivers/arm/make_bus.hpp"
#include "drivers/can/inprocess_bus.hpp"
#include "drivers/motor/damiao_status.hpp"
#include "drivers/motor/motor_side_codec.hpp"

namespace cosmik::arm::testing {

class FakeMotors {
 public:
  struct Motor {
    double p_rad = 0.0, v_rad_s = 0.0, t_nm = 0.0;  ///< motor-side state reported
    std::uint8_t fault_code = 0;                  ///< reported instead of the enable state
    bool silent = false;                          ///< never answers
    int lose_frames = 0;                          ///< the next this many frames are lost unanswered
    bool enabled = false;
    can::MitCommand last_command;                 ///< decoded, motor side
    std::array<std::uint8_t, 8> last_data{};      ///< raw bytes of the last frame
    std::uint64_t commands = 0;
    std::uint64_t enable_frames = 0;
    std::uint64_t set_zero = 0;
    std::chrono::steady_clock::time_point last_frame{};  ///< arrival of the last frame answered
  };

  /// One endpoint per configured bus (bus b of `config` must be "inprocess:NAME").
  explicit FakeMotors(const ArmDriverConfig& config) : config_(config) {
    for (const BusConfig& b : config.buses) buses_.push_back(std::make_unique<can::InProcessBus>(inProcessMedium(b.uri.substr(10)), "fake"));
    thread_ = std::thread([this] { loop(); });
  }
  ~FakeMotors() {
    stop_ = true;
    thread_.join();
  }

  template <class F>
  void edit(int j, F&& f) {
    std::lock_guard lock(mutex_);
    f(motors_[static_cast<std::size_t>(j)]);
  }
  Motor get(int j) {
    std::lock_guard lock(mutex_);
    return motors_[static_cast<std::size_t>(j)];
  }

 private:
  void loop() {
    std::array<can::CanFrame, 32> rx{};
    while (!stop_) {
      for (std::size_t b = 0; b < buses_.size(); ++b) {
        // Wait for one frame (bus 0 only), then take whatever else is queued.
        const auto deadline = std::chrono::steady_clock::now() + std::chrono::microseconds(b == 0 ? 500 : 0);
        int n = buses_[b]->receive(rx.data(), 1, deadline);
        if (n == 1) n += buses_[b]->receive(rx.data() + 1, static_cast<int>(rx.size()) - 1, {});
        for (int i = 0; i < n; ++i) handle(static_cast<int>(b), rx[static_cast<std::size_t>(i)]);
      }
    }
  }

  void handle(int bus, const can::CanFrame& f) {
    std::lock_guard lock(mutex_);
    for (std::size_t j = 0; j < config_.motors.size(); ++j) {
      const MotorConfig& mc = config_.motors[j];
      if (mc.bus != bus || mc.command_id != f.id) continue;
      Motor& m = motors_[j];
      if (m.silent) return;
      if (m.lose_frames > 0) {
        --m.lose_frames;
        return;
      }
      std::copy(f.data.begin(), f.data.begin() + 8, m.last_data.begin());
      m.last_frame = std::chrono::steady_clock::now();
      const std::span<const std::uint8_t> data(f.data.data(), 8);
      if (can::isSpecialFrame(data)) {
        if (f.data[7] == 0xFC) {
          m.enabled = true;
          ++m.enable_frames;
        }
        if (f.data[7] == 0xFD) m.enabled = false;
        if (f.data[7] == 0xFE) ++m.set_zero;
      } else if (auto c = can::decodeMitCommand(data, mc.ranges)) {
        m.last_command = *c;
        ++m.commands;
      }
      const std::uint8_t status =
          m.fault_code != 0 ? m.fault_code
                            : static_cast<std::uint8_t>(m.enabled ? can::DamiaoStatus::kEnabled : can::DamiaoStatus::kDisabled);
      can::CanFrame r;
      r.id = mc.reply_id;
      r.fd = f.fd;
      r.brs = f.brs;
      r.len = 8;
      const auto payload = can::encodeDamiaoReply(static_cast<std::uint8_t>(mc.command_id & 0xF), status, m.p_rad,
                                                     m.v_rad_s, m.t_nm, mc.ranges);
      std::copy(payload.begin(), payload.end(), r.data.begin());
      (void)buses_[static_cast<std::size_t>(bus)]->send(r);
      return;
    }
  }

  ArmDriverConfig config_;
  std::vector<std::unique_ptr<can::InProcessBus>> buses_;
  std::array<Motor, kMaxJoints> motors_{};
  std::mutex mutex_;
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

/// `n` Damiao DM4340 motors, command ids 1..n, reply ids 0x11.., on one in-process FD bus `medium`.
inline ArmDriverConfig fakeConfig(int n, const std::string& medium) {
  ArmDriverConfig c;
  c.buses.push_back({"fake0", "inprocess:" + medium, 1e6, 5e6});
  for (int j = 0; j < n; ++j) {
    MotorConfig m;
    m.joint = "joint" + std::to_string(j + 1);
    m.command_id = static_cast<std::uint32_t>(j + 1);
    m.reply_id = static_cast<std::uint32_t>(0x11 + j);
    m.ranges = can::rangesFor(can::MotorModel::kDm4340);
    c.motors.push_back(m);
  }
  return c;
}

}  // namespace cosmik::arm::testing
