#include "planner/mppi/rollout.hpp"

#include <limits>

#include "planner/mppi/kernel_targets.hpp"

namespace cosmik::mppi {
namespace {

/// Shared body of both entry points: `sample` fills ws.a for stage t. Inlined into each, so it
/// is compiled for each of their instruction-set clones.
template <class ControlSource>
[[gnu::always_inline]] inline void simulate(const RolloutProblem& p, int block, const CollisionSet& collisions,
                                            CollisionSet::Mode collision_mode, RolloutWorkspace& ws,
                                            RolloutBuffers& out, ControlSource&& sample) {
  const int n = p.dof;
  for (int j = 0; j < n; ++j)
#pragma GCC ivdep
    for (int l = 0; l < kLanes; ++l) {
      ws.q[j][l] = p.q0_rad[j];
      ws.v[j][l] = p.v0_rad_s[j];
    }
  float* min_clear = out.min_clearance.data() + static_cast<std::size_t>(block) * kLanes;
  float* min_self = out.min_self_clearance.data() + static_cast<std::size_t>(block) * kLanes;
#pragma GCC ivdep
  for (int l = 0; l < kLanes; ++l) {
    min_clear[l] = std::numeric_limits<float>::infinity();
    min_self[l] = std::numeric_limits<float>::infinity();
  }
  const float dt = p.dt_s;
  const float half_dt2 = 0.5f * dt * dt;
  for (int t = 0; t < p.horizon; ++t) {
    sample(t);
    float (*a_out)[kLanes] = out.controlsAt(block, t);
    for (int j = 0; j < n; ++j)
#pragma GCC ivdep
      for (int l = 0; l < kLanes; ++l) {
        const float amax = p.a_max_rad_s2[j];
        float a = ws.a[j][l];
        a = a > amax ? amax : (a < -amax ? -amax : a);
        a_out[j][l] = a;
        ws.q[j][l] += ws.v[j][l] * dt + a * half_dt2;
        ws.v[j][l] += a * dt;
      }
    p.kinematics->forward(ws.q, ws.X_world_body);
    LaneKinematics::framePose(ws.X_world_body[p.tcp.body], p.tcp, ws.X_world_tcp);

    const std::size_t idx = (static_cast<std::size_t>(block) * p.horizon + t) * kLanes;
    float* task = out.task_cost.data() + idx;
    float* coll = out.collision_violation.data() + idx;
    float* lim = out.limit_violation.data() + idx;
#pragma GCC ivdep
    for (int l = 0; l < kLanes; ++l) task[l] = coll[l] = lim[l] = 0.f;
    critics::TaskCritics::addStage(p.costs, {n, ws.q, ws.v, a_out, &ws.X_world_tcp}, task);
    // The collaborative speed limit near people is a bound on the motion, like the joint limits.
    collisions.evaluate(t, ws.X_world_body, p.safety_margin_m, collision_mode, ws.collision, coll, min_clear,
                           min_self, lim);
    critics::addJointLimitViolation(n, ws.q, ws.v, p.limits, lim);
  }
  float* term = out.terminal_cost.data() + static_cast<std::size_t>(block) * kLanes;
#pragma GCC ivdep
  for (int l = 0; l < kLanes; ++l) term[l] = 0.f;
  critics::TaskCritics::addTerminal(p.costs, {n, ws.q, ws.v, nullptr, &ws.X_world_tcp}, term);
}

}  // namespace

COSMIK_KERNEL_TARGETS
void rolloutBlock(const RolloutProblem& p, int block, RolloutWorkspace& ws, RolloutBuffers& out) {
  ws.rng.seed(p.noise_key * 65536u + static_cast<std::uint64_t>(block));
  const int n = p.dof;
  const bool special = p.special_lanes && block == 0;
  const bool wide = p.wide_noise_every > 0 && block % p.wide_noise_every == p.wide_noise_every - 1;
  float std_dev[kMaxDof];
  for (int j = 0; j < n; ++j) std_dev[j] = p.noise_std_rad_s2[j] * (wide ? p.wide_noise_scale : 1.f);
  // AR(1) noise, eps_t = rho eps_{t-1} + sqrt(1 - rho^2) n_t: the same marginal N(0, sigma^2) at
  // every stage, but neighbouring stages agree, so the weighted mean has smaller stage-to-stage
  // acceleration steps (the torque jumps at the stage boundaries).
  const float rho = p.noise_correlation;
  const float fresh = lane_math::sqrt(1.f - rho * rho);
  simulate(p, block, blockCollisions(p, block), CollisionSet::Mode::kBroadPhase, ws, out, [&](int t) {
    for (int j = 0; j < n; j += 2) ws.rng.next2(ws.noise[j], ws.noise[j + 1]);
    if (t == 0) {
      for (int j = 0; j < n; ++j)
#pragma GCC ivdep
        for (int l = 0; l < kLanes; ++l) ws.correlated[j][l] = ws.noise[j][l];
    } else {
      for (int j = 0; j < n; ++j)
#pragma GCC ivdep
        for (int l = 0; l < kLanes; ++l) ws.correlated[j][l] = rho * ws.correlated[j][l] + fresh * ws.noise[j][l];
    }
    const float* mu = p.mean_rad_s2 + static_cast<std::size_t>(t) * n;
    for (int j = 0; j < n; ++j)
#pragma GCC ivdep
      for (int l = 0; l < kLanes; ++l) ws.a[j][l] = mu[j] + std_dev[j] * ws.correlated[j][l];
    if (special) {
      for (int j = 0; j < n; ++j) {
        ws.a[j][0] = mu[j];
        // Brake: cancel the current speed within one stage, clipped to the limit later.
        ws.a[j][1] = -ws.v[j][1] / p.dt_s;
      }
    }
  });
}

void rolloutSequence(const RolloutProblem& p, const float* a_rad_s2, int block, RolloutWorkspace& ws,
                     RolloutBuffers& out) {
  const int n = p.dof;
  simulate(p, block, *p.collisions, CollisionSet::Mode::kExact, ws, out, [&](int t) {
    for (int j = 0; j < n; ++j)
#pragma GCC ivdep
      for (int l = 0; l < kLanes; ++l) ws.a[j][l] = a_rad_s2[static_cast<std::size_t>(t) * n + j];
  });
}

}  // namespace cosmik::mppi
