// Messages cosmik-cli builds, the persistent command sequence, the status view and wait-goal's
// decision, without LCM.
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>

#include "tools/cli/cli_messages.hpp"
#include "tools/cli/goal_waiter.hpp"
#include "tools/cli/status_view.hpp"

namespace cosmik::cli {
namespace {

TEST(CliMessages, PoseGoalIsInWorldWithANormalisedQuaternion) {
  PoseGoalArgs a;
  a.goal_id = 42;
  a.p_world_ee_m = {0.45, -0.35, 0.25};
  a.quat_world_ee_wxyz = {0, 2, 0, 0};
  a.position_tolerance_m = 0.01;
  a.orientation_tolerance_rad = 0.2;
  const goal_t g = makePoseGoal(a, 77);
  EXPECT_EQ(g.utime, 77);
  EXPECT_EQ(g.goal_id, 42);
  EXPECT_EQ(g.type, +goal_t::TYPE_EE_POSE);
  EXPECT_EQ(g.frame_id, "world");
  EXPECT_EQ(g.p_frame_ee_m[1], -0.35);
  EXPECT_EQ(g.quat_frame_ee_wxyz[1], 1.0);
  EXPECT_EQ(g.quat_frame_ee_wxyz[0], 0.0);
  EXPECT_EQ(g.position_tolerance_m, 0.01);
  EXPECT_EQ(g.orientation_tolerance_rad, 0.2);
  EXPECT_EQ(g.n_joints, 0);
  EXPECT_TRUE(g.q_rad.empty());
}

TEST(CliMessages, BadGoalsAreRefusedNamingTheOption) {
  PoseGoalArgs a;
  a.quat_world_ee_wxyz = {0, 0, 0, 0};
  EXPECT_THROW((void)makePoseGoal(a, 0), std::invalid_argument);
  a = PoseGoalArgs{};
  a.position_tolerance_m = 0.0;
  try {
    (void)makePoseGoal(a, 0);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "--tol-m: must be > 0, got 0.000000");
  }
  JointGoalArgs j;
  EXPECT_THROW((void)makeJointGoal(j, 0), std::invalid_argument);  // no joints
  j.q_rad.assign(17, 0.0);
  EXPECT_THROW((void)makeJointGoal(j, 0), std::invalid_argument);  // above MAX_JOINTS
}

TEST(CliMessages, JointGoalCarriesTheAngles) {
  JointGoalArgs j;
  j.goal_id = 3;
  j.q_rad = {0, -0.78, 0, -2.36, 0, 1.57, 0.78};
  j.joint_tolerance_rad = 0.02;
  const goal_t g = makeJointGoal(j, 1);
  EXPECT_EQ(g.type, +goal_t::TYPE_JOINT);
  EXPECT_EQ(g.n_joints, 7);
  EXPECT_EQ(g.q_rad, j.q_rad);
  EXPECT_EQ(g.joint_tolerance_rad, 0.02);
  EXPECT_EQ(g.frame_id, "world");
}

TEST(CliMessages, CommandsAndClient) {
  EXPECT_EQ(commandFromName("stop"), +command_t::COMMAND_STOP);
  EXPECT_EQ(commandFromName("enable"), +command_t::COMMAND_ENABLE);
  EXPECT_EQ(commandFromName("resume"), +command_t::COMMAND_RESUME);
  EXPECT_FALSE(commandFromName("jump").has_value());
  EXPECT_EQ(clientName().rfind("cosmik-cli@", 0), 0U);
  EXPECT_LE(clientName().size(), 64U);
  const command_t c = makeCommand(+command_t::COMMAND_HOLD, 5);
  EXPECT_EQ(c.utime, 5);
  EXPECT_EQ(c.command, +command_t::COMMAND_HOLD);
}

status_t statusFor(std::int64_t goal_id, std::int8_t goal_state) {
  status_t s{};
  s.goal_id = goal_id;
  s.goal_state = goal_state;
  s.goal_position_error_m = 0.012;
  s.goal_orientation_error_rad = -1;
  s.phase = status_t::PHASE_RUNNING;
  s.mode = robot_state_t::MODE_TRACKING;
  s.fault_joint = -1;
  return s;
}

TEST(GoalWaiter, DecidesOnlyOnItsOwnGoal) {
  GoalWaiter w(7);
  EXPECT_EQ(w.onStatus(statusFor(6, status_t::GOAL_REACHED)), GoalOutcome::kPending);
  EXPECT_EQ(w.explanation(), "goal 7 not reached; the daemon reports goal 6 REACHED");
  EXPECT_EQ(w.onStatus(statusFor(7, status_t::GOAL_ACTIVE)), GoalOutcome::kPending);
  EXPECT_EQ(w.onStatus(statusFor(7, status_t::GOAL_REACHED)), GoalOutcome::kReached);
  EXPECT_EQ(w.explanation(), "goal 7 reached (position error 0.012 m)");
  EXPECT_EQ(w.onStatus(statusFor(7, status_t::GOAL_ABANDONED)), GoalOutcome::kReached) << "final once decided";

  GoalWaiter a(7);
  status_t s = statusFor(7, status_t::GOAL_ABANDONED);
  s.fault_text = "joint 3 missed 5 replies";
  EXPECT_EQ(a.onStatus(s), GoalOutcome::kAbandoned);
  EXPECT_EQ(a.explanation(), "goal 7 abandoned: joint 3 missed 5 replies");
  EXPECT_EQ(GoalWaiter(1).explanation(), "goal 1: no status_t received");
}

TEST(StatusView, ShowsPhaseModeGoalClearanceLatenciesRejectionsGuardSafetyAndFault) {
  StatusView v;
  EXPECT_FALSE(v.hasStatus());
  status_t s = statusFor(7, status_t::GOAL_ACTIVE);
  s.loop_latency_p99_s = 45e-6;
  s.plan_time_p99_s = 0.022;
  s.rejected_goals = 2;
  s.rejected_human_capsules = 1;
  s.last_rejection = "goal outside workspace";
  s.fault_flags = +status_t::FAULT_BUS_OFF | +status_t::FAULT_HUMAN_DATA_STALE;
  s.fault_text = "can1 bus-off";
  s.human_capsules_age_s = 0.04;
  s.scene_age_s = -1;
  s.contact_brakes = 4;
  s.contact_brakes_worse = 1;
  s.contact_both_touch = 3;
  s.human_capsules_predicted = 2;
  s.separation_m = 0.123;
  s.protective_separation_m = 0.051;
  s.speed_scale = 0.4;
  s.speed_scaled_cycles = 900;
  s.contacts = 1;
  s.contact_joint = 3;
  s.contact_torque_Nm = 4.25;
  s.black_box_path = "/var/lib/cosmik/black_box/b.lcmlog";
  v.onStatus(s);
  plan_t p{};
  p.min_clearance_m = 0.084;
  p.scoring = plan_t::SCORING_CAT;
  v.onPlan(p);
  const std::string b = v.block();
  for (const char* expected : {"phase RUNNING", "mode TRACKING", "goal     7 ACTIVE err 0.012m", "clearance 0.084m",
                               "p99 45us", "p99 22.0ms", "goals 2", "\"goal outside workspace\"", "BUS_OFF|HUMAN_DATA_STALE",
                               "\"can1 bus-off\"", "human 0.04s scene -",
                               "guard    brakes 4  both touching 3 (plan kept 1)  predicted capsules 2",
                               "safety   separation 12.3 cm (S_p 5.1 cm)  speed scale 0.40 (slowed 900 cycles)  contacts 1 "
                               "(joint 4, 4.2 N m)  black box /var/lib/cosmik/black_box/b.lcmlog"})
    EXPECT_NE(b.find(expected), std::string::npos) << "missing '" << expected << "' in\n" << b;
  EXPECT_EQ(v.line(),
            "RUNNING TRACKING goal 7 ACTIVE err 0.012m | clear 0.084m | loop p99 45us plan p99 22.0ms | human 0.04s | "
            "rejected 3 | FAULT BUS_OFF|HUMAN_DATA_STALE \"can1 bus-off\"");
  EXPECT_EQ(faultFlagNames(0), "none");
  EXPECT_EQ(faultFlagNames(1 << 20), "0x100000");
}

}  // namespace
}  // namespace cosmik::cli
