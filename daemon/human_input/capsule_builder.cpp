#include "daemon/human_input/capsule_builder.hpp"

#include <algorithm>
#include <stdexcept>

namespace cosmik::human_input {

CapsuleBuilder::CapsuleBuilder(BodyModel model) : model_(std::move(model)) {
  if (const std::string problem = checkBodyModel(model_); !problem.empty()) throw std::invalid_argument(problem);
}

bool CapsuleBuilder::detected(const KeypointObservation& k) const {
  // Confidence 0 marks keypoints that are absent or invalid, whatever min_confidence says.
  return k.confidence > 0.0 && k.confidence >= model_.min_confidence;
}

CapsuleBuilder::PersonMemory& CapsuleBuilder::memoryOf(int person_id) {
  for (PersonMemory& m : memory_) {
    if (m.person_id == person_id) return m;
  }
  memory_.emplace_back();
  memory_.back().person_id = person_id;
  memory_.back().segments.resize(model_.segments.size());
  return memory_.back();
}

BuildReport CapsuleBuilder::build(const KeypointFrame& frame, std::vector<BodyCapsule>& out) {
  out.clear();
  BuildReport report;
  report.validation = frame.validation;
  const bool hold = model_.low_confidence_policy == LowConfidencePolicy::kHoldLast;
  if (!hold) memory_.clear();
  for (PersonMemory& m : memory_) m.in_frame = false;

  for (const PersonKeypoints& person : frame.persons) {
    PersonMemory* memory = nullptr;
    PersonMemory scratch;  // drop policy: no history is kept (segments stays empty)
    if (hold) {
      memory = &memoryOf(person.person_id);
      memory->in_frame = true;
    } else {
      memory = &scratch;
    }
    const std::size_t before = out.size();
    for (std::size_t s = 0; s < model_.segments.size(); ++s) buildSegment(&person, *memory, s, frame.utime, out, report);
    if (out.size() != before) ++report.persons;
  }
  // Persons that vanished from the message: their segments are low confidence everywhere.
  for (PersonMemory& m : memory_) {
    if (m.in_frame) continue;
    const std::size_t before = out.size();
    for (std::size_t s = 0; s < model_.segments.size(); ++s) buildSegment(nullptr, m, s, frame.utime, out, report);
    if (out.size() != before) ++report.persons;
  }
  forgetExpired(frame.utime);
  return report;
}

void CapsuleBuilder::buildSegment(const PersonKeypoints* person, PersonMemory& memory, std::size_t segment,
                                  std::chrono::microseconds utime, std::vector<BodyCapsule>& out,
                                  BuildReport& report) const {
  const BodySegment& seg = model_.segments[segment];
  const int person_id = person != nullptr ? person->person_id : memory.person_id;
  if (person != nullptr) {
    const KeypointObservation& a = person->keypoints[static_cast<std::size_t>(seg.a)];
    const KeypointObservation& b = person->keypoints[static_cast<std::size_t>(seg.b)];
    if (detected(a) && detected(b)) {
      out.push_back({person_id, seg.part, a.p_frame_m, b.p_frame_m, seg.radius_m, false});
      ++report.built;
      if (!memory.segments.empty()) memory.segments[segment] = {true, utime, a.p_frame_m, b.p_frame_m};
      return;
    }
  }
  if (model_.low_confidence_policy == LowConfidencePolicy::kDrop) {
    ++report.dropped_low_confidence;
    return;
  }
  const LastConfident& held = memory.segments[segment];
  if (!held.valid) {
    ++report.dropped_no_history;
    return;
  }
  // A clock that steps back is treated as no time elapsed rather than shrinking the capsule.
  const auto elapsed = std::max(utime - held.utime, std::chrono::microseconds{0});
  if (elapsed > model_.hold_max) {
    ++report.dropped_hold_expired;
    return;
  }
  const double elapsed_s = std::chrono::duration<double>(elapsed).count();
  out.push_back({person_id, seg.part, held.p_a_m, held.p_b_m, seg.radius_m + elapsed_s * model_.speed_bound_m_s, true});
  ++report.held;
}

void CapsuleBuilder::forgetExpired(std::chrono::microseconds utime) {
  const auto expired = [&](const PersonMemory& m) {
    return std::none_of(m.segments.begin(), m.segments.end(),
                        [&](const LastConfident& s) { return s.valid && utime - s.utime <= model_.hold_max; });
  };
  memory_.erase(std::remove_if(memory_.begin(), memory_.end(), expired), memory_.end());
}

}  // namespace cosmik::human_input
