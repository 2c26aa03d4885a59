#include "daemon/human_input/keypoint_frame.hpp"

#include <cmath>

namespace cosmik::human_input {
namespace {

PersonKeypoints& personSlot(std::vector<PersonKeypoints>& persons, int person_id) {
  for (PersonKeypoints& p : persons) {
    if (p.person_id == person_id) return p;
  }
  persons.emplace_back();
  persons.back().person_id = person_id;
  return persons.back();
}

}  // namespace

std::string readKeypointFrame(const human_keypoints_t& msg, KeypointFrame& out) {
  out.persons.clear();
  out.validation = KeypointValidation{};
  out.utime = std::chrono::microseconds(msg.utime);
  const auto n = static_cast<std::size_t>(msg.n_keypoints);
  if (msg.n_keypoints < 0 || msg.name.size() != n || msg.person_id.size() != n || msg.p_m.size() != n ||
      msg.confidence.size() != n)
    return "human_keypoints_t: name/person_id/p_m/confidence sizes differ from n_keypoints = " +
           std::to_string(msg.n_keypoints);
  KeypointValidation& v = out.validation;
  v.entries = msg.n_keypoints;
  for (std::size_t i = 0; i < n; ++i) {
    const std::optional<Keypoint> k = keypointFromName(msg.name[i]);
    if (!k) {
      ++v.unknown_names;
      continue;
    }
    if (msg.person_id[i] < 0) {
      ++v.invalid_person_ids;
      continue;
    }
    PersonKeypoints& person = personSlot(out.persons, msg.person_id[i]);
    if (person.named.test(static_cast<std::size_t>(*k))) {
      ++v.duplicate_names;
      continue;
    }
    person.named.set(static_cast<std::size_t>(*k));
    KeypointObservation& obs = person.keypoints[static_cast<std::size_t>(*k)];
    obs.p_frame_m = Eigen::Vector3d(msg.p_m[i][0], msg.p_m[i][1], msg.p_m[i][2]);
    const double c = msg.confidence[i];
    obs.confidence = c;
    if (!obs.p_frame_m.allFinite()) {
      ++v.nonfinite_positions;
      obs.confidence = 0.0;
    } else if (!(c >= 0.0 && c <= 1.0)) {
      ++v.invalid_confidences;
      obs.confidence = 0.0;
    }
  }
  return "";
}

}  // namespace cosmik::human_input
