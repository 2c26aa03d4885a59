#include "drivers/sim/plant_yaml.hpp"

#include <cmath>

namespace cosmik::sim {

PlantConfig readPlantConfig(const config::YamlMap& plant, int dof, PlantConfig c) {
  plant.rejectUnknown({"damping_Nms_rad", "frictionloss_Nm", "armature_kgm2", "q0_rad"});
  if (plant.has("q0_rad")) {
    c.q0_rad = plant.numbers("q0_rad", {});
    if (static_cast<int>(c.q0_rad.size()) != dof)
      plant.fail("q0_rad", "expected " + std::to_string(dof) + " angles (one per joint), got " + std::to_string(c.q0_rad.size()));
    for (double q : c.q0_rad)
      if (!std::isfinite(q)) plant.fail("q0_rad", "must be finite");
  }
  for (auto [key, values] : {std::pair{"damping_Nms_rad", &c.damping_Nms_rad}, std::pair{"frictionloss_Nm", &c.frictionloss_Nm},
                             std::pair{"armature_kgm2", &c.armature_kgm2}}) {
    if (!plant.has(key)) continue;
    *values = plant.numbers(key, {});
    if (!values->empty() && static_cast<int>(values->size()) != dof)
      plant.fail(key, "expected " + std::to_string(dof) + " values (one per joint) or [], got " + std::to_string(values->size()));
    for (std::size_t j = 0; j < values->size(); ++j)
      if (!std::isfinite((*values)[j]) || (*values)[j] < 0.0)
        plant.fail(key, "joint " + std::to_string(j + 1) + ": must be finite and >= 0");
  }
  return c;
}

PlantConfig loadPlantConfigFile(const std::string& path, int dof) {
  const config::YamlMap root = config::YamlMap::loadFile(path);
  return root.has("plant") ? readPlantConfig(root.map("plant"), dof) : PlantConfig{};
}

}  // namespace cosmik::sim
