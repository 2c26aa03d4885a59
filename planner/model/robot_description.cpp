#include "planner/model/robot_description.hpp"

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <set>
#include <sstream>

#include <yaml-cpp/yaml.h>

#include "planner/model/data_dir.hpp"
#include "planner/model/urdf_loader.hpp"

namespace cosmik::model {
namespace {

constexpr const char* kDefaultRobotRelative = "planner/robots/panda/panda.yaml";

class YamlReader {
 public:
  explicit YamlReader(std::string path) : path_(std::move(path)) {}

  [[noreturn]] void fail(const std::string& key, const std::string& reason) const {
    throw ModelError(path_ + ": " + key + ": " + reason);
  }

  YAML::Node require(const YAML::Node& parent, const std::string& field,
                     const std::string& key) const {
    if (!parent.IsMap()) fail(key, "expected a mapping");
    YAML::Node node = parent[field];
    if (!node.IsDefined() || node.IsNull()) fail(key, "missing");
    return node;
  }

  std::string string(const YAML::Node& node, const std::string& key) const {
    if (!node.IsScalar()) fail(key, "expected a string");
    const std::string s = node.as<std::string>();
    if (s.empty()) fail(key, "must not be empty");
    return s;
  }

  double number(const YAML::Node& node, const std::string& key) const {
    if (!node.IsScalar()) fail(key, "expected a number");
    double x = 0.0;
    try {
      x = node.as<double>();
    } catch (const YAML::Exception&) {
      fail(key, "expected a number, got '" + node.Scalar() + "'");
    }
    if (!std::isfinite(x)) fail(key, "must be finite, got " + node.Scalar());
    return x;
  }

  double positive(const YAML::Node& node, const std::string& key) const {
    const double x = number(node, key);
    if (!(x > 0.0)) {
      std::ostringstream os;
      os << "must be > 0, got " << x;
      fail(key, os.str());
    }
    return x;
  }

  Eigen::Vector3d vector3(const YAML::Node& node, const std::string& key) const {
    if (!node.IsSequence() || node.size() != 3)
      fail(key, "expected a list of 3 numbers [x, y, z]");
    Eigen::Vector3d v;
    for (std::size_t i = 0; i < 3; ++i)
      v[static_cast<Eigen::Index>(i)] = number(node[i], key + "[" + std::to_string(i) + "]");
    return v;
  }

  YAML::Node sequence(const YAML::Node& node, const std::string& key) const {
    if (!node.IsSequence()) fail(key, "expected a list");
    return node;
  }

  [[nodiscard]] const std::string& path() const { return path_; }

