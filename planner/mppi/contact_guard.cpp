#include "planner/mppi/contact_guard.hpp"

#include <algorithm>
#include <cmath>

namespace cosmik::mppi {

const Scene& ContactGuard::sceneAt(const Scene& scene, double t_s) {
  if (scene.moving.empty()) return scene;
  for (const MovingCapsule& m : scene.moving) {
    if (m.index < 0 || m.index >= static_cast<int>(scene.capsules.size())) continue;
    moved_.capsules[static_cast<std::size_t>(m.index)] = scene.capsuleAt(m, t_s);
  }
  return moved_;
}

ContactVerdict ContactGuard::check(const control::Plan& plan, const Scene& scene) {
  ContactVerdict v;
  if (!enabled() || plan.dof != q_rad_.size()) return v;
  boundaries_.build(plan);
  if (!scene.moving.empty()) {  // what does not move is copied once; sceneAt moves the rest per stage
    moved_.capsules.assign(scene.capsules.begin(), scene.capsules.end());
    moved_.spheres.assign(scene.spheres.begin(), scene.spheres.end());
    moved_.boxes.assign(scene.boxes.begin(), scene.boxes.end());
  }
  const auto clearanceAt = [&](int s) {
    for (int j = 0; j < plan.dof; ++j) q_rad_[j] = boundaries_.q_rad[static_cast<std::size_t>(s)][static_cast<std::size_t>(j)];
    const double predicted_m = probe_.evaluate(q_rad_, sceneAt(scene, s * plan.dt_s)).scene_m;
    if (scene.moving.empty()) return predicted_m;
    return std::min(predicted_m, probe_.evaluate(q_rad_, scene).scene_m);  // and as seen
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
