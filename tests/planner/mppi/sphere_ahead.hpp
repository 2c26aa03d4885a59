#pragma once
// A sphere on the circle the hand describes when the arm turns about its base joint, placed
// `gap_m` from the arm: the obstacle a plan turning joint 1 runs into (or away from).
#include <cmath>

#include <Eigen/Geometry>

#include "planner/mppi/clearance_probe.hpp"

namespace cosmik::mppi::test {

struct SphereAhead {
  Scene scene;             ///< the one sphere
  double angle_rad = 0.0;  ///< joint-1 turn that brings the hand's axis to its centre
};

/// `direction` +1 ahead of a positive joint-1 turn, -1 behind; `radius_m` the sphere's.
inline SphereAhead sphereAhead(const model::RobotDescription& robot, const Eigen::VectorXd& q, double direction,
                               double radius_m, double gap_m) {
  ClearanceProbe probe(robot);
  probe.evaluate(q, {});
  Eigen::Vector3d hand = Eigen::Vector3d::Zero();  // midpoint of the capsule furthest from the base axis
  for (const geometry::Capsule& c : probe.robotCapsulesWorld())
    if (const Eigen::Vector3d m = 0.5 * (c.p0 + c.p1); m.head<2>().norm() > hand.head<2>().norm()) hand = m;
  const auto at = [&](double angle) {
    Scene s;
    s.spheres.push_back({Eigen::AngleAxisd(direction * angle, Eigen::Vector3d::UnitZ()) * hand, radius_m});
    return s;
  };
  // Bisection on the angle: inside the arm at 0, clear of it at 1.5 rad.
  double lo = 0.0, hi = 1.5;
  for (int i = 0; i < 60; ++i) {
    const double mid = 0.5 * (lo + hi);
    (probe.evaluate(q, at(mid)).scene_m < gap_m ? lo : hi) = mid;
  }
  return {at(hi), hi};
}

}  // namespace cosmik::mppi::test
