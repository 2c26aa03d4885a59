#include "tests/hil/bus_trace_check.hpp"

#include <linux/can/error.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <span>
#include <tuple>

#include "drivers/arm/arm_driver.hpp"
#include "drivers/can/can_error.hpp"
#include "drivers/motor/damiao_status.hpp"
#include "drivers/motor/mit_codec.hpp"
#include "drivers/motor/motor_side_codec.hpp"

namespace cosmik::hil {
namespace {

enum class CommandKind { kMit, kEnable, kDisable, kSetZero, kOtherSpecial };

/// What the frames of one round to all motors were.
struct Cycle {
  std::vector<bool> seen;
  int last_joint = -1;
  int count = 0;
  bool mixed = false;
  /// Every frame a disable to a motor that had not confirmed the one before: disableAll's retry,
  /// which goes only to those motors and so may be a partial round.
  bool disable_retry = true;
  CommandKind kind = CommandKind::kMit;
  double t_first_s = 0.0;  ///< bus time of the round's first command (candump's clock). [s]
};

/// disableAll gives each round kDisableRound from just before its first frame; an answer that
/// reached the bus later than this after that frame may have missed the driver's deadline, and
/// then a retry to its motor is due. The margin covers the time from the driver's round start
/// to its first frame on the bus.
constexpr double kDisableAnswerLate_s =
    std::chrono::duration<double>(arm::ArmDriver::kDisableRound).count() - 1e-3;

/// Commands to one motor not answered yet, oldest first.
struct Waiting {
  struct Command {
    CommandKind kind;
    std::int64_t frame;      ///< 1-based frame number, for the notes
    double round_t_first_s;  ///< bus time of the first command of its round. [s]
  };
  std::vector<Command> commands;
};

constexpr std::size_t kMaxNotes = 20;

class TraceChecker {
 public:
  explicit TraceChecker(const arm::ArmDriverConfig& config) : config_(config), dof_(static_cast<int>(config.motors.size())) {
    for (std::size_t b = 0; b < config.buses.size(); ++b) {
      const std::string& uri = config.buses[b].uri;
      const std::string iface = uri.rfind("socketcan:", 0) == 0 ? uri.substr(10) : config.buses[b].name;
      bus_of_interface_[iface] = static_cast<int>(b);
    }
    for (int j = 0; j < dof_; ++j) {
      const arm::MotorConfig& m = config.motors[static_cast<std::size_t>(j)];
      const bool cmd_ext = m.command_id > can::kMaxStandardId, reply_ext = m.reply_id > can::kMaxStandardId;
      role_[{m.bus, m.command_id, cmd_ext}] = {j, true};
      role_[{m.bus, m.reply_id, reply_ext}] = {j, false};
    }
    waiting_.assign(static_cast<std::size_t>(dof_), {});
    enabled_.assign(static_cast<std::size_t>(dof_), false);
    disabled_.assign(static_cast<std::size_t>(dof_), false);
    confirmed_off_.assign(static_cast<std::size_t>(dof_), false);
    confirmed_off_late_.assign(static_cast<std::size_t>(dof_), false);
    startCycle();
  }

  void add(const LoggedFrame& f) {
    ++index_;  // 1-based frame number in the notes
    const auto bus = bus_of_interface_.find(f.interface);
    if (bus == bus_of_interface_.end()) {
      ++r_.unknown_frames;
      note("frame on interface " + f.interface + ", which the config does not name");
      return;
    }
    ++r_.frames_seen;
    if (f.is_error) return onError(f.error);
    const auto role = role_.find({bus->second, f.frame.id, f.frame.extended});
    if (role == role_.end()) {
      ++r_.unknown_frames;
      note("frame with id 0x" + hex(f.frame.id) + " on " + f.interface + ": no motor uses it");
      return;
    }
    const auto [joint, is_command] = role->second;
    if (is_command) {
      onCommand(joint, f.frame, f.t_s);
    } else {
      onReply(joint, f.frame, f.t_s);
    }
  }

  BusTraceReport finish() {
    // The recording ends mid-round at worst: a last round that is complete still counts.
    if (cycle_.count == dof_) closeCycle();
    // The recording runs on after the last command (candump is stopped last), so a command still
    // waiting now was never answered.
    for (std::size_t j = 0; j < waiting_.size(); ++j) {
      for (const Waiting::Command& c : waiting_[j].commands) {
        ++r_.missed_replies;
        if (r_.notes.size() < kMaxNotes)
          r_.notes.push_back("frame " + std::to_string(c.frame) + ": command to joint " + std::to_string(j + 1) + " never answered");
      }
    }
    return r_;
  }

