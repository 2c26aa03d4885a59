// checkWire accepts exactly the encodings the generated code produces and refuses, before any
// decode, what would make LCM's decode allocate or read out of bounds.
#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include "lcmtypes/wire_check.hpp"
#include "tests/lcmtypes/sample_messages.hpp"

namespace {

using namespace cosmik::lcmtypes::samples;
using cosmik::lcmtypes::checkWire;
using cosmik::lcmtypes::decodeChecked;
using cosmik::lcmtypes::WireCheck;

template <class Msg>
std::vector<std::uint8_t> encode(const Msg& msg) {
  std::vector<std::uint8_t> buf(static_cast<std::size_t>(msg.getEncodedSize()));
  EXPECT_EQ(msg.encode(buf.data(), 0, static_cast<int>(buf.size())), static_cast<int>(buf.size()));
  return buf;
}

template <class Msg>
WireCheck check(const std::vector<std::uint8_t>& buf) {
  return checkWire(buf.data(), static_cast<int>(buf.size()), static_cast<const Msg*>(nullptr));
}

void putInt32(std::vector<std::uint8_t>& buf, std::size_t at, std::int32_t v) {
  const auto u = static_cast<std::uint32_t>(v);
  for (int i = 0; i < 4; ++i) buf[at + static_cast<std::size_t>(i)] = static_cast<std::uint8_t>(u >> (24 - 8 * i));
}

/// Valid encodings pass; every proper prefix and one trailing byte fail.
template <class Msg>
void expectExactlyTheEncodingAccepted(const Msg& msg) {
  std::vector<std::uint8_t> buf = encode(msg);
  const WireCheck ok = check<Msg>(buf);
  EXPECT_TRUE(ok.ok) << ok.reason;
  for (std::size_t len = 0; len < buf.size(); ++len) {
    const std::vector<std::uint8_t> prefix(buf.begin(), buf.begin() + static_cast<std::ptrdiff_t>(len));
    EXPECT_FALSE(check<Msg>(prefix).ok) << "prefix of " << len << " bytes";
  }
  buf.push_back(0);
  EXPECT_FALSE(check<Msg>(buf).ok);
}

TEST(LcmWireCheck, AcceptsEveryValidMessageAndNoPrefix) {
  expectExactlyTheEncodingAccepted(makeKeypoints());
  expectExactlyTheEncodingAccepted(makeCapsules(5, true));
  expectExactlyTheEncodingAccepted(makeCapsules(0, false));
  expectExactlyTheEncodingAccepted(makeScene());
  expectExactlyTheEncodingAccepted(makeGoal());
  expectExactlyTheEncodingAccepted(makeCommand());
  expectExactlyTheEncodingAccepted(makeRobotState());
  expectExactlyTheEncodingAccepted(makePlan());
  expectExactlyTheEncodingAccepted(makeRollouts(3, 4));
  expectExactlyTheEncodingAccepted(makeRollouts(0, 4));
  expectExactlyTheEncodingAccepted(makeStatus());
  expectExactlyTheEncodingAccepted(makeBlackBoxCycle());
}

TEST(LcmWireCheck, AcceptsTheDocumentedMaxima) {
  EXPECT_TRUE(check<cosmik::human_capsules_t>(encode(makeCapsules(cosmik::human_capsules_t::MAX_CAPSULES, true))).ok);
  auto plan = makePlan();
  plan.n_stages = cosmik::plan_t::MAX_STAGES;
  plan.n_joints = cosmik::plan_t::MAX_JOINTS;
  plan.q_rad = rows(plan.n_stages, plan.n_joints, 0.0);
  plan.v_rad_s = plan.q_rad;
  plan.a_rad_s2 = plan.q_rad;
  EXPECT_TRUE(check<cosmik::plan_t>(encode(plan)).ok);
  EXPECT_TRUE(check<cosmik::rollouts_t>(
                  encode(makeRollouts(cosmik::rollouts_t::MAX_ROLLOUTS, cosmik::rollouts_t::MAX_STAGES)))
                  .ok);
}

TEST(LcmWireCheck, RefusesCountsAboveTheirMaximum) {
  EXPECT_FALSE(check<cosmik::rollouts_t>(encode(makeRollouts(cosmik::rollouts_t::MAX_ROLLOUTS + 1, 2))).ok);
  EXPECT_FALSE(check<cosmik::rollouts_t>(encode(makeRollouts(1, cosmik::rollouts_t::MAX_STAGES + 1))).ok);
  EXPECT_FALSE(
      check<cosmik::human_capsules_t>(encode(makeCapsules(cosmik::human_capsules_t::MAX_CAPSULES + 1, false))).ok);
  auto state = makeRobotState();
  state.n_joints = cosmik::robot_state_t::MAX_JOINTS + 1;
  for (auto* v : {&state.q_rad, &state.v_rad_s, &state.tau_measured_Nm, &state.tau_commanded_Nm}) v->resize(17, 0.5);
  EXPECT_FALSE(check<cosmik::robot_state_t>(encode(state)).ok);
  auto cycle = makeBlackBoxCycle();  // bounded like robot_state_t
  cycle.n_joints = cosmik::robot_state_t::MAX_JOINTS + 1;
  for (auto* v : {&cycle.q_rad, &cycle.v_rad_s, &cycle.tau_measured_Nm, &cycle.q_ref_rad, &cycle.v_ref_rad_s,
                  &cycle.a_ref_rad_s2, &cycle.tau_commanded_Nm, &cycle.external_torque_Nm})
    v->resize(17, 0.5);
  EXPECT_FALSE(check<cosmik::black_box_cycle_t>(encode(cycle)).ok);
}

TEST(LcmWireCheck, RefusesHostileCountsWithoutTheBytesBehindThem) {
  // Empty capsules message: its last 8 bytes are n_capsules and n_position_std.
  const std::vector<std::uint8_t> base = encode(makeCapsules(0, false));
  for (const std::int32_t hostile : {-1, 0x7fffffff, +cosmik::human_capsules_t::MAX_CAPSULES}) {
    for (const std::size_t at : {base.size() - 8, base.size() - 4}) {
      std::vector<std::uint8_t> buf = base;
      putInt32(buf, at, hostile);
      EXPECT_FALSE(check<cosmik::human_capsules_t>(buf).ok) << hostile << " at " << at;
    }
  }
  // Plan with n_joints = 0 and a huge n_stages: LCM would allocate n_stages vectors from 0 bytes.
  auto plan = makePlan();
  plan.n_stages = 0;
  plan.n_joints = 0;
  plan.q_rad.clear();
  plan.v_rad_s.clear();
  plan.a_rad_s2.clear();
  std::vector<std::uint8_t> buf = encode(plan);
  ASSERT_TRUE(check<cosmik::plan_t>(buf).ok);
  putInt32(buf, buf.size() - 11 * 8 - 8, 0x7fffffff);  // n_stages, followed by n_joints and 11 doubles
  const WireCheck refused = check<cosmik::plan_t>(buf);
  EXPECT_FALSE(refused.ok);
  EXPECT_NE(std::string(refused.reason).find("count"), std::string::npos) << refused.reason;
}

TEST(LcmWireCheck, RefusesBadStrings) {
  const auto command = makeCommand();  // hash, utime, command, then auth.client
  constexpr std::size_t kClientAt = 8 + 8 + 1;
  std::vector<std::uint8_t> zero_length = encode(command);
  putInt32(zero_length, kClientAt, 0);
  EXPECT_FALSE(check<cosmik::command_t>(zero_length).ok);

  std::vector<std::uint8_t> no_nul = encode(command);
  no_nul[kClientAt + 4 + command.auth.client.size()] = 'x';
  EXPECT_FALSE(check<cosmik::command_t>(no_nul).ok);

  std::vector<std::uint8_t> inner_nul = encode(command);  // would decode to a string that re-encodes short
  inner_nul[kClientAt + 4 + 3] = 0;
  const WireCheck refused = check<cosmik::command_t>(inner_nul);
  EXPECT_FALSE(refused.ok);
  EXPECT_NE(std::string(refused.reason).find("NUL"), std::string::npos) << refused.reason;

  auto long_client = command;
  long_client.auth.client = std::string(cosmik::operator_auth_t::MAX_STRING_LENGTH, 'a');
  EXPECT_TRUE(check<cosmik::command_t>(encode(long_client)).ok);
  long_client.auth.client.push_back('a');
  EXPECT_FALSE(check<cosmik::command_t>(encode(long_client)).ok);
}

TEST(LcmWireCheck, RefusesAnotherTypesFingerprint) {
  EXPECT_FALSE(check<cosmik::scene_t>(encode(makeCapsules(1, false))).ok);
  EXPECT_FALSE(check<cosmik::status_t>(encode(makeRobotState())).ok);
}

TEST(LcmWireCheck, DecodeCheckedDecodesOnlyWhatPasses) {
  const auto in = makeCapsules(3, true);
  std::vector<std::uint8_t> buf = encode(in);
  cosmik::human_capsules_t out;
  ASSERT_TRUE(decodeChecked(buf.data(), static_cast<int>(buf.size()), out).ok);
  EXPECT_EQ(out.p_a_m, in.p_a_m);
  EXPECT_EQ(out.position_std_m, in.position_std_m);

  cosmik::human_capsules_t untouched;
  untouched.sequence = 99;
  putInt32(buf, buf.size() - 3 * 8 - 4, -5);  // n_position_std
  EXPECT_FALSE(decodeChecked(buf.data(), static_cast<int>(buf.size()), untouched).ok);
  EXPECT_EQ(untouched.sequence, 99);
}

}  // namespace
