#pragma once
// One block of kLanes rollouts: sample the acceleration noise, integrate the double integrator
// from the measured state, and evaluate every stage's task cost and constraint violations.
#include <cstdint>

#include "planner/mppi/collision_set.hpp"
#include "planner/mppi/critics/joint_limit_violation.hpp"
#include "planner/mppi/critics/task_critics.hpp"
#include "planner/mppi/gaussian_lanes.hpp"
#include "planner/mppi/lane_kinematics.hpp"
#include "planner/mppi/rollout_buffers.hpp"

namespace cosmik::mppi {

/// Which special rollouts block 0 carries besides noisy samples.
enum class LaneRole : std::uint8_t {
  kSampled,  ///< mean + Gaussian noise
  kMean,     ///< the mean itself (no noise)
  kBrake,    ///< brake to rest at the acceleration limit (a safe fallback when all else collides)
};

/// Everything a rollout reads; fixed for the duration of a step.
struct RolloutProblem {
  const LaneKinematics* kinematics = nullptr;
  LaneKinematics::FixedFrame tcp;
  const CollisionSet* collisions = nullptr;
  /// With people drawn from their uncertainty (PersonDraws), the sampled block b is checked
  /// against person_draws[b % person_draw_count] instead; explicit sequences always against
  /// `collisions`, the scene as given.
  const CollisionSet* person_draws = nullptr;
  int person_draw_count = 0;
  critics::TaskCritics::Params costs;  ///< the task critics' weights in float and their targets
  critics::JointLimitsF limits;
  int dof = 0;
  int horizon = 0;
  float dt_s = 0.02f;
  float q0_rad[kMaxDof] = {};
  float v0_rad_s[kMaxDof] = {};
  float a_max_rad_s2[kMaxDof] = {};
  float noise_std_rad_s2[kMaxDof] = {};
  /// Every wide_noise_every-th block samples with its noise scaled by wide_noise_scale (0: never):
  /// a few far-reaching samples let the mean escape local minima while the others keep precision.
  int wide_noise_every = 0;
  float wide_noise_scale = 1.f;
  float noise_correlation = 0.f;  ///< AR(1) coefficient between consecutive stages' noise, [0, 1)
  const float* mean_rad_s2 = nullptr;  ///< [stage][joint], dof entries per stage
  float safety_margin_m = 0.05f;
  std::uint64_t noise_key = 0;  ///< per step; block b uses stream key noise_key * 65536 + b
  bool special_lanes = true;    ///< block 0 lane 0 = kMean, lane 1 = kBrake
};

/// The obstacles the sampled rollouts of block `block` are checked against.
[[nodiscard]] inline const CollisionSet& blockCollisions(const RolloutProblem& p, int block) {
  return p.person_draw_count > 0 ? p.person_draws[block % p.person_draw_count] : *p.collisions;
}

/// Scratch space of one thread.
struct RolloutWorkspace {
  alignas(64) float q[kMaxDof][kLanes];
  alignas(64) float v[kMaxDof][kLanes];
  alignas(64) float a[kMaxDof][kLanes];
  alignas(64) float noise[kMaxDof + 1][kLanes];
  alignas(64) float correlated[kMaxDof][kLanes];  ///< AR(1) noise state per joint
  PoseLanes X_world_body[kMaxDof + 1];
  PoseLanes X_world_tcp;
  CollisionSet::Workspace collision;
  GaussianLanes rng;
};

/// Fills block `block` of `out`. Deterministic in (problem, block). Collision pairs go through
/// the broad phase: exact violations, clearances beyond the margin bounded from below.
void rolloutBlock(const RolloutProblem& problem, int block, RolloutWorkspace& ws, RolloutBuffers& out);

/// Rolls out an explicit acceleration sequence (no noise) in lane 0 of a block, e.g. the new mean,
/// to predict its clearance (every pair exact). Uses `out` block `block` as storage.
void rolloutSequence(const RolloutProblem& problem, const float* a_rad_s2, int block, RolloutWorkspace& ws,
                     RolloutBuffers& out);

}  // namespace cosmik::mppi
