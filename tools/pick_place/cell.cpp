#include "tools/pick_place/cell.hpp"

#include <filesystem>

#include "planner/config/yaml_map.hpp"
#include "planner/model/data_dir.hpp"

namespace cosmik::pick_place {

Cell loadCell(const std::string& path) {
  const config::YamlMap root = config::YamlMap::loadFile(path);
  root.rejectUnknown({"goals", "tcp_wxyz", "person_shift_m"});
  Cell cell;
  const Eigen::Quaterniond all = root.quatWxyz("tcp_wxyz", Eigen::Quaterniond(0.0, 1.0, 0.0, 0.0));
  if (!root.has("goals")) root.fail("goals", "required (a list of {p_m: [x, y, z], wxyz: [w, x, y, z]})");
  for (const config::YamlMap& g : root.maps("goals")) {
    g.rejectUnknown({"p_m", "wxyz"});
    PickPlaceGoal goal;
    goal.p_world_tcp_m = g.vec3("p_m");
    goal.R_world_tcp = g.quatWxyz("wxyz", all);
    cell.goals.push_back(goal);
  }
  if (cell.goals.empty()) root.fail("goals", "expected at least one goal");
  cell.person_shift_m = root.vec3("person_shift_m", Eigen::Vector3d::Zero());
  return cell;
}

std::string cellPathFor(const std::string& robot_yaml) {
  return model::dataPath("tools/pick_place/cells/" + std::filesystem::path(robot_yaml).stem().string() + ".yaml");
}

}  // namespace cosmik::pick_place
