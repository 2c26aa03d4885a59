#pragma once
// Body-part ids of human_capsules_t (PART_*) and their names in configs ("forearm_left").
#include <cstdint>
#include <optional>
#include <string_view>

namespace cosmik::human_input {

/// A human_capsules_t PART_* id.
using BodyPart = std::int8_t;

/// nullopt for anything but the lower-case PART_* suffixes ("head", "upper_arm_right", ...).
[[nodiscard]] std::optional<BodyPart> bodyPartFromName(std::string_view name);
/// "unknown" for an id without a name.
[[nodiscard]] std::string_view bodyPartName(BodyPart part);
/// Whether `part` is one of the PART_* ids.
[[nodiscard]] bool isKnownBodyPart(int part);

}  // namespace cosmik::human_input
