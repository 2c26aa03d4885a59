#pragma once
// Where a robot does the benchmark's tasks. The shipped scenarios are drawn for one workspace
// (a Panda-sized reach, world = robot base frame); a robot of another size or joint ranges does
// the same tasks shrunk or grown about its base and turned to where its joints have room:
// p' = offset + R (scale p), every length (radii, box extents) times scale, the same times, each
// orientation turned by R and then by tcp_rotation in the TCP frame (a parallel gripper does the
// same grasp turned half a turn about its axis). The picture stays the same: obstacles lie where
// they lay relative to the path, only its size and heading change.
// Costs in metres change their weight against costs in radians with the size: `planner:` gives
// the planner settings the robot's tasks need on top of the daemon's (under the scenario's own).
// A map is a YAML file: {scale, rotation_wxyz, offset_m, tcp_rotation_wxyz, planner}, all optional.
// Where a task does not fit the robot as drawn (an obstacle where this robot's base or hand is
// thicker than the scenarios' arm), the directory beside the map file named as it (openarm.yaml:
// openarm/) holds that scenario redrawn, under the shipped name, in the same frame, mapped the same.
#include <optional>
#include <string>

#include <Eigen/Geometry>

#include "planner/config/yaml_map.hpp"
#include "planner/geometry/primitives.hpp"

namespace cosmik::bench {

struct WorkspaceMap {
  double scale = 1.0;
  Eigen::Quaterniond rotation = Eigen::Quaterniond::Identity();  ///< about the base, world frame
  Eigen::Vector3d offset_m = Eigen::Vector3d::Zero();
  Eigen::Quaterniond tcp_rotation = Eigen::Quaterniond::Identity();
  config::YamlMap planner_overrides{"planner"};  ///< applied as mppi_config_yaml.hpp reads them
  std::string scenario_dir;  ///< the scenarios redrawn for this workspace; empty: none

  [[nodiscard]] Eigen::Vector3d point(const Eigen::Vector3d& p_world) const {
    return offset_m + rotation * (scale * p_world);
  }
  [[nodiscard]] double length(double l_m) const { return scale * l_m; }
  [[nodiscard]] Eigen::Quaterniond orientation(const Eigen::Quaterniond& R_world_tcp) const {
    return (rotation * R_world_tcp * tcp_rotation).normalized();
  }
  [[nodiscard]] geometry::Capsule capsule(const geometry::Capsule& c) const {
    return {point(c.p0), point(c.p1), length(c.radius)};
  }
  [[nodiscard]] bool identity() const {
    const Eigen::Quaterniond I = Eigen::Quaterniond::Identity();
    return scale == 1.0 && offset_m.isZero() && rotation.angularDistance(I) == 0.0 && tcp_rotation.angularDistance(I) == 0.0;
  }
};

/// Reads a map file. Throws std::invalid_argument("<file>: <key>: <reason>").
WorkspaceMap loadWorkspaceMap(const std::string& path);

/// The map shipped for the robot whose YAML is `robot_yaml`: tools/scenarios/workspaces/STEM.yaml
/// under the data dir (STEM: the YAML's file name without .yaml), or nullopt when there is none.
std::optional<std::string> shippedWorkspaceMap(const std::string& robot_yaml);

}  // namespace cosmik::bench
