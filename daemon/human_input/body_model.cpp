#include "daemon/human_input/body_model.hpp"

#include <cmath>

#include "cosmik/human_capsules_t.hpp"

namespace cosmik::human_input {

BodyModel defaultBodyModel() {
  using K = Keypoint;
  using M = human_capsules_t;
  BodyModel m;
  // Radii err on the large side for an adult in clothes: the planner keeps its own margin on top,
  // but a radius that is too small is a collision the planner cannot see.
  m.segments = {
      // Sphere on the nose: the nose tip is ~0.22 m from the back of a large skull.
      {K::kNose, K::kNose, 0.22, M::PART_HEAD},
      // Chest half-depth ~0.12 m plus clothing; the shoulder keypoints sit at the joint centres.
      {K::kLeftShoulder, K::kRightShoulder, 0.14, M::PART_TORSO},
      {K::kLeftShoulder, K::kLeftHip, 0.15, M::PART_TORSO},
      {K::kRightShoulder, K::kRightHip, 0.15, M::PART_TORSO},
      // Abdomen / pelvis half-depth up to ~0.15 m.
      {K::kLeftHip, K::kRightHip, 0.15, M::PART_PELVIS},
      // Upper-arm circumference up to ~0.38 m (radius 0.06) plus a sleeve.
      {K::kLeftShoulder, K::kLeftElbow, 0.07, M::PART_UPPER_ARM_LEFT},
      {K::kRightShoulder, K::kRightElbow, 0.07, M::PART_UPPER_ARM_RIGHT},
      // Forearm circumference up to ~0.31 m (radius 0.05) plus a sleeve.
      {K::kLeftElbow, K::kLeftWrist, 0.06, M::PART_FOREARM_LEFT},
      {K::kRightElbow, K::kRightWrist, 0.06, M::PART_FOREARM_RIGHT},
      // Sphere on the wrist: a large hand is ~0.20 m from wrist to middle fingertip, so the hand is
      // inside whichever way it points.
      {K::kLeftWrist, K::kLeftWrist, 0.20, M::PART_HAND_LEFT},
      {K::kRightWrist, K::kRightWrist, 0.20, M::PART_HAND_RIGHT},
      // Thigh circumference up to ~0.63 m (radius 0.10).
      {K::kLeftHip, K::kLeftKnee, 0.10, M::PART_THIGH_LEFT},
      {K::kRightHip, K::kRightKnee, 0.10, M::PART_THIGH_RIGHT},
      // Calf circumference up to ~0.42 m (radius 0.07).
      {K::kLeftKnee, K::kLeftAnkle, 0.07, M::PART_SHIN_LEFT},
      {K::kRightKnee, K::kRightAnkle, 0.07, M::PART_SHIN_RIGHT},
  };
  return m;
}

std::string checkBodyModel(const BodyModel& model, const std::string& key_prefix) {
  const auto key = [&](const std::string& k) { return key_prefix + "." + k + ": "; };
  if (!(model.min_confidence >= 0.0 && model.min_confidence <= 1.0))
    return key("min_confidence") + "must be in [0, 1], got " + std::to_string(model.min_confidence);
  if (!(std::isfinite(model.speed_bound_m_s) && model.speed_bound_m_s >= 0.0))
    return key("speed_bound_m_s") + "must be finite and >= 0, got " + std::to_string(model.speed_bound_m_s);
  if (model.hold_max.count() < 0) return key("hold_max_s") + "must be >= 0";
  if (model.segments.empty()) return key("segments") + "must not be empty";
  if (model.segments.size() > static_cast<std::size_t>(human_capsules_t::MAX_CAPSULES))
    return key("segments") + "more than human_capsules_t::MAX_CAPSULES (" +
           std::to_string(+human_capsules_t::MAX_CAPSULES) + ") segments";
  for (std::size_t i = 0; i < model.segments.size(); ++i) {
    const BodySegment& s = model.segments[i];
    const std::string seg = "segments[" + std::to_string(i) + "].";
    if (!(std::isfinite(s.radius_m) && s.radius_m > 0.0))
      return key(seg + "radius_m") + "must be > 0, got " + std::to_string(s.radius_m);
    if (s.radius_m > 1.0) return key(seg + "radius_m") + "must be <= 1 m (a body part), got " + std::to_string(s.radius_m);
    if (!isKnownBodyPart(s.part)) return key(seg + "part") + "unknown body part id " + std::to_string(+s.part);
  }
  return "";
}

std::string_view policyName(LowConfidencePolicy policy) {
  return policy == LowConfidencePolicy::kDrop ? "drop" : "hold_last";
}

}  // namespace cosmik::human_input
