#pragma once
// Builds human_keypoints_t test inputs: a standing person with known keypoint positions.
#include <array>
#include <string>

#include "cosmik/human_keypoints_t.hpp"
#include "daemon/human_input/keypoint_names.hpp"

namespace cosmik::human_input::testing {

/// Keypoints of a person standing at (x, y) facing -x, numbers chosen to be hand-checkable [m].
inline std::array<std::array<double, 3>, kKeypointCount> standingKeypoints(double x, double y) {
  return {{{x - 0.10, y, 1.60},          // nose
           {x - 0.08, y - 0.03, 1.63},   // left_eye
           {x - 0.08, y + 0.03, 1.63},   // right_eye
           {x, y - 0.07, 1.60},          // left_ear
           {x, y + 0.07, 1.60},          // right_ear
           {x, y - 0.20, 1.40},          // left_shoulder
           {x, y + 0.20, 1.40},          // right_shoulder
           {x, y - 0.20, 1.10},          // left_elbow
           {x, y + 0.20, 1.10},          // right_elbow
           {x, y - 0.20, 0.80},          // left_wrist
           {x, y + 0.20, 0.80},          // right_wrist
           {x, y - 0.10, 0.90},          // left_hip
           {x, y + 0.10, 0.90},          // right_hip
           {x, y - 0.10, 0.50},          // left_knee
           {x, y + 0.10, 0.50},          // right_knee
           {x, y - 0.10, 0.10},          // left_ankle
           {x, y + 0.10, 0.10}}};        // right_ankle
}

inline void addPerson(human_keypoints_t& msg, int person_id, double x, double y, float confidence = 0.9F) {
  const auto kps = standingKeypoints(x, y);
  for (int k = 0; k < kKeypointCount; ++k) {
    msg.name.emplace_back(kKeypointNames[static_cast<std::size_t>(k)]);
    msg.person_id.push_back(static_cast<std::int16_t>(person_id));
    msg.p_m.push_back({kps[static_cast<std::size_t>(k)][0], kps[static_cast<std::size_t>(k)][1],
                       kps[static_cast<std::size_t>(k)][2]});
    msg.confidence.push_back(confidence);
  }
  msg.n_keypoints = static_cast<std::int32_t>(msg.name.size());
}

inline human_keypoints_t keypointsMessage(std::int64_t utime_us) {
  human_keypoints_t msg;
  msg.utime = utime_us;
  msg.source = "test";
  msg.sequence = 0;
  msg.frame_id = "world";
  msg.n_keypoints = 0;
  return msg;
}

/// Sets the confidence of every entry named `name` (all persons).
inline void setConfidence(human_keypoints_t& msg, const std::string& name, float confidence) {
  for (std::size_t i = 0; i < msg.name.size(); ++i) {
    if (msg.name[i] == name) msg.confidence[i] = confidence;
  }
}

}  // namespace cosmik::human_input::testing
