// Every cosmik message survives encode/decode field by field, its encoded size matches the
// bytes written, and a truncated buffer is refused by decode. The wire sizes of two messages
// are also checked against a hand count of LCM's format (8-byte fingerprint, big-endian
// scalars, strings as int32 length incl. NUL + bytes + NUL).
#include <gtest/gtest.h>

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
#include "cosmik/scene_t.hpp"
#include "cosmik/status_t.hpp"
#include "tests/lcmtypes/sample_messages.hpp"

namespace {

using namespace cosmik::lcmtypes::samples;

template <class Msg>
std::vector<std::uint8_t> encodeChecked(const Msg& msg) {
  const int size = msg.getEncodedSize();
  EXPECT_GT(size, 8);
  std::vector<std::uint8_t> buf(static_cast<std::size_t>(size));
  EXPECT_EQ(msg.encode(buf.data(), 0, size), size);
  // One byte short: encode must refuse rather than write past the end.
  std::vector<std::uint8_t> small(static_cast<std::size_t>(size - 1));
  EXPECT_LT(msg.encode(small.data(), 0, size - 1), 0);
  return buf;
}

template <class Msg>
Msg roundTrip(const Msg& in) {
  const std::vector<std::uint8_t> buf = encodeChecked(in);
  Msg out;
  EXPECT_EQ(out.decode(buf.data(), 0, static_cast<int>(buf.size())), static_cast<int>(buf.size()));
  EXPECT_EQ(out.getEncodedSize(), in.getEncodedSize());
  return out;
}

/// decode must fail (< 0) for every proper prefix of a valid encoding.
template <class Msg>
void expectEveryTruncationRejected(const Msg& in) {
  const std::vector<std::uint8_t> buf = encodeChecked(in);
  for (int len = 0; len < static_cast<int>(buf.size()); ++len) {
    Msg out;
    EXPECT_LT(out.decode(buf.data(), 0, len), 0) << "prefix of " << len << " of " << buf.size() << " bytes";
  }
}

// --- human_keypoints_t -------------------------------------------------------------------

TEST(LcmHumanKeypoints, RoundTripKeepsEveryField) {
  const auto in = makeKeypoints();
  const auto out = roundTrip(in);
  EXPECT_EQ(out.utime, in.utime);
  EXPECT_EQ(out.source, in.source);
  EXPECT_EQ(out.sequence, in.sequence);
  EXPECT_EQ(out.frame_id, in.frame_id);
  EXPECT_EQ(out.n_keypoints, in.n_keypoints);
  EXPECT_EQ(out.name, in.name);
  EXPECT_EQ(out.person_id, in.person_id);
  EXPECT_EQ(out.p_m, in.p_m);
  EXPECT_EQ(out.confidence, in.confidence);
}

TEST(LcmHumanKeypoints, TruncatedBufferIsRejected) { expectEveryTruncationRejected(makeKeypoints()); }

// --- human_capsules_t --------------------------------------------------------------------

void expectSameCapsules(const cosmik::human_capsules_t& out, const cosmik::human_capsules_t& in) {
  EXPECT_EQ(out.utime, in.utime);
  EXPECT_EQ(out.source, in.source);
  EXPECT_EQ(out.sequence, in.sequence);
  EXPECT_EQ(out.frame_id, in.frame_id);
  EXPECT_EQ(out.n_capsules, in.n_capsules);
  EXPECT_EQ(out.p_a_m, in.p_a_m);
  EXPECT_EQ(out.p_b_m, in.p_b_m);
  EXPECT_EQ(out.radius_m, in.radius_m);
  EXPECT_EQ(out.body_part, in.body_part);
  EXPECT_EQ(out.n_position_std, in.n_position_std);
  EXPECT_EQ(out.position_std_m, in.position_std_m);
}

TEST(LcmHumanCapsules, RoundTripKeepsEveryField) {
  const auto in = makeCapsules(5, true);
  expectSameCapsules(roundTrip(in), in);
}

TEST(LcmHumanCapsules, RoundTripWithoutStdDevAndEmpty) {
  const auto a = makeCapsules(4, false);
  expectSameCapsules(roundTrip(a), a);
  const auto b = makeCapsules(0, false);
  expectSameCapsules(roundTrip(b), b);
}

TEST(LcmHumanCapsules, EncodedSizeMatchesHandCount) {
  const int n = 5;
  const auto m = makeCapsules(n, true);
  const int strings = (4 + 12 + 1) + (4 + 5 + 1);  // "cosmik-human", "world"
  const int expected = 8 + 8 + 8 + strings + 4 + n * (3 * 8 + 3 * 8 + 8 + 1) + 4 + n * 8;
  EXPECT_EQ(m.getEncodedSize(), expected);
  EXPECT_EQ(static_cast<int>(encodeChecked(m).size()), expected);
}

TEST(LcmHumanCapsules, TruncatedBufferIsRejected) { expectEveryTruncationRejected(makeCapsules(3, true)); }

TEST(LcmHumanCapsules, OtherTypeIsRejectedByFingerprint) {
  const auto buf = encodeChecked(makeCapsules(2, false));
  cosmik::scene_t scene;
  EXPECT_LT(scene.decode(buf.data(), 0, static_cast<int>(buf.size())), 0);
}

TEST(LcmHumanCapsules, BoundsAndPartIdsAreTheDocumentedOnes) {
  // Unary + reads the constants without odr-using them (lcm-gen emits no out-of-class definitions).
  EXPECT_EQ(+cosmik::human_capsules_t::MAX_CAPSULES, 64);
  EXPECT_EQ(+cosmik::human_capsules_t::PART_UNKNOWN, 0);
  EXPECT_EQ(+cosmik::human_capsules_t::PART_FOOT_RIGHT, 16);
}

// --- scene_t -----------------------------------------------------------------------------

TEST(LcmScene, RoundTripKeepsEveryField) {
  const auto in = makeScene();
  const auto out = roundTrip(in);
  EXPECT_EQ(out.utime, in.utime);
  EXPECT_EQ(out.sequence, in.sequence);
  EXPECT_EQ(out.frame_id, in.frame_id);
  EXPECT_EQ(out.n_capsules, in.n_capsules);
  EXPECT_EQ(out.capsule_p_a_m, in.capsule_p_a_m);
  EXPECT_EQ(out.capsule_p_b_m, in.capsule_p_b_m);
  EXPECT_EQ(out.capsule_radius_m, in.capsule_radius_m);
  EXPECT_EQ(out.n_spheres, in.n_spheres);
  EXPECT_EQ(out.sphere_center_m, in.sphere_center_m);
  EXPECT_EQ(out.sphere_radius_m, in.sphere_radius_m);
  EXPECT_EQ(out.n_boxes, in.n_boxes);
  EXPECT_EQ(out.box_center_m, in.box_center_m);
  EXPECT_EQ(out.box_quat_wxyz, in.box_quat_wxyz);
  EXPECT_EQ(out.box_half_extents_m, in.box_half_extents_m);
}

TEST(LcmScene, TruncatedBufferIsRejected) { expectEveryTruncationRejected(makeScene()); }

// --- goal_t ------------------------------------------------------------------------------

TEST(LcmGoal, RoundTripKeepsEveryField) {
  const auto in = makeGoal();
  const auto out = roundTrip(in);
  EXPECT_EQ(out.utime, in.utime);
  EXPECT_EQ(out.goal_id, in.goal_id);
  EXPECT_EQ(out.type, in.type);
  EXPECT_EQ(out.frame_id, in.frame_id);
  for (int i = 0; i < 3; ++i) EXPECT_EQ(out.p_frame_ee_m[i], in.p_frame_ee_m[i]) << i;
  for (int i = 0; i < 4; ++i) EXPECT_EQ(out.quat_frame_ee_wxyz[i], in.quat_frame_ee_wxyz[i]) << i;
  EXPECT_EQ(out.position_tolerance_m, in.position_tolerance_m);
  EXPECT_EQ(out.orientation_tolerance_rad, in.orientation_tolerance_rad);
  EXPECT_EQ(out.n_joints, in.n_joints);
  EXPECT_EQ(out.q_rad, in.q_rad);
  EXPECT_EQ(out.joint_tolerance_rad, in.joint_tolerance_rad);
}

TEST(LcmGoal, TruncatedBufferIsRejected) { expectEveryTruncationRejected(makeGoal()); }

// --- command_t ---------------------------------------------------------------------------

TEST(LcmCommand, RoundTripKeepsEveryField) {
  const auto in = makeCommand();
  const auto out = roundTrip(in);
  EXPECT_EQ(out.utime, in.utime);
  EXPECT_EQ(out.command, in.command);
  EXPECT_EQ(out.auth.client, in.auth.client);
  EXPECT_EQ(out.auth.counter, in.auth.counter);
  for (int i = 0; i < 32; ++i) EXPECT_EQ(out.auth.mac[i], in.auth.mac[i]);
}

TEST(LcmCommand, CodesAreDistinctAndNonZero) {
  const std::vector<int> codes = {+cosmik::command_t::COMMAND_ENABLE, +cosmik::command_t::COMMAND_DISABLE,
                                  +cosmik::command_t::COMMAND_HOLD, +cosmik::command_t::COMMAND_STOP,
                                  +cosmik::command_t::COMMAND_RESUME};
  for (std::size_t i = 0; i < codes.size(); ++i) {
    EXPECT_NE(codes[i], 0);  // a zero-filled message must not be a valid command
    for (std::size_t j = i + 1; j < codes.size(); ++j) EXPECT_NE(codes[i], codes[j]);
  }
}

TEST(LcmCommand, TruncatedBufferIsRejected) { expectEveryTruncationRejected(makeCommand()); }

// --- robot_state_t -----------------------------------------------------------------------

TEST(LcmRobotState, RoundTripKeepsEveryField) {
  const auto in = makeRobotState();
  const auto out = roundTrip(in);
  EXPECT_EQ(out.utime, in.utime);
  EXPECT_EQ(out.sequence, in.sequence);
  EXPECT_EQ(out.mode, in.mode);
  EXPECT_EQ(out.n_joints, in.n_joints);
  EXPECT_EQ(out.q_rad, in.q_rad);
  EXPECT_EQ(out.v_rad_s, in.v_rad_s);
  EXPECT_EQ(out.tau_measured_Nm, in.tau_measured_Nm);
  EXPECT_EQ(out.tau_commanded_Nm, in.tau_commanded_Nm);
  EXPECT_EQ(out.speed_scale, in.speed_scale);
  EXPECT_EQ(out.separation_m, in.separation_m);
  EXPECT_EQ(out.protective_separation_m, in.protective_separation_m);
}

TEST(LcmRobotState, EncodedSizeMatchesHandCount) {
  const auto m = makeRobotState();
  EXPECT_EQ(m.getEncodedSize(), 8 + 8 + 8 + 1 + 4 + 4 * 7 * 8 + 3 * 8);
}

TEST(LcmRobotState, TruncatedBufferIsRejected) { expectEveryTruncationRejected(makeRobotState()); }

// --- plan_t ------------------------------------------------------------------------------

TEST(LcmPlan, RoundTripKeepsEveryField) {
  const auto in = makePlan();
  const auto out = roundTrip(in);
  EXPECT_EQ(out.utime, in.utime);
  EXPECT_EQ(out.sequence, in.sequence);
  EXPECT_EQ(out.goal_id, in.goal_id);
  EXPECT_EQ(out.scoring, in.scoring);
  EXPECT_EQ(out.n_rollouts, in.n_rollouts);
  EXPECT_EQ(out.dt_s, in.dt_s);
  EXPECT_EQ(out.n_stages, in.n_stages);
  EXPECT_EQ(out.n_joints, in.n_joints);
  EXPECT_EQ(out.q_rad, in.q_rad);
  EXPECT_EQ(out.v_rad_s, in.v_rad_s);
  EXPECT_EQ(out.a_rad_s2, in.a_rad_s2);
  EXPECT_EQ(out.cost_min, in.cost_min);
  EXPECT_EQ(out.cost_mean, in.cost_mean);
  EXPECT_EQ(out.cost_max, in.cost_max);
  EXPECT_EQ(out.cost_plan, in.cost_plan);
  EXPECT_EQ(out.effective_samples, in.effective_samples);
  EXPECT_EQ(out.survival_min, in.survival_min);
  EXPECT_EQ(out.survival_mean, in.survival_mean);
  EXPECT_EQ(out.survival_max, in.survival_max);
  EXPECT_EQ(out.terminated_fraction, in.terminated_fraction);
  EXPECT_EQ(out.min_clearance_m, in.min_clearance_m);
  EXPECT_EQ(out.compute_time_s, in.compute_time_s);
}

TEST(LcmPlan, TruncatedBufferIsRejected) { expectEveryTruncationRejected(makePlan()); }

// --- status_t ----------------------------------------------------------------------------

TEST(LcmStatus, RoundTripKeepsEveryField) {
  const auto in = makeStatus();
  const auto out = roundTrip(in);
  EXPECT_EQ(out.utime, in.utime);
  EXPECT_EQ(out.sequence, in.sequence);
  EXPECT_EQ(out.mode, in.mode);
  EXPECT_EQ(out.fault_flags, in.fault_flags);
  EXPECT_EQ(out.fault_joint, in.fault_joint);
  EXPECT_EQ(out.fault_text, in.fault_text);
  EXPECT_EQ(out.loop_period_s, in.loop_period_s);
  EXPECT_EQ(out.loop_cycles, in.loop_cycles);
  EXPECT_EQ(out.loop_latency_mean_s, in.loop_latency_mean_s);
  EXPECT_EQ(out.loop_latency_p50_s, in.loop_latency_p50_s);
  EXPECT_EQ(out.loop_latency_p99_s, in.loop_latency_p99_s);
  EXPECT_EQ(out.loop_latency_max_s, in.loop_latency_max_s);
  EXPECT_EQ(out.missed_cycles, in.missed_cycles);
  EXPECT_EQ(out.plan_time_p50_s, in.plan_time_p50_s);
  EXPECT_EQ(out.plan_time_p99_s, in.plan_time_p99_s);
  EXPECT_EQ(out.plan_time_max_s, in.plan_time_max_s);
  EXPECT_EQ(out.can_errors, in.can_errors);
  EXPECT_EQ(out.can_missed_replies, in.can_missed_replies);
  EXPECT_EQ(out.rejected_human_capsules, in.rejected_human_capsules);
  EXPECT_EQ(out.rejected_scenes, in.rejected_scenes);
  EXPECT_EQ(out.rejected_goals, in.rejected_goals);
  EXPECT_EQ(out.rejected_commands, in.rejected_commands);
  EXPECT_EQ(out.rejected_plans, in.rejected_plans);
  EXPECT_EQ(out.last_rejection, in.last_rejection);
  EXPECT_EQ(out.human_capsules_age_s, in.human_capsules_age_s);
  EXPECT_EQ(out.scene_age_s, in.scene_age_s);
  EXPECT_EQ(out.goal_age_s, in.goal_age_s);
  EXPECT_EQ(out.plan_age_s, in.plan_age_s);
  EXPECT_EQ(out.robot_state_age_s, in.robot_state_age_s);
  EXPECT_EQ(out.goal_id, in.goal_id);
  EXPECT_EQ(out.goal_state, in.goal_state);
  EXPECT_EQ(out.goals_reached, in.goals_reached);
  EXPECT_EQ(out.goal_position_error_m, in.goal_position_error_m);
  EXPECT_EQ(out.goal_orientation_error_rad, in.goal_orientation_error_rad);
  EXPECT_EQ(out.rejected_human_keypoints, in.rejected_human_keypoints);
  EXPECT_EQ(out.phase, in.phase);
  EXPECT_EQ(out.contact_brakes, in.contact_brakes);
  EXPECT_EQ(out.contact_brakes_worse, in.contact_brakes_worse);
  EXPECT_EQ(out.contact_both_touch, in.contact_both_touch);
  EXPECT_EQ(out.human_capsules_predicted, in.human_capsules_predicted);
  EXPECT_EQ(out.rejected_foreign, in.rejected_foreign);
  EXPECT_EQ(out.human_source, in.human_source);
  EXPECT_EQ(out.human_sequence_gaps, in.human_sequence_gaps);
  EXPECT_EQ(out.can_unexpected_frames, in.can_unexpected_frames);
  EXPECT_EQ(out.can_last_unexpected_id, in.can_last_unexpected_id);
  EXPECT_EQ(out.separation_m, in.separation_m);
  EXPECT_EQ(out.protective_separation_m, in.protective_separation_m);
  EXPECT_EQ(out.speed_scale, in.speed_scale);
  EXPECT_EQ(out.speed_scaled_cycles, in.speed_scaled_cycles);
  EXPECT_EQ(out.contacts, in.contacts);
  EXPECT_EQ(out.contact_joint, in.contact_joint);
  EXPECT_EQ(out.contact_torque_Nm, in.contact_torque_Nm);
  EXPECT_EQ(out.black_box_path, in.black_box_path);
}

TEST(LcmStatus, FaultFlagsAreDistinctBits) {
  const std::vector<std::int32_t> bits = {
      +cosmik::status_t::FAULT_MISSED_REPLIES,    +cosmik::status_t::FAULT_BUS_OFF,
      +cosmik::status_t::FAULT_MOTOR,             +cosmik::status_t::FAULT_NONFINITE_FEEDBACK,
      +cosmik::status_t::FAULT_EXCHANGE_FAILED,   +cosmik::status_t::FAULT_POSITION_LIMIT,
      +cosmik::status_t::FAULT_VELOCITY_LIMIT,    +cosmik::status_t::FAULT_TORQUE_LIMIT,
      +cosmik::status_t::FAULT_NONFINITE_COMMAND, +cosmik::status_t::FAULT_PLANNER_HEARTBEAT,
      +cosmik::status_t::FAULT_HUMAN_DATA_STALE, +cosmik::status_t::FAULT_SECOND_MASTER,
      +cosmik::status_t::FAULT_ENCODER_JUMP,      +cosmik::status_t::FAULT_ENCODER_FROZEN,
      +cosmik::status_t::FAULT_START_POSE,        +cosmik::status_t::FAULT_CONTACT};
  std::int32_t all = 0;
  for (const std::int32_t b : bits) {
    EXPECT_EQ(b & (b - 1), 0) << b << " is not a single bit";
    EXPECT_EQ(all & b, 0) << b << " reused";
    all |= b;
  }
}

TEST(LcmStatus, TruncatedBufferIsRejected) { expectEveryTruncationRejected(makeStatus()); }

// --- black_box_cycle_t -------------------------------------------------------------------

TEST(LcmBlackBoxCycle, RoundTripKeepsEveryField) {
  const auto in = makeBlackBoxCycle();
  const auto out = roundTrip(in);
  EXPECT_EQ(out.utime, in.utime);
  EXPECT_EQ(out.cycle, in.cycle);
  EXPECT_EQ(out.mode, in.mode);
  EXPECT_EQ(out.fault_flags, in.fault_flags);
  EXPECT_EQ(out.fault_joint, in.fault_joint);
  EXPECT_EQ(out.events, in.events);
  EXPECT_EQ(out.n_joints, in.n_joints);
  EXPECT_EQ(out.q_rad, in.q_rad);
  EXPECT_EQ(out.v_rad_s, in.v_rad_s);
  EXPECT_EQ(out.tau_measured_Nm, in.tau_measured_Nm);
  EXPECT_EQ(out.q_ref_rad, in.q_ref_rad);
  EXPECT_EQ(out.v_ref_rad_s, in.v_ref_rad_s);
  EXPECT_EQ(out.a_ref_rad_s2, in.a_ref_rad_s2);
  EXPECT_EQ(out.tau_commanded_Nm, in.tau_commanded_Nm);
  EXPECT_EQ(out.external_torque_Nm, in.external_torque_Nm);
  EXPECT_EQ(out.plan_sequence, in.plan_sequence);
  EXPECT_EQ(out.separation_m, in.separation_m);
  EXPECT_EQ(out.protective_separation_m, in.protective_separation_m);
  EXPECT_EQ(out.approach_speed_m_s, in.approach_speed_m_s);
  EXPECT_EQ(out.speed_scale, in.speed_scale);
  EXPECT_EQ(out.near_person_speed_m_s, in.near_person_speed_m_s);
  EXPECT_EQ(out.contact_joint, in.contact_joint);
}

TEST(LcmBlackBoxCycle, EncodedSizeMatchesHandCount) {
  // utime, cycle, mode, fault_flags, fault_joint, events, n_joints, 8 joint arrays, plan, 5 doubles, contact_joint
  EXPECT_EQ(makeBlackBoxCycle().getEncodedSize(), 8 + 8 + 8 + 1 + 4 + 1 + 4 + 4 + 8 * 7 * 8 + 8 + 5 * 8 + 1);
}

TEST(LcmBlackBoxCycle, TruncatedBufferIsRejected) { expectEveryTruncationRejected(makeBlackBoxCycle()); }

}  // namespace
