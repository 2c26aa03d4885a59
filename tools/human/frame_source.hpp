#pragma once
// The frames cosmik-human publishes, in order, with the times they show and leave at. Sources do
// not sleep or touch LCM (publisher.hpp does), so tests can run them on a virtual clock.
#include <cstdint>
#include <memory>
#include <vector>

#include "cosmik/human_capsules_t.hpp"
#include "cosmik/human_keypoints_t.hpp"
#include "daemon/human_input/capsule_builder.hpp"
#include "tools/human/estimator_noise.hpp"
#include "tools/human/motion_script.hpp"
#include "tools/human/recording.hpp"

namespace cosmik::human {

enum class OutputKind { kCapsules, kKeypoints };

inline constexpr const char* kSourceName = "cosmik-human";

struct HumanFrame {
  std::int64_t sequence = 0;
  double capture_s = 0.0;   ///< when the data was captured, after the first capture [s]
  double publish_s = 0.0;   ///< when it leaves the estimator, after the first capture [s]
  bool dropped = false;     ///< lost: not published, its sequence number becomes a gap
  OutputKind kind = OutputKind::kCapsules;
  human_capsules_t capsules;    ///< kind == kCapsules; utime = utime_origin + capture_s
  human_keypoints_t keypoints;  ///< kind == kKeypoints; utime = utime_origin + capture_s
  human_input::BuildReport build;  ///< scripted capsules: what the body model did
  /// The person as they really are at capture_s: the default body model on the noise-free
  /// keypoints (every keypoint confident), for observers that judge clearance. Never dropped.
  human_capsules_t truth;
};

class FrameSource {
 public:
  virtual ~FrameSource() = default;
  /// The next frame (dropped ones included); false when the source is finished.
  virtual bool next(HumanFrame& frame) = 0;
};

struct ScriptedSourceOptions {
  double rate_hz = 25.0;   ///< capture rate [Hz]
  double seconds = 0.0;    ///< frames captured in [0, seconds); 0: no end
  OutputKind output = OutputKind::kCapsules;
  std::int64_t utime_origin_us = 0;  ///< utime of capture_s = 0 [us]
};

/// A motion script seen through an estimator: keypoints with jitter and confidences, published
/// as they are or as capsules of the default body model (its hold_last policy on low confidence).
class ScriptedFrameSource final : public FrameSource {
 public:
  ScriptedFrameSource(std::unique_ptr<MotionScript> script, const ScriptedSourceOptions& options,
                      const NoiseOptions& noise);
  bool next(HumanFrame& frame) override;

 private:
  void fillKeypoints(double capture_s, human_keypoints_t& msg);
  void fillTruth(double capture_s, human_capsules_t& msg);

  std::unique_ptr<MotionScript> script_;
  ScriptedSourceOptions options_;
  EstimatorNoise noise_;
  human_input::CapsuleBuilder builder_;
  human_input::CapsuleBuilder truth_builder_;
  human_keypoints_t truth_keypoints_;
  std::int64_t index_ = 0;
  std::vector<ScriptedPerson> persons_;
  human_input::KeypointFrame keypoint_frame_;
  std::vector<human_input::BodyCapsule> body_capsules_;
};

/// A recording, published at its recorded times (relative to its first frame), no noise added.
class ReplayFrameSource final : public FrameSource {
 public:
  ReplayFrameSource(Recording recording, std::int64_t utime_origin_us, double seconds = 0.0);
  bool next(HumanFrame& frame) override;

 private:
  Recording recording_;
  std::int64_t utime_origin_us_;
  double seconds_;
  std::size_t index_ = 0;
};

/// Fills every field of `msg` but utime and sequence; at most MAX_CAPSULES are written.
void writeCapsules(const std::vector<human_input::BodyCapsule>& capsules, double position_std_m, human_capsules_t& msg);

}  // namespace cosmik::human
