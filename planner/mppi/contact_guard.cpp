#include "planner/mppi/contact_guard.hpp"

#include <algorithm>
#include <cmath>

namespace cosmik::mppi {

const Scene& ContactGuard::sceneAt(const Scene& scene, std::span<const MovingCapsule> moving, double t_s) {
  if (moving.empty()) return scene;
  for (const MovingCapsule& m : moving) {
    if (m.index < 0 || m.index >= static_cast<int>(scene.capsules.size())) continue;
    const geometry::Capsule& seen = scene.capsules[static_cast<std::size_t>(m.index)];
    geometry::Capsule& c = moved_.capsules[static_cast<std::size_t>(m.index)];
    c.p0 = seen.p0 + m.v_p0_m_s * t_s;
    c.p1 = seen.p1 + m.v_p1_m_s * t_s;
  }
  return moved_;
}

ContactVerdict ContactGuard::check(const control::Plan& plan, const Scene& scene, std::span<const MovingCapsule> moving,
                                   double lead_s) {
  ContactVerdict v;
  if (!enabled() || plan.dof != q_rad_.size()) return v;
  boundaries_.build(plan);
  if (!moving.empty()) {  // what does not move is copied once; sceneAt moves the rest per stage
    moved_.capsules.assign(scene.capsules.begin(), scene.capsules.end());
    moved_.spheres.assign(scene.spheres.begin(), scene.spheres.end());
    moved_.boxes.assign(scene.boxes.begin(), scene.boxes.end());
  }
  const auto clearanceAt = [&](int s) {
    for (int j = 0; j < plan.dof; ++j) q_rad_[j] = boundaries_.q_rad[static_cast<std::size_t>(s)][static_cast<std::size_t>(j)];
    return probe_.evaluate(q_rad_, sceneAt(scene, moving, lead_s + s * plan.dt_s)).scene_m;
  };
  v.start_clearance_m = clearanceAt(0);
  const int stages = std::min(plan.stages, static_cast<int>(std::ceil(config_.window_s / plan.dt_s - 1e-9)));
  const int executed = std::min(stages, static_cast<int>(std::ceil(config_.executed_s / plan.dt_s - 1e-9)));
  const bool in_contact = v.start_clearance_m < 0.0;
  for (int s = 1; s <= stages; ++s) {
    const double c = clearanceAt(s);
    if (c < v.least_clearance_m) {
      v.least_clearance_m = c;
      v.least_at_s = s * plan.dt_s;
    }
    if (in_contact && s <= executed && c < v.start_clearance_m) v.into_contact = true;
  }
  v.into_contact = v.into_contact || v.least_clearance_m < std::min(v.start_clearance_m, 0.0) - config_.min_deepening_m;
  return v;
}

}  // namespace cosmik::mppi
