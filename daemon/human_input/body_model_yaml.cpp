#include "daemon/human_input/body_model_yaml.hpp"

#include <algorithm>
#include <cmath>
#include <initializer_list>
#include <stdexcept>

namespace cosmik::human_input {
namespace {

[[noreturn]] void fail(const std::string& key, const std::string& reason) {
  throw std::invalid_argument(key + ": " + reason);
}

void onlyKeys(const YAML::Node& n, const std::string& key, std::initializer_list<const char*> allowed) {
  if (!n.IsMap()) fail(key, "expected a map");
  for (const auto& kv : n) {
    const std::string k = kv.first.as<std::string>();
    if (std::none_of(allowed.begin(), allowed.end(), [&](const char* a) { return k == a; }))
      fail(key + "." + k, "unknown key");
  }
}

double number(const YAML::Node& n, const std::string& key) {
  double v = 0.0;
  try {
    v = n.as<double>();
  } catch (const YAML::Exception&) {
    fail(key, "expected a number");
  }
  if (!std::isfinite(v)) fail(key, "must be finite");
  return v;
}

std::string text(const YAML::Node& n, const std::string& key) {
  if (!n.IsScalar()) fail(key, "expected a string");
  return n.as<std::string>();
}

Keypoint keypoint(const YAML::Node& n, const std::string& key) {
  const std::string name = text(n, key);
  const std::optional<Keypoint> k = keypointFromName(name);
  if (!k) fail(key, "unknown keypoint '" + name + "' (COCO-17 names: nose, left_eye, ..., right_ankle)");
  return *k;
}

BodyPart part(const YAML::Node& n, const std::string& key) {
  const std::string name = text(n, key);
  if (const std::optional<BodyPart> p = bodyPartFromName(name)) return *p;
  int id = -1;
  try {
    id = n.as<int>();
  } catch (const YAML::Exception&) {
    fail(key, "unknown body part '" + name + "' (a PART_* name such as forearm_left, or its id)");
  }
  if (!isKnownBodyPart(id)) fail(key, "unknown body part id " + std::to_string(id));
  return static_cast<BodyPart>(id);
}

BodySegment segment(const YAML::Node& n, const std::string& key) {
  onlyKeys(n, key, {"a", "b", "radius_m", "part"});
  for (const char* required : {"a", "b", "radius_m", "part"}) {
    if (!n[required]) fail(key + "." + required, "missing");
  }
  BodySegment s;
  s.a = keypoint(n["a"], key + ".a");
  s.b = keypoint(n["b"], key + ".b");
  s.radius_m = number(n["radius_m"], key + ".radius_m");
  s.part = part(n["part"], key + ".part");
  return s;
}

}  // namespace

BodyModel parseBodyModel(const YAML::Node& section, const std::string& key) {
  BodyModel m = defaultBodyModel();
  if (!section || section.IsNull()) return m;
  onlyKeys(section, key, {"min_confidence", "low_confidence_policy", "speed_bound_m_s", "hold_max_s", "segments"});
  if (const YAML::Node n = section["min_confidence"]) m.min_confidence = number(n, key + ".min_confidence");
  if (const YAML::Node n = section["low_confidence_policy"]) {
    const std::string policy = text(n, key + ".low_confidence_policy");
    if (policy == "drop") {
      m.low_confidence_policy = LowConfidencePolicy::kDrop;
    } else if (policy == "hold_last") {
      m.low_confidence_policy = LowConfidencePolicy::kHoldLast;
    } else {
      fail(key + ".low_confidence_policy", "expected drop or hold_last, got '" + policy + "'");
    }
  }
  if (const YAML::Node n = section["speed_bound_m_s"]) m.speed_bound_m_s = number(n, key + ".speed_bound_m_s");
  if (const YAML::Node n = section["hold_max_s"]) {
    const double hold_max_s = number(n, key + ".hold_max_s");
    if (hold_max_s < 0.0 || hold_max_s > 60.0) fail(key + ".hold_max_s", "must be in [0, 60] s, got " + std::to_string(hold_max_s));
    m.hold_max = std::chrono::microseconds(std::llround(hold_max_s * 1e6));
  }
  if (const YAML::Node n = section["segments"]) {
    if (!n.IsSequence()) fail(key + ".segments", "expected a list of {a, b, radius_m, part}");
    m.segments.clear();
    for (std::size_t i = 0; i < n.size(); ++i) m.segments.push_back(segment(n[i], key + ".segments[" + std::to_string(i) + "]"));
  }
  if (const std::string problem = checkBodyModel(m, key); !problem.empty()) throw std::invalid_argument(problem);
  return m;
}

BodyModel loadBodyModelFile(const std::string& path) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::Exception& e) {
    throw std::invalid_argument(path + ": " + e.what());
  }
  try {
    return parseBodyModel(root["body_model"]);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(path + ": " + e.what());
  }
}

}  // namespace cosmik::human_input
