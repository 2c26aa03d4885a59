// The daemon's checks of its LCM inputs, fed exactly as its LCM thread feeds them
// (daemon/lcm_io/lcm_bridge.cpp): decodeChecked, then checkHumanCapsules / checkScene /
// checkGoal / checkCommand, and for human_keypoints_t capsulesFromKeypoints (readKeypointFrame
// and the body model) then checkHumanCapsules. Byte 0 picks the type (daemon_input_format.hpp).
// What a check accepts must be finite, inside the configured boxes and within capacity; what it
// rejects leaves the output alone.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>

#include "cosmik/human_keypoints_t.hpp"
#include "daemon/config/daemon_config.hpp"
#include "daemon/human_input/capsule_builder.hpp"
#include "daemon/inputs/input_validation.hpp"
#include "daemon/inputs/keypoint_capsules.hpp"
#include "lcmtypes/wire_check.hpp"
#include "tests/fuzz/daemon_input_format.hpp"
#include "tests/fuzz/fuzz_check.hpp"

namespace {

using namespace cosmik;
using daemon::DaemonConfig;
using fuzz::kFuzzReceiveTime;

const DaemonConfig* g_config = nullptr;

template <std::size_t N>
bool finiteAll(const std::array<double, N>& v) {
  return std::all_of(v.begin(), v.end(), [](double x) { return std::isfinite(x); });
}
bool inside(const daemon::WorldBox& box, const std::array<double, 3>& p) {
  return box.contains(Eigen::Vector3d(p[0], p[1], p[2]));
}
bool unit(const std::array<double, 4>& q) {
  return finiteAll(q) && std::abs(std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]) - 1.0) < 1e-9;
}

void checkHumanFrame(const daemon::HumanFrame& f, const daemon::HumanInputConfig& h) {
  FUZZ_CHECK(f.n >= 0 && f.n <= daemon::kMaxHumanCapsules);
  FUZZ_CHECK(f.receive_ns == kFuzzReceiveTime.monotonic_ns && f.capture_ns <= f.receive_ns);
  // Uncertainty may grow a radius by uncertainty.sigmas standard deviations of at most max_radius_m.
  const double max_radius_m = h.max_radius_m * (1.0 + h.uncertainty.sigmas);
  for (int i = 0; i < f.n; ++i) {
    const daemon::WorldCapsule& c = f.capsules[static_cast<std::size_t>(i)];
    FUZZ_CHECK(finiteAll(c.p_a_m) && finiteAll(c.p_b_m) && inside(h.box, c.p_a_m) && inside(h.box, c.p_b_m));
    FUZZ_CHECK(std::isfinite(c.radius_m) && c.radius_m > 0.0 && c.radius_m <= max_radius_m);
    FUZZ_CHECK(c.position_std_m >= 0.0 && c.position_std_m <= h.max_radius_m);
  }
}

void humanCapsules(const std::uint8_t* data, int size) {
  human_capsules_t msg;
  if (!lcmtypes::decodeChecked(data, size, msg).ok) return;
  auto frame = std::make_unique<daemon::HumanFrame>();
  if (!daemon::checkHumanCapsules(msg, g_config->human, kFuzzReceiveTime, *frame).empty()) {
    FUZZ_CHECK(frame->receive_ns == 0 && frame->n == 0);  // a rejection keeps the last good frame
    return;
  }
  checkHumanFrame(*frame, g_config->human);
  for (int i = 0; i < frame->n; ++i) {
    const auto si = static_cast<std::size_t>(i);
    FUZZ_CHECK(msg.radius_m[si] > 0.0 && msg.radius_m[si] <= g_config->human.max_radius_m);
  }
}

void humanKeypoints(const std::uint8_t* data, int size) {
  human_keypoints_t msg;
  if (!lcmtypes::decodeChecked(data, size, msg).ok) return;
  // A fresh builder per input keeps runs reproducible; the daemon keeps one across frames.
  human_input::CapsuleBuilder builder(g_config->human.body_model);
  daemon::KeypointScratch scratch;
  human_capsules_t caps;
  if (!daemon::capsulesFromKeypoints(msg, builder, scratch, caps).empty()) return;
  for (const auto& person : scratch.frame.persons) {
    FUZZ_CHECK(person.person_id >= 0);
    for (const auto& k : person.keypoints) {
      FUZZ_CHECK(k.confidence >= 0.0 && k.confidence <= 1.0);
      FUZZ_CHECK(k.confidence == 0.0 || k.p_frame_m.allFinite());
    }
  }
  FUZZ_CHECK(caps.n_capsules >= 0 && caps.n_capsules <= daemon::kMaxHumanCapsules);
  auto out = std::make_unique<daemon::HumanFrame>();
  if (!daemon::checkHumanCapsules(caps, g_config->human, kFuzzReceiveTime, *out).empty()) return;
  FUZZ_CHECK(out->n == caps.n_capsules);
  checkHumanFrame(*out, g_config->human);
}

