#pragma once
// The simulated arm's motors on CAN: every joint of a MuJoCo plant is a Damiao-style MIT motor
// with its own ids and enable state, answering the same frames a real motor answers.
//
// Timing: the plant is free-running at its timestep on CLOCK_MONOTONIC (absolute deadlines on a
// fixed grid; steps missed while the process was not scheduled are caught up back to back, and
// after more than `max_catch_up` steps the grid is restarted and counted). Like a real motor,
// the MIT law runs on the latest command whether or not the host keeps up; between steps the
// motors answer every command at once with the current state. Lock-stepping the plant to the
// host's commands would hide exactly what the driver must handle (late or missing host cycles)
// and would make the communication timeout meaningless.
#include <array>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <memory>
#include <optional>
#include <random>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "drivers/arm/arm_driver_config.hpp"
#include "drivers/arm/arm_io.hpp"
#include "drivers/can/can_bus.hpp"
#include "drivers/can/inprocess_bus.hpp"
#include "drivers/motor/mit_codec.hpp"
#include "drivers/sim/mujoco_arm.hpp"
#include "tools/simarm/encoder_faults.hpp"
#include "tools/simarm/push.hpp"

namespace cosmik::simarm {

struct SimArmOptions {
  /// A motor without any frame for this long disables itself (zero torque, reports disabled).
  std::chrono::milliseconds comm_timeout{50};
  /// Each joint has a holding brake that engages whenever its motor gives no torque (disabled,
  /// timed out, faulted) and holds the joint where it was, like the Panda's brakes; off: a
  /// disabled arm falls under gravity.
  bool brakes = false;
  double drop_rate = 0.0;                      ///< probability a frame is lost, each direction
  std::chrono::microseconds reply_delay{0};    ///< added before every reply
  int dead_motor = -1;                         ///< joint index that never answers (-1: none)
  std::vector<std::pair<int, std::uint8_t>> fault_codes;  ///< joint index, Damiao code (e.g. 0xA)
  double bus_off_after_s = -1.0;               ///< stop all traffic after this long (< 0: never)
  /// Another node floods each bus with this many frames per second (foreign_traffic.hpp:
  /// floodFrame; 0: none). It is a thread of its own, SCHED_OTHER, on the CPUs the motors do not
  /// run on: a foreign node costs the host nothing, and on the motors' CPU at their priority it
  /// would hold off the torque thread, which would measure this tool, not the daemon.
  double flood_hz = 0.0;
  /// After this long, another master commands every motor every kSecondMasterPeriod (a passive
  /// MIT command, secondMasterFrame), and the motors obey it as real ones would: they cannot
  /// tell two masters apart (< 0: never).
  double second_master_after_s = -1.0;
  /// Encoder faults: from their time after the faults' start, a joint reports its position offset
  /// or stuck while the plant moves on (each joint at most one of each kind).
  std::vector<EncoderJump> encoder_jumps;
  std::vector<EncoderFreeze> encoder_freezes;
  /// Pushes on the arm's links, from their time after the faults' start (push.hpp). Windows on
  /// the same link must not overlap.
  std::vector<Push> pushes;
  /// Media that get a bus-off error frame when traffic stops (in-process buses only).
  std::vector<std::shared_ptr<can::InProcessMedium>> bus_off_media;
  /// The faults above (drop rate, reply delay, dead motor, fault codes, traffic stop, flood, second
  /// master, encoder faults, pushes) begin only
  /// at armFaults() (cosmik-simarm: on SIGUSR1), so a test can inject them mid-motion; the
  /// traffic stop then counts from that moment. Off: they hold from the start.
  bool faults_on_request = false;
  /// Where writeHeldOffLog() puts the held-off times (empty: nowhere): at the end of run() and,
  /// while it runs, after requestHeldOffLog().
  std::string held_off_log_path;
  int max_catch_up = 20;                       ///< plant steps run back to back before a restart
  std::uint64_t seed = 1;
};

/// Per-motor state, readable while run() is going on.
struct SimMotorStats {
  std::atomic<bool> enabled{false};
  std::atomic<std::uint64_t> commands{0};       ///< MIT command frames received
  std::atomic<std::uint64_t> replies{0};        ///< replies sent
  std::atomic<std::uint64_t> comm_losses{0};    ///< times the timeout disabled the motor
  std::atomic<std::uint64_t> set_zero_frames{0};  ///< set-zero requests (never expected)
};

class SimMotorBus {
 public:
  /// `buses[b]` is config.buses[b]; motor j drives plant joint j. Throws std::invalid_argument
  /// when counts differ or an option names a joint that does not exist.
  SimMotorBus(arm::ArmDriverConfig config, std::vector<std::unique_ptr<can::CanBus>> buses,
              sim::MujocoArm& plant, SimArmOptions options);

