// Not a ctest: what the contact guard adds to each planning step, against a person of 14
// capsules and the table, with the default window (0.2 s: ten stage ends and the start), the
// person still (0) or with a moving arm (1).
#include <benchmark/benchmark.h>

#include <array>
#include <vector>

#include "planner/control/brake_plan.hpp"
#include "planner/mppi/contact_guard.hpp"

namespace {

using namespace cosmik;

void BM_ContactGuardCheck(benchmark::State& state) {
  const model::RobotDescription robot = model::loadRobotDescription(model::defaultRobotYaml());
  mppi::ContactGuard guard(robot, {});
  mppi::Scene scene;
  for (int i = 0; i < 14; ++i)  // limbs and torso across the table
    scene.capsules.push_back({Eigen::Vector3d(0.9, -0.3 + 0.05 * i, 0.1), Eigen::Vector3d(0.9, -0.3 + 0.05 * i, 0.6), 0.05});
  geometry::Box table;
  table.X_frame_box.translation() = Eigen::Vector3d(0.5, 0.0, -0.02);
  table.half_extents = Eigen::Vector3d(0.6, 0.8, 0.02);
  scene.boxes.push_back(table);
  const std::array<double, 7> q{0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785};
  const std::array<double, 7> v{0.8, 0.3, 0.0, 0.2, 0.0, 0.0, 0.0};
  const std::array<double, 7> coast{};
  control::Plan plan;
  static_cast<void>(control::brakePlan(plan, 0, q, v, coast, 0.02, 50));
  // Arg 1: three of the capsules (a swinging arm) move, measured where they will be.
  scene.lead_s = 0.05;
  if (state.range(0) == 1)
    for (int i = 0; i < 3; ++i) scene.moving.push_back({i, Eigen::Vector3d(-0.6, 0.0, 0.0), Eigen::Vector3d(-0.6, 0.0, 0.2)});
  for (auto _ : state) benchmark::DoNotOptimize(guard.check(plan, scene));
}
BENCHMARK(BM_ContactGuardCheck)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
