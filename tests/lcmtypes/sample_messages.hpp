#pragma once
// Messages with every field set to a distinct, exactly representable value, shared by the
// lcmtypes tests.
#include <cstdint>
#include <string>
#include <vector>

#include "cosmik/black_box_cycle_t.hpp"
#include "cosmik/command_t.hpp"
#include "cosmik/goal_t.hpp"
#include "cosmik/human_capsules_t.hpp"
#include "cosmik/human_keypoints_t.hpp"
#include "cosmik/plan_t.hpp"
#include "cosmik/robot_state_t.hpp"
#include "cosmik/rollouts_t.hpp"
#include "cosmik/scene_t.hpp"
#include "cosmik/status_t.hpp"

namespace cosmik::lcmtypes::samples {

inline std::vector<double> seq(int n, double start, double step) {
  std::vector<double> v;
  for (int i = 0; i < n; ++i) v.push_back(start + step * i);
  return v;
}

inline std::vector<std::vector<double>> rows(int n, int m, double start) {
  std::vector<std::vector<double>> r;
  for (int i = 0; i < n; ++i) r.push_back(seq(m, start + 10.0 * i, -0.25));
  return r;
}

inline cosmik::human_keypoints_t makeKeypoints() {
  cosmik::human_keypoints_t m;
  m.utime = 1'765'540'000'123'456;
  m.source = "rtmpose-cam0";
  m.sequence = 4711;
  m.frame_id = "world";
  m.n_keypoints = 3;
  m.name = {"nose", "left_wrist", "right_ankle"};
  m.person_id = {0, 0, 7};
  m.p_m = rows(3, 3, 0.125);
  m.confidence = {0.5f, 0.875f, 0.0625f};
  return m;
}

inline cosmik::human_capsules_t makeCapsules(int n, bool with_std) {
  cosmik::human_capsules_t m;
  m.utime = 1'765'540'000'654'321;
  m.source = "cosmik-human";
  m.sequence = -3;  // signedness survives
  m.frame_id = "world";
  m.n_capsules = n;
  m.p_a_m = rows(n, 3, 0.3);
  m.p_b_m = rows(n, 3, -1.7);
  m.radius_m = seq(n, 0.05, 0.01);
  for (int i = 0; i < n; ++i) m.body_part.push_back(static_cast<std::int8_t>(i % 17));
  m.n_position_std = with_std ? n : 0;
  m.position_std_m = with_std ? seq(n, 0.01, 0.002) : std::vector<double>{};
  return m;
}

/// A signature with every field set (not a valid MAC: the decoders do not check it).
inline cosmik::operator_auth_t makeAuth() {
  cosmik::operator_auth_t a;
  a.client = "cosmik-cli@bench";
  a.counter = 1'700'000'000'000'003;
  for (int i = 0; i < 32; ++i) a.mac[i] = static_cast<std::int8_t>(i * 7 - 100);
  return a;
}

inline cosmik::scene_t makeScene() {
  cosmik::scene_t m;
  m.utime = 42;
  m.sequence = 9;
  m.frame_id = "world";
  m.n_capsules = 2;
  m.capsule_p_a_m = rows(2, 3, 0.4);
  m.capsule_p_b_m = rows(2, 3, 0.9);
  m.capsule_radius_m = {0.05, 0.2};
  m.n_spheres = 1;
  m.sphere_center_m = rows(1, 3, -0.6);
  m.sphere_radius_m = {0.15};
  m.n_boxes = 3;
  m.box_center_m = rows(3, 3, 1.5);
  m.box_quat_wxyz = {{1.0, 0.0, 0.0, 0.0}, {0.5, 0.5, 0.5, 0.5}, {0.0, 0.0, 0.0, 1.0}};
  m.box_half_extents_m = rows(3, 3, 2.0);
  m.auth = makeAuth();
  return m;
}

inline cosmik::goal_t makeGoal() {
  cosmik::goal_t m;
  m.utime = 123;
  m.goal_id = 77;
  m.type = cosmik::goal_t::TYPE_JOINT;
  m.frame_id = "world";
  m.p_frame_ee_m[0] = 0.5;
  m.p_frame_ee_m[1] = -0.25;
  m.p_frame_ee_m[2] = 0.75;
  m.quat_frame_ee_wxyz[0] = 0.0;
  m.quat_frame_ee_wxyz[1] = 1.0;
  m.quat_frame_ee_wxyz[2] = 0.0;
  m.quat_frame_ee_wxyz[3] = 0.0;
  m.position_tolerance_m = 0.01;
  m.orientation_tolerance_rad = 0.05;
  m.n_joints = 7;
  m.q_rad = seq(7, -1.5, 0.5);
  m.joint_tolerance_rad = 0.02;
  m.auth = makeAuth();
  return m;
}

inline cosmik::command_t makeCommand() {
  cosmik::command_t m;
  m.utime = 99;
  m.command = cosmik::command_t::COMMAND_STOP;
  m.auth = makeAuth();
  return m;
}

inline cosmik::robot_state_t makeRobotState() {
  cosmik::robot_state_t m;
  m.utime = 1'000'001;
  m.sequence = 12;
  m.mode = cosmik::robot_state_t::MODE_TRACKING;
  m.n_joints = 7;
  m.q_rad = seq(7, 0.1, 0.1);
  m.v_rad_s = seq(7, -0.3, 0.05);
  m.tau_measured_Nm = seq(7, 10.0, -2.5);
  m.tau_commanded_Nm = seq(7, 9.5, -2.25);
  m.speed_scale = 0.625;
  m.separation_m = 0.4375;
  m.protective_separation_m = 0.3125;
  return m;
}

inline cosmik::plan_t makePlan() {
  cosmik::plan_t m;
  m.utime = 5'000'000;
  m.sequence = 250;
  m.goal_id = 77;
  m.scoring = cosmik::plan_t::SCORING_CAT;
  m.n_rollouts = 1000;
  m.dt_s = 0.02;
  m.n_stages = 4;
  m.n_joints = 7;
  m.q_rad = rows(4, 7, 0.0);
  m.v_rad_s = rows(4, 7, 1.0);
  m.a_rad_s2 = rows(4, 7, -2.0);
  m.cost_min = -12.5;
  m.cost_mean = -3.25;
  m.cost_max = 8.0;
  m.cost_plan = -11.0;
  m.effective_samples = 37.5;
  m.survival_min = 0.125;
  m.survival_mean = 0.75;
  m.survival_max = 1.0;
  m.terminated_fraction = 0.375;
  m.min_clearance_m = -0.0125;
  m.compute_time_s = 0.0215;
  return m;
}

inline cosmik::rollouts_t makeRollouts(int n_rollouts, int n_stages) {
  cosmik::rollouts_t m;
  m.utime = 5'000'000;
  m.plan_sequence = 250;
  m.dt_s = 0.02;
  m.n_rollouts = n_rollouts;
  m.n_stages = n_stages;
  for (int r = 0; r < n_rollouts; ++r) m.p_world_tcp_m.push_back(rows(n_stages, 3, 0.1 * r));
  m.weight = seq(n_rollouts, 0.5, -0.01);
  m.survival = seq(n_rollouts, 1.0, -0.05);
  return m;
}

inline cosmik::status_t makeStatus() {
  cosmik::status_t m;
  m.utime = 7'000'000;
  m.sequence = 7;
  m.mode = cosmik::robot_state_t::MODE_FAULT;
  // lcm-gen emits int32 constants as separate anonymous enums: combine them as ints.
  m.fault_flags = +cosmik::status_t::FAULT_BUS_OFF | +cosmik::status_t::FAULT_HUMAN_DATA_STALE;
  m.fault_joint = 3;
  m.fault_text = "bus-off on can1";
  m.loop_period_s = 0.001;
  m.loop_cycles = 123'456'789;
  m.loop_latency_mean_s = 1.5e-5;
  m.loop_latency_p50_s = 1.2e-5;
  m.loop_latency_p99_s = 4.0e-5;
  m.loop_latency_max_s = 9.0e-5;
  m.missed_cycles = 2;
  m.plan_time_p50_s = 0.018;
  m.plan_time_p99_s = 0.024;
  m.plan_time_max_s = 0.031;
  m.can_errors = 11;
  m.can_missed_replies = 13;
  m.rejected_human_capsules = 17;
  m.rejected_scenes = 19;
  m.rejected_goals = 23;
  m.rejected_commands = 29;
  m.rejected_plans = 31;
  m.last_rejection = "goal outside workspace box";
  m.human_capsules_age_s = 0.04;
  m.scene_age_s = 12.5;
  m.goal_age_s = -1.0;
  m.plan_age_s = 0.01;
  m.robot_state_age_s = 0.001;
  m.goal_id = 41;
  m.goal_state = cosmik::status_t::GOAL_REACHED;
  m.goals_reached = 3;
  m.goal_position_error_m = 0.012;
  m.goal_orientation_error_rad = 0.05;
  m.rejected_human_keypoints = 37;
  m.phase = cosmik::status_t::PHASE_RUNNING;
  m.contact_brakes = 43;
  m.contact_brakes_worse = 47;
  m.contact_both_touch = 71;
  m.human_capsules_predicted = 6;
  m.rejected_foreign = 53;
  m.human_source = "rtmpose-cam0";
  m.human_sequence_gaps = 59;
  m.can_unexpected_frames = 61;
  m.can_last_unexpected_id = 0x141;
  m.separation_m = 0.1875;
  m.protective_separation_m = 0.25;
  m.speed_scale = 0.5;
  m.speed_scaled_cycles = 67;
  m.contacts = 2;
  m.contact_joint = 4;
  m.contact_torque_Nm = -12.75;
  m.black_box_path = "/var/lib/cosmik/black_box/black-box-20250614T101502.123Z-contact.lcmlog";
  return m;
}

inline cosmik::black_box_cycle_t makeBlackBoxCycle() {
  cosmik::black_box_cycle_t m;
  m.utime = 8'000'123;
  m.cycle = 123'457;
  m.mode = cosmik::robot_state_t::MODE_FAULT;
  m.fault_flags = cosmik::status_t::FAULT_CONTACT;
  m.fault_joint = 4;
  m.events = (1 << 5) | (1 << 8);  // kEventFault | kEventContact
  m.n_joints = 7;
  m.q_rad = seq(7, 0.1, 0.1);
  m.v_rad_s = seq(7, -0.3, 0.05);
  m.tau_measured_Nm = seq(7, 10.0, -2.5);
  m.q_ref_rad = seq(7, 0.125, 0.1);
  m.v_ref_rad_s = seq(7, -0.25, 0.05);
  m.a_ref_rad_s2 = seq(7, 1.5, -0.5);
  m.tau_commanded_Nm = seq(7, 9.5, -2.25);
  m.external_torque_Nm = seq(7, -1.0, 0.75);
  m.plan_sequence = 250;
  m.separation_m = -1.0;
  m.protective_separation_m = 0.3125;
  m.approach_speed_m_s = 0.375;
  m.speed_scale = 0.0;
  m.near_person_speed_m_s = 0.125;
  m.contact_joint = 4;
  return m;
}

}  // namespace cosmik::lcmtypes::samples
