#pragma once
// What a real markerless pose estimator adds to the truth: endpoint jitter, capture-to-publish
// latency, dropped frames and uneven keypoint confidences. Seeded, so runs repeat.
#include <cstdint>
#include <random>

#include <Eigen/Core>

namespace cosmik::human {

struct NoiseOptions {
  double position_std_m = 0.01;       ///< Gaussian jitter per axis of every keypoint (1 sigma) [m]
  double latency_min_s = 0.030;       ///< capture-to-publish latency, uniform in [min, max] [s]
  double latency_max_s = 0.050;
  double drop_probability = 0.03;     ///< a frame is lost (its sequence number is skipped)
  double low_confidence_probability = 0.02;  ///< per keypoint and frame: detected poorly
  std::uint64_t seed = 1;
};

class EstimatorNoise {
 public:
  /// Throws std::invalid_argument naming the option that is out of range.
  explicit EstimatorNoise(const NoiseOptions& options);

  [[nodiscard]] Eigen::Vector3d jitter(const Eigen::Vector3d& p_m);
  [[nodiscard]] double latencyS();
  [[nodiscard]] bool dropFrame();
  /// Mostly in [0.75, 0.98]; with low_confidence_probability in [0.05, 0.35].
  [[nodiscard]] float confidence();

  [[nodiscard]] const NoiseOptions& options() const { return options_; }

 private:
  NoiseOptions options_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> jitter_;
};

}  // namespace cosmik::human
