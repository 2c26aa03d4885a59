#pragma once
// A plan as the torque loop consumes it: a start state and a piecewise-constant joint
// acceleration profile. Trivially copyable and fixed-size so it can live in a TripleBuffer.
// Instants on the plan's path (a plan's start, the time it is sampled at) are CLOCK_MONOTONIC
// nanoseconds, the controller's clock; durations within a plan are seconds.
#include <array>
#include <cstdint>

namespace cosmik::control {

inline constexpr int kPlanMaxDof = 8;
inline constexpr int kPlanMaxStages = 128;

struct Plan {
  std::uint64_t sequence = 0;   ///< numbered by whoever publishes it (daemon/torque_loop/planner_link.hpp); 0 = none
  /// Instant of the start state, in the torque loop's planned time: CLOCK_MONOTONIC while the
  /// loop follows plans at their pace, lagging it once speed and separation monitoring has slowed
  /// one (RobotStateSample::plan_clock_ns). [ns]
  std::int64_t t_start_ns = 0;
  double dt_s = 0.02;           ///< stage duration. [s]
  int dof = 0;
  int stages = 0;               ///< valid entries of a_rad_s2
  std::array<double, kPlanMaxDof> q0_rad{};     ///< start joint positions. [rad]
  std::array<double, kPlanMaxDof> v0_rad_s{};   ///< start joint velocities. [rad/s]
  /// Joint acceleration held over stage i, i.e. over [t_start + i dt, t_start + (i+1) dt). [rad/s^2]
  std::array<std::array<double, kPlanMaxDof>, kPlanMaxStages> a_rad_s2{};

  [[nodiscard]] double duration_s() const { return stages * dt_s; }
  /// Time from the plan's start to `t_ns` (negative before it). [s]
  [[nodiscard]] double secondsInto(std::int64_t t_ns) const { return static_cast<double>(t_ns - t_start_ns) * 1e-9; }
};

/// Reference state of a plan at one instant.
struct PlanSample {
  std::array<double, kPlanMaxDof> q_rad{};
  std::array<double, kPlanMaxDof> v_rad_s{};
  std::array<double, kPlanMaxDof> a_rad_s2{};
  bool past_end = false;  ///< the instant lies after the last stage (the plan has run out)
};

/// States at the stage boundaries of one plan, so that sampling it every control cycle costs the
/// same whatever the instant (instead of re-integrating from the start each time).
struct PlanBoundaries {
  std::uint64_t sequence = 0;  ///< plan these belong to; 0 = none
  std::int64_t t_start_ns = 0;
  int stages = 0;              ///< boundaries 0..stages are valid
  std::array<std::array<double, kPlanMaxDof>, kPlanMaxStages + 1> q_rad{};
  std::array<std::array<double, kPlanMaxDof>, kPlanMaxStages + 1> v_rad_s{};

  /// True when these boundaries were built from `plan` (a plan with a sequence number is treated
  /// as immutable; sequence 0 never matches).
  [[nodiscard]] bool matches(const Plan& plan) const {
    return plan.sequence != 0 && plan.sequence == sequence && plan.t_start_ns == t_start_ns && plan.stages == stages;
  }
  void build(const Plan& plan);
};

/// Exact integration of the piecewise-constant acceleration (zero-order hold):
/// q(t + s) = q + v s + a s^2 / 2, v(t + s) = v + a s. The MPPI rollouts use the same model.
/// Past the end the state is propagated with zero acceleration and past_end is set.
PlanSample samplePlan(const Plan& plan, std::int64_t t_ns);

/// The same sample from precomputed boundaries (which must match `plan`): identical results,
/// constant cost. Allocation-free; for the torque loop.
PlanSample samplePlan(const Plan& plan, std::int64_t t_ns, const PlanBoundaries& boundaries);

}  // namespace cosmik::control