void scene(const std::uint8_t* data, int size) {
  scene_t msg;
  if (!lcmtypes::decodeChecked(data, size, msg).ok) return;
  auto f = std::make_unique<daemon::SceneFrame>();
  if (!daemon::checkScene(msg, g_config->human, kFuzzReceiveTime, *f).empty()) {
    FUZZ_CHECK(f->receive_ns == 0 && f->n_capsules == 0 && f->n_spheres == 0 && f->n_boxes == 0);
    return;
  }
  const daemon::WorldBox& box = g_config->human.box;
  FUZZ_CHECK(f->n_capsules >= 0 && f->n_capsules <= daemon::kMaxSceneCapsules);
  FUZZ_CHECK(f->n_spheres >= 0 && f->n_spheres <= daemon::kMaxSceneSpheres);
  FUZZ_CHECK(f->n_boxes >= 0 && f->n_boxes <= daemon::kMaxSceneBoxes);
  for (int i = 0; i < f->n_capsules; ++i) {
    const daemon::WorldCapsule& c = f->capsules[static_cast<std::size_t>(i)];
    FUZZ_CHECK(finiteAll(c.p_a_m) && finiteAll(c.p_b_m) && inside(box, c.p_a_m) && inside(box, c.p_b_m));
    FUZZ_CHECK(std::isfinite(c.radius_m) && c.radius_m > 0.0 && c.radius_m <= 10.0);
  }
  for (int i = 0; i < f->n_spheres; ++i) {
    const daemon::WorldSphere& s = f->spheres[static_cast<std::size_t>(i)];
    FUZZ_CHECK(finiteAll(s.center_m) && inside(box, s.center_m));
    FUZZ_CHECK(std::isfinite(s.radius_m) && s.radius_m > 0.0 && s.radius_m <= 10.0);
  }
  for (int i = 0; i < f->n_boxes; ++i) {
    const daemon::WorldBoxObstacle& b = f->boxes[static_cast<std::size_t>(i)];
    FUZZ_CHECK(finiteAll(b.center_m) && inside(box, b.center_m) && unit(b.quat_wxyz));
    for (double h : b.half_extents_m) FUZZ_CHECK(std::isfinite(h) && h > 0.0 && h <= 10.0);
  }
}

void goal(const std::uint8_t* data, int size) {
  goal_t msg;
  if (!lcmtypes::decodeChecked(data, size, msg).ok) return;
  daemon::GoalFrame g;
  if (!daemon::checkGoal(msg, g_config->robot, g_config->goals, kFuzzReceiveTime, g).empty()) {
    FUZZ_CHECK(g.goal_id == -1 && g.receive_ns == 0);
    return;
  }
  FUZZ_CHECK(g.goal_id == msg.goal_id && g.receive_ns == kFuzzReceiveTime.monotonic_ns);
  if (g.joint_goal) {
    const auto& joints = g_config->robot.model.joints;
    FUZZ_CHECK(g.dof == g_config->robot.model.dof() && g.dof <= static_cast<int>(g.q_rad.size()));
    for (int j = 0; j < g.dof; ++j) {
      const double q = g.q_rad[static_cast<std::size_t>(j)];
      const auto& l = joints[static_cast<std::size_t>(j)].limits;
      FUZZ_CHECK(std::isfinite(q) && q >= l.q_min_rad && q <= l.q_max_rad);
    }
    FUZZ_CHECK(std::isfinite(g.joint_tolerance_rad) && g.joint_tolerance_rad > 0.0 && g.joint_tolerance_rad <= 0.5);
  } else {
    FUZZ_CHECK(finiteAll(g.p_world_tcp_m) && inside(g_config->goals.box, g.p_world_tcp_m));
    FUZZ_CHECK(unit(g.quat_world_tcp_wxyz));
    FUZZ_CHECK(g.position_tolerance_m > 0.0 && g.position_tolerance_m <= g_config->goals.max_position_tolerance_m);
    FUZZ_CHECK(g.orientation_tolerance_rad > 0.0 && g.orientation_tolerance_rad <= M_PI);
  }
}

void command(const std::uint8_t* data, int size) {
  command_t msg;
  if (!lcmtypes::decodeChecked(data, size, msg).ok) return;
  if (!daemon::checkCommand(msg, g_config->operator_channel.accept_enable_resume).empty()) return;
  FUZZ_CHECK(msg.command >= command_t::COMMAND_ENABLE && msg.command <= command_t::COMMAND_RESUME);
  const bool moves = msg.command == command_t::COMMAND_ENABLE || msg.command == command_t::COMMAND_RESUME;
  FUZZ_CHECK(!moves || g_config->operator_channel.accept_enable_resume);
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int* /*argc*/, char*** /*argv*/) {
  static const DaemonConfig config = daemon::loadDaemonConfig(COSMIK_SOURCE_DIR "/daemon/cosmikd_sim.yaml");
  g_config = &config;
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1 || size > 1 << 20) return -1;  // far above any valid message; keeps the int length exact
  const auto kind = static_cast<fuzz::DaemonInput>(data[0] % fuzz::kDaemonInputKinds);
  const std::uint8_t* datagram = data + 1;
  const int datagram_size = static_cast<int>(size - 1);
  switch (kind) {
    case fuzz::DaemonInput::kHumanCapsules: humanCapsules(datagram, datagram_size); break;
    case fuzz::DaemonInput::kScene: scene(datagram, datagram_size); break;
    case fuzz::DaemonInput::kGoal: goal(datagram, datagram_size); break;
    case fuzz::DaemonInput::kCommand: command(datagram, datagram_size); break;
    case fuzz::DaemonInput::kHumanKeypoints: humanKeypoints(datagram, datagram_size); break;
  }
  return 0;
}
