#include "tools/bench/planner_timing.hpp"

#include <chrono>
#include <cmath>
#include <memory>
#include <stdexcept>

#include "planner/mppi/mppi_planner.hpp"

namespace cosmik::bench {

PlannerTiming timePlannerSteps(const Scenario& scenario, const model::RobotDescription& robot,
                               const mppi::MppiConfig& config, const std::vector<int>& threads, int steps, int warmup) {
  if (threads.empty()) throw std::invalid_argument("timePlannerSteps: no thread counts");
  std::vector<std::unique_ptr<mppi::MppiPlanner>> planners;
  for (const int n : threads) {
    mppi::MppiConfig c = config;
    c.threads = n;
    planners.push_back(std::make_unique<mppi::MppiPlanner>(robot, c));
    if (const std::string e = planners.back()->setScene(scenario.sceneAt(0.0)); !e.empty())
      throw std::runtime_error(scenario.name + ": " + e);
    planners.back()->setGoal({scenario.goals.front().p_world_tcp, scenario.goals.front().R_world_tcp});
  }
  std::vector<std::vector<double>> ms(planners.size());
  for (auto& m : ms) m.reserve(static_cast<std::size_t>(steps));
  std::vector<mppi::JointState> x(planners.size(),
                                  {0, scenario.start_q_rad, Eigen::VectorXd::Zero(robot.model.dof())});
  double exact_sum = 0.0;
  for (int i = 0; i < steps + warmup; ++i) {
    for (std::size_t p = 0; p < planners.size(); ++p) {
      const auto t0 = std::chrono::steady_clock::now();
      planners[p]->optimize(x[p]);
      const double dt = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
      if (i >= warmup) ms[p].push_back(dt);
      if (i >= warmup && p == 0) exact_sum += planners[p]->stats().exact_pair_fraction;
      x[p].t_ns += std::llround(config.dt_s * 1e9);
    }
  }
  PlannerTiming t;
  t.pairs = planners.front()->pairCount();
  t.blocks = planners.front()->blocks();
  t.rollouts = t.blocks * mppi::kLanes;
  t.exact_pair_fraction = steps > 0 ? exact_sum / steps : 1.0;
  t.threads = threads;
  for (const auto& m : ms) t.step_ms.push_back(percentiles(m));
  return t;
}

}  // namespace cosmik::bench
