#include "planner/model/capsule_coverage.hpp"

#include <cmath>
#include <limits>
#include <numbers>
#include <sstream>

#include "planner/geometry/segment_distance.hpp"
#include "planner/model/model_error.hpp"

namespace cosmik::model {

std::vector<LinkCoverage> capsuleCoverage(const RobotDescription& robot, const std::vector<LinkHull>& hulls,
                                          double tolerance_m) {
  std::vector<LinkCoverage> out;
  for (const LinkHull& hull : hulls) {
    LinkCoverage c;
    c.link = hull.link;
    c.points = static_cast<int>(hull.points_body.size());
    c.worst_outside_m = -std::numeric_limits<double>::infinity();
    for (const LinkCapsule& lc : robot.capsules) {
      if (lc.body != hull.body) continue;
      const geometry::Capsule& k = lc.capsule_body;
      const double r = k.radius;
      c.capsule_volume_m3 += std::numbers::pi * r * r * ((k.p1 - k.p0).norm() + 4.0 / 3.0 * r);
    }
    for (const Eigen::Vector3d& p : hull.points_body) {
      double best = std::numeric_limits<double>::infinity();  // distance outside the nearest capsule
      for (const LinkCapsule& lc : robot.capsules) {
        if (lc.body != hull.body) continue;
        const geometry::Capsule& k = lc.capsule_body;
        const double t = geometry::closestParameterPointSegment(p, k.p0, k.p1);
        best = std::min(best, (p - (k.p0 + t * (k.p1 - k.p0))).norm() - k.radius);
      }
      if (best > tolerance_m) ++c.outside;
      if (best > c.worst_outside_m) {
        c.worst_outside_m = best;
        c.worst_point_body = p;
      }
    }
    out.push_back(c);
  }
  return out;
}

void requireCoverage(const std::vector<LinkCoverage>& coverage) {
  for (const LinkCoverage& c : coverage) {
    if (c.outside == 0) continue;
    std::ostringstream os;
    os << "capsules: link '" << c.link << "' is not covered: ";
    if (std::isinf(c.worst_outside_m)) {
      os << "no capsule on its body";
    } else {
      os << c.outside << " of " << c.points << " hull points outside its capsules, up to " << 1e3 * c.worst_outside_m
         << " mm (worst at " << c.worst_point_body.x() << ", " << c.worst_point_body.y() << ", "
         << c.worst_point_body.z() << " in the link's body frame)";
    }
    throw ModelError(os.str());
  }
}

}  // namespace cosmik::model
