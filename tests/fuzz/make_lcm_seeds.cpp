// Writes the seed inputs of fuzz_lcm_decode: the sample message of every cosmik type (the same as
// the lcmtypes tests use), encoded by the generated code, plus a few at their documented maxima.
// Run by run-fuzzers into the scratch corpus, so the seeds follow any change of a .lcm file
// (which changes its fingerprint); the copies under corpus/lcm_decode/ are its output.
//   make_lcm_seeds DIR
#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include "tests/lcmtypes/sample_messages.hpp"

namespace {

using namespace cosmik::lcmtypes::samples;

template <class Msg>
bool write(const std::string& dir, const std::string& name, const Msg& msg) {
  std::vector<char> buf(static_cast<std::size_t>(msg.getEncodedSize()));
  if (msg.encode(buf.data(), 0, static_cast<int>(buf.size())) != static_cast<int>(buf.size())) return false;
  std::ofstream out(dir + "/" + name, std::ios::binary);
  out.write(buf.data(), static_cast<std::streamsize>(buf.size()));
  return static_cast<bool>(out);
}

cosmik::plan_t maxPlan() {
  cosmik::plan_t m = makePlan();
  m.n_stages = m.MAX_STAGES;
  m.n_joints = m.MAX_JOINTS;
  m.q_rad = rows(m.n_stages, m.n_joints, 0.0);
  m.v_rad_s = rows(m.n_stages, m.n_joints, 1.0);
  m.a_rad_s2 = rows(m.n_stages, m.n_joints, 2.0);
  return m;
}

cosmik::black_box_cycle_t maxBlackBoxCycle() {
  cosmik::black_box_cycle_t m = makeBlackBoxCycle();
  m.n_joints = cosmik::robot_state_t::MAX_JOINTS;
  for (auto* v : {&m.q_rad, &m.v_rad_s, &m.tau_measured_Nm, &m.q_ref_rad, &m.v_ref_rad_s, &m.a_ref_rad_s2,
                  &m.tau_commanded_Nm, &m.external_torque_Nm})
    *v = seq(m.n_joints, 0.5, 0.25);
  return m;
}

cosmik::human_keypoints_t emptyKeypoints() {
  cosmik::human_keypoints_t m = makeKeypoints();
  m.source = "";
  m.n_keypoints = 0;
  m.name.clear();
  m.person_id.clear();
  m.p_m.clear();
  m.confidence.clear();
  return m;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s DIR\n", argv[0]);
    return 2;
  }
  const std::string dir = argv[1];
  cosmik::status_t long_text = makeStatus();
  long_text.fault_text = std::string(long_text.MAX_STRING_LENGTH, 'x');
  const bool ok = write(dir, "human_keypoints_t", makeKeypoints()) &&
                  write(dir, "human_keypoints_t_empty", emptyKeypoints()) &&
                  write(dir, "human_capsules_t", makeCapsules(5, true)) &&
                  write(dir, "human_capsules_t_max", makeCapsules(cosmik::human_capsules_t::MAX_CAPSULES, false)) &&
                  write(dir, "scene_t", makeScene()) && write(dir, "goal_t", makeGoal()) &&
                  write(dir, "command_t", makeCommand()) && write(dir, "robot_state_t", makeRobotState()) &&
                  write(dir, "plan_t", makePlan()) && write(dir, "plan_t_max", maxPlan()) &&
                  write(dir, "status_t", makeStatus()) && write(dir, "status_t_longest_text", long_text) &&
                  write(dir, "black_box_cycle_t", makeBlackBoxCycle()) &&
                  write(dir, "black_box_cycle_t_max", maxBlackBoxCycle());
  if (!ok) std::fprintf(stderr, "make_lcm_seeds: cannot write into %s\n", dir.c_str());
  return ok ? 0 : 1;
}
