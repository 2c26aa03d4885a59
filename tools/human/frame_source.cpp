#include "tools/human/frame_source.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace cosmik::human {
namespace {

std::int64_t utimeOf(std::int64_t origin_us, double t_s) { return origin_us + std::llround(t_s * 1e6); }

void setVec3(std::vector<double>& out, const Eigen::Vector3d& p) { out = {p.x(), p.y(), p.z()}; }

}  // namespace

void writeCapsules(const std::vector<human_input::BodyCapsule>& capsules, double position_std_m, human_capsules_t& msg) {
  const int n = std::min(static_cast<int>(capsules.size()), +human_capsules_t::MAX_CAPSULES);
  msg.source = kSourceName;
  msg.frame_id = "world";
  msg.n_capsules = n;
  msg.p_a_m.resize(static_cast<std::size_t>(n));
  msg.p_b_m.resize(static_cast<std::size_t>(n));
  msg.radius_m.resize(static_cast<std::size_t>(n));
  msg.body_part.resize(static_cast<std::size_t>(n));
  for (std::size_t i = 0; i < static_cast<std::size_t>(n); ++i) {
    setVec3(msg.p_a_m[i], capsules[i].p_a_m);
    setVec3(msg.p_b_m[i], capsules[i].p_b_m);
    msg.radius_m[i] = capsules[i].radius_m;
    msg.body_part[i] = capsules[i].part;
  }
  msg.n_position_std = position_std_m > 0.0 ? n : 0;
  msg.position_std_m.assign(static_cast<std::size_t>(msg.n_position_std), position_std_m);
}

ScriptedFrameSource::ScriptedFrameSource(std::unique_ptr<MotionScript> script, const ScriptedSourceOptions& options,
                                         const NoiseOptions& noise)
    : script_(std::move(script)),
      options_(options),
      noise_(noise),
      builder_(human_input::defaultBodyModel()),
      truth_builder_(human_input::defaultBodyModel()) {
  if (!(options_.rate_hz > 0.0 && options_.rate_hz <= 1000.0))
    throw std::invalid_argument("--rate-hz: must be in (0, 1000], got " + std::to_string(options_.rate_hz));
  if (!(options_.seconds >= 0.0)) throw std::invalid_argument("--seconds: must be >= 0");
}

void ScriptedFrameSource::fillKeypoints(double capture_s, human_keypoints_t& msg) {
  script_->evaluate(capture_s, persons_);
  msg.source = kSourceName;
  msg.frame_id = "world";
  msg.name.clear();
  msg.person_id.clear();
  msg.p_m.clear();
  msg.confidence.clear();
  for (const ScriptedPerson& person : persons_) {
    for (int k = 0; k < human_input::kKeypointCount; ++k) {
      msg.name.emplace_back(human_input::kKeypointNames[static_cast<std::size_t>(k)]);
      msg.person_id.push_back(static_cast<std::int16_t>(person.person_id));
      msg.p_m.emplace_back();
      setVec3(msg.p_m.back(), noise_.jitter(person.keypoints[static_cast<std::size_t>(k)]));
      msg.confidence.push_back(noise_.confidence());
    }
  }
  msg.n_keypoints = static_cast<std::int32_t>(msg.name.size());
}

void ScriptedFrameSource::fillTruth(double capture_s, human_capsules_t& msg) {
  // persons_ holds the script's pose at capture_s (fillKeypoints evaluated it).
  human_keypoints_t& k = truth_keypoints_;
  k.source = kSourceName;
  k.frame_id = "world";
  k.name.clear();
  k.person_id.clear();
  k.p_m.clear();
  k.confidence.clear();
  for (const ScriptedPerson& person : persons_) {
    for (int i = 0; i < human_input::kKeypointCount; ++i) {
      k.name.emplace_back(human_input::kKeypointNames[static_cast<std::size_t>(i)]);
      k.person_id.push_back(static_cast<std::int16_t>(person.person_id));
      k.p_m.emplace_back();
      setVec3(k.p_m.back(), person.keypoints[static_cast<std::size_t>(i)]);
      k.confidence.push_back(1.0f);
    }
  }
  k.n_keypoints = static_cast<std::int32_t>(k.name.size());
  if (const std::string problem = human_input::readKeypointFrame(k, keypoint_frame_); !problem.empty())
    throw std::logic_error(problem);
  static_cast<void>(truth_builder_.build(keypoint_frame_, body_capsules_));
  writeCapsules(body_capsules_, 0.0, msg);
  msg.utime = utimeOf(options_.utime_origin_us, capture_s);
}

bool ScriptedFrameSource::next(HumanFrame& frame) {
  const double capture_s = static_cast<double>(index_) / options_.rate_hz;
  if (options_.seconds > 0.0 && capture_s >= options_.seconds) return false;
  frame.sequence = index_++;
  frame.capture_s = capture_s;
  frame.publish_s = capture_s + noise_.latencyS();
  frame.dropped = noise_.dropFrame();
  frame.kind = options_.output;
  frame.build = {};
  // Noise is drawn for dropped frames too, so a seed gives the same published frames whatever
  // the output kind.
  fillKeypoints(capture_s, frame.keypoints);
  frame.keypoints.utime = utimeOf(options_.utime_origin_us, capture_s);
  frame.keypoints.sequence = frame.sequence;
  if (options_.output == OutputKind::kCapsules) {
    if (const std::string problem = human_input::readKeypointFrame(frame.keypoints, keypoint_frame_); !problem.empty())
      throw std::logic_error(problem);
    frame.build = builder_.build(keypoint_frame_, body_capsules_);
    writeCapsules(body_capsules_, noise_.options().position_std_m, frame.capsules);
    frame.capsules.utime = frame.keypoints.utime;
    frame.capsules.sequence = frame.sequence;
  }
  fillTruth(capture_s, frame.truth);
  frame.truth.sequence = frame.sequence;
  return true;
}

ReplayFrameSource::ReplayFrameSource(Recording recording, std::int64_t utime_origin_us, double seconds)
    : recording_(std::move(recording)), utime_origin_us_(utime_origin_us), seconds_(seconds) {
  if (recording_.frames.empty()) throw std::invalid_argument("replay: the recording has no frames");
}

bool ReplayFrameSource::next(HumanFrame& frame) {
  if (index_ >= recording_.frames.size()) return false;
  const RecordedFrame& rec = recording_.frames[index_];
  const double t_s = rec.t_s - recording_.frames.front().t_s;
  if (seconds_ > 0.0 && t_s >= seconds_) return false;
  frame.sequence = static_cast<std::int64_t>(index_++);
  frame.capture_s = t_s;
  frame.publish_s = t_s;
  frame.dropped = false;
  frame.kind = OutputKind::kCapsules;
  frame.build = {};
  std::vector<human_input::BodyCapsule> capsules;
  capsules.reserve(rec.capsules.size());
  for (const RecordedCapsule& c : rec.capsules) capsules.push_back({c.person, c.part, c.p_a_m, c.p_b_m, c.radius_m, false});
  writeCapsules(capsules, 0.0, frame.capsules);
  frame.capsules.utime = utimeOf(utime_origin_us_, t_s);
  frame.truth = frame.capsules;  // a recording is its own truth
  frame.capsules.sequence = frame.sequence;
  return true;
}

}  // namespace cosmik::human
