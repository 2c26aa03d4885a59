#include "tools/bench/scenario.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <sstream>
#include <stdexcept>

#include "planner/model/data_dir.hpp"
#include "planner/mppi/scene_yaml.hpp"
#include "tools/bench/inverse_kinematics.hpp"

namespace cosmik::bench {
namespace {

namespace fs = std::filesystem;

using config::YamlMap;

ScenarioGoal readGoal(const YamlMap& m, const WorkspaceMap& map) {
  m.rejectUnknown({"position_m", "orientation_wxyz", "tolerance_m", "tolerance_rad"});
  ScenarioGoal g;
  g.p_world_tcp = map.point(m.vec3("position_m"));
  if (m.has("orientation_wxyz")) g.R_world_tcp = map.orientation(m.quatWxyz("orientation_wxyz"));
  g.tolerance_m = m.positive("tolerance_m", g.tolerance_m);
  g.tolerance_rad = m.positive("tolerance_rad", g.tolerance_rad);
  return g;
}

MovingCapsule readMovingCapsule(const YamlMap& m, std::size_t index, const WorkspaceMap& map) {
  m.rejectUnknown({"name", "radius_m", "keyframes"});
  MovingCapsule c;
  c.name = m.text("name", "moving_capsules[" + std::to_string(index) + "]");
  c.radius_m = map.length(m.positive("radius_m"));
  m.require("keyframes");
  for (const YamlMap& k : m.maps("keyframes")) {
    k.rejectUnknown({"t_s", "p0_m", "p1_m"});
    MovingCapsule::Keyframe f;
    f.t_s = k.number("t_s");
    f.p0 = map.point(k.vec3("p0_m"));
    f.p1 = map.point(k.vec3("p1_m"));
    if (!c.keyframes.empty() && f.t_s <= c.keyframes.back().t_s) k.fail("t_s", "must increase");
    c.keyframes.push_back(f);
  }
  if (c.keyframes.empty()) m.fail("keyframes", "expected a non-empty list");
  return c;
}

/// Appends the static obstacles of `from` to `to`.
void appendObstacles(const mppi::Scene& from, mppi::Scene& to) {
  to.capsules.insert(to.capsules.end(), from.capsules.begin(), from.capsules.end());
  to.spheres.insert(to.spheres.end(), from.spheres.begin(), from.spheres.end());
  to.boxes.insert(to.boxes.end(), from.boxes.begin(), from.boxes.end());
}

/// The obstacles of the scene files `include_scenes` names (each relative to the scenario file,
/// in the daemon's static-scene format), one after the other.
mppi::Scene readIncludedScenes(const YamlMap& root, const fs::path& scenario_path) {
  mppi::Scene out;
  const std::vector<std::string> files = root.texts("include_scenes", {});
  for (std::size_t i = 0; i < files.size(); ++i) {
    const std::string key = "include_scenes[" + std::to_string(i) + "]";
    const fs::path file = fs::path(files[i]).is_absolute() ? fs::path(files[i]) : scenario_path.parent_path() / files[i];
    if (!fs::is_regular_file(file)) root.fail(key.c_str(), "no such file: " + file.string());
    appendObstacles(mppi::readStaticScene(YamlMap::loadFile(file.string())), out);
  }
  return out;
}

/// The number after a shipped name's leading 's' (s10_x sorts after s9_y), or -1.
int scenarioNumber(const std::string& name) {
  if (name.size() < 2 || name[0] != 's' || !std::isdigit(static_cast<unsigned char>(name[1]))) return -1;
  return std::atoi(name.c_str() + 1);
}

std::string resolvePath(const std::string& name_or_path, const WorkspaceMap& map) {
  if (fs::exists(name_or_path) && fs::is_regular_file(name_or_path)) return name_or_path;
  if (!map.scenario_dir.empty()) {
    const fs::path redrawn = fs::path(map.scenario_dir) / (name_or_path + ".yaml");
    if (fs::exists(redrawn)) return redrawn.string();
  }
  const fs::path shipped = fs::path(model::dataDir()) / "tools" / "scenarios" / (name_or_path + ".yaml");
  if (fs::exists(shipped)) return shipped.string();
  std::ostringstream os;
  os << "scenario '" << name_or_path << "': no such file, and not a shipped scenario (known:";
  for (const auto& n : shippedScenarioNames()) os << ' ' << n;
  os << ")";
  throw std::invalid_argument(os.str());
}

mppi::Scene mapScene(mppi::Scene scene, const WorkspaceMap& map) {
  for (geometry::Capsule& c : scene.capsules) c = map.capsule(c);
  for (geometry::Sphere& s : scene.spheres) s = {map.point(s.center), map.length(s.radius)};
  for (geometry::Box& b : scene.boxes) {
    b.X_frame_box.linear() = map.rotation.toRotationMatrix() * b.X_frame_box.linear();
    b.X_frame_box.translation() = map.point(b.X_frame_box.translation());
    b.half_extents = map.length(1.0) * b.half_extents;
  }
  return scene;
}

}  // namespace

geometry::Capsule MovingCapsule::at(double t_s) const {
  geometry::Capsule c;
  c.radius = radius_m;
  if (t_s <= keyframes.front().t_s) {
    c.p0 = keyframes.front().p0;
    c.p1 = keyframes.front().p1;
    return c;
  }
  for (std::size_t i = 1; i < keyframes.size(); ++i) {
    if (t_s < keyframes[i].t_s) {
      const auto& a = keyframes[i - 1];
      const auto& b = keyframes[i];
      const double u = (t_s - a.t_s) / (b.t_s - a.t_s);
      c.p0 = (1 - u) * a.p0 + u * b.p0;
      c.p1 = (1 - u) * a.p1 + u * b.p1;
      return c;
    }
  }
  c.p0 = keyframes.back().p0;
  c.p1 = keyframes.back().p1;
  return c;
}

mppi::Scene Scenario::sceneAt(double t_s) const {
  mppi::Scene s = static_scene;
  // The moving capsules are the person (the episode feeds them to the daemon as human capsules).
  s.first_person_capsule = static_cast<int>(s.capsules.size());
  for (const auto& m : moving_capsules) s.capsules.push_back(m.at(t_s));
  return s;
}

std::vector<std::string> shippedScenarioNames() {
  std::vector<std::string> names;
  const fs::path dir = fs::path(model::dataDir()) / "tools" / "scenarios";
  if (fs::is_directory(dir))
    for (const auto& e : fs::directory_iterator(dir))
      if (e.path().extension() == ".yaml") names.push_back(e.path().stem().string());
  std::sort(names.begin(), names.end(), [](const std::string& a, const std::string& b) {
    const int na = scenarioNumber(a), nb = scenarioNumber(b);
    return na != nb ? na < nb : a < b;
  });
  return names;
}

Scenario loadScenario(const std::string& name_or_path, const model::RobotDescription& robot) {
  return loadScenario(name_or_path, robot, WorkspaceMap{});
}

Scenario loadScenario(const std::string& name_or_path, const model::RobotDescription& robot, const WorkspaceMap& map) {
  const std::string path = resolvePath(name_or_path, map);
  const YamlMap root = YamlMap::loadFile(path);
  root.rejectUnknown({"name", "description", "episode_s", "start_q_rad", "start", "goals", "scene", "moving_capsules",
                      "planner", "expect_infeasible", "include_scenes"});
  Scenario s;
  s.source_path = path;
  s.name = root.text("name", fs::path(path).stem().string());
  s.description = root.text("description", "");
  s.episode_s = root.positive("episode_s", s.episode_s);
  const int n = robot.model.dof();
  if (root.has("start_q_rad")) {
    if (!map.identity()) root.fail("start_q_rad", "a joint-space start cannot be mapped into another robot's workspace (give start)");
    s.start_q_rad = root.vector("start_q_rad", n);
  } else if (root.has("start")) {
    const ScenarioGoal start = readGoal(root.map("start"), map);
    const auto q = solveIk(robot, {start.p_world_tcp, start.R_world_tcp}, robot.ready_pose_rad);
    if (!q) root.fail("start", "no inverse-kinematics solution for this TCP pose");
    s.start_q_rad = *q;
  } else {
    root.fail("start_q_rad", "required (give start_q_rad or start)");
  }
  for (int j = 0; j < n; ++j) {
    const auto& lim = robot.model.joints[j].limits;
    if (s.start_q_rad[j] < lim.q_min_rad || s.start_q_rad[j] > lim.q_max_rad)
      root.fail(("start_q_rad[" + std::to_string(j) + "]").c_str(), "outside the joint limits");
  }
  root.require("goals");
  for (const YamlMap& g : root.maps("goals")) s.goals.push_back(readGoal(g, map));
  if (s.goals.empty()) root.fail("goals", "expected a non-empty list");
  // The scenario's own obstacles first (their indices do not depend on the shared ones), then
  // the included scenes' (the work cell every shipped scenario stands in), all of them
  // through the workspace map.
  s.static_scene = mppi::readStaticScene(root.map("scene"));
  appendObstacles(readIncludedScenes(root, path), s.static_scene);
  s.static_scene = mapScene(std::move(s.static_scene), map);
  for (const YamlMap& c : root.maps("moving_capsules"))
    s.moving_capsules.push_back(readMovingCapsule(c, s.moving_capsules.size(), map));
  s.planner_overrides = root.map("planner");
  s.expect_infeasible = root.boolean("expect_infeasible", s.expect_infeasible);
  return s;
}

}  // namespace cosmik::bench
