// The daemon configuration loader (loadDaemonConfig, cosmikd --config) on arbitrary YAML text
// written to a scratch file. Bad input throws std::invalid_argument naming the file; anything
// else escapes and fails. An accepted configuration keeps every documented bound.
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>

#include "daemon/config/daemon_config.hpp"
#include "tests/fuzz/fuzz_check.hpp"
#include "tests/support/scratch_dir.hpp"

namespace {

using cosmik::daemon::DaemonConfig;

const cosmik::test::ScratchDir& scratch() {
  static const cosmik::test::ScratchDir dir("cosmik-fuzz");
  return dir;
}

/// `robot:` may name any robot YAML on the machine: only the shipped Panda (or the default, which
/// is the Panda) is fuzzed, so the target never reads files outside the repository.
bool robotIsPanda(const std::string& text) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception&) {
    return true;  // the loader fails on the same text before it resolves the robot
  }
  if (!root.IsMap()) return true;
  for (const auto& entry : root) {
    if (!entry.first.IsScalar() || entry.first.Scalar() != "robot") continue;
    if (!entry.second.IsScalar() || entry.second.Scalar() != "panda") return false;
  }
  return true;
}

bool boxOrdered(const cosmik::daemon::WorldBox& b) {
  return b.min_m.allFinite() && b.max_m.allFinite() && (b.min_m.array() < b.max_m.array()).all();
}

void checkAccepted(const DaemonConfig& c) {
  const int dof = c.robot.model.dof();
  FUZZ_CHECK(dof > 0 && static_cast<int>(c.arm.motors.size()) == dof);
  FUZZ_CHECK(c.arm.period.count() > 0);
  FUZZ_CHECK(c.planner.validate(dof).empty());
  FUZZ_CHECK(boxOrdered(c.human.box) && boxOrdered(c.goals.box));
  FUZZ_CHECK(std::isfinite(c.human.max_radius_m) && c.human.max_radius_m > 0.0);
  FUZZ_CHECK(std::isfinite(c.human.speed_bound_m_s) && c.human.speed_bound_m_s > 0.0);
  FUZZ_CHECK(std::isfinite(c.human.max_inflation_m) && c.human.max_inflation_m > 0.0);
  FUZZ_CHECK(std::isfinite(c.goals.max_position_tolerance_m) && c.goals.max_position_tolerance_m > 0.0);
  for (const auto& s : c.human.body_model.segments) FUZZ_CHECK(std::isfinite(s.radius_m) && s.radius_m > 0.0);
  for (const auto& cap : c.static_scene.capsules) FUZZ_CHECK(std::isfinite(cap.radius) && cap.radius > 0.0);
  for (const auto& sph : c.static_scene.spheres) FUZZ_CHECK(std::isfinite(sph.radius) && sph.radius > 0.0);
  for (const auto& box : c.static_scene.boxes) FUZZ_CHECK((box.half_extents.array() > 0.0).all());
  const int torque = c.torque_thread.fifo_priority;
  const int planner = c.planner_thread.fifo_priority;
  FUZZ_CHECK(torque >= 0 && torque <= 99 && planner >= 0 && planner <= 99);
  FUZZ_CHECK(torque == 0 || planner < torque);
  FUZZ_CHECK(!c.require_rt || torque > 0);
  FUZZ_CHECK(c.lcm.robot_state_rate_hz >= 100.0 && c.lcm.robot_state_rate_hz <= 1000.0);
  FUZZ_CHECK(c.lcm.rollouts_rate_hz >= 0.0 && c.lcm.rollouts_rate_hz <= 10.0);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  if (!robotIsPanda(text)) return 0;
  const std::string path = scratch().write("cosmikd.yaml", data, size);
  DaemonConfig config;
  try {
    config = cosmik::daemon::loadDaemonConfig(path);
  } catch (const std::invalid_argument& e) {
    FUZZ_CHECK(std::string(e.what()).rfind(path, 0) == 0);  // errors start with the file
    return 0;
  }
  checkAccepted(config);
  return 0;
}
