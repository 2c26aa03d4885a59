// The shipped motion scripts. World frame: robot base at the origin, table top z = 0, the arm
// works in about x 0.2-0.8, |y| < 0.6, z 0-0.8 and moves between bin A (0.45, 0.35, 0.25) and
// bin B (0.45, -0.35, 0.25) (tools/pick_place/cells/panda.yaml). The person stands across the
// table facing -x. Another robot's cell moves the whole person (ScriptOptions::shift_m).
#include <optional>
#include <stdexcept>

#include "tools/human/motion_script.hpp"
#include "tools/human/pose_track.hpp"

namespace cosmik::human {
namespace {

/// Both arms hanging from wherever the shoulders of `pose` are.
BodyPose armsDown(BodyPose pose) {
  pose.wrist_left_m = hangingWrist(pose, false);
  pose.wrist_right_m = hangingWrist(pose, true);
  return pose;
}

BodyPose standing(double x, double y) {
  BodyPose p;
  p.pelvis_xy_m = {x, y};
  return armsDown(p);
}

// stand: the person stands at the table, arms down, and does not move (the arm's path is clear).
std::unique_ptr<MotionScript> stand() {
  return std::make_unique<PoseTrack>(std::vector<PoseKey>{{0.0, standing(1.05, 0.0)}}, 0.0);
}

// block-rest: the right forearm swings in across the arm's A-B path, blocks it, is lowered to rest
// on it, and is withdrawn; the torso leans 10 degrees but keeps the head beyond 0.85 m of the base.
std::unique_ptr<MotionScript> blockRest(double period_s) {
  if (period_s < 6.0) throw std::invalid_argument("--period-s: block-rest needs >= 6 s, got " + std::to_string(period_s));
  const BodyPose stand = standing(1.05, 0.0);
  BodyPose block = stand;
  block.lean_rad = 0.174;
  block = armsDown(block);
  block.wrist_right_m = {0.50, 0.03, 0.33};
  block.elbow_hint_left = {0.0, -0.5, -1.0};
  BodyPose rest = block;
  rest.crouch_m = 0.20;
  rest = armsDown(rest);
  rest.wrist_right_m = {0.50, 0.02, 0.24};
  rest.elbow_hint_left = {0.0, -0.3, -1.0};
  // Key times as fractions of the 12 s default cycle.
  const double k = period_s / 12.0;
  return std::make_unique<PoseTrack>(std::vector<PoseKey>{{0.0, stand},
                                                          {1.5 * k, stand},   // swing in over 1.5 s
                                                          {3.0 * k, block},   // block
                                                          {5.5 * k, block},   // lower onto the path
                                                          {7.0 * k, rest},    // rest
                                                          {10.0 * k, rest},   // withdraw
                                                          {11.5 * k, stand},
                                                          {12.0 * k, stand}},
                                     period_s);
}

/// One transfer of the `right` hand from its own side's bin to the other one, keys over [t0, t0 + T).
void addTransfer(std::vector<PoseKey>& keys, double t0, double T, bool right) {
  const double s = right ? 1.0 : -1.0;  // +y is the person's right
  const auto pose = [&](double pelvis_y, double crouch_m, const std::optional<Eigen::Vector3d>& wrist) {
    BodyPose p;
    p.pelvis_xy_m = {1.20, s * pelvis_y};
    p.crouch_m = crouch_m;
    p.lean_rad = 0.35;
    p = armsDown(p);
    if (wrist) (right ? p.wrist_right_m : p.wrist_left_m) = *wrist;
    return p;
  };
  const Eigen::Vector3d in_source(0.80, s * 0.25, 0.14), lifted(0.76, s * 0.20, 0.32), across(0.62, 0.0, 0.32),
      above_target(0.78, -s * 0.20, 0.30), in_target(0.80, -s * 0.25, 0.16);
  keys.push_back({t0, pose(0.0, 0.0, std::nullopt)});
  keys.push_back({t0 + 0.10 * T, pose(0.05, 0.04, in_source)});
  keys.push_back({t0 + 0.20 * T, pose(0.05, 0.04, in_source)});  // grasp
  keys.push_back({t0 + 0.35 * T, pose(0.03, 0.02, lifted)});
  keys.push_back({t0 + 0.50 * T, pose(-0.05, 0.02, across)});   // through the arm's region
  keys.push_back({t0 + 0.60 * T, pose(-0.12, 0.06, above_target)});
  keys.push_back({t0 + 0.70 * T, pose(-0.12, 0.06, in_target)});
  keys.push_back({t0 + 0.80 * T, pose(-0.12, 0.06, in_target)});  // release
}

// bins: items go from the person's right bin (0.80, 0.25, 0.10) to the left one (0.80, -0.25, 0.10)
// with the right hand, then back with the left hand; each transfer takes half the period.
std::unique_ptr<MotionScript> bins(double period_s) {
  if (period_s < 4.0) throw std::invalid_argument("--period-s: bins needs >= 4 s, got " + std::to_string(period_s));
  std::vector<PoseKey> keys;
  addTransfer(keys, 0.0, period_s / 2.0, true);
  addTransfer(keys, period_s / 2.0, period_s / 2.0, false);
  keys.push_back({period_s, keys.front().pose});
  return std::make_unique<PoseTrack>(std::move(keys), period_s);
}

// ring: the arms close a loop in front of the body at path height (elbows out, hands together),
// formed over 2 s and then held still: the inside of the loop is a dead end for the arm. The
// person's pelvis at x = pelvis_x, the wrists at (wrist_x, +-wrist_y, 0.36).
std::unique_ptr<MotionScript> ring(double pelvis_x, double wrist_x, double wrist_y) {
  const BodyPose stand = standing(pelvis_x, 0.0);
  BodyPose r = stand;
  r.lean_rad = 0.10;
  r.crouch_m = 0.08;
  r.wrist_left_m = {wrist_x, -wrist_y, 0.36};
  r.wrist_right_m = {wrist_x, wrist_y, 0.36};
  r.elbow_hint_left = {0.0, -1.0, -0.2};
  return std::make_unique<PoseTrack>(std::vector<PoseKey>{{0.0, stand}, {0.5, stand}, {2.5, r}}, 0.0);
}

/// `inner`'s people, every keypoint moved by `shift_m`.
class ShiftedScript final : public MotionScript {
 public:
  ShiftedScript(std::unique_ptr<MotionScript> inner, const Eigen::Vector3d& shift_m)
      : inner_(std::move(inner)), shift_m_(shift_m) {}
  void evaluate(double t_s, std::vector<ScriptedPerson>& out) const override {
    inner_->evaluate(t_s, out);
    for (ScriptedPerson& p : out)
      for (Eigen::Vector3d& k : p.keypoints) k += shift_m_;
  }

