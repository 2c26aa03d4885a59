#pragma once
// The row formats of the page's frames (view_frame.hpp documents the frame), shared by the live
// view and the benchmark's recordings so the one page draws both.
#include <string>

#include <nlohmann/json.hpp>

#include "planner/mppi/scene.hpp"

namespace cosmik::viz {

/// 0.1 mm / 0.1 ms is finer than anything drawn and keeps frames small. Non-finite: null.
[[nodiscard]] nlohmann::json rounded(double x);
/// [x, y, z]
[[nodiscard]] nlohmann::json point(const Eigen::Vector3d& p);
/// [ax, ay, az, bx, by, bz, radius]
[[nodiscard]] nlohmann::json capsuleRow(const geometry::Capsule& c);
/// {"source", "capsules": [capsuleRow], "spheres": [[cx, cy, cz, r]], "boxes": [[cx, cy, cz, qw, qx, qy, qz, hx, hy, hz]]}
[[nodiscard]] nlohmann::json sceneJson(const mppi::Scene& scene, const std::string& source);

}  // namespace cosmik::viz
