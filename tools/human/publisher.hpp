#pragma once
// Publishes a FrameSource over LCM at the frames' publish times (steady clock), until the source
// ends or `stop` is set; each frame's truth goes out at its capture time, before the estimator's
// delayed output of it.
#include <atomic>
#include <cstdint>
#include <cstdio>
#include <string>

#include <lcm/lcm-cpp.hpp>

#include "tools/human/frame_source.hpp"

namespace cosmik::human {

struct PublishOptions {
  std::string capsules_channel = "COSMIK_HUMAN_CAPSULES";
  std::string keypoints_channel = "COSMIK_HUMAN_KEYPOINTS";
  /// Noise-free capsules at their capture instants, for observers judging clearance (not for
  /// cosmikd). Empty: not published.
  std::string truth_channel = "COSMIK_HUMAN_TRUTH";
  double start_delay_s = 0.0;    ///< wait before the first capture [s]
  std::FILE* print = nullptr;    ///< one line per published frame when set
};

struct PublishSummary {
  std::int64_t published = 0;
  std::int64_t dropped = 0;       ///< frames the simulated estimator lost
  std::int64_t failed = 0;        ///< lcm publish errors
  double first_publish_s = 0.0;   ///< steady-clock time of the first and last publication [s]
  double last_publish_s = 0.0;
  /// Publications per second between the first and the last one (0 with fewer than two).
  [[nodiscard]] double rateHz() const;
  [[nodiscard]] std::string text() const;
};

[[nodiscard]] PublishSummary runPublisher(FrameSource& source, lcm::LCM& lcm, const PublishOptions& options,
                                          const std::atomic<bool>& stop);

/// One line describing a frame, for --print.
[[nodiscard]] std::string frameLine(const HumanFrame& frame);

}  // namespace cosmik::human