 private:
  std::string path_;
};

int requireFrame(const RobotModel& model, const std::string& link, const YamlReader& in,
                 const std::string& key) {
  const std::optional<int> frame = model.findFrame(link);
  if (!frame)
    in.fail(key, "link '" + link + "' is not on the chain " + model.frames.front().name + " -> " +
                     model.frames.back().name);
  return *frame;
}

}  // namespace

RobotDescription loadRobotDescription(const std::string& yaml_path) {
  const YamlReader in(yaml_path);
  YAML::Node root;
  try {
    root = YAML::LoadFile(yaml_path);
  } catch (const YAML::BadFile&) {
    in.fail("file", "cannot open (missing or unreadable)");
  } catch (const YAML::ParserException& e) {
    in.fail("file", std::string("YAML parse error: ") + e.what());
  }
  if (!root.IsMap()) in.fail("file", "top level must be a mapping");

  namespace fs = std::filesystem;
  fs::path urdf_path = in.string(in.require(root, "urdf", "urdf"), "urdf");
  if (urdf_path.is_relative()) urdf_path = fs::path(yaml_path).parent_path() / urdf_path;
  const std::string base_link = in.string(in.require(root, "base_link", "base_link"), "base_link");
  const std::string tip_link = in.string(in.require(root, "tip_link", "tip_link"), "tip_link");

  RobotDescription desc;
  desc.model = loadUrdf(urdf_path.string(), base_link, tip_link);
  desc.urdf_path = urdf_path.string();
  RobotModel& model = desc.model;

  const std::string tcp = in.string(in.require(root, "tcp_frame", "tcp_frame"), "tcp_frame");
  desc.tcp_frame = requireFrame(model, tcp, in, "tcp_frame");

  {
    const std::string key = "acceleration_limits_rad_s2";
    const YAML::Node acc = in.sequence(in.require(root, key, key), key);
    if (static_cast<int>(acc.size()) != model.dof())
      in.fail(key, "expected " + std::to_string(model.dof()) + " entries (one per joint), got " +
                       std::to_string(acc.size()));
    for (std::size_t i = 0; i < acc.size(); ++i)
      model.joints[i].limits.a_max_rad_s2 =
          in.positive(acc[i], key + "[" + std::to_string(i) + "]");
  }

  const YAML::Node capsules = in.sequence(in.require(root, "capsules", "capsules"), "capsules");
  for (std::size_t i = 0; i < capsules.size(); ++i) {
    const std::string key = "capsules[" + std::to_string(i) + "]";
    const YAML::Node c = capsules[i];
    LinkCapsule capsule;
    capsule.name = in.string(in.require(c, "name", key + ".name"), key + ".name");
    for (const LinkCapsule& other : desc.capsules)
      if (other.name == capsule.name) in.fail(key + ".name", "duplicate name '" + capsule.name + "'");
    const std::string link = in.string(in.require(c, "link", key + ".link"), key + ".link");
    const Frame& frame = model.frames[static_cast<std::size_t>(
        requireFrame(model, link, in, key + ".link"))];
    capsule.body = frame.body;
    capsule.capsule_body.p0 = frame.X_body_frame * in.vector3(in.require(c, "p0", key + ".p0"), key + ".p0");
    capsule.capsule_body.p1 = frame.X_body_frame * in.vector3(in.require(c, "p1", key + ".p1"), key + ".p1");
    capsule.capsule_body.radius = in.positive(in.require(c, "radius", key + ".radius"), key + ".radius");
    desc.capsules.push_back(capsule);
  }

  auto capsuleIndex = [&](const std::string& name, const std::string& key) {
    for (std::size_t i = 0; i < desc.capsules.size(); ++i)
      if (desc.capsules[i].name == name) return static_cast<int>(i);
    in.fail(key, "unknown capsule '" + name + "'");
  };
  const YAML::Node pairs =
      in.sequence(in.require(root, "self_collision_pairs", "self_collision_pairs"),
                  "self_collision_pairs");
  std::set<std::pair<int, int>> seen;
  for (std::size_t i = 0; i < pairs.size(); ++i) {
    const std::string key = "self_collision_pairs[" + std::to_string(i) + "]";
    const YAML::Node p = pairs[i];
    if (!p.IsSequence() || p.size() != 2) in.fail(key, "expected [capsule name, capsule name]");
    int a = capsuleIndex(in.string(p[0], key + "[0]"), key + "[0]");
    int b = capsuleIndex(in.string(p[1], key + "[1]"), key + "[1]");
    if (desc.capsules[a].body == desc.capsules[b].body)
      in.fail(key, "capsules '" + desc.capsules[a].name + "' and '" + desc.capsules[b].name +
                       "' are on the same rigid body and can never move relative to each other");
    if (a > b) std::swap(a, b);
    if (!seen.insert({a, b}).second) in.fail(key, "duplicate pair");
    desc.self_pairs.emplace_back(a, b);
  }
  return desc;
}

std::string defaultRobotYaml() {
  const std::string path = dataPath(kDefaultRobotRelative);
  if (!std::filesystem::exists(path)) throw ModelError(dataDir() + ": no " + kDefaultRobotRelative + " there");
  return path;
}

}  // namespace cosmik::model
