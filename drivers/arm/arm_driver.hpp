#pragma once
// ArmDriver: the ArmIo of a real (or simulated) arm of MIT-mode motors on 1..M CAN buses.
// Configure-time work (validation, bus-load check, buffers, the buses' master locks) happens in
// the constructor; the per-cycle exchange() neither allocates, locks nor throws (the transports
// keep to the same rules; the in-process test medium uses a mutex), and returns by its deadline
// whatever comes in on the buses.
#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "drivers/arm/arm_driver_config.hpp"
#include "drivers/arm/arm_io.hpp"
#include "drivers/can/bus_master_lock.hpp"
#include "drivers/can/can_bus.hpp"

namespace cosmik::arm {

/// Per-joint counters since construction.
struct MotorCounters {
  std::uint64_t replies = 0;              ///< replies decoded and routed to this motor
  std::uint64_t missed = 0;               ///< cycles whose reply did not arrive by the deadline
  std::uint64_t late_replies = 0;         ///< replies to exchange() that arrived after its deadline
  std::uint64_t non_finite_commands = 0;  ///< commands with NaN/inf, sent as passive commands
  std::uint64_t clamped_commands = 0;     ///< commands with a field clamped to the motor range
  std::uint64_t tx_failed = 0;            ///< command frames the bus refused
};

class ArmDriver final : public ArmIo {
 public:
  /// `buses[b]` carries config.buses[b]. Takes the master lock of every bus another process can
  /// reach (lockBuses in make_bus.hpp): a second driver of the same bus, in this process or any
  /// other of the network namespace, is refused with can::BusLockedError naming the bus and the
  /// holder. Throws std::invalid_argument when the config is inconsistent, the bus count
  /// differs, or a bus is overloaded under BusLoadPolicy::kReject (with kWarn the messages are
  /// kept in warnings() and printed to stderr).
  ArmDriver(ArmDriverConfig config, std::vector<std::unique_ptr<can::CanBus>> buses);
  /// The same with the locks already taken (makeArmDriver takes them before it opens the buses).
  ArmDriver(ArmDriverConfig config, std::vector<std::unique_ptr<can::CanBus>> buses,
            std::vector<can::BusMasterLock> master_locks);

  [[nodiscard]] int dof() const override { return static_cast<int>(config_.motors.size()); }
  [[nodiscard]] bool exchange(const JointCommand& command, JointFeedback& feedback,
                              std::chrono::steady_clock::time_point deadline) override;
  /// Length of one enable round (frames to every motor, then their replies are collected).
  static constexpr std::chrono::milliseconds kEnableRound{20};
  /// disableAll: a round waits this long for the answers, and gives up after kDisableTimeout.
  static constexpr std::chrono::milliseconds kDisableRound{5};
  static constexpr std::chrono::milliseconds kDisableTimeout{100};
  /// Sends enable frames to every motor in rounds of kEnableRound until every motor replied in
  /// the enabled state; each round goes to all motors, so none times out while another is still
  /// silent, and on success every motor has had a frame within the last kEnableRound (see
  /// ArmIo::enableAll for what the caller must do next). On failure lastError() names the silent
  /// or faulted motors, or another master seen on a bus (then it fails at once). Clears the
  /// driver's latched faults, missed counts and second-master report first; never sends set-zero
  /// or clear-error frames.
  bool enableAll(std::chrono::milliseconds timeout) override;
  /// Sends disable frames in rounds of kDisableRound to every motor not yet confirmed off,
  /// for at most kDisableTimeout; lastError() names the motors that never confirmed. From then
  /// on exchange() sends disable frames instead of commands until enableAll is called again.
  void disableAll() override;
  [[nodiscard]] BusHealth health() const override;

  /// Exchanges with the deadline config.reply_deadline after now.
  [[nodiscard]] bool exchange(const JointCommand& command, JointFeedback& feedback);

