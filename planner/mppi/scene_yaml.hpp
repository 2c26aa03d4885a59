#pragma once
// Static obstacles from a config map, the one format of the daemon's `scene:` and the scenario
// files' (world frame, metres):
//
//   capsules: [{p0_m: [x, y, z], p1_m: [x, y, z], radius_m: r}]
//   spheres:  [{center_m: [x, y, z], radius_m: r}]
//   boxes:    [{center_m: [x, y, z], half_extents_m: [hx, hy, hz], quat_wxyz: [w, x, y, z]}]  # quat optional: identity
#include "planner/config/yaml_map.hpp"
#include "planner/mppi/scene.hpp"

namespace cosmik::mppi {

/// The obstacles of `scene` (no moving capsules). Throws std::invalid_argument naming the key,
/// e.g. "cosmikd.yaml: scene.boxes[0].half_extents_m: must be > 0 on every axis".
[[nodiscard]] Scene readStaticScene(const config::YamlMap& scene);

}  // namespace cosmik::mppi
