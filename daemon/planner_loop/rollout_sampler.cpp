#include "daemon/planner_loop/rollout_sampler.hpp"

#include <algorithm>
#include <numeric>

#include "planner/model/kinematics.hpp"

namespace cosmik::daemon {

RolloutSampler::RolloutSampler(const model::RobotDescription& robot, int max_samples)
    : robot_(robot),
      order_(static_cast<std::size_t>(std::max(max_samples, 0))),
      q_rad_(robot.model.dof()),
      v_rad_s_(robot.model.dof()),
      X_world_body_(static_cast<std::size_t>(robot.model.dof() + 1)) {}

int RolloutSampler::pick(const mppi::MppiPlanner& planner) {
  const std::span<const double> weight = planner.weights();
  const std::span<const float> survival = planner.survivals();
  const int k = static_cast<int>(std::min(weight.size(), order_.size()));
  const int n = std::min(k, RolloutSample::kMaxRollouts);
  const auto begin = order_.begin();
  std::iota(begin, begin + k, 0);
  const int best = std::min(n, kBestRollouts);
  // Ties (and the whole order) are broken by index, so the same step gives the same picks.
  std::partial_sort(begin, begin + best, begin + k, [&](int a, int b) {
    return weight[static_cast<std::size_t>(a)] > weight[static_cast<std::size_t>(b)] ||
           (weight[static_cast<std::size_t>(a)] == weight[static_cast<std::size_t>(b)] && a < b);
  });
  std::partial_sort(begin + best, begin + n, begin + k, [&](int a, int b) {
    return survival[static_cast<std::size_t>(a)] < survival[static_cast<std::size_t>(b)] ||
           (survival[static_cast<std::size_t>(a)] == survival[static_cast<std::size_t>(b)] && a < b);
  });
  return n;
}

void RolloutSampler::sample(const mppi::MppiPlanner& planner, const mppi::JointState& x0, RolloutSample& out) {
  const mppi::RolloutBuffers& buffers = planner.rollouts();
  const double dt = planner.config().dt_s;
  const int dof = robot_.model.dof();
  out.dt_s = dt;
  out.stages = std::min(buffers.horizon + 1, RolloutSample::kMaxStages);
  out.rollouts = pick(planner);
  for (int r = 0; r < out.rollouts; ++r) {
    const int k = order_[static_cast<std::size_t>(r)];
    out.rollout[static_cast<std::size_t>(r)] = k;
    out.weight[static_cast<std::size_t>(r)] = planner.weights()[static_cast<std::size_t>(k)];
    out.survival[static_cast<std::size_t>(r)] = planner.survivals()[static_cast<std::size_t>(k)];
    q_rad_ = x0.q_rad;
    v_rad_s_ = x0.v_rad_s;
    for (int i = 0; i < out.stages; ++i) {
      if (i > 0) {
        const float (*a)[mppi::kLanes] = buffers.controlsAt(k / mppi::kLanes, i - 1);
        for (int j = 0; j < dof; ++j) {
          const double a_rad_s2 = a[j][k % mppi::kLanes];
          q_rad_[j] += v_rad_s_[j] * dt + 0.5 * a_rad_s2 * dt * dt;
          v_rad_s_[j] += a_rad_s2 * dt;
        }
      }
      model::forwardKinematics(robot_.model, q_rad_, X_world_body_);
      const Eigen::Vector3d p = model::framePose(robot_.model, X_world_body_, robot_.tcp_frame).translation();
      out.p_world_tcp_m[static_cast<std::size_t>(r)][static_cast<std::size_t>(i)] = {p.x(), p.y(), p.z()};
    }
  }
}

}  // namespace cosmik::daemon