 private:
  std::unique_ptr<MotionScript> inner_;
  Eigen::Vector3d shift_m_;
};

std::unique_ptr<MotionScript> unshiftedScript(const std::string& name, const ScriptOptions& options) {
  if (name == "stand") return stand();
  if (name == "block-rest") return blockRest(options.period_s);
  if (name == "bins") return bins(options.period_s);
  if (name == "ring") return ring(1.05, 0.58, 0.15);
  // ring-gap: the same loop 15 cm further from the robot, the hands together in the middle, more
  // than 0.45 m from bin A and bin B: the bins are reachable, and the way between them is the gap
  // between the hands and the robot's base.
  if (name == "ring-gap") return ring(1.20, 0.80, 0.05);
  throw std::invalid_argument("--script: unknown script '" + name + "' (stand, block-rest, bins, ring, ring-gap, replay FILE)");
}

}  // namespace

const std::vector<std::string>& motionScriptNames() {
  static const std::vector<std::string> names = {"stand", "block-rest", "bins", "ring", "ring-gap"};
  return names;
}

std::unique_ptr<MotionScript> makeMotionScript(const std::string& name, const ScriptOptions& options) {
  std::unique_ptr<MotionScript> script = unshiftedScript(name, options);
  if (!options.shift_m.allFinite()) throw std::invalid_argument("--shift-m: must be finite");
  if (options.shift_m.isZero()) return script;
  return std::make_unique<ShiftedScript>(std::move(script), options.shift_m);
}

}  // namespace cosmik::human
