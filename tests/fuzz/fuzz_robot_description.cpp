// The robot description loader (loadRobotDescription) on arbitrary YAML text, next to the Panda
// URDF it may name. Bad input may throw ModelError (the config reader's errors and yaml-cpp's
// become it); anything else escapes and fails. An accepted description is internally consistent
// (indices in range, radii positive, one acceleration limit per joint).
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>

#include "planner/model/robot_description.hpp"
#include "tests/fuzz/fuzz_check.hpp"
#include "tests/support/scratch_dir.hpp"

namespace {

using namespace cosmik::model;

const cosmik::test::ScratchDir& scratch() {
  static const cosmik::test::ScratchDir dir("cosmik-fuzz");
  return dir;
}

/// The loader opens whatever file `urdf` names; keep it inside the scratch folder (where only
/// panda.urdf and the input itself live) so no input can make it read /dev/zero or the like.
bool urdfStaysInScratch(const std::string& text) {
  try {
    const YAML::Node root = YAML::Load(text);
    if (!root.IsMap() || !root["urdf"] || !root["urdf"].IsScalar()) return true;
    const std::string urdf = root["urdf"].Scalar();
    return urdf.find('/') == std::string::npos && urdf != "." && urdf != "..";
  } catch (const YAML::Exception&) {
    return true;  // the loader fails on it before it opens anything
  }
}

void checkAccepted(const RobotDescription& d) {
  const RobotModel& m = d.model;
  FUZZ_CHECK(d.tcp_frame >= 0 && d.tcp_frame < static_cast<int>(m.frames.size()));
  for (const auto& j : m.joints) FUZZ_CHECK(std::isfinite(j.limits.a_max_rad_s2) && j.limits.a_max_rad_s2 > 0.0);
  for (const LinkCapsule& c : d.capsules) {
    FUZZ_CHECK(!c.name.empty() && c.body >= 0 && c.body < static_cast<int>(m.bodies.size()));
    FUZZ_CHECK(std::isfinite(c.capsule_body.radius) && c.capsule_body.radius > 0.0);
    FUZZ_CHECK(c.capsule_body.p0.allFinite() && c.capsule_body.p1.allFinite());
  }
  for (const auto& [a, b] : d.self_pairs) {
    FUZZ_CHECK(a >= 0 && a < b && b < static_cast<int>(d.capsules.size()));
    FUZZ_CHECK(d.capsules[static_cast<std::size_t>(a)].body != d.capsules[static_cast<std::size_t>(b)].body);
  }
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  const std::filesystem::path urdf =
      std::filesystem::path(COSMIK_SOURCE_DIR) / "planner" / "robots" / "panda" / "panda.urdf";
  std::filesystem::create_symlink(urdf, scratch().path() / "panda.urdf");
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  if (!urdfStaysInScratch(text)) return -1;
  const std::string path = scratch().write("robot.yaml", data, size);
  try {
    checkAccepted(loadRobotDescription(path));
  } catch (const ModelError& e) {
    FUZZ_CHECK(std::string(e.what()).find(':') != std::string::npos);  // "<file>: <key>: <reason>"
  }
  return 0;
}