 private:
  static std::string hex(std::uint32_t v) {
    char buf[16];
    std::snprintf(buf, sizeof(buf), "%X", v);
    return buf;
  }

  void note(std::string s) {
    if (r_.notes.size() < kMaxNotes) r_.notes.push_back("frame " + std::to_string(index_) + ": " + std::move(s));
  }

  void startCycle() {
    cycle_ = Cycle{};
    cycle_.seen.assign(static_cast<std::size_t>(dof_), false);
  }

  void closeCycle() {
    ++r_.cycles;
    if (cycle_.count != dof_ && cycle_.disable_retry) {
      ++r_.disable_retry_cycles;
    } else if (cycle_.count != dof_) {
      ++r_.incomplete_cycles;
      note("round " + std::to_string(r_.cycles) + " has " + std::to_string(cycle_.count) + " of " + std::to_string(dof_) +
           " motors");
    }
    if (cycle_.mixed) {
      ++r_.mixed_cycles;
      note("round " + std::to_string(r_.cycles) + " mixes MIT commands and special frames");
    }
    if (bus_off_cycle_ >= 0 && !r_.disabled_after_bus_off && cycle_.kind == CommandKind::kDisable && !cycle_.mixed &&
        cycle_.count == dof_) {
      r_.disabled_after_bus_off = true;
      r_.cycles_bus_off_to_disable = r_.cycles - bus_off_cycle_;
    }
    startCycle();
  }

  static CommandKind kindOf(std::span<const std::uint8_t> data) {
    if (!can::isSpecialFrame(data)) return CommandKind::kMit;
    switch (data[7]) {
      case 0xFC: return CommandKind::kEnable;
      case 0xFD: return CommandKind::kDisable;
      case 0xFE: return CommandKind::kSetZero;
      default: return CommandKind::kOtherSpecial;
    }
  }

  void onCommand(int joint, const can::CanFrame& f, double t_s) {
    ++r_.commands;
    const auto sj = static_cast<std::size_t>(joint);
    const arm::MotorConfig& m = config_.motors[sj];
    if (f.len != 8) {
      ++r_.undecodable;
      note("command to joint " + std::to_string(joint + 1) + " has " + std::to_string(f.len) + " bytes, not 8");
      return;
    }
    const std::span<const std::uint8_t> data(f.data.data(), 8);
    const CommandKind kind = kindOf(data);
    if (kind == CommandKind::kSetZero) {
      ++r_.zeroing_frames;
      note("set-zero frame to joint " + std::to_string(joint + 1));
    }
    if (kind == CommandKind::kMit) {
      const auto c = can::decodeMitCommand(data, m.ranges);
      if (!c) {
        ++r_.undecodable;
        note("MIT command to joint " + std::to_string(joint + 1) + " does not decode");
      } else if (disabled_[sj] && !passive(*c, m.ranges)) {
        ++r_.active_commands_while_disabled;
        note("joint " + std::to_string(joint + 1) + " disabled, yet commanded with gains or torque");
      }
    }
    if (kind == CommandKind::kEnable) disabled_[sj] = false;
    if (kind == CommandKind::kDisable) disabled_[sj] = true;

    // The driver sends each round in joint order, one command per motor: a motor seen again, or
    // the order starting over, begins the next round. A frame missing or sent twice, or a round
    // out of order, thus leaves a round short, and the round after it whole.
    if (cycle_.seen[sj] || joint < cycle_.last_joint) closeCycle();
    if (cycle_.count == 0) {
      cycle_.kind = kind;
      cycle_.t_first_s = t_s;
    }
    cycle_.mixed = cycle_.mixed || kind != cycle_.kind;
    // disableAll retries a motor whose answer did not come within its round: one that still owes
    // a reply now, whose last answer was not "off", or whose "off" came too late for its round.
    const bool unconfirmed = !waiting_[sj].commands.empty() || !confirmed_off_[sj] || confirmed_off_late_[sj];
    cycle_.disable_retry = cycle_.disable_retry && kind == CommandKind::kDisable && unconfirmed;
    if (kind == CommandKind::kEnable) confirmed_off_[sj] = false;
    cycle_.seen[sj] = true;
    cycle_.last_joint = joint;
    ++cycle_.count;

    // A motor answers every frame it is sent; one still owing a reply when the next command goes
    // out answers late or not at all. Replies are matched to the oldest waiting command.
    Waiting& w = waiting_[sj];
    if (!w.commands.empty()) ++r_.late_replies;
    w.commands.push_back({kind, index_, cycle_.t_first_s});
  }

