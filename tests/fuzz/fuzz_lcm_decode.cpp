// Every cosmik LCM message through decodeChecked(): each input is offered as every type (the
// fingerprint picks at most one). Accepted datagrams must decode to counts within the documented
// maxima and re-encode to the very same bytes.
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include "lcmtypes/wire_check.hpp"
#include "tests/fuzz/fuzz_check.hpp"

namespace {

using namespace cosmik;

template <class T>
bool sized(const std::vector<T>& v, int n) {
  return static_cast<int>(v.size()) == n;
}
template <class T>
bool sized(const std::vector<std::vector<T>>& v, int n, int m) {
  if (!sized(v, n)) return false;
  for (const auto& row : v) {
    if (!sized(row, m)) return false;
  }
  return true;
}
bool shortString(const std::string& s, int max_chars) { return static_cast<int>(s.size()) <= max_chars; }

void checkCounts(const human_keypoints_t& m) {
  FUZZ_CHECK(m.n_keypoints >= 0 && m.n_keypoints <= m.MAX_KEYPOINTS);
  FUZZ_CHECK(sized(m.name, m.n_keypoints) && sized(m.person_id, m.n_keypoints) &&
             sized(m.p_m, m.n_keypoints, 3) && sized(m.confidence, m.n_keypoints));
  FUZZ_CHECK(shortString(m.source, m.MAX_STRING_LENGTH) && shortString(m.frame_id, m.MAX_STRING_LENGTH));
  for (const auto& s : m.name) FUZZ_CHECK(shortString(s, m.MAX_STRING_LENGTH));
}
void checkCounts(const human_capsules_t& m) {
  FUZZ_CHECK(m.n_capsules >= 0 && m.n_capsules <= m.MAX_CAPSULES);
  FUZZ_CHECK(m.n_position_std >= 0 && m.n_position_std <= m.MAX_CAPSULES);
  FUZZ_CHECK(sized(m.p_a_m, m.n_capsules, 3) && sized(m.p_b_m, m.n_capsules, 3) &&
             sized(m.radius_m, m.n_capsules) && sized(m.body_part, m.n_capsules) &&
             sized(m.position_std_m, m.n_position_std));
  FUZZ_CHECK(shortString(m.source, m.MAX_STRING_LENGTH) && shortString(m.frame_id, m.MAX_STRING_LENGTH));
}
void checkCounts(const scene_t& m) {
  FUZZ_CHECK(m.n_capsules >= 0 && m.n_capsules <= m.MAX_CAPSULES);
  FUZZ_CHECK(m.n_spheres >= 0 && m.n_spheres <= m.MAX_SPHERES);
  FUZZ_CHECK(m.n_boxes >= 0 && m.n_boxes <= m.MAX_BOXES);
  FUZZ_CHECK(sized(m.capsule_p_a_m, m.n_capsules, 3) && sized(m.capsule_p_b_m, m.n_capsules, 3) &&
             sized(m.capsule_radius_m, m.n_capsules));
  FUZZ_CHECK(sized(m.sphere_center_m, m.n_spheres, 3) && sized(m.sphere_radius_m, m.n_spheres));
  FUZZ_CHECK(sized(m.box_center_m, m.n_boxes, 3) && sized(m.box_quat_wxyz, m.n_boxes, 4) &&
             sized(m.box_half_extents_m, m.n_boxes, 3));
  FUZZ_CHECK(shortString(m.frame_id, m.MAX_STRING_LENGTH) && shortString(m.auth.client, m.auth.MAX_STRING_LENGTH));
}
void checkCounts(const goal_t& m) {
  FUZZ_CHECK(m.n_joints >= 0 && m.n_joints <= m.MAX_JOINTS && sized(m.q_rad, m.n_joints));
  FUZZ_CHECK(shortString(m.frame_id, m.MAX_STRING_LENGTH) && shortString(m.auth.client, m.auth.MAX_STRING_LENGTH));
}
void checkCounts(const command_t& m) { FUZZ_CHECK(shortString(m.auth.client, m.auth.MAX_STRING_LENGTH)); }
void checkCounts(const robot_state_t& m) {
  FUZZ_CHECK(m.n_joints >= 0 && m.n_joints <= m.MAX_JOINTS);
  FUZZ_CHECK(sized(m.q_rad, m.n_joints) && sized(m.v_rad_s, m.n_joints) &&
             sized(m.tau_measured_Nm, m.n_joints) && sized(m.tau_commanded_Nm, m.n_joints));
}
void checkCounts(const plan_t& m) {
  FUZZ_CHECK(m.n_stages >= 0 && m.n_stages <= m.MAX_STAGES);
  FUZZ_CHECK(m.n_joints >= 0 && m.n_joints <= m.MAX_JOINTS);
  FUZZ_CHECK(sized(m.q_rad, m.n_stages, m.n_joints) && sized(m.v_rad_s, m.n_stages, m.n_joints) &&
             sized(m.a_rad_s2, m.n_stages, m.n_joints));
}
void checkCounts(const status_t& m) {
  FUZZ_CHECK(shortString(m.fault_text, m.MAX_STRING_LENGTH) && shortString(m.last_rejection, m.MAX_STRING_LENGTH) &&
             shortString(m.human_source, m.MAX_STRING_LENGTH) && shortString(m.black_box_path, m.MAX_STRING_LENGTH));
}
void checkCounts(const black_box_cycle_t& m) {
  FUZZ_CHECK(m.n_joints >= 0 && m.n_joints <= robot_state_t::MAX_JOINTS);
  FUZZ_CHECK(sized(m.q_rad, m.n_joints) && sized(m.v_rad_s, m.n_joints) && sized(m.tau_measured_Nm, m.n_joints) &&
             sized(m.q_ref_rad, m.n_joints) && sized(m.v_ref_rad_s, m.n_joints) && sized(m.a_ref_rad_s2, m.n_joints) &&
             sized(m.tau_commanded_Nm, m.n_joints) && sized(m.external_torque_Nm, m.n_joints));
}

template <class Msg>
void decodeAs(const std::uint8_t* data, std::size_t size) {
  Msg msg;
  const lcmtypes::WireCheck check = lcmtypes::decodeChecked(data, static_cast<int>(size), msg);
  if (!check.ok) {
    FUZZ_CHECK(check.reason != nullptr && *check.reason != '\0');
    // What the check lets through, LCM's decode must consume exactly.
    FUZZ_CHECK(std::strcmp(check.reason, "decode failed") != 0);
    return;
  }
  checkCounts(msg);
  const int encoded_size = msg.getEncodedSize();
  FUZZ_CHECK(encoded_size == static_cast<int>(size));
  std::vector<std::uint8_t> again(size);
  FUZZ_CHECK(msg.encode(again.data(), 0, encoded_size) == encoded_size);
  FUZZ_CHECK(std::memcmp(again.data(), data, size) == 0);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size > 1 << 20) return -1;  // far above any valid message; keeps the int length exact
  decodeAs<human_keypoints_t>(data, size);
  decodeAs<human_capsules_t>(data, size);
  decodeAs<scene_t>(data, size);
  decodeAs<goal_t>(data, size);
  decodeAs<command_t>(data, size);
  decodeAs<robot_state_t>(data, size);
  decodeAs<plan_t>(data, size);
  decodeAs<status_t>(data, size);
  decodeAs<black_box_cycle_t>(data, size);
  return 0;
}
