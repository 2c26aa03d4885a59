#pragma once
// A validated human_keypoints_t: per tracked person, one observation per COCO-17 keypoint.
#include <array>
#include <bitset>
#include <chrono>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "cosmik/human_keypoints_t.hpp"
#include "daemon/human_input/keypoint_names.hpp"

namespace cosmik::human_input {

struct KeypointObservation {
  Eigen::Vector3d p_frame_m = Eigen::Vector3d::Zero();  ///< position in the message's frame_id [m]
  double confidence = 0.0;  ///< in [0, 1]; 0 when absent or invalid
};

struct PersonKeypoints {
  int person_id = 0;
  std::array<KeypointObservation, kKeypointCount> keypoints{};  ///< indexed by Keypoint
  std::bitset<kKeypointCount> named;  ///< keypoints the message contained for this person
};

/// What validation did to one message's entries.
struct KeypointValidation {
  int entries = 0;                 ///< n_keypoints of the message
  int unknown_names = 0;           ///< not COCO-17: ignored
  int nonfinite_positions = 0;     ///< NaN/inf coordinate: kept with confidence 0
  int invalid_confidences = 0;     ///< NaN or outside [0, 1]: kept with confidence 0
  int duplicate_names = 0;         ///< a person's keypoint named twice: the first is kept
  int invalid_person_ids = 0;      ///< negative person_id: ignored
};

struct KeypointFrame {
  std::chrono::microseconds utime{0};  ///< capture time, estimator clock
  std::vector<PersonKeypoints> persons;  ///< in order of first appearance in the message
  KeypointValidation validation;
};

/// Fills `out` from `msg` (its vectors keep their capacity). Returns "" on success, or the reason
/// the whole message is unusable (array sizes that disagree with n_keypoints); then `out` holds no
/// persons. Individual bad entries are counted in out.validation, not fatal.
[[nodiscard]] std::string readKeypointFrame(const human_keypoints_t& msg, KeypointFrame& out);

}  // namespace cosmik::human_input
