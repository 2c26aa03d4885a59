#include "daemon/human_input/keypoint_names.hpp"

namespace cosmik::human_input {

std::optional<Keypoint> keypointFromName(std::string_view name) {
  for (int i = 0; i < kKeypointCount; ++i) {
    if (kKeypointNames[static_cast<std::size_t>(i)] == name) return static_cast<Keypoint>(i);
  }
  return std::nullopt;
}

}  // namespace cosmik::human_input
