#pragma once
// The collision pairs one rollout stage is checked against: every robot capsule against every
// scene obstacle, plus the configured self-collision pairs. Holds float copies of the shapes,
// moving capsules placed per stage, with capacities fixed at configure time; evaluating a stage
// touches no heap.
//
// Broad phase: per block and stage, each robot capsule's 16 lane copies are enclosed in one
// capsule (the lane-mean segment, radius grown by the largest endpoint spread). A pair whose
// enclosing shapes are provably farther apart than the safety margin cannot add to any lane's
// violation, so the exact kernel runs only for the others. Violation sums are therefore the
// exact kernels' own. The clearances reported for a culled pair are the enclosing shapes'
// distance less kCullSlackM: a proven lower bound of every lane's clearance, and above the
// margin; where any lane comes within the margin the pair is evaluated and reported exactly.
//
// Carried bounds: a pair's lower bound (from its enclosures, or its exact clearances) stays a
// lower bound at the next stage less how far the two shapes can have moved in between (the
// robot capsule's fastest endpoint over the lanes, the obstacle's placed motion): no point of a
// segment moves farther than its farther endpoint. While the carried bound clears the margin
// the pair is culled without computing anything; an obstacle's bounds are computed only when
// one of its pairs' carried bound no longer clears it. The pairs that run exactly are the same
// as without carrying, so violation sums are unchanged.
//
// Near people the stage is also checked against the collaborative speed limit
// (people_speed_cap.hpp): the robot capsules' motion since the stage before, against the
// capsules that are people.
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "planner/model/robot_description.hpp"
#include "planner/mppi/lanes.hpp"
#include "planner/mppi/people_speed_cap.hpp"
#include "planner/mppi/scene.hpp"

namespace cosmik::mppi {

inline constexpr int kMaxRobotCapsules = 24;
inline constexpr int kRobotBlocks = (kMaxRobotCapsules + kLanes - 1) / kLanes;

class CollisionSet {
 public:
  /// A culled pair's bound is its float distance less this: covers the rounding of the bound's
  /// own arithmetic (a few 1e-7 m at workspace scale) many times over. [m]
  static constexpr float kCullSlackM = 1e-4f;

  struct RobotCapsuleF {
    int body = 0;
    float p0_body[3] = {0, 0, 0};
    float p1_body[3] = {0, 0, 0};
    float radius_m = 0.f;
  };
  struct CapsuleF {
    Vec3f p0, p1;
    float radius_m;
  };
  struct SphereF {
    Vec3f center;
    float radius_m;
  };

  /// kLanes capsules side by side: the broad phase bounds one obstacle against 16 robot capsules
  /// (or 16 self pairs) in one vector pass.
  struct alignas(64) CapsuleLanes {
    Vec3Lanes p0, p1;
    float radius_m[kLanes];
  };

  /// Scratch space of one thread: robot capsule endpoints in world for a stage and the one
  /// before (their difference is the capsules' motion), their enclosing capsules, and how many
  /// pairs the last evaluations ran exactly or culled.
  struct Workspace {
    Vec3Lanes p0_world[2][kMaxRobotCapsules];  ///< [stage % 2][robot capsule]
    Vec3Lanes p1_world[2][kMaxRobotCapsules];
    /// Robot capsule i's enclosure in lane i % 16 of block i / 16, made when a stage first needs
    /// a bound; unused lanes stay zero.
    CapsuleLanes enclosing[kRobotBlocks] = {};
    CapsuleLanes self_a = {}, self_b = {};  ///< enclosures of 16 self pairs' two sides
    /// The broad phase's bounds: one obstacle against every robot capsule, or 16 self pairs.
    alignas(64) float bound[kRobotBlocks * kLanes] = {};
    alignas(64) float depth[kLanes];
    /// Per robot capsule, how far its fastest endpoint over the lanes moved since the stage
    /// before, rounded up. [m]
    alignas(64) float moved_m[kRobotBlocks * kLanes] = {};
    /// Per pair, a lower bound of every lane's clearance at the last stage evaluated: [obstacle
    /// (capsules, spheres, boxes)][robot capsule, padded to whole blocks of 16], then the self
    /// pairs. Sized by prepare(); empty, nothing is carried. [m]
    std::vector<float> carried_bound_m;
    int last_stage = -1;              ///< the stage the carried bounds belong to; -1: none
    /// The set and scene they belong to: a workspace serves several sets (the copies of the scene
    /// with people drawn from their uncertainty), and a bound carries within one only.
    const CollisionSet* owner = nullptr;
    std::uint64_t scene_version = 0;
    long exact_pairs = 0;
    long culled_pairs = 0;
    long carried_pairs = 0;  ///< of the culled ones, those culled by their carried bound alone
  };

  enum class Mode {
    kBroadPhase,  ///< cull pairs provably beyond the margin (the rollouts)
    kExact,       ///< every pair exactly: exact clearances everywhere (the predicted plan)
  };