  /// Runs until requestStop() or for `duration` (zero: no limit). Call from one thread.
  void run(std::chrono::nanoseconds duration = std::chrono::nanoseconds::zero());
  /// Any thread, also a signal handler (one lock-free store).
  void requestStop() noexcept { stop_.store(true, std::memory_order_relaxed); }
  /// Begins the configured faults (SimArmOptions::faults_on_request). Any thread, also a signal handler.
  void armFaults() noexcept { arm_request_.store(true, std::memory_order_relaxed); }
  /// Has run() write the held-off log (SimArmOptions::held_off_log_path) between two plant steps,
  /// so a test can read it while the motors go on. Any thread, also a signal handler.
  void requestHeldOffLog() noexcept { held_off_log_request_.store(true, std::memory_order_relaxed); }

  [[nodiscard]] const SimMotorStats& motor(int j) const { return motors_[static_cast<std::size_t>(j)].stats; }
  [[nodiscard]] std::uint64_t framesIn() const { return frames_in_.load(std::memory_order_relaxed); }
  [[nodiscard]] std::uint64_t framesOut() const { return frames_out_.load(std::memory_order_relaxed); }
  [[nodiscard]] std::uint64_t framesDropped() const { return dropped_.load(std::memory_order_relaxed); }
  [[nodiscard]] std::uint64_t plantSteps() const { return steps_.load(std::memory_order_relaxed); }
  [[nodiscard]] std::uint64_t gridRestarts() const { return restarts_.load(std::memory_order_relaxed); }
  /// Times the process was held off the CPU for more than kHeldOff (a plant step came that late
  /// after its deadline, or a command's answer that late after the command arrived): replies due
  /// meanwhile were late through no fault of the protocol. Overlapping times count once.
  [[nodiscard]] std::uint64_t heldOff() const { return held_off_.load(std::memory_order_relaxed); }
  [[nodiscard]] bool trafficStopped() const { return traffic_stopped_.load(std::memory_order_relaxed); }
  /// Frames the flood and the second master put on the buses.
  [[nodiscard]] std::uint64_t floodFrames() const { return flood_frames_.load(std::memory_order_relaxed); }
  [[nodiscard]] std::uint64_t secondMasterFrames() const { return second_master_frames_.load(std::memory_order_relaxed); }
  /// Pushes (SimArmOptions::pushes) begun so far.
  [[nodiscard]] std::uint64_t pushesBegun() const { return pushes_begun_.load(std::memory_order_relaxed); }
  static constexpr std::chrono::milliseconds kSecondMasterPeriod{10};
  /// One line: frames in/out/dropped, plant steps, per-motor enable state, how often (and at
  /// most how long) the process was held off the CPU. After run() only.
  [[nodiscard]] std::string summary() const;
  /// Writes the first kMaxHeldOffLog held-off times to SimArmOptions::held_off_log_path, one per
  /// line: "FROM_NS LENGTH_US" (start on CLOCK_MONOTONIC [ns], length [us]), for tests that
  /// excuse late replies. The file appears whole (written beside it, then renamed). From the
  /// thread of run(), or after it. Returns false when the file cannot be written.
  bool writeHeldOffLog() const;

 private:
  using Clock = std::chrono::steady_clock;
  /// A plant step, or a command's answer, this late means the process was held off the CPU: it
  /// is several plant steps' compute (the whole process uses ~20 % of a core at 1 kHz).
  static constexpr std::chrono::microseconds kHeldOff{300};
  struct Motor {
    arm::MotorConfig config;
    can::MitCommand command;           ///< latest MIT command, motor side
    Clock::time_point last_frame{};
    std::uint8_t fault_code = 0;       ///< injected Damiao error (0: none)
    bool dead = false;
    double tau_motor_Nm = 0.0;         ///< torque applied in the last step, motor side
    bool braked = false;               ///< holding brake engaged (SimArmOptions::brakes)
    double q_brake_rad = 0.0;          ///< joint position the brake holds. [rad]
    Clock::time_point jump_at = Clock::time_point::max();    ///< reported position offset from then on
    double jump_rad = 0.0;             ///< by this, joint side. [rad]
    Clock::time_point freeze_at = Clock::time_point::max();  ///< reported position stuck from then on
    std::optional<double> q_frozen_rad;  ///< where it is stuck (joint side), once reported. [rad]
    SimMotorStats stats;
  };
  /// A time the process was not serving: start on CLOCK_MONOTONIC and length.
  struct HeldOff {
    std::int64_t from_ns = 0;
    std::int64_t length_us = 0;
  };
  static constexpr std::size_t kMaxHeldOffLog = 4096;
  struct PendingReply {
    Clock::time_point due;
    int bus = 0;
    can::CanFrame frame;
  };

