#pragma once
// A skeleton estimator's human_keypoints_t turned into the human_capsules_t message the daemon
// checks and plans with, through the configured body model: keypoints and capsules then pass
// one and the same validation (checkHumanCapsules).
#include <string>
#include <vector>

#include "cosmik/human_capsules_t.hpp"
#include "cosmik/human_keypoints_t.hpp"
#include "daemon/human_input/capsule_builder.hpp"
#include "daemon/human_input/keypoint_frame.hpp"

namespace cosmik::daemon {

/// Buffers reused from frame to frame.
struct KeypointScratch {
  human_input::KeypointFrame frame;
  std::vector<human_input::BodyCapsule> capsules;
};

/// Fills `out` (utime, source, sequence and frame_id copied; no position std-dev) with the body
/// model's capsules for `msg`. Returns "" or why the message is unusable (frame, array sizes,
/// more capsules than human_capsules_t carries); `builder` keeps its low-confidence history.
[[nodiscard]] std::string capsulesFromKeypoints(const human_keypoints_t& msg, human_input::CapsuleBuilder& builder,
                                                KeypointScratch& scratch, human_capsules_t& out);

}  // namespace cosmik::daemon