  [[nodiscard]] const ArmDriverConfig& config() const { return config_; }
  [[nodiscard]] const std::string& lastError() const { return last_error_; }
  [[nodiscard]] const std::vector<std::string>& warnings() const { return warnings_; }
  /// Latest feedback (also updated by enableAll/disableAll replies).
  [[nodiscard]] const JointFeedback& latest() const { return latest_; }
  [[nodiscard]] const MotorCounters& counters(int joint) const {
    return counters_[static_cast<std::size_t>(joint)];
  }
  /// Data frames that matched no motor (unknown id, wrong length, wrong motor nibble).
  [[nodiscard]] std::uint64_t unexpectedFrames() const { return unexpected_frames_.load(std::memory_order_relaxed); }
  [[nodiscard]] can::CanBus& bus(int b) { return *buses_[static_cast<std::size_t>(b)]; }

 private:
  static constexpr int kRxBatch = 32;
  static constexpr int kErrorBatch = 16;

  using Payloads = std::array<std::array<std::uint8_t, 8>, kMaxJoints>;
  /// Sends payloads[j] to each motor j with to[j] set, each bus's frames as one burst
  /// (CanBus::sendBurst); marks the motors it reached as waiting_ and counts the others'
  /// tx_failed. Returns how many frames went out.
  int sendToMotors(const Payloads& payloads, const std::array<bool, kMaxJoints>& to);
  [[nodiscard]] std::array<bool, kMaxJoints> everyMotor() const {
    std::array<bool, kMaxJoints> all{};
    std::fill_n(all.begin(), dof(), true);
    return all;
  }
  /// Receives on every bus until each joint in `waiting` replied (stop_when_all) or nothing more
  /// comes by `wait_until` (a past time: take only what is queued). Whatever keeps coming (a flood
  /// of foreign frames), no batch starts after `deadline`: it returns within one batch of it.
  void collect(std::chrono::steady_clock::time_point wait_until, std::chrono::steady_clock::time_point deadline,
               bool fresh, bool stop_when_all);
  void handleFrame(int bus, const can::CanFrame& frame, bool fresh);
  void noteUnexpected(const can::CanFrame& frame);
  void drainErrorEvents();
  [[nodiscard]] std::string describe(int joint) const;

  ArmDriverConfig config_;
  std::vector<can::BusMasterLock> master_locks_;  ///< held while the buses are open (declared first: released last)
  std::vector<std::unique_ptr<can::CanBus>> buses_;
  std::vector<std::vector<int>> joints_on_bus_;  ///< built once
  std::vector<std::string> warnings_;
  std::string last_error_;
  JointFeedback latest_{};
  std::array<MotorCounters, kMaxJoints> counters_{};
  std::array<bool, kMaxJoints> latched_fault_{};  ///< a motor-reported error, until the next enableAll
  std::array<bool, kMaxJoints> waiting_{};
  bool expect_enabled_ = false;
  bool repeat_disable_ = false;  ///< since disableAll() and until enableAll(): exchange() sends disable frames
  /// The last call was exchange(): replies still coming in are late cycle replies, not answers
  /// to enable or disable frames.
  bool after_exchange_ = false;
  // Written by the thread that exchanges, read by health() from any thread.
  std::atomic<std::uint64_t> unexpected_frames_{0};
  std::atomic<std::int64_t> last_unexpected_id_{-1};
  std::atomic<int> second_master_joint_{-1};  ///< first joint whose command id came in, until enableAll
  std::array<can::CanFrame, kRxBatch> rx_{};
  Payloads tx_payload_{};
  std::array<can::CanFrame, kMaxJoints> tx_{};  ///< one bus's burst
  std::array<int, kMaxJoints> tx_joint_{};      ///< the joint of tx_[i]
  std::array<bool, kMaxJoints> tx_accepted_{};
  std::array<can::CanErrorEvent, kErrorBatch> errors_{};
};

/// Takes every bus's master lock (lockBuses: a second master stops here, with the holder named),
/// opens every configured bus with makeBus(bus.uri, bus.fd(), masterFilter(config, b)) and builds
/// the driver.
[[nodiscard]] std::unique_ptr<ArmDriver> makeArmDriver(const ArmDriverConfig& config);

}  // namespace cosmik::arm
