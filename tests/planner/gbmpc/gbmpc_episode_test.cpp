// GB-MPC in cosmikd's own closed loop (the benchmark's episode: TorqueLoop at 1 kHz on the MuJoCo
// plant, PlannerLoop planning with GB-MPC, each plan applied after its measured compute time).
#include <gtest/gtest.h>

#include "planner/model/data_dir.hpp"
#include "planner/mppi/mppi_config_yaml.hpp"
#include "tools/bench/episode.hpp"

namespace cosmik::bench {
namespace {

TEST(GbmpcEpisode, ReachesTheFreeSpaceGoalInTheDaemonsClosedLoop) {
  EpisodeOptions o;
  o.daemon = daemon::loadDaemonConfig(model::dataPath("daemon/cosmikd_sim.yaml"));
  // Free space: s1 without the work cell it stands in. With the cell's 55 robot-scene pairs as
  // constraints at every stage each solve runs into its time limit on a busy 2-core machine.
  Scenario s = loadScenario("s1_free", o.daemon.robot);
  s.static_scene = {};
  mppi::applyConfigYaml(s.planner_overrides, o.daemon.planner);
  o.gbmpc = gbmpc::GbmpcOptions{};
  const EpisodeResult r = runEpisode(s, o);
  std::printf("s1 gbmpc: success %d, dist %.2f cm, %.2f s simulated, %d solves (%d converged), fault '%s'\n", r.success,
              r.dist_to_target_cm, r.episode_s, r.gbmpc.solves, r.gbmpc.converged, r.fault.c_str());
  EXPECT_TRUE(r.success);
  EXPECT_EQ(r.fault, "");
  EXPECT_LT(r.dist_to_target_cm, 2.5);
  EXPECT_EQ(r.goals_reached, 1);
  EXPECT_GT(r.gbmpc.solves, 10);
  EXPECT_EQ(r.gbmpc.solves, static_cast<int>(r.plan_ms.size()));
  EXPECT_GT(r.gbmpc.converged, r.gbmpc.solves / 2);
}

}  // namespace
}  // namespace cosmik::bench
