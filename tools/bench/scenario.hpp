#pragma once
// A benchmark scenario (YAML, documented in README.md "Scenario files"): start configuration,
// goal sequence, obstacles (a static scene in the daemon's format, the shared scene files it
// includes, such as the work cell, and keyframed capsules), episode length and planner overrides.
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "planner/config/yaml_map.hpp"
#include "planner/model/robot_description.hpp"
#include "planner/mppi/scene.hpp"
#include "tools/bench/workspace_map.hpp"

namespace cosmik::bench {

struct ScenarioGoal {
  Eigen::Vector3d p_world_tcp = Eigen::Vector3d::Zero();  ///< [m]
  std::optional<Eigen::Quaterniond> R_world_tcp;           ///< optional orientation
  double tolerance_m = 0.025;                              ///< position tolerance. [m]
  double tolerance_rad = 0.1;                              ///< orientation tolerance. [rad]
};

/// A capsule moving along keyframes (linear interpolation, held after the last one).
struct MovingCapsule {
  struct Keyframe {
    double t_s = 0.0;
    Eigen::Vector3d p0 = Eigen::Vector3d::Zero();
    Eigen::Vector3d p1 = Eigen::Vector3d::Zero();
  };
  std::string name;
  double radius_m = 0.0;
  std::vector<Keyframe> keyframes;  ///< strictly increasing t_s

  [[nodiscard]] geometry::Capsule at(double t_s) const;
};

struct Scenario {
  std::string name;
  std::string description;
  std::string source_path;
  Eigen::VectorXd start_q_rad;
  std::vector<ScenarioGoal> goals;
  double episode_s = 10.0;
  mppi::Scene static_scene;  ///< `scene:`'s obstacles, then those of each `include_scenes:` file
  std::vector<MovingCapsule> moving_capsules;
  /// The `planner:` map, applied on top of the defaults (mppi_config_yaml.hpp).
  config::YamlMap planner_overrides{"planner"};
  bool expect_infeasible = false;   ///< negative control: the goal cannot be reached safely

  /// Every obstacle at time t_s (static ones plus moving capsules at their current pose).
  [[nodiscard]] mppi::Scene sceneAt(double t_s) const;
  [[nodiscard]] bool hasMovingObstacles() const { return !moving_capsules.empty(); }
};

/// Loads NAME (a file tools/scenarios/NAME.yaml under the data dir) or a path to a YAML file.
/// `robot` resolves a start pose given as a TCP pose (inverse kinematics from its ready pose).
/// Throws std::invalid_argument("<file>: <key>: <reason>").
Scenario loadScenario(const std::string& name_or_path, const model::RobotDescription& robot);
/// The same, every pose, obstacle and length carried into the robot's workspace by `map`; a
/// shipped NAME the map's scenario_dir redraws is read from there.
Scenario loadScenario(const std::string& name_or_path, const model::RobotDescription& robot, const WorkspaceMap& map);

/// Names of the scenarios shipped under tools/scenarios/, by their number (s1_..., s2_..., s10_...).
std::vector<std::string> shippedScenarioNames();

}  // namespace cosmik::bench
