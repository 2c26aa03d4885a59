#pragma once
// The torque loop's view of an arm: one exchange per cycle sends every joint's command and
// returns every joint's latest feedback. ArmDriver implements it over CAN; tests implement it
// directly on a simulated plant. Joint-side units (after gear ratio, direction and offset).
#include <array>
#include <chrono>
#include <cstdint>

namespace cosmik::arm {

inline constexpr int kMaxJoints = 8;

/// What a motor is told for one cycle (MIT mode). Host-side torque control sends kp = kd = 0.
struct JointCommand {
  std::array<double, kMaxJoints> q_rad{};      ///< position set-point. [rad]
  std::array<double, kMaxJoints> v_rad_s{};    ///< velocity set-point. [rad/s]
  std::array<double, kMaxJoints> kp_Nm_rad{};  ///< motor-side position gain. [N m/rad]
  std::array<double, kMaxJoints> kd_Nms_rad{}; ///< motor-side velocity gain. [N m s/rad]
  std::array<double, kMaxJoints> tau_ff_Nm{};  ///< feed-forward torque. [N m]
};

/// Latest reply of each motor.
struct JointFeedback {
  std::array<double, kMaxJoints> q_rad{};      ///< measured position. [rad]
  std::array<double, kMaxJoints> v_rad_s{};    ///< measured velocity. [rad/s]
  std::array<double, kMaxJoints> tau_Nm{};     ///< measured torque. [N m]
  std::array<bool, kMaxJoints> fresh{};        ///< a reply arrived this cycle
  std::array<std::uint8_t, kMaxJoints> status{};  ///< motor status/error code (model specific, 0 = none known)
  /// The motor reports an error state (an error code, or disabled while it should be enabled).
  /// Silence is not a fault here: it shows in `fresh` and `consecutive_missed`, and the caller
  /// decides how many missed replies make a fault.
  std::array<bool, kMaxJoints> fault{};
  std::array<std::uint32_t, kMaxJoints> consecutive_missed{};  ///< cycles without a reply in a row
  std::int64_t t_ns = 0;                       ///< CLOCK_MONOTONIC time of the exchange. [ns]
};

/// Bus-level condition the torque loop reacts to.
struct BusHealth {
  bool bus_off = false;
  std::uint64_t error_frames = 0;
  std::uint64_t tx_dropped = 0;
  /// Data frames that reached the driver but belong to no motor (an id no motor uses, a reply of
  /// the wrong length or with another motor's id inside), since start.
  std::uint64_t unexpected_frames = 0;
  /// Identifier of the newest of them, kernel form (bit 31, CAN_EFF_FLAG, set for a 29-bit id);
  /// -1: none yet.
  std::int64_t last_unexpected_id = -1;
  /// Another master drives the motors: a frame with the command id of this joint's motor came
  /// in, which this driver did not send (its own never come back). -1: none since the last
  /// enableAll.
  int second_master_joint = -1;
  int second_master_bus = -1;          ///< the bus it came on (index into the arm's buses)
  std::uint32_t second_master_id = 0;  ///< the command id it carried
};

class ArmIo {
 public:
  virtual ~ArmIo() = default;
  [[nodiscard]] virtual int dof() const = 0;
  /// Sends `command` to every joint and collects replies until `deadline`. Must not allocate,
  /// lock or throw. Returns false when the exchange could not be attempted at all.
  [[nodiscard]] virtual bool exchange(const JointCommand& command, JointFeedback& feedback,
                                      std::chrono::steady_clock::time_point deadline) = 0;
  /// Enables every motor (blocking, outside the loop). Never re-zeroes encoders. An enabled
  /// motor that gets no frame for its communication timeout disables itself (Damiao: the
  /// configurable CAN timeout; cosmik-simarm: 50 ms), so after a successful enableAll the caller
  /// must make the first exchange within that timeout less the age of the motors' last frame
  /// (ArmDriver: at most one enable round, 20 ms): enable from the torque thread right before
  /// its first cycle, not before other start-up work.
  virtual bool enableAll(std::chrono::milliseconds timeout) = 0;
  /// Disables every motor (blocking, outside the loop).
  virtual void disableAll() = 0;
  [[nodiscard]] virtual BusHealth health() const = 0;
};

}  // namespace cosmik::arm
