#include "planner/model/robot_description.hpp"

#include <filesystem>
#include <set>
#include <sstream>
#include <stdexcept>

#include "planner/config/yaml_map.hpp"
#include "planner/model/data_dir.hpp"
#include "planner/model/urdf_loader.hpp"

namespace cosmik::model {
namespace {

using config::YamlMap;

constexpr const char* kDefaultRobotRelative = "planner/robots/panda/panda.yaml";

std::string shownNumber(double x) {
  std::ostringstream os;
  os << x;
  return os.str();
}

int requireFrame(const RobotModel& model, const YamlMap& m, const char* key) {
  const std::string link = m.text(key);
  const std::optional<int> frame = model.findFrame(link);
  if (!frame)
    m.fail(key, "link '" + link + "' is not on the chain " + model.frames.front().name + " -> " + model.frames.back().name);
  return *frame;
}

RobotDescription readRobotDescription(const YamlMap& root, const std::string& yaml_path) {
  root.rejectUnknown({"urdf", "base_link", "tip_link", "tcp_frame", "acceleration_limits_rad_s2", "capsules",
                      "self_collision_pairs"});
  namespace fs = std::filesystem;
  fs::path urdf_path = root.text("urdf");
  if (urdf_path.is_relative()) urdf_path = fs::path(yaml_path).parent_path() / urdf_path;
  const std::string base_link = root.text("base_link");
  const std::string tip_link = root.text("tip_link");

  RobotDescription desc;
  desc.model = loadUrdf(urdf_path.string(), base_link, tip_link);
  desc.urdf_path = urdf_path.string();
  RobotModel& model = desc.model;
  desc.tcp_frame = requireFrame(model, root, "tcp_frame");

  {
    const char* key = "acceleration_limits_rad_s2";
    root.require(key);
    const std::vector<double> acc = root.numbers(key, {});
    if (static_cast<int>(acc.size()) != model.dof())
      root.fail(key, "expected " + std::to_string(model.dof()) + " entries (one per joint), got " + std::to_string(acc.size()));
    for (std::size_t i = 0; i < acc.size(); ++i) {
      const std::string entry = std::string(key) + "[" + std::to_string(i) + "]";
      if (!(acc[i] > 0.0)) root.fail(entry.c_str(), "must be > 0, got " + shownNumber(acc[i]));
      model.joints[i].limits.a_max_rad_s2 = acc[i];
    }
  }

  root.require("capsules");
  for (const YamlMap& c : root.maps("capsules")) {
    c.rejectUnknown({"name", "link", "p0", "p1", "radius"});
    LinkCapsule capsule;
    capsule.name = c.text("name");
    for (const LinkCapsule& other : desc.capsules)
      if (other.name == capsule.name) c.fail("name", "duplicate name '" + capsule.name + "'");
    const Frame& frame = model.frames[static_cast<std::size_t>(requireFrame(model, c, "link"))];
    capsule.body = frame.body;
    capsule.capsule_body.p0 = frame.X_body_frame * c.vec3("p0");
    capsule.capsule_body.p1 = frame.X_body_frame * c.vec3("p1");
    capsule.capsule_body.radius = c.positive("radius");
    desc.capsules.push_back(capsule);
  }

  const char* pairs_key = "self_collision_pairs";
  root.require(pairs_key);
  const std::vector<std::vector<std::string>> pairs = root.textRows(pairs_key);
  std::set<std::pair<int, int>> seen;
  for (std::size_t i = 0; i < pairs.size(); ++i) {
    const std::string key = std::string(pairs_key) + "[" + std::to_string(i) + "]";
    if (pairs[i].size() != 2) root.fail(key.c_str(), "expected [capsule name, capsule name]");
    const auto capsuleIndex = [&](std::size_t side) {
      for (std::size_t c = 0; c < desc.capsules.size(); ++c)
        if (desc.capsules[c].name == pairs[i][side]) return static_cast<int>(c);
      root.fail((key + "[" + std::to_string(side) + "]").c_str(), "unknown capsule '" + pairs[i][side] + "'");
    };
    int a = capsuleIndex(0);
    int b = capsuleIndex(1);
    if (desc.capsules[a].body == desc.capsules[b].body)
      root.fail(key.c_str(), "capsules '" + desc.capsules[a].name + "' and '" + desc.capsules[b].name +
                                 "' are on the same rigid body and can never move relative to each other");
    if (a > b) std::swap(a, b);
    if (!seen.insert({a, b}).second) root.fail(key.c_str(), "duplicate pair");
    desc.self_pairs.emplace_back(a, b);
  }
  return desc;
}

}  // namespace

RobotDescription loadRobotDescription(const std::string& yaml_path) {
  // The config reader's errors become the model's own error type.
  try {
    return readRobotDescription(YamlMap::loadFile(yaml_path), yaml_path);
  } catch (const std::invalid_argument& e) {
    throw ModelError(e.what());
  }
}

std::string defaultRobotYaml() {
  const std::string path = dataPath(kDefaultRobotRelative);
  if (!std::filesystem::exists(path)) throw ModelError(dataDir() + ": no " + kDefaultRobotRelative + " there");
  return path;
}

void placeCapsules(const RobotDescription& robot, const std::vector<Eigen::Isometry3d>& X_world_body,
                   std::vector<geometry::Capsule>& capsules_world) {
  if (capsules_world.size() != robot.capsules.size()) capsules_world.resize(robot.capsules.size());
  for (std::size_t i = 0; i < robot.capsules.size(); ++i) {
    const LinkCapsule& c = robot.capsules[i];
    const Eigen::Isometry3d& X = X_world_body[static_cast<std::size_t>(c.body)];
    capsules_world[i] = {X * c.capsule_body.p0, X * c.capsule_body.p1, c.capsule_body.radius};
  }
}

}  // namespace cosmik::model
