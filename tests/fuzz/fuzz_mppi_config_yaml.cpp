// Planner settings from YAML (applyConfigYaml), as given in a scenario's `planner:` map or by
// `cosmik-bench --set`. Bad input may throw std::invalid_argument (the config reader turns
// yaml-cpp's errors into it); anything else escapes and fails. Whatever values get through,
// validate() judges them without failing.
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>

#include "planner/mppi/mppi_config_yaml.hpp"
#include "tests/fuzz/fuzz_check.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  cosmik::mppi::MppiConfig config;
  try {
    cosmik::mppi::applyConfigYaml(cosmik::config::YamlMap::parse(text, "planner"), config);
  } catch (const std::invalid_argument& e) {
    FUZZ_CHECK(std::string(e.what()).rfind("planner", 0) == 0);  // errors name where they are
    return 0;
  }
  // validate() is the planner's gate for these values: it must judge any of them (NaN, huge,
  // negative) without throwing or tripping a sanitizer, and name the field it refuses.
  const std::string refused = config.validate(7);
  FUZZ_CHECK(refused.empty() || refused.find(':') != std::string::npos);
  return 0;
}
