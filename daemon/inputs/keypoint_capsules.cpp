#include "daemon/inputs/keypoint_capsules.hpp"

#include "daemon/inputs/input_validation.hpp"

namespace cosmik::daemon {

std::string capsulesFromKeypoints(const human_keypoints_t& msg, human_input::CapsuleBuilder& builder,
                                  KeypointScratch& scratch, human_capsules_t& out) {
  if (msg.frame_id != kWorldFrame) return "frame_id: '" + msg.frame_id + "', only 'world' is accepted";
  if (std::string e = human_input::readKeypointFrame(msg, scratch.frame); !e.empty()) return e;
  static_cast<void>(builder.build(scratch.frame, scratch.capsules));
  const std::size_t n = scratch.capsules.size();
  if (n > static_cast<std::size_t>(kMaxHumanCapsules))
    return std::to_string(n) + " capsules from the body model, at most " + std::to_string(kMaxHumanCapsules);
  out.utime = msg.utime;
  out.source = msg.source;
  out.sequence = msg.sequence;
  out.frame_id = msg.frame_id;
  out.n_capsules = static_cast<std::int32_t>(n);
  out.p_a_m.resize(n);
  out.p_b_m.resize(n);
  out.radius_m.resize(n);
  out.body_part.resize(n);
  out.n_position_std = 0;
  out.position_std_m.clear();
  for (std::size_t i = 0; i < n; ++i) {
    const human_input::BodyCapsule& c = scratch.capsules[i];
    out.p_a_m[i] = {c.p_a_m.x(), c.p_a_m.y(), c.p_a_m.z()};
    out.p_b_m[i] = {c.p_b_m.x(), c.p_b_m.y(), c.p_b_m.z()};
    out.radius_m[i] = c.radius_m;
    out.body_part[i] = static_cast<std::int8_t>(c.part);
  }
  return "";
}

}  // namespace cosmik::daemon