  /// Zero gains and (within one quantisation step) zero torque: what a disabled motor is sent.
  static bool passive(const can::MitCommand& c, const can::MotorRanges& r) {
    const double t_step_Nm = 2.0 * r.t_max_nm / ((1 << can::kFieldBits) - 1);
    return c.kp_nm_per_rad == 0.0 && c.kd_nm_s_per_rad == 0.0 && std::abs(c.t_ff_nm) <= t_step_Nm;
  }

  void onReply(int joint, const can::CanFrame& f, double t_s) {
    ++r_.replies;
    const auto sj = static_cast<std::size_t>(joint);
    const arm::MotorConfig& m = config_.motors[sj];
    const auto reply = can::decodeReply(std::span<const std::uint8_t>(f.data.data(), f.len), m.family, m.ranges);
    if (!reply) {
      ++r_.undecodable;
      note("reply of joint " + std::to_string(joint + 1) + " does not decode (" + std::to_string(f.len) + " bytes)");
      return;
    }
    if (m.family == can::MotorFamily::kDamiao && reply->motor_id != (m.command_id & 0x0F)) {
      ++r_.undecodable;
      note("reply on joint " + std::to_string(joint + 1) + "'s id names motor " + std::to_string(reply->motor_id));
      return;
    }
    Waiting& w = waiting_[sj];
    if (w.commands.empty()) {
      ++r_.unmatched_replies;
      note("reply of joint " + std::to_string(joint + 1) + " to no command");
      return;
    }
    const Waiting::Command answered = w.commands.front();
    w.commands.erase(w.commands.begin());
    // What disableAll takes for "off".
    if (answered.kind == CommandKind::kDisable && reply->has_status && can::isDamiaoOff(reply->status)) {
      confirmed_off_[sj] = true;
      confirmed_off_late_[sj] = t_s - answered.round_t_first_s > kDisableAnswerLate_s;
    }
    if (answered.kind == CommandKind::kEnable && reply->has_status &&
        reply->status == static_cast<std::uint8_t>(can::DamiaoStatus::kEnabled) && !enabled_[sj]) {
      enabled_[sj] = true;
      ++r_.motors_enabled;
    }
  }

  void onError(const ::can_frame& ef) {
    ++r_.error_frames;
    const can::CanErrorEvent ev = can::decodeErrorFrame(ef);
    if (!ev.has(CAN_ERR_BUSOFF)) return;
    ++r_.bus_off_frames;
    if (bus_off_cycle_ < 0) bus_off_cycle_ = r_.cycles + (cycle_.count > 0 ? 1 : 0);  // rounds begun so far
  }

  const arm::ArmDriverConfig& config_;
  int dof_;
  std::map<std::string, int> bus_of_interface_;
  std::map<std::tuple<int, std::uint32_t, bool>, std::pair<int, bool>> role_;  // (bus, id, ext) -> (joint, command?)
  std::vector<Waiting> waiting_;
  std::vector<bool> enabled_, disabled_;
  std::vector<bool> confirmed_off_;  ///< per motor: answered a disable with "disabled" or an error, not enabled since
  std::vector<bool> confirmed_off_late_;  ///< per motor: that answer came after kDisableAnswerLate_s
  Cycle cycle_;
  std::int64_t bus_off_cycle_ = -1;
  std::int64_t index_ = 0;
  BusTraceReport r_;
};

}  // namespace

bool BusTraceReport::protocolOk(int dof) const {
  return cycles > 0 && incomplete_cycles == 0 && mixed_cycles == 0 && unmatched_replies == 0 && undecodable == 0 &&
         unknown_frames == 0 && zeroing_frames == 0 && motors_enabled == dof && active_commands_while_disabled == 0 &&
         missed_replies == 0;
}

BusTraceReport checkBusTrace(const std::vector<LoggedFrame>& frames, const arm::ArmDriverConfig& config) {
  TraceChecker checker(config);
  for (const LoggedFrame& f : frames) checker.add(f);
  return checker.finish();
}

}  // namespace cosmik::hil