  /// `stages` and `stage_dt_s` place moving capsules: stage t is (t + 1) stage_dt_s after the
  /// plan's start.
  void configure(const std::vector<model::LinkCapsule>& robot_capsules,
                 const std::vector<std::pair<int, int>>& self_pairs, int max_capsules, int max_spheres,
                 int max_boxes, int stages, double stage_dt_s);

  /// Sizes a workspace's carried bounds for this set's capacities (allocates: call it outside
  /// the hot path). Without it, kBroadPhase computes every bound at every stage.
  void prepare(Workspace& ws) const;

  /// Robot points near the scene's people (Scene::first_person_capsule on) keep to this limit
  /// from the second stage on; off until set.
  void setPeopleSpeedCap(const PeopleSpeedCap& cap) { speed_cap_ = toFloat(cap, stage_dt_s_); }

  /// Self pairs violate from this clearance on instead of evaluate()'s margin (the robot's
  /// self_collision_margin_m: no estimate's uncertainty between its own links). Unit: [m]
  void setSelfMargin(double margin_m) { self_margin_m_ = static_cast<float>(margin_m); }
  /// The self pairs' margin when the scene's is `margin_m`. Unit: [m]
  [[nodiscard]] float selfMargin(float margin_m) const { return self_margin_m_ >= 0.f ? self_margin_m_ : margin_m; }

  /// Copies the scene in. Returns an empty string, or why it was refused (over capacity, a
  /// moving capsule out of range or not finite); the old scene is kept then.
  [[nodiscard]] std::string setScene(const Scene& scene);

  /// Stage `stage` of kLanes rollouts with bodies posed at X_world_body:
  /// violation[l] += sum over pairs of max(d_sgn + margin, 0); min_clearance[l] = min(
  /// min_clearance[l], smallest clearance -d_sgn over robot-scene pairs); self pairs count in the
  /// violation and in min_self_clearance. With speed_excess, stages after 0 add the collaborative
  /// speed limit's excess (addSpeedExcessNearPerson) of every robot capsule and person pair
  /// (kBroadPhase skips the pairs whose bounds prove it zero: beyond reach, or no endpoint as fast
  /// as the limit allows there); stages must then come in order. kBroadPhase carries bounds from
  /// the workspace's previous evaluation when that was stage - 1 of the same scene of this set.
  void evaluate(int stage, const PoseLanes* X_world_body, float margin_m, Mode mode, Workspace& ws,
                float* violation, float* min_clearance, float* min_self_clearance,
                float* speed_excess = nullptr) const;

  [[nodiscard]] int robotCapsuleCount() const { return static_cast<int>(robot_.size()); }
  [[nodiscard]] int scenePairCount() const {
    return robotCapsuleCount() * (n_capsules_ + n_spheres_ + n_boxes_);
  }
  [[nodiscard]] int selfPairCount() const { return static_cast<int>(self_pairs_.size()); }
  [[nodiscard]] int pairCount() const { return scenePairCount() + selfPairCount(); }
  [[nodiscard]] int movingCapsuleCount() const { return n_moving_; }

 private:
  [[nodiscard]] int robotLanes() const { return (robotCapsuleCount() + kLanes - 1) / kLanes * kLanes; }
  [[nodiscard]] int capsuleBlocks() const { return (capsule_capacity_ + kLanes - 1) / kLanes; }
  [[nodiscard]] const CapsuleLanes* capsulesAt(int stage) const {
    return stage_capsules_.data() + static_cast<std::size_t>(stage) * capsuleBlocks();
  }

  std::vector<RobotCapsuleF> robot_;
  std::vector<std::pair<int, int>> self_pairs_;
  /// [stage][block]: every stage's copy of the scene capsules, 16 to a block, moving ones where
  /// they are then; lanes past the last capsule are never read.
  std::vector<CapsuleLanes> stage_capsules_;
  /// [stage][capsule]: how far the capsule moved since the stage before, radius growth included,
  /// rounded up; zero for the ones that stand still and at stage 0. [m]
  std::vector<float> capsule_moved_m_;
  std::vector<SphereF> spheres_;
  std::vector<geometry::lanes::BoxF> boxes_;
  int stages_ = 1;
  double stage_dt_s_ = 0.0;
  int capsule_capacity_ = 0;
  int n_capsules_ = 0, n_spheres_ = 0, n_boxes_ = 0, n_moving_ = 0;
  int first_person_ = 0;  ///< scene capsules [first_person_, n_capsules_) are people
  std::uint64_t scene_version_ = 0;  ///< counts accepted scenes: bounds carried from another are void
  PeopleSpeedCapF speed_cap_;
  float self_margin_m_ = -1.f;  ///< < 0: evaluate()'s margin
};

}  // namespace cosmik::mppi
