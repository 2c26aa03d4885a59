#include "tools/viz/frame_json.hpp"

#include <cmath>

namespace cosmik::viz {

using nlohmann::json;

json rounded(double x) {
  if (!std::isfinite(x)) return nullptr;
  return std::round(x * 1e4) / 1e4;
}

json point(const Eigen::Vector3d& p) { return json::array({rounded(p.x()), rounded(p.y()), rounded(p.z())}); }

json capsuleRow(const geometry::Capsule& c) {
  return json::array({rounded(c.p0.x()), rounded(c.p0.y()), rounded(c.p0.z()), rounded(c.p1.x()), rounded(c.p1.y()),
                      rounded(c.p1.z()), rounded(c.radius)});
}

json sceneJson(const mppi::Scene& scene, const std::string& source) {
  json capsules = json::array(), spheres = json::array(), boxes = json::array();
  for (const auto& c : scene.capsules) capsules.push_back(capsuleRow(c));
  for (const auto& s : scene.spheres)
    spheres.push_back({rounded(s.center.x()), rounded(s.center.y()), rounded(s.center.z()), rounded(s.radius)});
  for (const auto& b : scene.boxes) {
    const Eigen::Vector3d c = b.X_frame_box.translation();
    const Eigen::Quaterniond q(b.X_frame_box.rotation());
    boxes.push_back({rounded(c.x()), rounded(c.y()), rounded(c.z()), rounded(q.w()), rounded(q.x()), rounded(q.y()),
                     rounded(q.z()), rounded(b.half_extents.x()), rounded(b.half_extents.y()),
                     rounded(b.half_extents.z())});
  }
  return {{"source", source}, {"capsules", capsules}, {"spheres", spheres}, {"boxes", boxes}};
}

}  // namespace cosmik::viz
