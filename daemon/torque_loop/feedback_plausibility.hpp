#pragma once
// Plausibility of motor feedback: whether what the encoders report can be the arm's motion. Three
// named faults, each with the joint:
//  - kEncoderJump: a step between two fresh positions that the measured velocities cannot explain;
//  - kEncoderFrozen: a position that stays put for a window while the reference moves away;
//  - kStartPoseMismatch: the first complete feedback is not where the arm was last seen.
// A frame that passes its CRC can still carry a wrong position (a lost encoder turn, a re-zeroed
// motor, a stuck reading); everything the torque loop does next to a person (limits, speed and
// separation, contact detection) trusts that position, so it is checked here before use.
#include <array>
#include <chrono>
#include <cstdint>
#include <optional>
#include <span>
#include <string>

#include "daemon/torque_loop/loop_mode.hpp"
#include "drivers/arm/arm_io.hpp"

namespace cosmik::daemon {

/// Defaults suit DM-series motors at 1 kHz: one position code is range / 65535 (25 rad / 65535 =
/// 0.38 mrad on the motor, divided by the gear ratio at the joint: 0.19 mrad behind the 2:1 stage
/// of drivers/arm/panda_sim_arm.yaml, 0.38 mrad on the direct DM4340s).
struct PlausibilityConfig {
  // ---- encoder jump ------------------------------------------------------------------------
  // Between two fresh replies of a joint, dt apart (its cycle times: missed replies in between
  // widen dt), with measured velocities v0 and v1:
  //   |q1 - q0| <= (max(|v0|, |v1|) + a_max dt) (dt + jump_timing_slack) + jump_tolerance_rad.
  // The joint cannot have been faster in between than the faster measurement plus what its
  // acceleration limit adds over dt (twice the exact bound a_max dt / 2, for velocity filter lag).

  /// Covers the quantisation of both positions (2 codes), the velocity's own quantisation and
  /// filter lag, and a reply that carries a sample a few cycles older or newer than its neighbours
  /// (a motor controller held off for a moment: the simulated arm's catch-up after the host took
  /// its CPU faulted 3 mrad on the wrist in the fault matrix's torque-CPU stall row). 20 mrad, about
  /// 1 degree: a wrong encoder turn or a re-zeroed motor is 100 times larger. [rad]
  double jump_tolerance_rad = 0.02;
  /// How much longer than dt the motors' two sampling instants may lie apart: each samples when
  /// its command arrives, so the torque thread's wake-up latency moves them. One period covers a
  /// thread that wakes up to a period late (later cycles are skipped and show in dt).
  std::chrono::nanoseconds jump_timing_slack{std::chrono::milliseconds(1)};

  // ---- frozen encoder ------------------------------------------------------------------------
  // A joint's position counts as frozen when, for frozen_window or longer, it stayed within
  // frozen_band_rad of where the stretch began while the reference sent to it spanned at least
  // frozen_min_reference_motion_rad. Torque alone proves nothing: an arm holding still under
  // gravity applies torque at a constant position. A slow joint whose position code stays put
  // for many cycles does not fault either: its reference, too, moves less than the threshold.

  /// 100 ms: more than three times the 10-30 ms within which contact detection stops an arm
  /// blocked by an obstacle (a blocked joint also stays put while its reference moves on), so a
  /// collision is reported as the contact it is. Much longer would leave the safety layer
  /// planning from a stale position for longer: a joint frozen at 1 rad/s is 0.1 rad away by then.
  std::chrono::nanoseconds frozen_window{std::chrono::milliseconds(100)};
  /// A live encoder leaves this band (about 5 codes of the coarsest joint) once its joint moves;
  /// a stuck one stays in it, even with a code of noise. [rad]
  double frozen_band_rad = 0.002;
  /// Larger than the tracking error dry friction can hold a joint at (stiction / kp: 2.5 N m at
  /// kp 50 N m/rad is 0.05 rad): a slow reference creeping away from a sticking joint that has
  /// not yet broken loose is no frozen encoder. [rad]
  double frozen_min_reference_motion_rad = 0.05;

