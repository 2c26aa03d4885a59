#include "daemon/human_input/body_part.hpp"

#include <array>

#include "cosmik/human_capsules_t.hpp"

namespace cosmik::human_input {
namespace {

using M = human_capsules_t;

struct NamedPart {
  std::string_view name;
  BodyPart part;
};

// Indexed by id: PART_* are dense from PART_UNKNOWN = 0 to PART_FOOT_RIGHT = 16.
constexpr std::array<NamedPart, 17> kParts = {{
    {"unknown", M::PART_UNKNOWN},
    {"head", M::PART_HEAD},
    {"neck", M::PART_NECK},
    {"torso", M::PART_TORSO},
    {"pelvis", M::PART_PELVIS},
    {"upper_arm_left", M::PART_UPPER_ARM_LEFT},
    {"forearm_left", M::PART_FOREARM_LEFT},
    {"hand_left", M::PART_HAND_LEFT},
    {"upper_arm_right", M::PART_UPPER_ARM_RIGHT},
    {"forearm_right", M::PART_FOREARM_RIGHT},
    {"hand_right", M::PART_HAND_RIGHT},
    {"thigh_left", M::PART_THIGH_LEFT},
    {"shin_left", M::PART_SHIN_LEFT},
    {"foot_left", M::PART_FOOT_LEFT},
    {"thigh_right", M::PART_THIGH_RIGHT},
    {"shin_right", M::PART_SHIN_RIGHT},
    {"foot_right", M::PART_FOOT_RIGHT},
}};

}  // namespace

std::optional<BodyPart> bodyPartFromName(std::string_view name) {
  for (const NamedPart& p : kParts) {
    if (p.name == name) return p.part;
  }
  return std::nullopt;
}

std::string_view bodyPartName(BodyPart part) {
  return isKnownBodyPart(part) ? kParts[static_cast<std::size_t>(part)].name : kParts[0].name;
}

bool isKnownBodyPart(int part) { return part >= 0 && part < static_cast<int>(kParts.size()); }

}  // namespace cosmik::human_input
