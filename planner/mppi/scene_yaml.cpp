#include "planner/mppi/scene_yaml.hpp"

namespace cosmik::mppi {

Scene readStaticScene(const config::YamlMap& scene) {
  scene.rejectUnknown({"capsules", "spheres", "boxes"});
  Scene s;
  for (const config::YamlMap& e : scene.maps("capsules")) {
    e.rejectUnknown({"p0_m", "p1_m", "radius_m"});
    s.capsules.push_back({e.vec3("p0_m"), e.vec3("p1_m"), e.positive("radius_m")});
  }
  for (const config::YamlMap& e : scene.maps("spheres")) {
    e.rejectUnknown({"center_m", "radius_m"});
    s.spheres.push_back({e.vec3("center_m"), e.positive("radius_m")});
  }
  for (const config::YamlMap& e : scene.maps("boxes")) {
    e.rejectUnknown({"center_m", "half_extents_m", "quat_wxyz"});
    geometry::Box b;
    b.X_frame_box = Eigen::Isometry3d::Identity();
    b.X_frame_box.translation() = e.vec3("center_m");
    b.X_frame_box.linear() = e.quatWxyz("quat_wxyz", Eigen::Quaterniond::Identity()).toRotationMatrix();
    b.half_extents = e.vec3("half_extents_m");
    if (!(b.half_extents.array() > 0.0).all()) e.fail("half_extents_m", "must be > 0 on every axis");
    s.boxes.push_back(b);
  }
  return s;
}

}  // namespace cosmik::mppi
