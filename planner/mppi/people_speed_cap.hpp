#pragma once
// The torque loop's collaborative speed limit (daemon/torque_loop/speed_separation.hpp) as a
// constraint of the rollouts: a robot point within distance_m of a person moves at most speed_m_s
// towards or along them, and a point farther off at most the speed from which deceleration_m_s2
// brings it to speed_m_s at the zone's edge. The torque loop enforces the limit by slowing the
// plan it follows; a planner that does not know it plans to pass a person at a speed the loop
// then takes away, and the slowed arm lingers in the person's way.
#include <algorithm>
#include <cmath>

#include "planner/geometry/lane_types.hpp"
#include "planner/mppi/lanes.hpp"

namespace cosmik::mppi {

struct PeopleSpeedCap {
  double distance_m = 0.0;          ///< the collaborative zone around a person; 0: no limit. [m]
  double speed_m_s = 0.25;          ///< the cap inside it. [m/s]
  double deceleration_m_s2 = 1.25;  ///< the braking curve in front of it. [m/s^2]
  /// false: motion straight away from the person is not counted (the arm may yield at speed).
  bool cap_retreat = false;
  /// Pairs are checked out to this far beyond the zone (the braking curve there allows
  /// sqrt(speed^2 + 2 deceleration reach_m)); farther pairs are left to the torque loop. [m]
  double reach_m = 0.15;

  [[nodiscard]] bool enabled() const { return distance_m > 0.0; }
};

/// What the lane loop reads, in float.
struct PeopleSpeedCapF {
  float zone_m = 0.f;
  float speed_sq = 0.f;         ///< speed_m_s^2. [m^2/s^2]
  float two_deceleration = 0.f;  ///< [m/s^2]
  float check_to_m = -1.f;       ///< zone_m + reach_m; < 0: off. [m]
  bool cap_retreat = false;
  float stage_dt_s = 0.02f;
};

[[nodiscard]] inline PeopleSpeedCapF toFloat(const PeopleSpeedCap& cap, double stage_dt_s) {
  PeopleSpeedCapF f;
  f.zone_m = static_cast<float>(cap.distance_m);
  f.speed_sq = static_cast<float>(cap.speed_m_s * cap.speed_m_s);
  f.two_deceleration = static_cast<float>(2.0 * cap.deceleration_m_s2);
  f.check_to_m = cap.enabled() ? static_cast<float>(cap.distance_m + cap.reach_m) : -1.f;
  f.cap_retreat = cap.cap_retreat;
  f.stage_dt_s = static_cast<float>(stage_dt_s);
  return f;
}

namespace detail {

/// The speed of a point moving at v that the limit counts: all of it, or without its part
/// straight away from the person (n points from the robot to the person).
[[gnu::always_inline]] inline float countedSpeed(float vx, float vy, float vz, float nx, float ny, float nz,
                                                 bool cap_retreat) {
  const float towards = vx * nx + vy * ny + vz * nz;
  const float away = cap_retreat | (towards > 0.f) ? 0.f : towards;  // | and &, not || and &&: no branch
  const float wx = vx - away * nx, wy = vy - away * ny, wz = vz - away * nz;
  return std::sqrt(wx * wx + wy * wy + wz * wz);
}

}  // namespace detail

/// excess[l] += stage_dt_s x max(0, counted speed - allowed speed) of robot capsule lane l against
/// the person's capsule b0 b1 (radius rb, shared by the lanes). The capsule's endpoints moved from
/// a0_before a1_before one stage earlier to a0 a1; each endpoint's speed is counted, the larger
/// taken (the radius' share of a rotation is left out). Zero beyond check_to_m. The unit matches
/// the joint-speed limit's (a speed excess times the stage time). [m]
[[gnu::always_inline]] inline void addSpeedExcessNearPerson(const Vec3Lanes& a0, const Vec3Lanes& a1,
                                                            const Vec3Lanes& a0_before, const Vec3Lanes& a1_before,
                                                            float ra, Vec3f b0, Vec3f b1, float rb,
                                                            const PeopleSpeedCapF& cap, float* excess) {
  // Locals: `excess` could alias `cap` as far as the compiler knows.
  const float dt_s = cap.stage_dt_s, inv_dt = 1.f / dt_s;
  const float zone_m = cap.zone_m, speed_sq = cap.speed_sq, two_deceleration = cap.two_deceleration;
  const float check_to_m = cap.check_to_m;
  const bool cap_retreat = cap.cap_retreat;
  const float d2x = b1.x - b0.x, d2y = b1.y - b0.y, d2z = b1.z - b0.z;
#pragma GCC ivdep
  for (int l = 0; l < kLanes; ++l) {
    const float d1x = a1.x[l] - a0.x[l], d1y = a1.y[l] - a0.y[l], d1z = a1.z[l] - a0.z[l];
    float s, t;
    const float dsq = geometry::lanes::detail::segmentSegmentClosest(a0.x[l], a0.y[l], a0.z[l], d1x, d1y, d1z, b0.x,
                                                                     b0.y, b0.z, d2x, d2y, d2z, s, t);
    const float axis_m = std::sqrt(dsq);
    const float inv_axis = 1.f / std::max(axis_m, 1e-9f);
    // From the robot's closest point to the person's.
    const float nx = (b0.x + t * d2x - (a0.x[l] + s * d1x)) * inv_axis;
    const float ny = (b0.y + t * d2y - (a0.y[l] + s * d1y)) * inv_axis;
    const float nz = (b0.z + t * d2z - (a0.z[l] + s * d1z)) * inv_axis;
    const float v0 = detail::countedSpeed((a0.x[l] - a0_before.x[l]) * inv_dt, (a0.y[l] - a0_before.y[l]) * inv_dt,
                                          (a0.z[l] - a0_before.z[l]) * inv_dt, nx, ny, nz, cap_retreat);
    const float v1 = detail::countedSpeed((a1.x[l] - a1_before.x[l]) * inv_dt, (a1.y[l] - a1_before.y[l]) * inv_dt,
                                          (a1.z[l] - a1_before.z[l]) * inv_dt, nx, ny, nz, cap_retreat);
    const float separation_m = axis_m - ra - rb;
    const float beyond_m = separation_m > zone_m ? separation_m - zone_m : 0.f;
    const float allowed = std::sqrt(speed_sq + two_deceleration * beyond_m);
    const float over = std::max(v0, v1) - allowed;
    excess[l] += (separation_m <= check_to_m) & (over > 0.f) ? dt_s * over : 0.f;
  }
}

}  // namespace cosmik::mppi
