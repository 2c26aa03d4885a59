// The benchmark scenario loader (loadScenario, tools/bench/scenario.hpp) on arbitrary YAML text,
// against the Panda description, including the `planner:` overrides it carries. Bad input may
// throw std::invalid_argument (the config reader turns yaml-cpp's errors into it); anything else
// escapes and fails. An accepted scenario keeps the documented bounds and yields a finite scene
// at every time.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>

#include "planner/mppi/mppi_config_yaml.hpp"
#include "tests/fuzz/fuzz_check.hpp"
#include "tests/support/scratch_dir.hpp"
#include "tools/bench/scenario.hpp"

namespace {

using namespace cosmik;

const model::RobotDescription& robot() {
  static const model::RobotDescription panda = model::loadRobotDescription(model::defaultRobotYaml());
  return panda;
}

const test::ScratchDir& scratch() {
  static const test::ScratchDir dir("cosmik-fuzz");
  return dir;
}

bool finite(const geometry::Capsule& c) {
  return c.p0.allFinite() && c.p1.allFinite() && std::isfinite(c.radius) && c.radius > 0.0;
}

void checkScene(const mppi::Scene& s) {
  for (const auto& c : s.capsules) FUZZ_CHECK(finite(c));
  for (const auto& sp : s.spheres) FUZZ_CHECK(sp.center.allFinite() && std::isfinite(sp.radius) && sp.radius > 0.0);
  for (const auto& b : s.boxes) {
    FUZZ_CHECK(b.X_frame_box.matrix().allFinite() && b.half_extents.allFinite() && (b.half_extents.array() > 0.0).all());
  }
}

void checkAccepted(const bench::Scenario& s) {
  const model::RobotModel& m = robot().model;
  FUZZ_CHECK(s.start_q_rad.size() == m.dof());
  for (int j = 0; j < m.dof(); ++j) {
    const auto& lim = m.joints[static_cast<std::size_t>(j)].limits;
    FUZZ_CHECK(s.start_q_rad[j] >= lim.q_min_rad && s.start_q_rad[j] <= lim.q_max_rad);
  }
  FUZZ_CHECK(std::isfinite(s.episode_s) && s.episode_s > 0.0);
  FUZZ_CHECK(!s.goals.empty());
  for (const auto& g : s.goals) {
    FUZZ_CHECK(g.p_world_tcp.allFinite() && std::isfinite(g.tolerance_m) && g.tolerance_m > 0.0);
    FUZZ_CHECK(std::isfinite(g.tolerance_rad) && g.tolerance_rad > 0.0);
    if (g.R_world_tcp) FUZZ_CHECK(std::abs(g.R_world_tcp->norm() - 1.0) < 1e-9);
  }
  checkScene(s.static_scene);
  for (const auto& mc : s.moving_capsules) {
    FUZZ_CHECK(!mc.keyframes.empty() && std::isfinite(mc.radius_m) && mc.radius_m > 0.0);
    for (std::size_t i = 1; i < mc.keyframes.size(); ++i) FUZZ_CHECK(mc.keyframes[i].t_s > mc.keyframes[i - 1].t_s);
    for (const auto& kf : mc.keyframes) {
      FUZZ_CHECK(finite(mc.at(kf.t_s)));
      FUZZ_CHECK(finite(mc.at(kf.t_s - 1.0)) && finite(mc.at(kf.t_s + 1.0)));
    }
  }
  for (const double t_s : {0.0, 0.5 * s.episode_s, s.episode_s}) checkScene(s.sceneAt(t_s));

  mppi::MppiConfig config;
  try {
    mppi::applyConfigYaml(s.planner_overrides, config);
  } catch (const std::invalid_argument&) {
  }
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  (void)robot();
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = scratch().write("scenario.yaml", data, size);
  try {
    checkAccepted(bench::loadScenario(path, robot()));
  } catch (const std::invalid_argument& e) {
    FUZZ_CHECK(std::string(e.what()).find(':') != std::string::npos);  // "<file>: <key>: <reason>"
  }
  return 0;
}
