// Writes the seed inputs of fuzz_daemon_inputs (format: daemon_input_format.hpp): valid messages of
// the five types the daemon receives, stamped fresh for the fuzzer's receive time, and near-valid
// ones that each break one rule (frame, radius, age, earliest utime, quaternion, joint limit,
// command code).
// Run by run-fuzzers into the scratch corpus; the copies under corpus/fuzz_daemon_inputs/ are its output.
//   make_daemon_input_seeds DIR
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

#include "tests/daemon/human_input/keypoint_messages.hpp"
#include "tests/fuzz/daemon_input_format.hpp"
#include "tests/lcmtypes/sample_messages.hpp"

namespace {

using namespace cosmik;
using namespace cosmik::lcmtypes::samples;
using fuzz::DaemonInput;

constexpr std::int64_t kFreshUtime = fuzz::kFuzzReceiveTime.wall_us - 20'000;  ///< 20 ms of transport

template <class Msg>
bool write(const std::string& dir, const std::string& name, DaemonInput kind, const Msg& msg) {
  std::vector<char> buf(1 + static_cast<std::size_t>(msg.getEncodedSize()));
  buf[0] = static_cast<char>(kind);
  const int size = static_cast<int>(buf.size()) - 1;
  if (msg.encode(buf.data() + 1, 0, size) != size) return false;
  std::ofstream out(dir + "/" + name, std::ios::binary);
  out.write(buf.data(), static_cast<std::streamsize>(buf.size()));
  return static_cast<bool>(out);
}

/// n points in front of the robot, inside the default human box (the samples' rows are not). [m]
std::vector<std::vector<double>> pointsInBox(int n, double z_m) {
  std::vector<std::vector<double>> p;
  for (int i = 0; i < n; ++i) p.push_back({0.8 + 0.01 * i, -0.3 + 0.01 * i, z_m});
  return p;
}

human_capsules_t capsules(int n, bool with_std) {
  human_capsules_t m = makeCapsules(n, with_std);
  m.utime = kFreshUtime;
  m.p_a_m = pointsInBox(n, 0.4);
  m.p_b_m = pointsInBox(n, 0.7);
  m.radius_m.assign(static_cast<std::size_t>(n), 0.05);
  return m;
}

scene_t scene() {
  scene_t m = makeScene();
  m.capsule_p_a_m = pointsInBox(m.n_capsules, 0.1);
  m.capsule_p_b_m = pointsInBox(m.n_capsules, 0.2);
  m.sphere_center_m = pointsInBox(m.n_spheres, 0.5);
  m.box_center_m = pointsInBox(m.n_boxes, -0.05);
  m.box_half_extents_m.assign(static_cast<std::size_t>(m.n_boxes), {0.3, 0.3, 0.05});
  return m;
}

goal_t poseGoal() {
  goal_t m = makeGoal();
  m.type = goal_t::TYPE_EE_POSE;
  m.n_joints = 0;
  m.q_rad.clear();
  return m;
}

goal_t jointGoal() {
  goal_t m = makeGoal();
  m.q_rad = {0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785};  // the Panda's ready pose
  return m;
}

command_t command(std::int8_t code) {
  command_t m = makeCommand();
  m.command = code;
  return m;
}

human_keypoints_t keypoints(int persons, float confidence) {
  human_keypoints_t m = human_input::testing::keypointsMessage(kFreshUtime);
  for (int p = 0; p < persons; ++p) human_input::testing::addPerson(m, p, 1.0, -0.8 + 0.8 * p, confidence);
  return m;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s DIR\n", argv[0]);
    return 2;
  }
  const std::string dir = argv[1];
  human_capsules_t other_frame = capsules(5, false);
  other_frame.frame_id = "camera";
  human_capsules_t too_wide = capsules(5, true);
  too_wide.radius_m[2] = 0.6;
  human_capsules_t stale = capsules(5, false);
  stale.utime = fuzz::kFuzzReceiveTime.wall_us - 300'000;
  human_capsules_t earliest = capsules(5, false);
  earliest.utime = std::numeric_limits<std::int64_t>::min();
  scene_t skewed_box = scene();
  skewed_box.box_quat_wxyz[1] = {0.5, 0.5, 0.5, 0.6};
  goal_t out_of_limits = jointGoal();
  out_of_limits.q_rad[3] = 0.0;
  human_keypoints_t sample_keypoints = makeKeypoints();
  sample_keypoints.utime = kFreshUtime;
  human_keypoints_t nan_wrist = keypoints(1, 0.9F);
  nan_wrist.p_m[9][0] = std::numeric_limits<double>::quiet_NaN();

  const bool ok = write(dir, "human_capsules_t", DaemonInput::kHumanCapsules, capsules(5, true)) &&
                  write(dir, "human_capsules_t_max", DaemonInput::kHumanCapsules, capsules(daemon::kMaxHumanCapsules, false)) &&
                  write(dir, "human_capsules_t_frame", DaemonInput::kHumanCapsules, other_frame) &&
                  write(dir, "human_capsules_t_radius", DaemonInput::kHumanCapsules, too_wide) &&
                  write(dir, "human_capsules_t_stale", DaemonInput::kHumanCapsules, stale) &&
                  write(dir, "human_capsules_t_earliest", DaemonInput::kHumanCapsules, earliest) &&
                  write(dir, "scene_t", DaemonInput::kScene, scene()) &&
                  write(dir, "scene_t_quaternion", DaemonInput::kScene, skewed_box) &&
                  write(dir, "goal_t_pose", DaemonInput::kGoal, poseGoal()) &&
                  write(dir, "goal_t_joint", DaemonInput::kGoal, jointGoal()) &&
                  write(dir, "goal_t_joint_limit", DaemonInput::kGoal, out_of_limits) &&
                  write(dir, "command_t_stop", DaemonInput::kCommand, command(command_t::COMMAND_STOP)) &&
                  write(dir, "command_t_enable", DaemonInput::kCommand, command(command_t::COMMAND_ENABLE)) &&
                  write(dir, "command_t_unknown", DaemonInput::kCommand, command(9)) &&
                  write(dir, "human_keypoints_t", DaemonInput::kHumanKeypoints, keypoints(2, 0.9F)) &&
                  write(dir, "human_keypoints_t_low_confidence", DaemonInput::kHumanKeypoints, keypoints(1, 0.3F)) &&
                  write(dir, "human_keypoints_t_nan", DaemonInput::kHumanKeypoints, nan_wrist) &&
                  write(dir, "human_keypoints_t_sample", DaemonInput::kHumanKeypoints, sample_keypoints);
  if (!ok) std::fprintf(stderr, "make_daemon_input_seeds: cannot write into %s\n", dir.c_str());
  return ok ? 0 : 1;
}