  void serveUntil(Clock::time_point until);
  /// Answers the frames already queued on every bus, without waiting.
  void serveQueued();
  void handleFrame(int bus, const can::CanFrame& frame, Clock::time_point now);
  void reply(int joint, const can::CanFrame& request, Clock::time_point now);
  /// The joint position motor `joint` reports at `now`: the plant's, moved on by its velocity
  /// while the plant is behind its grid (this process was held off: the steps it catches up
  /// next are motion a real motor would already report), then the injected encoder faults. [rad]
  double reportedPosition(int joint, Clock::time_point now);
  /// Sends the replies due at `now`, each bus's as one burst.
  void sendDue(Clock::time_point now);
  void flushBurst(int bus);
  void stepPlant(Clock::time_point now);
  /// Starts and ends the pushes due at `now` on the plant.
  void applyPushes(Clock::time_point now);
  void stopTraffic();
  /// Sends the second master's frames when due; returns when the next are (max(): never).
  Clock::time_point sendSecondMaster(Clock::time_point now);
  /// The flood's thread: sends floodFrame()s at flood_hz from the faults' start until stop.
  void floodUntilStopped();
  /// Logs a held-off time when answering `request` took longer than kHeldOff since it arrived.
  void noteAnswerTime(const can::CanFrame& request);
  void logHeldOff(Clock::time_point from, Clock::time_point to);
  bool drop() { return faults_active_ && options_.drop_rate > 0.0 && uniform_(rng_) < options_.drop_rate; }
  /// Puts the configured faults into effect (dead motor, fault codes) from `now` on.
  void activateFaults(Clock::time_point now);

  arm::ArmDriverConfig config_;
  std::vector<std::unique_ptr<can::CanBus>> buses_;
  sim::MujocoArm& plant_;
  SimArmOptions options_;
  std::array<Motor, arm::kMaxJoints> motors_;
  Eigen::VectorXd tau_joint_Nm_;
  std::array<can::CanFrame, 32> rx_{};
  static constexpr std::size_t kMaxPending = 256;
  std::array<PendingReply, kMaxPending> pending_{};
  std::size_t pending_head_ = 0, pending_count_ = 0;
  static constexpr std::size_t kBurst = arm::kMaxJoints;
  std::vector<std::array<can::CanFrame, kBurst>> burst_;  ///< per bus: the replies sendDue gathers
  std::vector<std::size_t> burst_size_;
  std::mt19937_64 rng_;
  std::uniform_real_distribution<double> uniform_{0.0, 1.0};
  std::atomic<bool> stop_{false};
  std::atomic<bool> held_off_log_request_{false};
  std::atomic<bool> arm_request_{false};
  bool faults_active_ = false;
  Clock::time_point faults_since_{};
  Clock::time_point next_second_master_{};
  Clock::duration step_{};          ///< the plant's timestep
  Clock::time_point plant_time_{};  ///< the instant the plant's state is at (its last grid step)
  std::atomic<bool> flood_on_{false};  ///< set with the faults, read by the flood's thread
  std::atomic<bool> run_over_{false};  ///< run() has returned: the flood's thread ends
  std::atomic<bool> traffic_stopped_{false};
  std::atomic<std::uint64_t> frames_in_{0}, frames_out_{0}, dropped_{0}, steps_{0}, restarts_{0}, held_off_{0};
  std::atomic<std::uint64_t> flood_frames_{0}, second_master_frames_{0};
  std::array<HeldOff, kMaxHeldOffLog> held_off_log_{};
  /// SimArmOptions::pushes with the plant's body ids and windows after the faults' start.
  struct PushWindow {
    int body = 0;
    Eigen::Vector3d f_world_N = Eigen::Vector3d::Zero();
    Clock::duration from{}, to{};
    bool on = false;
  };
  std::vector<PushWindow> pushes_;
  std::atomic<std::uint64_t> pushes_begun_{0};
};

}  // namespace cosmik::simarm
