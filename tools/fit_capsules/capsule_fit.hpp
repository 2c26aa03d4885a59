#pragma once
// The smallest capsule (by volume) that contains a point set, and the points that span the set's
// convex hull. A capsule is convex, so it contains a mesh exactly when it contains the mesh's
// vertices.
#include <vector>

#include <Eigen/Core>

#include "planner/geometry/primitives.hpp"

namespace cosmik::fit {

/// A capsule containing every point, of small volume: the axis direction is searched (from the
/// principal axes, refined by local search), for each direction the axis passes through the
/// centre of the smallest circle around the points projected across it, and the radius trades
/// off against the segment length. Not the global optimum, but every point is inside.
geometry::Capsule fitCapsule(const std::vector<Eigen::Vector3d>& points);

/// The points that are farthest along one of `directions` Fibonacci-sphere directions: a subset
/// of the hull's vertices (every vertex of the hull when the directions are dense enough), in
/// input order, without repeats.
std::vector<Eigen::Vector3d> supportPoints(const std::vector<Eigen::Vector3d>& points, int directions);

/// Largest distance of a point outside the capsule (<= 0: all inside). [m]
double worstOutside(const geometry::Capsule& capsule, const std::vector<Eigen::Vector3d>& points);

/// pi r^2 |p1 - p0| + 4/3 pi r^3. [m^3]
double capsuleVolume(const geometry::Capsule& capsule);

}  // namespace cosmik::fit
