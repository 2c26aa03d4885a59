#pragma once
// MppiConfig from a config map: every key optional, unknown keys and keys given twice rejected,
// errors name the full key.
#include "planner/config/yaml_map.hpp"
#include "planner/mppi/mppi_config.hpp"

namespace cosmik::mppi {

/// Overwrites the fields of `config` given in `settings` (e.g. a scenario's `planner:` map).
/// Throws std::invalid_argument("<settings path>.<key>: <reason>").
void applyConfigYaml(const config::YamlMap& settings, MppiConfig& config);

}  // namespace cosmik::mppi