  // ---- start pose --------------------------------------------------------------------------
  /// The first complete feedback may differ from the expected start pose by this much per joint.
  /// Above how far joints settle onto their brakes after the motors are disabled; below a lost
  /// encoder turn (2 pi / gear ratio) and 4 cm at the Panda's reach. [rad]
  double start_pose_tolerance_rad = 0.05;
  /// The arm's last known pose (first dof entries, joint order of the robot): std::nullopt, no
  /// expectation (a first start, no history). cosmikd fills it from last_pose_file. [rad]
  std::optional<std::array<double, arm::kMaxJoints>> expected_start_q_rad;
  /// Where cosmikd keeps the last known pose between runs (daemon/supervisor/last_pose.hpp);
  /// empty: nowhere, no start-pose check. Read by cosmikd only, not by the torque loop.
  std::string last_pose_file;
};

/// What a check found: a fault reason (kNone: plausible) and the joint, with the measured value
/// against its limit, for the report.
struct PlausibilityFault {
  FaultReason reason = FaultReason::kNone;
  int joint = -1;
  /// kEncoderJump: the step; kEncoderFrozen: the reference's span over the frozen stretch;
  /// kStartPoseMismatch: |q - expected|. [rad]
  double value_rad = 0.0;
  /// What it was allowed to be (kEncoderFrozen: the most the reference may span). [rad]
  double limit_rad = 0.0;
  [[nodiscard]] bool any() const noexcept { return reason != FaultReason::kNone; }
};

class FeedbackPlausibility {
 public:
  /// Sizes everything for dof = a_max_rad_s2.size() joints (the joints' acceleration limits).
  /// Throws std::invalid_argument when dof is not in 1..arm::kMaxJoints, an a_max is not > 0, or
  /// the config is inconsistent (a tolerance, band or window not > 0, jump_timing_slack < 0, a
  /// band not below the reference motion, a non-finite expected start pose).
  FeedbackPlausibility(const PlausibilityConfig& config, std::span<const double> a_max_rad_s2);

  /// One cycle, right after an exchange that succeeded (ArmIo::exchange returned true; a cycle
  /// without a call counts as one without replies: only `t_ns` measures time). Torque thread; no
  /// allocation, locks, logging or exceptions.
  ///  - `t_ns`: the cycle's time (CLOCK_MONOTONIC, the loop's t_ns). [ns]
  ///  - `feedback`: as exchanged. A joint counts where fresh with finite q and v.
  ///  - `q_ref_rad`: per joint, the position reference the motors were driven towards while this
  ///    feedback was measured (the reference of the previous cycle), or empty when there was
  ///    none (no frozen test then, and its stretches start again). [rad]
  /// Returns the first implausibility, in this order: the start pose (at the first feedback with
  /// every joint fresh and finite, once per object), then jumps, then frozen positions (each the
  /// lowest joint). After a fault the loop stops checking until reset().
  [[nodiscard]] PlausibilityFault check(std::int64_t t_ns, const arm::JointFeedback& feedback,
                                        std::span<const double> q_ref_rad) noexcept;

  /// Forgets the previous positions and the frozen stretches (the next fresh reply of each joint
  /// starts afresh). Call when the loop leaves a fault or kDisabled into kHold, i.e. whenever
  /// checking resumes after a pause. The start pose is checked once per object and stays checked.
  void reset() noexcept;

  [[nodiscard]] int dof() const noexcept { return n_; }
  /// Whether the start pose has been compared (or there was nothing to compare it with).
  [[nodiscard]] bool startPoseChecked() const noexcept { return start_checked_; }

 private:
  [[nodiscard]] PlausibilityFault checkStartPose(const arm::JointFeedback& feedback) noexcept;
  [[nodiscard]] PlausibilityFault checkJump(int j, std::int64_t t_ns, double q, double v) const noexcept;
  [[nodiscard]] PlausibilityFault updateFrozen(int j, std::int64_t t_ns, double q, double q_ref) noexcept;

  PlausibilityConfig config_;
  int n_ = 0;
  std::array<double, arm::kMaxJoints> a_max_{};  ///< [rad/s^2]
  bool start_checked_ = false;

  // Jump: each joint's last fresh sample.
  std::array<bool, arm::kMaxJoints> have_last_{};
  std::array<std::int64_t, arm::kMaxJoints> last_t_ns_{};
  std::array<double, arm::kMaxJoints> last_q_{};  ///< [rad]
  std::array<double, arm::kMaxJoints> last_v_{};  ///< [rad/s]

  // Frozen: the stretch over which each joint's position has stayed within the band.
  std::array<bool, arm::kMaxJoints> in_stretch_{};
  std::array<std::int64_t, arm::kMaxJoints> stretch_t_ns_{};  ///< when it began. [ns]
  std::array<double, arm::kMaxJoints> stretch_q_{};           ///< the position it began at. [rad]
  std::array<double, arm::kMaxJoints> ref_min_{}, ref_max_{};  ///< the reference's range over it. [rad]
};

}  // namespace cosmik::daemon
