#include "tools/bench/workspace_map.hpp"

#include <filesystem>

#include "planner/config/yaml_map.hpp"
#include "planner/model/data_dir.hpp"

namespace cosmik::bench {

WorkspaceMap loadWorkspaceMap(const std::string& path) {
  const config::YamlMap m = config::YamlMap::loadFile(path);
  m.rejectUnknown({"scale", "rotation_wxyz", "offset_m", "tcp_rotation_wxyz", "planner"});
  WorkspaceMap map;
  map.scale = m.positive("scale", map.scale);
  map.rotation = m.quatWxyz("rotation_wxyz", map.rotation);
  map.offset_m = m.vec3("offset_m", map.offset_m);
  map.tcp_rotation = m.quatWxyz("tcp_rotation_wxyz", map.tcp_rotation);
  map.planner_overrides = m.map("planner");
  const std::filesystem::path dir = std::filesystem::path(path).replace_extension();
  if (std::filesystem::is_directory(dir)) map.scenario_dir = dir.string();
  return map;
}

std::optional<std::string> shippedWorkspaceMap(const std::string& robot_yaml) {
  namespace fs = std::filesystem;
  const fs::path path =
      fs::path(model::dataDir()) / "tools" / "scenarios" / "workspaces" / (fs::path(robot_yaml).stem().string() + ".yaml");
  if (fs::is_regular_file(path)) return path.string();
  return std::nullopt;
}

}  // namespace cosmik::bench
