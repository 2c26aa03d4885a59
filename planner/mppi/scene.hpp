#pragma once
// Obstacles the planner avoids, all in the world (robot base) frame: scene objects and human
// body capsules alike. Capsules may move at constant velocity: each rollout stage, and each
// stage end the contact guard checks, sees a moving capsule where it will be by then.
#include <algorithm>
#include <limits>
#include <vector>

#include "planner/geometry/primitives.hpp"

namespace cosmik::mppi {

/// A scene capsule that moves at constant velocity: t seconds after the scene's time its
/// endpoints are p0 + v_p0 t, p1 + v_p1 t and its radius is radius + radius_rate t (uncertainty
/// that grows with the extrapolation). World frame.
struct MovingCapsule {
  int index = 0;                                         ///< into Scene::capsules
  Eigen::Vector3d v_p0_m_s = Eigen::Vector3d::Zero();   ///< [m/s]
  Eigen::Vector3d v_p1_m_s = Eigen::Vector3d::Zero();   ///< [m/s]
  double radius_rate_m_s = 0.0;                          ///< [m/s], >= 0
};

struct Scene {
  std::vector<geometry::Capsule> capsules;
  std::vector<geometry::Sphere> spheres;
  std::vector<geometry::Box> boxes;
  /// Capsules that move or grow along the horizon; the others stand still as they are.
  std::vector<MovingCapsule> moving;
  /// capsules[first_person_capsule, end) are people (body capsules), the ones before objects;
  /// robot points near people keep to the collaborative speed limit.
  int first_person_capsule = std::numeric_limits<int>::max();
  /// The estimator's 1-sigma uncertainty of each person capsule's endpoints (isotropic, per
  /// axis): person_std_m[i] belongs to capsules[first_person_capsule + i], missing entries are 0.
  /// Only a planner that draws people's poses from it reads it (PersonDraws); the radii hold
  /// whatever margin the caller gave them. [m]
  std::vector<double> person_std_m;
  /// How long before the plan's start the moving capsules were where `capsules` shows them (the
  /// age of the data they came from). [s]
  double lead_s = 0.0;
  /// Motion is extrapolated at most this long past the scene's time; the capsules then stay
  /// where they got to: a fitted velocity says little about a person a second later. [s]
  double extrapolate_max_s = std::numeric_limits<double>::infinity();

  [[nodiscard]] int size() const { return static_cast<int>(capsules.size() + spheres.size() + boxes.size()); }

  /// The capsule `m` moves, as it is `t_s` after the plan's start.
  [[nodiscard]] geometry::Capsule capsuleAt(const MovingCapsule& m, double t_s) const {
    const double since_scene_s = std::min(lead_s + t_s, extrapolate_max_s);
    const geometry::Capsule& seen = capsules[static_cast<std::size_t>(m.index)];
    return {seen.p0 + m.v_p0_m_s * since_scene_s, seen.p1 + m.v_p1_m_s * since_scene_s,
            seen.radius + m.radius_rate_m_s * since_scene_s};
  }
};

}  // namespace cosmik::mppi
