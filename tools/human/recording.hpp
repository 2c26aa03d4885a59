#pragma once
// A recorded capsule sequence for `--script replay FILE`, from CSV or JSON (README, cosmik-human).
//   CSV:  t_s,person,part,ax,ay,az,bx,by,bz,radius_m   one capsule per row; rows with the same
//         t_s (consecutive) form one frame; optional header row; '#' starts a comment line.
//   JSON: {"frames": [{"t_s": 0.0, "capsules": [{"person": 0, "part": "forearm_right",
//          "a": [x, y, z], "b": [x, y, z], "radius_m": 0.06}]}]}
// part is a PART_* name ("forearm_right") or its id; positions in world [m].
#include <istream>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "daemon/human_input/body_part.hpp"

namespace cosmik::human {

struct RecordedCapsule {
  int person = 0;
  human_input::BodyPart part = 0;
  Eigen::Vector3d p_a_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d p_b_m = Eigen::Vector3d::Zero();
  double radius_m = 0.0;
};

struct RecordedFrame {
  double t_s = 0.0;  ///< recording time, non-decreasing over frames [s]
  std::vector<RecordedCapsule> capsules;
};

struct Recording {
  std::vector<RecordedFrame> frames;  ///< at least one
};

/// Format by extension (.csv, .json). Throws std::invalid_argument naming file, line/key and reason.
[[nodiscard]] Recording loadRecording(const std::string& path);
[[nodiscard]] Recording parseRecordingCsv(std::istream& in, const std::string& name);
[[nodiscard]] Recording parseRecordingJson(const std::string& text, const std::string& name);

}  // namespace cosmik::human
