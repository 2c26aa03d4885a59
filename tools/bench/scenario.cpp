#include "tools/bench/scenario.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <sstream>
#include <stdexcept>

#include "planner/model/data_dir.hpp"
#include "tools/bench/inverse_kinematics.hpp"

namespace cosmik::bench {
namespace {

namespace fs = std::filesystem;

/// Reads YAML with errors that name the file and key.
class Reader {
 public:
  explicit Reader(std::string file) : file_(std::move(file)) {}

  [[noreturn]] void fail(const std::string& key, const std::string& reason) const {
    throw std::invalid_argument(file_ + ": " + key + ": " + reason);
  }

  YAML::Node require(const YAML::Node& parent, const std::string& field, const std::string& key) const {
    const YAML::Node n = parent[field];
    if (!n) fail(key, "missing");
    return n;
  }

  double number(const YAML::Node& n, const std::string& key) const {
    double v = 0.0;
    try {
      v = n.as<double>();
    } catch (const YAML::Exception&) {
      fail(key, "expected a number");
    }
    if (!std::isfinite(v)) fail(key, "must be finite");
    return v;
  }

  bool boolean(const YAML::Node& n, const std::string& key) const {
    try {
      return n.as<bool>();
    } catch (const YAML::Exception&) {
      fail(key, "expected true or false");
    }
  }

  double positive(const YAML::Node& n, const std::string& key) const {
    const double v = number(n, key);
    if (v <= 0.0) fail(key, "must be > 0, got " + std::to_string(v));
    return v;
  }

  Eigen::VectorXd vector(const YAML::Node& n, const std::string& key, int size) const {
    if (!n.IsSequence() || static_cast<int>(n.size()) != size)
      fail(key, "expected a list of " + std::to_string(size) + " numbers");
    Eigen::VectorXd v(size);
    for (int i = 0; i < size; ++i) v[i] = number(n[i], key + "[" + std::to_string(i) + "]");
    return v;
  }

  Eigen::Vector3d vec3(const YAML::Node& n, const std::string& key) const { return vector(n, key, 3); }

  Eigen::Quaterniond quatWxyz(const YAML::Node& n, const std::string& key) const {
    const Eigen::VectorXd v = vector(n, key, 4);
    const double norm = v.norm();
    if (norm < 1e-6) fail(key, "quaternion must not be zero");
    if (!std::isfinite(norm)) fail(key, "quaternion too large to normalise");  // would become zero
    return Eigen::Quaterniond(v[0], v[1], v[2], v[3]).normalized();
  }

  void onlyKeys(const YAML::Node& n, const std::string& key, std::initializer_list<const char*> allowed) const {
    if (!n.IsMap()) fail(key, "expected a map");
    for (const auto& kv : n) {
      const std::string k = kv.first.as<std::string>();
      if (std::none_of(allowed.begin(), allowed.end(), [&](const char* a) { return k == a; }))
        fail(key.empty() ? k : key + "." + k, "unknown key");
    }
  }

