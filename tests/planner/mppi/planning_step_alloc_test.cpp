// A planning step allocates nothing once the planner is built, also when it draws the person from
// their uncertainty: the draws' copies of the scene and their collision sets are sized in the
// constructor, and a scene within the capacities is copied into them in place.
#include <gtest/gtest.h>

#include "planner/mppi/mppi_planner.hpp"
#include "tests/support/allocation_counter.hpp"

namespace cosmik::mppi {
namespace {

Scene cellWithAPerson() {
  Scene s;
  s.capsules.push_back({Eigen::Vector3d(0.35, -0.7, -0.1), Eigen::Vector3d(0.35, 0.7, -0.1), 0.1});
  s.first_person_capsule = 1;
  for (int i = 0; i < 14; ++i)
    s.capsules.push_back({Eigen::Vector3d(0.7, -0.3 + 0.05 * i, 0.1), Eigen::Vector3d(0.7, -0.3 + 0.05 * i, 0.6), 0.05});
  for (int i = 0; i < 3; ++i)
    s.moving.push_back({1 + i, Eigen::Vector3d(-0.6, 0.0, 0.0), Eigen::Vector3d(-0.6, 0.0, 0.2), 0.5});
  s.person_std_m.assign(14, 0.03);
  return s;
}

TEST(PlanningStep, AllocatesNothingWithOrWithoutPersonDraws) {
  const model::RobotDescription robot = model::loadRobotDescription(model::defaultRobotYaml());
  for (const int draws : {0, 7}) {
    MppiConfig c;
    c.samples = 256;
    c.horizon = 30;
    c.threads = 2;
    c.person_draws.draws = draws;
    MppiPlanner p(robot, c);
    const Scene scene = cellWithAPerson();
    Goal goal;
    goal.p_world_tcp = Eigen::Vector3d(0.45, -0.35, 0.25);
    p.setGoal(goal);
    Eigen::VectorXd q(7);
    q << 0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785;
    JointState x{0, q, Eigen::VectorXd::Zero(7)};
    ASSERT_EQ(p.setScene(scene), "");
    static_cast<void>(p.optimize(x));  // the first step may size what it touches
    std::uint64_t allocations = 0;
    {
      test::AllocationCounter counter;
      for (int k = 0; k < 5; ++k) {
        x.t_ns += 20'000'000;
        static_cast<void>(p.setScene(scene));
        static_cast<void>(p.optimize(x));
      }
      allocations = counter.count();
    }
    EXPECT_EQ(allocations, 0u) << draws << " draws";
  }
}

}  // namespace
}  // namespace cosmik::mppi
