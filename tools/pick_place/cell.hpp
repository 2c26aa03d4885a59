#pragma once
// The pick-and-place cell of a robot (tools/pick_place/cells/<robot>.yaml): the goals of the
// demo's sequence and where cosmik-human's person stands relative to the scripts' own cell.
#include <string>
#include <vector>

#include <Eigen/Geometry>

namespace cosmik::pick_place {

struct PickPlaceGoal {
  Eigen::Vector3d p_world_tcp_m = Eigen::Vector3d::Zero();
  Eigen::Quaterniond R_world_tcp = Eigen::Quaterniond(0.0, 1.0, 0.0, 0.0);  ///< TCP pointing down
  double tolerance_m = 0.025;
  double tolerance_rad = 0.15;
};

struct Cell {
  std::vector<PickPlaceGoal> goals;  ///< in the order they are sent
  Eigen::Vector3d person_shift_m = Eigen::Vector3d::Zero();  ///< moves the scripted person. [m]
};

/// Reads a cell file: `goals` (list of {p_m: [x, y, z], wxyz: [w, x, y, z]}, at least one; wxyz
/// defaults to `tcp_wxyz`, itself TCP pointing down), `person_shift_m`. Throws
/// std::invalid_argument "<path>: <key>: <reason>".
[[nodiscard]] Cell loadCell(const std::string& path);

/// The shipped cell of the robot whose description is `robot_yaml`: cells/<its file stem>.yaml
/// (planner/robots/openarm/openarm.yaml -> tools/pick_place/cells/openarm.yaml) under the data dir.
[[nodiscard]] std::string cellPathFor(const std::string& robot_yaml);

}  // namespace cosmik::pick_place
