// Not a ctest: what drawing the person from their uncertainty (MppiConfig::person_draws) costs.
// setScene of one collision set (one draw's copy of the scene: the work cell's five capsules and
// a person of 14, three of them moving, at the daemon's capacities and horizon), and a whole
// planning step (K = 1000, T = 50, 2 threads) without draws (0) and with 7 (the default).
#include <benchmark/benchmark.h>

#include "planner/mppi/mppi_planner.hpp"

namespace {

using namespace cosmik;

const model::RobotDescription& panda() {
  static const model::RobotDescription robot = model::loadRobotDescription(model::defaultRobotYaml());
  return robot;
}

mppi::Scene cellWithAPerson(double std_m) {
  mppi::Scene s;
  for (double x : {0.35, 0.60, 0.85}) s.capsules.push_back({Eigen::Vector3d(x, -0.7, -0.1), Eigen::Vector3d(x, 0.7, -0.1), 0.1});
  for (double y : {0.35, -0.35}) s.capsules.push_back({Eigen::Vector3d(0.38, y, 0.01), Eigen::Vector3d(0.52, y, 0.01), 0.05});
  s.first_person_capsule = static_cast<int>(s.capsules.size());
  for (int i = 0; i < 14; ++i)  // limbs and torso across the table
    s.capsules.push_back({Eigen::Vector3d(0.9, -0.3 + 0.05 * i, 0.1), Eigen::Vector3d(0.9, -0.3 + 0.05 * i, 0.6), 0.05});
  for (int i = 0; i < 3; ++i)
    s.moving.push_back({s.first_person_capsule + i, Eigen::Vector3d(-0.6, 0.0, 0.0), Eigen::Vector3d(-0.6, 0.0, 0.2), 0.5});
  s.lead_s = 0.05;
  s.extrapolate_max_s = 0.35;
  s.person_std_m.assign(14, std_m);
  return s;
}

void BM_CollisionSetSetScene(benchmark::State& state) {
  const mppi::MppiConfig c;
  mppi::CollisionSet set;
  set.configure(panda().capsules, panda().self_pairs, c.max_scene_capsules, c.max_scene_spheres, c.max_scene_boxes,
                c.horizon, c.dt_s);
  const mppi::Scene scene = cellWithAPerson(0.02);
  for (auto _ : state) benchmark::DoNotOptimize(set.setScene(scene));
}
BENCHMARK(BM_CollisionSetSetScene)->Unit(benchmark::kMicrosecond);

void BM_PlanningStep(benchmark::State& state) {
  mppi::MppiConfig c;
  c.person_draws.draws = static_cast<int>(state.range(0));
  mppi::MppiPlanner p(panda(), c);
  if (!p.setScene(cellWithAPerson(0.02)).empty()) state.SkipWithError("scene refused");
  mppi::Goal goal;
  goal.p_world_tcp = Eigen::Vector3d(0.45, -0.35, 0.25);
  p.setGoal(goal);
  Eigen::VectorXd q(7);
  q << 0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785;
  mppi::JointState x{0, q, Eigen::VectorXd::Zero(7)};
  for (auto _ : state) {
    benchmark::DoNotOptimize(p.optimize(x));
    x.t_ns += 20'000'000;  // the same start state one period later: the mean shifts each step
  }
}
BENCHMARK(BM_PlanningStep)->Arg(0)->Arg(7)->Unit(benchmark::kMillisecond)->MinTime(3.0);

}  // namespace

BENCHMARK_MAIN();
