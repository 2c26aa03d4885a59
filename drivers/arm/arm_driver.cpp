#include "drivers/arm/arm_driver.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <thread>

#include "drivers/arm/bus_load.hpp"
#include "drivers/arm/make_bus.hpp"
#include "drivers/arm/master_filter.hpp"
#include "drivers/motor/damiao_status.hpp"
#include "drivers/motor/mit_codec.hpp"
#include "rt/monotonic_clock.hpp"

namespace cosmik::arm {
namespace {

using Clock = std::chrono::steady_clock;

bool finiteCommand(const JointCommand& c, std::size_t j) {
  return std::isfinite(c.q_rad[j]) && std::isfinite(c.v_rad_s[j]) && std::isfinite(c.kp_Nm_rad[j]) &&
         std::isfinite(c.kd_Nms_rad[j]) && std::isfinite(c.tau_ff_Nm[j]);
}

char hexDigit(unsigned x) { return "0123456789ABCDEF"[x & 0xF]; }

/// "0x001", or eight digits for an id beyond 12 bits.
std::string describeId(std::uint32_t id) {
  std::string s = "0x";
  for (int shift = id > 0xFFF ? 28 : 8; shift >= 0; shift -= 4) s += hexDigit(id >> shift);
  return s;
}

}  // namespace

ArmDriver::ArmDriver(ArmDriverConfig config, std::vector<std::unique_ptr<can::CanBus>> buses)
    : ArmDriver(config, std::move(buses), lockBuses(config)) {}

ArmDriver::ArmDriver(ArmDriverConfig config, std::vector<std::unique_ptr<can::CanBus>> buses,
                     std::vector<can::BusMasterLock> master_locks)
    : config_(std::move(config)), master_locks_(std::move(master_locks)), buses_(std::move(buses)) {
  validate(config_, "arm");
  if (buses_.size() != config_.buses.size())
    throw std::invalid_argument("arm: " + std::to_string(config_.buses.size()) + " buses configured, " +
                                std::to_string(buses_.size()) + " given");
  for (const auto& b : buses_)
    if (!b) throw std::invalid_argument("arm: null bus");
  warnings_ = checkBusLoad(config_);
  for (const std::string& w : warnings_) std::fprintf(stderr, "warning: arm: %s\n", w.c_str());
  joints_on_bus_.resize(buses_.size());
  for (int j = 0; j < dof(); ++j) joints_on_bus_[static_cast<std::size_t>(config_.motors[static_cast<std::size_t>(j)].bus)].push_back(j);
}

int ArmDriver::sendToMotors(const Payloads& payloads, const std::array<bool, kMaxJoints>& to) {
  int sent = 0;
  for (std::size_t b = 0; b < buses_.size(); ++b) {
    const BusConfig& bc = config_.buses[b];
    std::size_t n = 0;
    for (int j : joints_on_bus_[b]) {
      const auto sj = static_cast<std::size_t>(j);
      if (!to[sj]) continue;
      const MotorConfig& m = config_.motors[sj];
      can::CanFrame& f = tx_[n];
      f = can::CanFrame{};
      f.id = m.command_id;
      f.extended = m.command_id > can::kMaxStandardId;
      f.fd = bc.fd();
      f.brs = bc.fd();
      f.len = 8;
      std::copy(payloads[sj].begin(), payloads[sj].end(), f.data.begin());
      tx_joint_[n++] = j;
    }
    if (n == 0) continue;
    static_cast<void>(buses_[b]->sendBurst({tx_.data(), n}, {tx_accepted_.data(), n}));
    for (std::size_t i = 0; i < n; ++i) {
      const auto sj = static_cast<std::size_t>(tx_joint_[i]);
      if (tx_accepted_[i]) {
        waiting_[sj] = true;
        ++sent;
      } else {
        ++counters_[sj].tx_failed;
      }
    }
  }
  return sent;
}

void ArmDriver::noteUnexpected(const can::CanFrame& f) {
  // One writer (the exchanging thread): a plain add, no read-modify-write on the bus.
  unexpected_frames_.store(unexpected_frames_.load(std::memory_order_relaxed) + 1, std::memory_order_relaxed);
  last_unexpected_id_.store(can::kernelId(f), std::memory_order_relaxed);
}

void ArmDriver::handleFrame(int bus, const can::CanFrame& f, bool fresh) {
  for (int j : joints_on_bus_[static_cast<std::size_t>(bus)]) {
    const auto sj = static_cast<std::size_t>(j);
    const MotorConfig& m = config_.motors[sj];
    // No transport hands a node its own frames back (receive_own is off): this command came
    // from another master, and the motor obeys whichever spoke last.
    if (f.id == m.command_id && f.extended == (m.command_id > can::kMaxStandardId)) {
      if (second_master_joint_.load(std::memory_order_relaxed) < 0) second_master_joint_.store(j, std::memory_order_relaxed);
      return;
    }
    if (f.id != m.reply_id || f.extended != (m.reply_id > can::kMaxStandardId)) continue;
    const auto reply = can::decodeReply(std::span<const std::uint8_t>(f.data.data(), f.len), m.family, m.ranges);
    // Damiao puts the low nibble of the motor's id in byte 0; a mismatch is a wiring/config error.
    if (!reply || (m.family == can::MotorFamily::kDamiao && reply->motor_id != (m.command_id & 0x0F))) {
      noteUnexpected(f);
      return;
    }
    latest_.q_rad[sj] = m.direction * reply->p_rad / m.gear_ratio + m.offset_rad;
    latest_.v_rad_s[sj] = m.direction * reply->v_rad_s / m.gear_ratio;
    latest_.tau_Nm[sj] = m.direction * reply->t_nm * m.gear_ratio;
    latest_.status[sj] = reply->has_status ? reply->status : 0;
    bool error = false;
    if (reply->has_status) {
      if (m.family == can::MotorFamily::kDamiao) {
        error = can::isDamiaoFault(reply->status) ||
                (expect_enabled_ && reply->status == static_cast<std::uint8_t>(can::DamiaoStatus::kDisabled));
      } else {
        error = reply->status != 0;
      }
    }
    latched_fault_[sj] = latched_fault_[sj] || error;
    ++counters_[sj].replies;
    if (fresh) {
      latest_.fresh[sj] = true;
      waiting_[sj] = false;
    } else if (after_exchange_) {
      ++counters_[sj].late_replies;
    }
    return;
  }
  noteUnexpected(f);
}

void ArmDriver::collect(Clock::time_point wait_until, Clock::time_point deadline, bool fresh, bool stop_when_all) {
  for (std::size_t b = 0; b < buses_.size(); ++b) {
    for (;;) {
      int pending = 0;
      for (int j : joints_on_bus_[b]) pending += waiting_[static_cast<std::size_t>(j)] ? 1 : 0;
      if (stop_when_all && pending == 0) break;
      const int max = stop_when_all ? std::min(pending, kRxBatch) : kRxBatch;
      const int n = buses_[b]->receive(rx_.data(), max, wait_until);
      for (int i = 0; i < n; ++i) handleFrame(static_cast<int>(b), rx_[static_cast<std::size_t>(i)], fresh);
      // A full batch says more may be queued, a short one that nothing more came by wait_until
      // (or a receive error: retried while there is time). Checked after every batch, full or
      // not: frames that keep coming (a flood of foreign ones) cannot hold the caller past the
      // deadline.
      const Clock::time_point now = Clock::now();
      if (n == 0 || now >= deadline || (n < max && now >= wait_until)) break;
    }
  }
}

void ArmDriver::drainErrorEvents() {
  // Bus state and error counters live in each bus's stats(); the events are drained so the
  // queue never overflows.
  for (auto& b : buses_)
    while (b->takeErrorEvents(errors_.data(), kErrorBatch) == kErrorBatch) {
    }
}

bool ArmDriver::exchange(const JointCommand& command, JointFeedback& feedback) {
  return exchange(command, feedback, Clock::now() + config_.reply_deadline);
}

bool ArmDriver::exchange(const JointCommand& command, JointFeedback& feedback, Clock::time_point deadline) {
  latest_.t_ns = rt::MonotonicClock::now().time_since_epoch().count();
  // Replies that came in after the previous deadline: keep their values, but they are not fresh.
  // Only what is queued, and not past this exchange's deadline whatever keeps coming.
  waiting_.fill(false);
  collect(Clock::time_point{}, deadline, false, false);
  latest_.fresh.fill(false);

  for (int j = 0; j < dof(); ++j) {
    const auto sj = static_cast<std::size_t>(j);
    const MotorConfig& m = config_.motors[sj];
    can::MitCommand mc;  // passive: zero gains, zero torque
    if (finiteCommand(command, sj)) {
      const double s = m.direction * m.gear_ratio;
      const double g2 = m.gear_ratio * m.gear_ratio;
      mc.p_des_rad = s * (command.q_rad[sj] - m.offset_rad);
      mc.v_des_rad_s = s * command.v_rad_s[sj];
      mc.kp_nm_per_rad = command.kp_Nm_rad[sj] / g2;
      mc.kd_nm_s_per_rad = command.kd_Nms_rad[sj] / g2;
      mc.t_ff_nm = m.direction * command.tau_ff_Nm[sj] / m.gear_ratio;
    } else {
      ++counters_[sj].non_finite_commands;
    }
    can::ClampReport report;
    // While the motors should be off, every cycle repeats the disable frame instead (its reply
    // carries the same feedback): a motor that missed disableAll's frames is switched off now
    // rather than kept powered at zero torque, where a joint without a brake falls.
    tx_payload_[sj] = repeat_disable_ ? can::disableFrame() : can::encodeCommand(mc, m.ranges, &report);
    if (report.any()) ++counters_[sj].clamped_commands;
  }
  const int sent = sendToMotors(tx_payload_, everyMotor());

  collect(deadline, deadline, true, true);

  for (int j = 0; j < dof(); ++j) {
    const auto sj = static_cast<std::size_t>(j);
    if (latest_.fresh[sj]) {
      latest_.consecutive_missed[sj] = 0;
    } else {
      ++latest_.consecutive_missed[sj];
      ++counters_[sj].missed;
    }
    latest_.fault[sj] = latched_fault_[sj];
  }
  drainErrorEvents();
  after_exchange_ = true;
  feedback = latest_;
  return sent > 0;
}

std::string ArmDriver::describe(int joint) const {
  const MotorConfig& m = config_.motors[static_cast<std::size_t>(joint)];
  return (m.joint.empty() ? "joint " + std::to_string(joint) : m.joint) + " (motor " + describeId(m.command_id) + " on " +
         config_.buses[static_cast<std::size_t>(m.bus)].name + ")";
}

bool ArmDriver::enableAll(std::chrono::milliseconds timeout) {
  const auto give_up = Clock::now() + timeout;
  after_exchange_ = false;
  repeat_disable_ = false;
  latched_fault_.fill(false);
  second_master_joint_.store(-1, std::memory_order_relaxed);
  latest_.consecutive_missed.fill(0);
  latest_.fresh.fill(false);
  expect_enabled_ = false;
  std::array<bool, kMaxJoints> ok{};
  for (;;) {
    const auto round_start = Clock::now();
    // Every round goes to every motor, also those already enabled: an enable frame to an enabled
    // motor only refreshes its communication timeout, which must not run out while another
    // motor is still being waited for.
    waiting_.fill(false);
    latest_.fresh.fill(false);
    tx_payload_.fill(can::enableFrame());
    sendToMotors(tx_payload_, everyMotor());
    const Clock::time_point round_end = std::min(give_up, round_start + kEnableRound);
    collect(round_end, round_end, true, true);
    if (const int j = second_master_joint_.load(std::memory_order_relaxed); j >= 0) {
      const MotorConfig& m = config_.motors[static_cast<std::size_t>(j)];
      last_error_ = "enable refused: another master sends command id " + describeId(m.command_id) + " on bus " +
                    config_.buses[static_cast<std::size_t>(m.bus)].name + " (to " +
                    (m.joint.empty() ? "joint " + std::to_string(j) : m.joint) + "); two masters would fight over the motors";
      return false;
    }
    bool all = true;
    for (int j = 0; j < dof(); ++j) {
      const auto sj = static_cast<std::size_t>(j);
      const MotorConfig& m = config_.motors[sj];
      if (latest_.fresh[sj]) {
        ok[sj] = m.family == can::MotorFamily::kDamiao
                     ? latest_.status[sj] == static_cast<std::uint8_t>(can::DamiaoStatus::kEnabled)
                     : latest_.status[sj] == 0;
      }
      all = all && ok[sj];
    }
    if (all) break;
    // A motor that answers at once with an error must not turn this into a busy loop.
    std::this_thread::sleep_until(std::min(give_up, round_start + kEnableRound));
    if (Clock::now() >= give_up) {
      std::string silent, faulted;
      for (int j = 0; j < dof(); ++j) {
        const auto sj = static_cast<std::size_t>(j);
        if (ok[sj]) continue;
        if (counters_[sj].replies == 0 || !latest_.fresh[sj]) {
          silent += (silent.empty() ? "" : ", ") + describe(j);
        } else {
          const MotorConfig& m = config_.motors[sj];
          faulted += (faulted.empty() ? "" : ", ") + describe(j) + ": " +
                     (m.family == can::MotorFamily::kDamiao ? can::damiaoStatusName(latest_.status[sj])
                                                            : "error " + std::to_string(latest_.status[sj]));
        }
      }
      last_error_ = "enable failed after " + std::to_string(timeout.count()) + " ms:";
      if (!silent.empty()) last_error_ += " no reply from " + silent + ";";
      if (!faulted.empty()) last_error_ += " not enabled: " + faulted + ";";
      last_error_.pop_back();
      // A motor that answered but is not enabled reports an error state; a silent one does not.
      for (int j = 0; j < dof(); ++j) {
        const auto sj = static_cast<std::size_t>(j);
        latest_.fault[sj] = !ok[sj] && latest_.fresh[sj];
      }
      return false;
    }
  }
  expect_enabled_ = true;
  last_error_.clear();
  latest_.fault.fill(false);
  return true;
}

void ArmDriver::disableAll() {
  expect_enabled_ = false;
  repeat_disable_ = true;
  after_exchange_ = false;
  // Repeated to every motor that has not answered "disabled" (or with an error state, in which
  // it gives no torque either): one lost frame must not leave a motor powered. exchange() keeps
  // sending disable frames after this, for a motor that is still not confirmed.
  std::array<bool, kMaxJoints> off{};
  const auto give_up = Clock::now() + kDisableTimeout;
  for (;;) {
    const auto round_start = Clock::now();
    waiting_.fill(false);
    latest_.fresh.fill(false);
    std::array<bool, kMaxJoints> to{};
    for (int j = 0; j < dof(); ++j) to[static_cast<std::size_t>(j)] = !off[static_cast<std::size_t>(j)];
    tx_payload_.fill(can::disableFrame());
    sendToMotors(tx_payload_, to);
    const Clock::time_point round_end = std::min(give_up, round_start + kDisableRound);
    collect(round_end, round_end, true, true);
    bool all = true;
    for (int j = 0; j < dof(); ++j) {
      const auto sj = static_cast<std::size_t>(j);
      const MotorConfig& m = config_.motors[sj];
      if (latest_.fresh[sj])
        off[sj] = m.family != can::MotorFamily::kDamiao || can::isDamiaoOff(latest_.status[sj]);
      all = all && off[sj];
    }
    if (all) {
      last_error_.clear();
      return;
    }
    if (Clock::now() >= give_up) break;
  }
  last_error_ = "disable not confirmed within " + std::to_string(kDisableTimeout.count()) + " ms by";
  for (int j = 0; j < dof(); ++j)
    if (!off[static_cast<std::size_t>(j)]) last_error_.append(" ").append(describe(j)).append(",");
  last_error_.pop_back();
}

BusHealth ArmDriver::health() const {
  BusHealth h;
  for (const auto& b : buses_) {
    const can::BusStats s = b->stats();
    h.bus_off = h.bus_off || s.state == can::BusState::kBusOff;
    h.error_frames += s.error_frames;
    h.tx_dropped += s.tx_dropped;
  }
  h.unexpected_frames = unexpected_frames_.load(std::memory_order_relaxed);
  h.last_unexpected_id = last_unexpected_id_.load(std::memory_order_relaxed);
  if (const int j = second_master_joint_.load(std::memory_order_relaxed); j >= 0) {
    const MotorConfig& m = config_.motors[static_cast<std::size_t>(j)];
    h.second_master_joint = j;
    h.second_master_bus = m.bus;
    h.second_master_id = m.command_id;
  }
  return h;
}

std::unique_ptr<ArmDriver> makeArmDriver(const ArmDriverConfig& config) {
  // The locks first: a second master is refused naming the first before it opens anything (on
  // the loopback bus it would otherwise fail on its node's port, which names nobody).
  std::vector<can::BusMasterLock> locks = lockBuses(config);
  std::vector<std::unique_ptr<can::CanBus>> buses;
  for (std::size_t b = 0; b < config.buses.size(); ++b)
    buses.push_back(makeBus(config.buses[b].uri, config.buses[b].fd(), masterFilter(config, static_cast<int>(b))));
  return std::make_unique<ArmDriver>(config, std::move(buses), std::move(locks));
}

}  // namespace cosmik::arm
