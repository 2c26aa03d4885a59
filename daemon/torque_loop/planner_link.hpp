#pragma once
// Everything that crosses between the planner thread and the torque thread, in one place: the
// planner's newest command (a plan to follow, or a stop) and its heartbeat one way, the measured
// arm state the other. Wait-free both ways: two triple buffers and one atomic. Instants on this
// link are CLOCK_MONOTONIC nanoseconds, as on the plan (planner/control/plan.hpp).
#include <array>
#include <atomic>
#include <cstdint>
#include <limits>
#include <type_traits>

#include "daemon/torque_loop/loop_mode.hpp"
#include "drivers/arm/arm_io.hpp"
#include "planner/control/plan.hpp"
#include "rt/triple_buffer.hpp"

namespace cosmik::daemon {

/// What the planner wants the torque loop to do, as of its latest decision. One counter numbers
/// both kinds (plan.sequence): a stop numbered s means "stop, and follow no plan numbered s or
/// lower", so a newer plan resumes tracking and an older one can never.
struct PlannerCommand {
  enum class Kind : std::uint8_t {
    kFollow,  ///< follow `plan`
    kStop,    ///< decelerate to rest along the followed reference, then hold; only plan.sequence is set
  };
  Kind kind = Kind::kFollow;
  control::Plan plan{};  ///< sequence 0: nothing published yet
};

/// The planner's liveness: the time of its latest completed iteration, planning or idle, so the
/// torque loop can tell a silent planner from one that has nothing to plan.
class PlannerHeartbeat {
 public:
  /// Planner thread: records one completed iteration that began at `t_ns`.
  void beatFromPlanner(std::int64_t t_ns) noexcept { last_ns_.store(t_ns, std::memory_order_release); }
  /// Any thread: time of the last beat, kNever before the first one. [ns]
  [[nodiscard]] std::int64_t lastBeatNs() const noexcept { return last_ns_.load(std::memory_order_acquire); }
  static constexpr std::int64_t kNever = std::numeric_limits<std::int64_t>::min();

 private:
  std::atomic<std::int64_t> last_ns_{kNever};
};

/// Measured arm state as the torque loop publishes it every cycle.
struct RobotStateSample {
  std::int64_t t_ns = 0;   ///< cycle time, CLOCK_MONOTONIC. [ns]
  int dof = 0;
  /// Every joint has been measured: a joint whose reply is missing this cycle carries its last
  /// measurement, at most missed_reply_limit cycles old (more is a fault). The planner plans
  /// from it; waiting for a cycle in which all joints answered would make it plan from states
  /// a planning period old whenever frames are lost.
  bool valid = false;
  LoopMode mode = LoopMode::kHold;
  std::uint64_t plan_sequence = 0;  ///< plan being followed (0: none)
  /// Planned time at this cycle: the time base of Plan::t_start_ns and of the instant the loop
  /// follows its plans at. It equals t_ns until speed and separation monitoring slows a plan
  /// (daemon/torque_loop/speed_separation.hpp), then lags it by the time slowed down. [ns]
  std::int64_t plan_clock_ns = 0;
  double speed_scale = 1.0;  ///< the pace the plan is followed at, in [0, 1]
  std::array<double, arm::kMaxJoints> q_rad{};      ///< measured joint positions. [rad]
  std::array<double, arm::kMaxJoints> v_rad_s{};    ///< measured joint velocities. [rad/s]
  std::array<double, arm::kMaxJoints> tau_Nm{};     ///< measured joint torques. [N m]
};

static_assert(std::is_trivially_copyable_v<PlannerCommand> && std::is_trivially_copyable_v<RobotStateSample>,
              "the planner link crosses threads through wait-free copies");

/// The link itself. Large (three copies of each value): create it on the heap before the threads.
struct PlannerLink {
  rt::TripleBuffer<PlannerCommand> commands;  ///< planner -> torque loop
  PlannerHeartbeat heartbeat;                 ///< planner -> torque loop
  rt::TripleBuffer<RobotStateSample> states;  ///< torque loop -> planner
};

}  // namespace cosmik::daemon
