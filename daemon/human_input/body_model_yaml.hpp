#pragma once
// The `body_model:` config section. Every key is optional (defaults: defaultBodyModel());
// unknown keys, keys given twice and bad values throw std::invalid_argument naming the key and
// the reason, e.g. "cosmikd.yaml: human.body_model.segments[3].radius_m: must be > 0, got -0.1".
//
//   body_model:
//     min_confidence: 0.5               # [0, 1]
//     low_confidence_policy: hold_last  # drop | hold_last
//     speed_bound_m_s: 2.0              # hold_last inflation speed [m/s]
//     hold_max_s: 0.3                   # hold_last: longest hold [s]
//     segments:                         # replaces the default segment list
//       - {a: left_elbow, b: left_wrist, radius_m: 0.06, part: forearm_left}   # part: name or PART_* id
#include <string>

#include "daemon/human_input/body_model.hpp"
#include "planner/config/yaml_map.hpp"

namespace cosmik::human_input {

/// Parses the section itself (not its parent); an empty map gives the defaults.
[[nodiscard]] BodyModel parseBodyModel(const config::YamlMap& section);

/// Reads the top-level `body_model:` section of a YAML file (defaults when it is absent).
/// Errors are prefixed with the file name.
[[nodiscard]] BodyModel loadBodyModelFile(const std::string& path);

}  // namespace cosmik::human_input
