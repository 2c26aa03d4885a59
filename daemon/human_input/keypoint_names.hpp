#pragma once
// The COCO-17 keypoint names human_keypoints_t uses, as a dense index.
#include <array>
#include <optional>
#include <string_view>

namespace cosmik::human_input {

/// COCO-17 order; `kKeypointCount` sizes per-person keypoint arrays.
enum class Keypoint : int {
  kNose, kLeftEye, kRightEye, kLeftEar, kRightEar,
  kLeftShoulder, kRightShoulder, kLeftElbow, kRightElbow, kLeftWrist, kRightWrist,
  kLeftHip, kRightHip, kLeftKnee, kRightKnee, kLeftAnkle, kRightAnkle,
};
inline constexpr int kKeypointCount = 17;

/// Wire names in Keypoint order ("nose", "left_eye", ...).
inline constexpr std::array<std::string_view, kKeypointCount> kKeypointNames = {
    "nose",       "left_eye",    "right_eye",      "left_ear",  "right_ear",   "left_shoulder",
    "right_shoulder", "left_elbow", "right_elbow", "left_wrist", "right_wrist", "left_hip",
    "right_hip",  "left_knee",   "right_knee",     "left_ankle", "right_ankle"};

[[nodiscard]] constexpr std::string_view keypointName(Keypoint k) { return kKeypointNames[static_cast<int>(k)]; }

/// nullopt for a name outside COCO-17.
[[nodiscard]] std::optional<Keypoint> keypointFromName(std::string_view name);

}  // namespace cosmik::human_input
