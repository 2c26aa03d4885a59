#include "planner/model/robot_description.hpp"

#include <cmath>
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

/// A required list of exactly `dof` numbers (one per joint).
std::vector<double> dofNumbers(const YamlMap& m, const char* key, int dof) {
  m.require(key);
  const std::vector<double> v = m.numbers(key, {});
  if (static_cast<int>(v.size()) != dof)
    m.fail(key, "expected " + std::to_string(dof) + " entries (one per joint), got " + std::to_string(v.size()));
  return v;
}

int requireFrame(const RobotModel& model, const YamlMap& m, const char* key) {
  const std::string link = m.text(key);
  const std::optional<int> frame = model.findFrame(link);
  if (!frame)
    m.fail(key, "link '" + link + "' is not on the chain " + model.frames.front().name + " -> " + model.frames.back().name);
  return *frame;
}

RobotDescription readRobotDescription(const YamlMap& root, const std::string& yaml_path) {
  root.rejectUnknown({"urdf", "base_link", "tip_link", "tcp_frame", "acceleration_limits_rad_s2",
                      "velocity_limits_rad_s", "ready_pose_rad", "follower_gains", "capsules", "self_collision_pairs",
                      "self_collision_margin_m", "collision_hulls"});
  namespace fs = std::filesystem;
  const auto besideYaml = [&](const std::string& file) {
    fs::path path = file;
    if (path.is_relative()) path = fs::path(yaml_path).parent_path() / path;
    return path;
  };
  const fs::path urdf_path = besideYaml(root.text("urdf"));
  const std::string base_link = root.text("base_link");
  const std::string tip_link = root.text("tip_link");

  RobotDescription desc;
  desc.model = loadUrdf(urdf_path.string(), base_link, tip_link);
  desc.urdf_path = urdf_path.string();
  RobotModel& model = desc.model;
  desc.tcp_frame = requireFrame(model, root, "tcp_frame");

  {
    const char* key = "acceleration_limits_rad_s2";
    const std::vector<double> acc = dofNumbers(root, key, model.dof());
    for (std::size_t i = 0; i < acc.size(); ++i) {
      const std::string entry = std::string(key) + "[" + std::to_string(i) + "]";
      if (!(acc[i] > 0.0)) root.fail(entry.c_str(), "must be > 0, got " + shownNumber(acc[i]));
      model.joints[i].limits.a_max_rad_s2 = acc[i];
    }
  }
  if (root.has("velocity_limits_rad_s")) {
    const std::vector<double> v = dofNumbers(root, "velocity_limits_rad_s", model.dof());
    for (std::size_t i = 0; i < v.size(); ++i) {
      const std::string entry = "velocity_limits_rad_s[" + std::to_string(i) + "]";
      const double urdf_v = model.joints[i].limits.v_max_rad_s;
      if (!(v[i] > 0.0)) root.fail(entry.c_str(), "must be > 0, got " + shownNumber(v[i]));
      if (v[i] > urdf_v)
        root.fail(entry.c_str(), shownNumber(v[i]) + " rad/s is above the URDF's velocity limit of joint '" +
                                     model.joints[i].name + "' (" + shownNumber(urdf_v) + " rad/s)");
      model.joints[i].limits.v_max_rad_s = v[i];
    }
  }
  {
    const std::vector<double> q = dofNumbers(root, "ready_pose_rad", model.dof());
    desc.ready_pose_rad = Eigen::Map<const Eigen::VectorXd>(q.data(), static_cast<Eigen::Index>(q.size()));
    for (std::size_t i = 0; i < q.size(); ++i) {
      const JointLimits& l = model.joints[i].limits;
      if (!(q[i] >= l.q_min_rad && q[i] <= l.q_max_rad))
        root.fail(("ready_pose_rad[" + std::to_string(i) + "]").c_str(),
                  shownNumber(q[i]) + " rad is outside the limits of joint '" + model.joints[i].name + "' [" +
                      shownNumber(l.q_min_rad) + ", " + shownNumber(l.q_max_rad) + "]");
    }
  }
  {
    root.require("follower_gains");
    const YamlMap gains = root.map("follower_gains");
    gains.rejectUnknown({"kp_Nm_rad", "kd_Nms_rad"});
    const auto gainList = [&](const char* key) {
      const std::vector<double> g = dofNumbers(gains, key, model.dof());
      for (std::size_t i = 0; i < g.size(); ++i)
        if (!(g[i] >= 0.0 && std::isfinite(g[i])))
          gains.fail((std::string(key) + "[" + std::to_string(i) + "]").c_str(), "must be finite and >= 0, got " + shownNumber(g[i]));
      return g;
    };
    desc.follower_gains.kp_Nm_rad = gainList("kp_Nm_rad");
    desc.follower_gains.kd_Nms_rad = gainList("kd_Nms_rad");
  }
  if (root.has("collision_hulls")) desc.collision_hulls_path = besideYaml(root.text("collision_hulls")).string();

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
  if (root.has("self_collision_margin_m"))
    desc.self_collision_margin_m = root.positive("self_collision_margin_m", 0.0, /*allow_zero=*/true);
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

std::string robotYaml(const std::string& name_or_path) {
  if (std::filesystem::is_regular_file(name_or_path)) return name_or_path;
  const bool plain_name = !name_or_path.empty() && name_or_path.find('/') == std::string::npos &&
                          name_or_path.find('.') == std::string::npos;
  if (plain_name) {
    const std::string relative = "planner/robots/" + name_or_path + "/" + name_or_path + ".yaml";
    const std::string path = dataPath(relative);
    if (std::filesystem::is_regular_file(path)) return path;
    throw ModelError("robot '" + name_or_path + "': neither a file nor a shipped robot (no " + relative + " under " +
                     dataDir() + ")");
  }
  throw ModelError("robot '" + name_or_path + "': no such file");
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
