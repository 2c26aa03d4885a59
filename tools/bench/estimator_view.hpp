#pragma once
// What a pose estimator shows the planner of a scenario's moving capsules, as cosmikd would see
// it: frames captured at rate_hz, each arriving latency_s later; capsules grown by their age x
// speed_bound_m_s (the daemon's inflate_by_age); velocities fitted by the daemon's own
// HumanMotionPredictor from the frames that have arrived, never from the script's future.
// The benchmark's collision verdicts still come from the scenario's true obstacles.
#include <vector>

#include "daemon/planner_loop/human_prediction.hpp"
#include "planner/mppi/scene.hpp"
#include "tools/bench/scenario.hpp"

namespace cosmik::bench {

struct EstimatorModel {
  double rate_hz = 25.0;         ///< frames per second (cosmik-human's rate)
  double latency_s = 0.03;       ///< capture to arrival. [s]
  double speed_bound_m_s = 2.0;  ///< inflation by age, as human.speed_bound_m_s. [m/s]
  /// human.prediction; lookahead_s 0 plans every capsule as frozen where it was last seen.
  daemon::HumanPredictionConfig prediction;
};

class EstimatorView {
 public:
  EstimatorView(const Scenario& scenario, const EstimatorModel& model);

  /// The planner's scene at time t_s of the episode: the static obstacles exactly, each moving
  /// capsule as the newest frame that has arrived by t_s shows it, with its fitted motion unless
  /// the scenario marks it unpredictable.
  const mppi::Scene& sceneAt(double t_s);

  /// Capsules planned as moving in the last sceneAt.
  [[nodiscard]] int movingCount() const { return static_cast<int>(scene_.moving.size()); }

 private:
  [[nodiscard]] daemon::HumanFrame frame(long k) const;

  const Scenario& scenario_;
  EstimatorModel model_;
  daemon::HumanMotionPredictor predictor_;
  long observed_ = -1;          ///< index of the newest frame handed to the predictor
  daemon::HumanFrame newest_;   ///< that frame
  mppi::Scene scene_;
  std::vector<mppi::MovingCapsule> fitted_;
};

}  // namespace cosmik::bench
