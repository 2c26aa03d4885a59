#pragma once
// Scripted human motion: noise-free skeletons as a function of script time.
#include <memory>
#include <string>
#include <vector>

#include "tools/human/skeleton.hpp"

namespace cosmik::human {

struct ScriptedPerson {
  int person_id = 0;
  Skeleton keypoints{};
};

class MotionScript {
 public:
  virtual ~MotionScript() = default;
  /// Replaces `out` with everybody's skeleton at script time t_s >= 0 [s].
  virtual void evaluate(double t_s, std::vector<ScriptedPerson>& out) const = 0;
};

struct ScriptOptions {
  double period_s = 12.0;  ///< cycle of the periodic scripts (block-rest, bins) [s]
  /// The whole person moves by this: the scripts are written for the cell of
  /// tools/pick_place/cells/panda.yaml, another robot's cell says how far its bins are from those
  /// (person_shift_m). World frame [m].
  Eigen::Vector3d shift_m = Eigen::Vector3d::Zero();
};

/// Names makeMotionScript knows (replay is not a motion script: see recording.hpp).
[[nodiscard]] const std::vector<std::string>& motionScriptNames();

/// Throws std::invalid_argument for an unknown name or a period below the script's minimum.
[[nodiscard]] std::unique_ptr<MotionScript> makeMotionScript(const std::string& name, const ScriptOptions& options);

}  // namespace cosmik::human