 private:
  std::string file_;
};

ScenarioGoal readGoal(const Reader& rd, const YAML::Node& n, const std::string& key) {
  rd.onlyKeys(n, key, {"position_m", "orientation_wxyz", "tolerance_m", "tolerance_rad"});
  ScenarioGoal g;
  g.p_world_tcp = rd.vec3(rd.require(n, "position_m", key + ".position_m"), key + ".position_m");
  if (n["orientation_wxyz"]) g.R_world_tcp = rd.quatWxyz(n["orientation_wxyz"], key + ".orientation_wxyz");
  if (n["tolerance_m"]) g.tolerance_m = rd.positive(n["tolerance_m"], key + ".tolerance_m");
  if (n["tolerance_rad"]) g.tolerance_rad = rd.positive(n["tolerance_rad"], key + ".tolerance_rad");
  return g;
}

void readObstacle(const Reader& rd, const YAML::Node& n, const std::string& key, Scenario& s) {
  rd.onlyKeys(n, key, {"capsule", "sphere", "box"});
  if (n.size() != 1) rd.fail(key, "expected exactly one of capsule, sphere, box");
  if (const YAML::Node c = n["capsule"]) {
    const std::string k = key + ".capsule";
    rd.onlyKeys(c, k, {"name", "p0_m", "p1_m", "radius_m", "keyframes", "predictable"});
    const double r = rd.positive(rd.require(c, "radius_m", k + ".radius_m"), k + ".radius_m");
    if (const YAML::Node kfs = c["keyframes"]) {
      if (!kfs.IsSequence() || kfs.size() < 1) rd.fail(k + ".keyframes", "expected a non-empty list");
      MovingCapsule m;
      m.name = c["name"] ? c["name"].as<std::string>() : k;
      m.radius_m = r;
      if (const YAML::Node pr = c["predictable"]) m.predictable = rd.boolean(pr, k + ".predictable");
      for (std::size_t i = 0; i < kfs.size(); ++i) {
        const std::string kk = k + ".keyframes[" + std::to_string(i) + "]";
        rd.onlyKeys(kfs[i], kk, {"t_s", "p0_m", "p1_m"});
        MovingCapsule::Keyframe f;
        f.t_s = rd.number(rd.require(kfs[i], "t_s", kk + ".t_s"), kk + ".t_s");
        f.p0 = rd.vec3(rd.require(kfs[i], "p0_m", kk + ".p0_m"), kk + ".p0_m");
        f.p1 = rd.vec3(rd.require(kfs[i], "p1_m", kk + ".p1_m"), kk + ".p1_m");
        if (!m.keyframes.empty() && f.t_s <= m.keyframes.back().t_s) rd.fail(kk + ".t_s", "must increase");
        m.keyframes.push_back(f);
      }
      s.moving_capsules.push_back(std::move(m));
    } else {
      if (c["predictable"]) rd.fail(k + ".predictable", "only a capsule with keyframes moves");
      geometry::Capsule cap;
      cap.p0 = rd.vec3(rd.require(c, "p0_m", k + ".p0_m"), k + ".p0_m");
      cap.p1 = rd.vec3(rd.require(c, "p1_m", k + ".p1_m"), k + ".p1_m");
      cap.radius = r;
      s.static_scene.capsules.push_back(cap);
    }
  } else if (const YAML::Node sp = n["sphere"]) {
    const std::string k = key + ".sphere";
    rd.onlyKeys(sp, k, {"name", "center_m", "radius_m"});
    geometry::Sphere sph;
    sph.center = rd.vec3(rd.require(sp, "center_m", k + ".center_m"), k + ".center_m");
    sph.radius = rd.positive(rd.require(sp, "radius_m", k + ".radius_m"), k + ".radius_m");
    s.static_scene.spheres.push_back(sph);
  } else if (const YAML::Node b = n["box"]) {
    const std::string k = key + ".box";
    rd.onlyKeys(b, k, {"name", "center_m", "half_extents_m", "rpy_rad"});
    geometry::Box box;
    const Eigen::Vector3d c = rd.vec3(rd.require(b, "center_m", k + ".center_m"), k + ".center_m");
    box.half_extents = rd.vec3(rd.require(b, "half_extents_m", k + ".half_extents_m"), k + ".half_extents_m");
    if ((box.half_extents.array() <= 0.0).any()) rd.fail(k + ".half_extents_m", "must all be > 0");
    Eigen::Vector3d rpy = Eigen::Vector3d::Zero();
    if (b["rpy_rad"]) rpy = rd.vec3(b["rpy_rad"], k + ".rpy_rad");
    box.X_frame_box = Eigen::Isometry3d::Identity();
    box.X_frame_box.translation() = c;
    box.X_frame_box.linear() = (Eigen::AngleAxisd(rpy.z(), Eigen::Vector3d::UnitZ()) *
                                Eigen::AngleAxisd(rpy.y(), Eigen::Vector3d::UnitY()) *
                                Eigen::AngleAxisd(rpy.x(), Eigen::Vector3d::UnitX()))
                                   .toRotationMatrix();
    s.static_scene.boxes.push_back(box);
  }
}

std::string resolvePath(const std::string& name_or_path) {
  if (fs::exists(name_or_path) && fs::is_regular_file(name_or_path)) return name_or_path;
  const fs::path shipped = fs::path(model::dataDir()) / "tools" / "scenarios" / (name_or_path + ".yaml");
  if (fs::exists(shipped)) return shipped.string();
  std::ostringstream os;
  os << "scenario '" << name_or_path << "': no such file, and not a shipped scenario (known:";
  for (const auto& n : shippedScenarioNames()) os << ' ' << n;
  os << ")";
  throw std::invalid_argument(os.str());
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
  for (const auto& m : moving_capsules) s.capsules.push_back(m.at(t_s));
  return s;
}

std::vector<std::string> shippedScenarioNames() {
  std::vector<std::string> names;
  const fs::path dir = fs::path(model::dataDir()) / "tools" / "scenarios";
  if (fs::is_directory(dir))
    for (const auto& e : fs::directory_iterator(dir))
      if (e.path().extension() == ".yaml") names.push_back(e.path().stem().string());
  std::sort(names.begin(), names.end());
  return names;
}

Scenario loadScenario(const std::string& name_or_path, const model::RobotDescription& robot) {
  const std::string path = resolvePath(name_or_path);
  const Reader rd(path);
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::Exception& e) {
    throw std::invalid_argument(path + ": YAML parse error: " + e.what());
  }
  rd.onlyKeys(root, "", {"name", "description", "episode_s", "start_q_rad", "start", "goals", "obstacles",
                         "planner", "expect_infeasible"});
  Scenario s;
  s.source_path = path;
  s.name = root["name"] ? root["name"].as<std::string>() : fs::path(path).stem().string();
  s.description = root["description"] ? root["description"].as<std::string>() : "";
  if (root["episode_s"]) s.episode_s = rd.positive(root["episode_s"], "episode_s");
  const int n = robot.model.dof();
  if (root["start_q_rad"]) {
    s.start_q_rad = rd.vector(root["start_q_rad"], "start_q_rad", n);
  } else if (root["start"]) {
    const ScenarioGoal start = readGoal(rd, root["start"], "start");
    const auto q = solveIk(robot, {start.p_world_tcp, start.R_world_tcp}, pandaReadyPose());
    if (!q) rd.fail("start", "no inverse-kinematics solution for this TCP pose");
    s.start_q_rad = *q;
  } else {
    rd.fail("start_q_rad", "missing (give start_q_rad or start)");
  }
  for (int j = 0; j < n; ++j) {
    const auto& lim = robot.model.joints[j].limits;
    if (s.start_q_rad[j] < lim.q_min_rad || s.start_q_rad[j] > lim.q_max_rad)
      rd.fail("start_q_rad[" + std::to_string(j) + "]", "outside the joint limits");
  }
  const YAML::Node goals = rd.require(root, "goals", "goals");
  if (!goals.IsSequence() || goals.size() == 0) rd.fail("goals", "expected a non-empty list");
  for (std::size_t i = 0; i < goals.size(); ++i) s.goals.push_back(readGoal(rd, goals[i], "goals[" + std::to_string(i) + "]"));
  if (const YAML::Node obs = root["obstacles"]) {
    if (!obs.IsSequence()) rd.fail("obstacles", "expected a list");
    for (std::size_t i = 0; i < obs.size(); ++i) readObstacle(rd, obs[i], "obstacles[" + std::to_string(i) + "]", s);
  }
  s.planner_overrides = root["planner"];
  if (root["expect_infeasible"]) s.expect_infeasible = root["expect_infeasible"].as<bool>();
  return s;
}

}  // namespace cosmik::bench
