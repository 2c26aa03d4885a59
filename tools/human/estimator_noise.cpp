#include "tools/human/estimator_noise.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace cosmik::human {
namespace {

void requireProbability(double p, const char* name) {
  if (!(p >= 0.0 && p <= 1.0)) throw std::invalid_argument(std::string(name) + ": must be in [0, 1], got " + std::to_string(p));
}

}  // namespace

EstimatorNoise::EstimatorNoise(const NoiseOptions& options)
    : options_(options), rng_(options.seed), jitter_(0.0, options.position_std_m) {
  if (!(std::isfinite(options.position_std_m) && options.position_std_m >= 0.0))
    throw std::invalid_argument("position std-dev: must be >= 0, got " + std::to_string(options.position_std_m));
  if (!(options.latency_min_s >= 0.0 && options.latency_max_s >= options.latency_min_s && options.latency_max_s < 10.0))
    throw std::invalid_argument("latency: need 0 <= min <= max < 10 s, got " + std::to_string(options.latency_min_s) +
                                ".." + std::to_string(options.latency_max_s));
  requireProbability(options.drop_probability, "drop probability");
  requireProbability(options.low_confidence_probability, "low-confidence probability");
}

Eigen::Vector3d EstimatorNoise::jitter(const Eigen::Vector3d& p_m) {
  if (options_.position_std_m == 0.0) return p_m;
  const double dx = jitter_(rng_), dy = jitter_(rng_), dz = jitter_(rng_);
  return p_m + Eigen::Vector3d(dx, dy, dz);
}

double EstimatorNoise::latencyS() {
  return std::uniform_real_distribution<double>(options_.latency_min_s, options_.latency_max_s)(rng_);
}

bool EstimatorNoise::dropFrame() { return std::bernoulli_distribution(options_.drop_probability)(rng_); }

float EstimatorNoise::confidence() {
  const bool low = std::bernoulli_distribution(options_.low_confidence_probability)(rng_);
  return low ? std::uniform_real_distribution<float>(0.05F, 0.35F)(rng_)
             : std::uniform_real_distribution<float>(0.75F, 0.98F)(rng_);
}

}  // namespace cosmik::human
