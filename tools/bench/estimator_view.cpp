#include "tools/bench/estimator_view.hpp"

#include <algorithm>
#include <cmath>

namespace cosmik::bench {
namespace {

constexpr std::int64_t kNsPerS = 1'000'000'000;

std::array<double, 3> arr(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

}  // namespace

EstimatorView::EstimatorView(const Scenario& scenario, const EstimatorModel& model)
    : scenario_(scenario),
      model_(model),
      // Frames further apart than three periods start the fit over, as a stale gap does.
      predictor_(model.prediction, model.speed_bound_m_s, 3.0 / model.rate_hz) {
  scene_ = scenario.static_scene;
  scene_.capsules.reserve(scene_.capsules.size() + scenario.moving_capsules.size());
  scene_.moving.reserve(scenario.moving_capsules.size());
  fitted_.reserve(scenario.moving_capsules.size());
}

daemon::HumanFrame EstimatorView::frame(long k) const {
  const double t_capture_s = static_cast<double>(k) / model_.rate_hz;
  daemon::HumanFrame f;
  f.sequence = static_cast<std::uint64_t>(k + 1);
  f.capture_ns = static_cast<std::int64_t>(std::llround(t_capture_s * kNsPerS));
  f.receive_ns = f.capture_ns + static_cast<std::int64_t>(std::llround(model_.latency_s * kNsPerS));
  f.n = static_cast<int>(std::min<std::size_t>(scenario_.moving_capsules.size(), daemon::kMaxHumanCapsules));
  for (int i = 0; i < f.n; ++i) {
    const MovingCapsule& m = scenario_.moving_capsules[static_cast<std::size_t>(i)];
    const geometry::Capsule c = m.at(t_capture_s);
    f.capsules[static_cast<std::size_t>(i)] = {arr(c.p0), arr(c.p1), c.radius, static_cast<std::int8_t>(i)};
  }
  return f;
}

const mppi::Scene& EstimatorView::sceneAt(double t_s) {
  if (scenario_.moving_capsules.empty()) return scene_;
  // The newest frame that has arrived; before the first arrives, the first (the person was there).
  const long newest = std::max(0L, static_cast<long>(std::floor((t_s - model_.latency_s) * model_.rate_hz + 1e-9)));
  for (; observed_ < newest; ++observed_) {
    newest_ = frame(observed_ + 1);
    predictor_.observe(newest_);
  }
  const daemon::HumanFrame& f = newest_;
  const double age_s = std::max(0.0, t_s - static_cast<double>(f.capture_ns) / kNsPerS);
  scene_.capsules.resize(scenario_.static_scene.capsules.size());
  const int first = static_cast<int>(scene_.capsules.size());
  for (int i = 0; i < f.n; ++i) {
    const daemon::WorldCapsule& c = f.capsules[static_cast<std::size_t>(i)];
    scene_.capsules.push_back({Eigen::Vector3d::Map(c.p_a_m.data()), Eigen::Vector3d::Map(c.p_b_m.data()),
                               c.radius_m + age_s * model_.speed_bound_m_s});
  }
  fitted_.clear();
  static_cast<void>(predictor_.appendMoving(first, fitted_));
  scene_.moving.clear();
  for (const mppi::MovingCapsule& m : fitted_)
    if (scenario_.moving_capsules[static_cast<std::size_t>(m.index - first)].predictable) scene_.moving.push_back(m);
  predictor_.setExtrapolation(age_s, scene_);
  return scene_;
}

}  // namespace cosmik::bench
