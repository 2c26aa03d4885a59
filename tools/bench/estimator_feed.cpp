#include "tools/bench/estimator_feed.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace cosmik::bench {
namespace {

constexpr double kNsPerS = 1e9;

std::array<double, 3> arr(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

}  // namespace

EstimatorFeed::EstimatorFeed(const Scenario& scenario, const EstimatorModel& model, std::int64_t t0_ns)
    : scenario_(scenario), model_(model), t0_ns_(t0_ns) {
  if (scenario.moving_capsules.size() > static_cast<std::size_t>(daemon::kMaxHumanCapsules))
    throw std::invalid_argument(scenario.source_path + ": obstacles: " + std::to_string(scenario.moving_capsules.size()) +
                                " moving capsules, a human frame holds " + std::to_string(daemon::kMaxHumanCapsules));
  if (!(model.rate_hz > 0.0) || !(model.latency_s >= 0.0))
    throw std::invalid_argument("estimator: rate must be > 0 and latency >= 0");
}

daemon::HumanFrame EstimatorFeed::frame(long k) const {
  const double t_capture_s = static_cast<double>(k) / model_.rate_hz;
  daemon::HumanFrame f;
  f.sequence = static_cast<std::uint64_t>(k + 1);
  f.capture_ns = t0_ns_ + std::llround(t_capture_s * kNsPerS);
  f.receive_ns = f.capture_ns + std::llround(model_.latency_s * kNsPerS);
  f.n = static_cast<int>(scenario_.moving_capsules.size());
  for (int i = 0; i < f.n; ++i) {
    const geometry::Capsule c = scenario_.moving_capsules[static_cast<std::size_t>(i)].at(t_capture_s);
    // Each capsule its own body part: the daemon's motion fit pairs capsules across frames by it.
    f.capsules[static_cast<std::size_t>(i)] = {arr(c.p0), arr(c.p1), c.radius, static_cast<std::int8_t>(i)};
  }
  return f;
}

const daemon::HumanFrame* EstimatorFeed::arrivedBy(std::int64_t t_ns) {
  const double since_s = static_cast<double>(t_ns - t0_ns_) / kNsPerS - model_.latency_s;
  if (since_s < 0.0) return nullptr;
  const long newest = static_cast<long>(std::floor(since_s * model_.rate_hz + 1e-9));
  if (newest <= returned_) return nullptr;
  returned_ = newest;
  newest_ = frame(newest);
  return &newest_;
}

}  // namespace cosmik::bench
