#pragma once
// What a pose estimator sends cosmikd of a scenario's moving capsules: frames captured at
// rate_hz, each arriving latency_s later, as the LCM thread hands them to the planner thread
// (daemon/inputs/input_frames.hpp). The daemon's planner loop does the rest (age inflation, the
// fitted motion, staleness), as it does for a real estimator. A scenario without moving capsules
// still gets its (empty) frames: an estimator that sees nobody says so. The benchmark's
// collision verdicts come from the scenario's true obstacles, never from these frames.
#include <cstdint>

#include "daemon/inputs/input_frames.hpp"
#include "tools/bench/scenario.hpp"

namespace cosmik::bench {

struct EstimatorModel {
  double rate_hz = 25.0;    ///< frames per second (cosmik-human's rate)
  double latency_s = 0.03;  ///< capture to arrival. [s]
};

class EstimatorFeed {
 public:
  /// Scenario time 0 is `t0_ns` on the controller's clock. Throws std::invalid_argument when
  /// the scenario has more moving capsules than a frame holds.
  EstimatorFeed(const Scenario& scenario, const EstimatorModel& model, std::int64_t t0_ns);

  /// The newest frame that has arrived by `t_ns`, when it is newer than the last one returned;
  /// else nullptr (nothing new arrived).
  const daemon::HumanFrame* arrivedBy(std::int64_t t_ns);

 private:
  [[nodiscard]] daemon::HumanFrame frame(long k) const;

  const Scenario& scenario_;
  EstimatorModel model_;
  std::int64_t t0_ns_;
  long returned_ = -1;  ///< index of the newest frame returned
  daemon::HumanFrame newest_;
};

}  // namespace cosmik::bench
