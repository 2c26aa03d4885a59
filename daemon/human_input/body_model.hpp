#pragma once
// The body model: which keypoint pairs become capsules of what radius, and what happens to a
// segment whose keypoints are not confidently detected.
#include <chrono>
#include <string>
#include <vector>

#include "daemon/human_input/body_part.hpp"
#include "daemon/human_input/keypoint_names.hpp"

namespace cosmik::human_input {

/// Capsule from keypoint a to keypoint b; a == b is a sphere around that keypoint.
struct BodySegment {
  Keypoint a = Keypoint::kNose;
  Keypoint b = Keypoint::kNose;
  double radius_m = 0.0;  ///< > 0. Unit: [m]
  BodyPart part = 0;      ///< human_capsules_t PART_*
};

/// What a segment whose keypoints fall below min_confidence becomes.
enum class LowConfidencePolicy {
  kDrop,      ///< no capsule this frame
  kHoldLast,  ///< the last confident capsule, radius grown by elapsed time x speed bound, until hold_max
};

struct BodyModel {
  /// A keypoint counts as detected when its confidence is >= this (and > 0: absent and invalid
  /// keypoints have confidence 0), in [0, 1].
  double min_confidence = 0.5;
  LowConfidencePolicy low_confidence_policy = LowConfidencePolicy::kHoldLast;
  /// Fastest a body point is assumed to move while unseen (hold_last inflation). Unit: [m/s]
  double speed_bound_m_s = 2.0;
  /// Longest a segment is held after its last confident capsule (hold_last), >= 0.
  std::chrono::microseconds hold_max{300'000};
  std::vector<BodySegment> segments;
};

/// The shipped model of an adult; the radii are in body_model.cpp with their reasons.
[[nodiscard]] BodyModel defaultBodyModel();

/// "" when the model is usable, else "KEY: reason" with KEY under `key_prefix`
/// (e.g. "body_model.segments[3].radius_m: must be > 0").
[[nodiscard]] std::string checkBodyModel(const BodyModel& model, const std::string& key_prefix = "body_model");

[[nodiscard]] std::string_view policyName(LowConfidencePolicy policy);

}  // namespace cosmik::human_input
