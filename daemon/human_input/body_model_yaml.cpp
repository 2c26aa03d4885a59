#include "daemon/human_input/body_model_yaml.hpp"

#include <charconv>
#include <cmath>
#include <stdexcept>

namespace cosmik::human_input {
namespace {

using config::YamlMap;

Keypoint keypoint(const YamlMap& m, const char* key) {
  const std::string name = m.text(key);
  const std::optional<Keypoint> k = keypointFromName(name);
  if (!k) m.fail(key, "unknown keypoint '" + name + "' (COCO-17 names: nose, left_eye, ..., right_ankle)");
  return *k;
}

BodyPart part(const YamlMap& m, const char* key) {
  const std::string name = m.text(key);
  if (const std::optional<BodyPart> p = bodyPartFromName(name)) return *p;
  int id = -1;
  const auto [end, error] = std::from_chars(name.data(), name.data() + name.size(), id);
  if (error != std::errc() || end != name.data() + name.size())
    m.fail(key, "unknown body part '" + name + "' (a PART_* name such as forearm_left, or its id)");
  if (!isKnownBodyPart(id)) m.fail(key, "unknown body part id " + std::to_string(id));
  return static_cast<BodyPart>(id);
}

BodySegment segment(const YamlMap& m) {
  m.rejectUnknown({"a", "b", "radius_m", "part"});
  BodySegment s;
  s.a = keypoint(m, "a");
  s.b = keypoint(m, "b");
  s.radius_m = m.number("radius_m");
  s.part = part(m, "part");
  return s;
}

}  // namespace

BodyModel parseBodyModel(const YamlMap& section) {
  section.rejectUnknown({"min_confidence", "low_confidence_policy", "speed_bound_m_s", "hold_max_s", "segments"});
  BodyModel m = defaultBodyModel();
  m.min_confidence = section.number("min_confidence", m.min_confidence);
  const bool drops = m.low_confidence_policy == LowConfidencePolicy::kDrop;
  const std::string policy = section.choice("low_confidence_policy", drops ? "drop" : "hold_last", {"drop", "hold_last"});
  m.low_confidence_policy = policy == "drop" ? LowConfidencePolicy::kDrop : LowConfidencePolicy::kHoldLast;
  m.speed_bound_m_s = section.number("speed_bound_m_s", m.speed_bound_m_s);
  if (section.has("hold_max_s")) {
    const double hold_max_s = section.number("hold_max_s");
    if (hold_max_s < 0.0 || hold_max_s > 60.0)
      section.fail("hold_max_s", "must be in [0, 60] s, got " + std::to_string(hold_max_s));
    m.hold_max = std::chrono::microseconds(std::llround(hold_max_s * 1e6));
  }
  if (section.has("segments")) {
    m.segments.clear();
    for (const YamlMap& s : section.maps("segments")) m.segments.push_back(segment(s));
  }
  if (const std::string problem = checkBodyModel(m, section.path()); !problem.empty()) throw std::invalid_argument(problem);
  return m;
}

BodyModel loadBodyModelFile(const std::string& path) { return parseBodyModel(YamlMap::loadFile(path).map("body_model")); }

}  // namespace cosmik::human_input
