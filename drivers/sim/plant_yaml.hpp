#pragma once
// The `plant` map of a simulated arm's config file (drivers/arm/openarm.yaml): what its MuJoCo
// plant has beyond the rigid-body model. Keys, each a list of one value per joint (or [] for
// none): damping_Nms_rad (viscous), frictionloss_Nm (dry), armature_kgm2 (reflected rotor
// inertia); q0_rad, the pose a simulated arm's process starts in. A key not given keeps the
// PlantConfig default.
#include <string>

#include "drivers/sim/mujoco_arm.hpp"
#include "planner/config/yaml_map.hpp"

namespace cosmik::sim {

/// Reads `plant` over `defaults` for an arm of `dof` joints. Throws std::invalid_argument naming
/// the key ("cosmikd.yaml: plant.damping_Nms_rad: expected 7 values (one per joint), got 6").
[[nodiscard]] PlantConfig readPlantConfig(const config::YamlMap& plant, int dof, PlantConfig defaults = {});

/// The `plant` map of the file at `path` over the defaults; the defaults when it has none.
[[nodiscard]] PlantConfig loadPlantConfigFile(const std::string& path, int dof);

}  // namespace cosmik::sim
