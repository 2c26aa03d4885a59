#pragma once
// What the planner thread hands the LCM thread for rollouts_t (lcm.rollouts_rate_hz): a handful
// of one planning step's rollouts as TCP paths with their weights and survivals. Fixed size, so
// it crosses threads through a triple buffer without allocating.
#include <array>
#include <cstdint>
#include <type_traits>

namespace cosmik::daemon {

struct RolloutSample {
  static constexpr int kMaxRollouts = 16;  ///< rollouts_t.MAX_ROLLOUTS
  static constexpr int kMaxStages = 64;    ///< rollouts_t.MAX_STAGES

  std::uint64_t plan_sequence = 0;  ///< plan of the step sampled (0: none yet)
  std::int64_t state_ns = 0;        ///< CLOCK_MONOTONIC of the robot state the step started from. [ns]
  double dt_s = 0.0;                ///< stage spacing. [s]
  int rollouts = 0;                 ///< filled entries, 0 .. kMaxRollouts
  int stages = 0;                   ///< stages per rollout (stage 0: the start state), 0 .. kMaxStages
  /// TCP position of rollout r at stage i, world (robot base) frame (kMaxRollouts x kMaxStages x 3). [m]
  std::array<std::array<std::array<double, 3>, kMaxStages>, kMaxRollouts> p_world_tcp_m{};
  std::array<int, kMaxRollouts> rollout{};      ///< index k of each among the step's rollouts
  std::array<double, kMaxRollouts> weight{};    ///< normalised softmax weight eta_k. [-]
  std::array<double, kMaxRollouts> survival{};  ///< S_T at the horizon (1 under vanilla scoring). [-]
};

static_assert(std::is_trivially_copyable_v<RolloutSample>, "RolloutSample crosses threads through a triple buffer");

}  // namespace cosmik::daemon
