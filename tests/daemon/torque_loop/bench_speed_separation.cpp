// Not a ctest: one cycle of speed and separation monitoring on the Panda (11 capsules) against N
// human capsules (arg), all within reach so no pair is skipped: 14 is a person, 64 the frame's
// capacity (kMaxHumanCapsules), the bound of the cycle's cost.
#include <benchmark/benchmark.h>

#include <string>

#include "daemon/torque_loop/speed_separation.hpp"

namespace {

using namespace cosmik;

void BM_SpeedSeparationEvaluate(benchmark::State& state) {
  const model::RobotDescription robot =
      model::loadRobotDescription(std::string(COSMIK_SOURCE_DIR) + "/planner/robots/panda/panda.yaml");
  daemon::SpeedSeparationMonitor monitor(robot, daemon::SpeedSeparationConfig{});
  daemon::HumanFrame frame;
  frame.receive_ns = frame.capture_ns = 1;
  frame.n = static_cast<int>(state.range(0));
  for (int i = 0; i < frame.n; ++i) {
    daemon::WorldCapsule& c = frame.capsules[static_cast<std::size_t>(i)];
    c.p_a_m = {0.5, -0.4 + 0.0125 * i, 0.1};
    c.p_b_m = {0.5, -0.4 + 0.0125 * i, 0.6};
    c.radius_m = 0.04;
  }
  monitor.setHumans(frame);
  Eigen::VectorXd q(7), v(7);
  q << 0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785;
  v << 0.8, 0.3, -0.2, 0.2, 0.1, -0.3, 0.4;
  for (auto _ : state) benchmark::DoNotOptimize(monitor.evaluate(q, v, v, 2).allowed_scale);
}
BENCHMARK(BM_SpeedSeparationEvaluate)->Arg(0)->Arg(14)->Arg(64)->Unit(benchmark::kMicrosecond)->Repetitions(5)->ReportAggregatesOnly(true);

}  // namespace

BENCHMARK_MAIN();
