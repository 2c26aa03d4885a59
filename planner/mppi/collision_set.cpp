#include "planner/mppi/collision_set.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "planner/mppi/kernel_targets.hpp"

namespace cosmik::mppi {
namespace {

namespace gl = geometry::lanes;

Vec3f toF(const Eigen::Vector3d& v) {
  return {static_cast<float>(v.x()), static_cast<float>(v.y()), static_cast<float>(v.z())};
}

inline void accumulate(const float* __restrict depth, float margin, float* __restrict violation,
                       float* __restrict min_clear) {
#pragma GCC ivdep
  for (int l = 0; l < kLanes; ++l) {
    const float v = depth[l] + margin;
    violation[l] += v > 0.f ? v : 0.f;
    const float c = -depth[l];
    min_clear[l] = c < min_clear[l] ? c : min_clear[l];
  }
}

inline void lowerBound(float bound, float* min_clear) {
#pragma GCC ivdep
  for (int l = 0; l < kLanes; ++l) min_clear[l] = bound < min_clear[l] ? bound : min_clear[l];
}

/// Sum and max over the 16 lanes by halving: each step is one vector operation, where a running
/// scalar sum cannot be vectorised (float addition does not reassociate).
inline float laneSum(const float* x) {
  float h[kLanes / 2];
  for (int l = 0; l < kLanes / 2; ++l) h[l] = x[l] + x[l + kLanes / 2];
  for (int w = kLanes / 4; w >= 1; w /= 2)
    for (int l = 0; l < w; ++l) h[l] += h[l + w];
  return h[0];
}

inline float laneMax(const float* x) {
  float h[kLanes / 2];
  for (int l = 0; l < kLanes / 2; ++l) h[l] = std::max(x[l], x[l + kLanes / 2]);
  for (int w = kLanes / 4; w >= 1; w /= 2)
    for (int l = 0; l < w; ++l) h[l] = std::max(h[l], h[l + w]);
  return h[0];
}

inline float laneMin(const float* x) {
  float h[kLanes / 2];
  for (int l = 0; l < kLanes / 2; ++l) h[l] = std::min(x[l], x[l + kLanes / 2]);
  for (int w = kLanes / 4; w >= 1; w /= 2)
    for (int l = 0; l < w; ++l) h[l] = std::min(h[l], h[l + w]);
  return h[0];
}

/// The lane-mean segment of p0..p1 with the radius grown by the largest distance of a lane's
/// endpoint from the mean's: every point of a lane's segment lies within that distance of the
/// mean segment's point at the same parameter (the segment is affine in its endpoints).
[[gnu::always_inline]] inline CollisionSet::CapsuleF enclose(const Vec3Lanes& p0, const Vec3Lanes& p1,
                                                             float radius_m) {
  constexpr float kInv = 1.f / kLanes;
  const Vec3f m0{laneSum(p0.x) * kInv, laneSum(p0.y) * kInv, laneSum(p0.z) * kInv};
  const Vec3f m1{laneSum(p1.x) * kInv, laneSum(p1.y) * kInv, laneSum(p1.z) * kInv};
  alignas(64) float spread_sq[kLanes];
#pragma GCC ivdep
  for (int l = 0; l < kLanes; ++l) {
    const float ax = p0.x[l] - m0.x, ay = p0.y[l] - m0.y, az = p0.z[l] - m0.z;
    const float bx = p1.x[l] - m1.x, by = p1.y[l] - m1.y, bz = p1.z[l] - m1.z;
    spread_sq[l] = std::max(ax * ax + ay * ay + az * az, bx * bx + by * by + bz * bz);
  }
  return {m0, m1, radius_m + std::sqrt(laneMax(spread_sq))};
}

/// bound[k] = distance from capsule k of `a` to the capsule b0 b1 shared by all, both radii off.
[[gnu::always_inline]] inline void capsuleBounds(const CollisionSet::CapsuleLanes& a, Vec3f b0, Vec3f b1, float rb,
                                                 float* bound) {
  const float d2x = b1.x - b0.x, d2y = b1.y - b0.y, d2z = b1.z - b0.z;
#pragma GCC ivdep
  for (int k = 0; k < kLanes; ++k) {
    const float dsq = gl::detail::segmentSegmentDistanceSq(a.p0.x[k], a.p0.y[k], a.p0.z[k], a.p1.x[k] - a.p0.x[k],
                                                           a.p1.y[k] - a.p0.y[k], a.p1.z[k] - a.p0.z[k], b0.x, b0.y,
                                                           b0.z, d2x, d2y, d2z);
    bound[k] = std::sqrt(dsq) - a.radius_m[k] - rb;
  }
}

/// bound[k] = distance between capsules k of `a` and of `b`, radii off.
[[gnu::always_inline]] inline void pairBounds(const CollisionSet::CapsuleLanes& a, const CollisionSet::CapsuleLanes& b,
                                              float* bound) {
#pragma GCC ivdep
  for (int k = 0; k < kLanes; ++k) {
    const float dsq = gl::detail::segmentSegmentDistanceSq(
        a.p0.x[k], a.p0.y[k], a.p0.z[k], a.p1.x[k] - a.p0.x[k], a.p1.y[k] - a.p0.y[k], a.p1.z[k] - a.p0.z[k], b.p0.x[k],
        b.p0.y[k], b.p0.z[k], b.p1.x[k] - b.p0.x[k], b.p1.y[k] - b.p0.y[k], b.p1.z[k] - b.p0.z[k]);
    bound[k] = std::sqrt(dsq) - a.radius_m[k] - b.radius_m[k];
  }
}

void setLane(CollisionSet::CapsuleLanes& block, int lane, Vec3f p0, Vec3f p1, float radius_m) {
  block.p0.x[lane] = p0.x, block.p0.y[lane] = p0.y, block.p0.z[lane] = p0.z;
  block.p1.x[lane] = p1.x, block.p1.y[lane] = p1.y, block.p1.z[lane] = p1.z;
  block.radius_m[lane] = radius_m;
}

Vec3f laneP0(const CollisionSet::CapsuleLanes& b, int lane) { return {b.p0.x[lane], b.p0.y[lane], b.p0.z[lane]}; }
Vec3f laneP1(const CollisionSet::CapsuleLanes& b, int lane) { return {b.p1.x[lane], b.p1.y[lane], b.p1.z[lane]}; }

/// How far the farther endpoint moved over one stage, the largest over the lanes, rounded up
/// (a relative 1e-6 covers the float arithmetic). [m]
[[gnu::always_inline]] inline float farthestMove(const Vec3Lanes& a0, const Vec3Lanes& a1, const Vec3Lanes& a0_before,
                                                 const Vec3Lanes& a1_before) {
  alignas(64) float moved_sq[kLanes];
#pragma GCC ivdep
  for (int l = 0; l < kLanes; ++l) {
    const float ax = a0.x[l] - a0_before.x[l], ay = a0.y[l] - a0_before.y[l], az = a0.z[l] - a0_before.z[l];
    const float bx = a1.x[l] - a1_before.x[l], by = a1.y[l] - a1_before.y[l], bz = a1.z[l] - a1_before.z[l];
    moved_sq[l] = std::max(ax * ax + ay * ay + az * az, bx * bx + by * by + bz * bz);
  }
  return std::sqrt(laneMax(moved_sq)) * (1.f + 1e-6f);
}

/// How far capsule `lane` of `to` lies from its placement in `from` at most: its farther
/// endpoint's move plus the growth of its radius, rounded up. [m]
float movedBetween(const CollisionSet::CapsuleLanes& from, const CollisionSet::CapsuleLanes& to, int lane) {
  const auto dist = [](const Vec3f& a, const Vec3f& b) {
    const double x = double(a.x) - b.x, y = double(a.y) - b.y, z = double(a.z) - b.z;
    return std::sqrt(x * x + y * y + z * z);
  };
  const double moved = std::max(dist(laneP0(from, lane), laneP0(to, lane)), dist(laneP1(from, lane), laneP1(to, lane))) +
                       std::max(0.0, double(to.radius_m[lane]) - from.radius_m[lane]);
  return static_cast<float>(moved * (1.0 + 1e-6) + 1e-7);
}

/// Whether no lane of a robot capsule can exceed the collaborative limit near a person: beyond
/// reach, or no endpoint faster than what the limit allows at the enclosure's bound (the
/// allowance grows with distance, and a lane's counted speed is at most its endpoint's speed).
/// The 1e-5 keeps the float rounding of the counted speed from mattering.
[[gnu::always_inline]] inline bool skipsSpeedCheck(const PeopleSpeedCapF& cap, float bound_m, float fastest_m_s) {
  if (bound_m > cap.check_to_m + CollisionSet::kCullSlackM) return true;
  const float beyond_m = std::max(0.f, bound_m - CollisionSet::kCullSlackM - cap.zone_m);
  const float allowed_sq = cap.speed_sq + cap.two_deceleration * beyond_m;
  const float fastest = fastest_m_s * (1.f + 1e-5f);
  return fastest * fastest < allowed_sq;
}

/// Distance from the segment's box-frame bounding box to the box, less the radius: the segment
/// lies inside that bounding box, so no point of the capsule is nearer the box.
float boxDistance(const CollisionSet::CapsuleF& a, const gl::BoxF& box) {
  const float* R = box.R;
  const float h[3] = {box.half_extents.x, box.half_extents.y, box.half_extents.z};
  const float p[3] = {a.p0.x - box.center.x, a.p0.y - box.center.y, a.p0.z - box.center.z};
  const float q[3] = {a.p1.x - box.center.x, a.p1.y - box.center.y, a.p1.z - box.center.z};
  float gap_sq = 0.f;
  for (int j = 0; j < 3; ++j) {
    const float pj = R[j] * p[0] + R[3 + j] * p[1] + R[6 + j] * p[2];
    const float qj = R[j] * q[0] + R[3 + j] * q[1] + R[6 + j] * q[2];
    const float lo = std::min(pj, qj), hi = std::max(pj, qj);
    const float gap = std::max(std::max(lo - h[j], -h[j] - hi), 0.f);
    gap_sq += gap * gap;
  }
  return std::sqrt(gap_sq) - a.radius_m;
}

}  // namespace

void CollisionSet::configure(const std::vector<model::LinkCapsule>& robot_capsules,
                             const std::vector<std::pair<int, int>>& self_pairs, int max_capsules,
                             int max_spheres, int max_boxes, int stages, double stage_dt_s) {
  if (static_cast<int>(robot_capsules.size()) > kMaxRobotCapsules)
    throw std::invalid_argument("CollisionSet: more robot capsules than kMaxRobotCapsules");
  if (stages < 1) throw std::invalid_argument("CollisionSet: stages must be >= 1");
  robot_.clear();
  for (const auto& c : robot_capsules) {
    RobotCapsuleF f;
    f.body = c.body;
    for (int i = 0; i < 3; ++i) {
      f.p0_body[i] = static_cast<float>(c.capsule_body.p0[i]);
      f.p1_body[i] = static_cast<float>(c.capsule_body.p1[i]);
    }
    f.radius_m = static_cast<float>(c.capsule_body.radius);
    robot_.push_back(f);
  }
  for (const auto& [a, b] : self_pairs)
    if (a < 0 || b < 0 || a >= robotCapsuleCount() || b >= robotCapsuleCount())
      throw std::invalid_argument("CollisionSet: self pair index out of range");
  self_pairs_ = self_pairs;
  stages_ = stages;
  stage_dt_s_ = stage_dt_s;
  capsule_capacity_ = max_capsules;
  stage_capsules_.assign(static_cast<std::size_t>(capsuleBlocks()) * stages, CapsuleLanes{});
  capsule_moved_m_.assign(static_cast<std::size_t>(max_capsules) * stages, 0.f);
  spheres_.assign(static_cast<std::size_t>(max_spheres), SphereF{});
  boxes_.assign(static_cast<std::size_t>(max_boxes), geometry::lanes::BoxF{});
  n_capsules_ = n_spheres_ = n_boxes_ = n_moving_ = 0;
  ++scene_version_;
}

void CollisionSet::prepare(Workspace& ws) const {
  const int obstacles = capsule_capacity_ + static_cast<int>(spheres_.size()) + static_cast<int>(boxes_.size());
  // Lanes past the last robot capsule stay infinite: they never hold a pair back.
  ws.carried_bound_m.assign(static_cast<std::size_t>(obstacles * robotLanes() + selfPairCount()),
                            std::numeric_limits<float>::infinity());
  ws.last_stage = -1;
}

std::string CollisionSet::setScene(const Scene& scene) {
  std::ostringstream err;
  if (static_cast<int>(scene.capsules.size()) > capsule_capacity_)
    err << "scene: " << scene.capsules.size() << " capsules exceed the capacity of " << capsule_capacity_;
  else if (scene.spheres.size() > spheres_.size())
    err << "scene: " << scene.spheres.size() << " spheres exceed the capacity of " << spheres_.size();
  else if (scene.boxes.size() > boxes_.size())
    err << "scene: " << scene.boxes.size() << " boxes exceed the capacity of " << boxes_.size();
  else if (!std::isfinite(scene.lead_s) || scene.lead_s < 0.0)
    err << "scene: lead_s must be finite and >= 0, got " << scene.lead_s;
  else if (std::isnan(scene.extrapolate_max_s) || scene.extrapolate_max_s < 0.0)
    err << "scene: extrapolate_max_s must be >= 0, got " << scene.extrapolate_max_s;
  for (std::size_t i = 0; i < scene.moving.size() && err.str().empty(); ++i) {
    const MovingCapsule& m = scene.moving[i];
    if (m.index < 0 || m.index >= static_cast<int>(scene.capsules.size()))
      err << "scene: moving[" << i << "].index: " << m.index << " is not one of the " << scene.capsules.size()
          << " capsules";
    else if (!m.v_p0_m_s.allFinite() || !m.v_p1_m_s.allFinite())
      err << "scene: moving[" << i << "]: velocity not finite";
    else if (!std::isfinite(m.radius_rate_m_s) || m.radius_rate_m_s < 0.0)
      err << "scene: moving[" << i << "].radius_rate_m_s: must be finite and >= 0";
  }
  if (!err.str().empty()) return err.str();
  n_capsules_ = static_cast<int>(scene.capsules.size());
  n_spheres_ = static_cast<int>(scene.spheres.size());
  n_boxes_ = static_cast<int>(scene.boxes.size());
  n_moving_ = static_cast<int>(scene.moving.size());
  first_person_ = std::clamp(scene.first_person_capsule, 0, n_capsules_);
  for (int t = 0; t < stages_; ++t) {
    CapsuleLanes* at = stage_capsules_.data() + static_cast<std::size_t>(t) * capsuleBlocks();
    for (int i = 0; i < n_capsules_; ++i) {
      const auto& c = scene.capsules[static_cast<std::size_t>(i)];
      setLane(at[i / kLanes], i % kLanes, toF(c.p0), toF(c.p1), static_cast<float>(c.radius));
    }
    for (const MovingCapsule& m : scene.moving) {
      const geometry::Capsule c = scene.capsuleAt(m, (t + 1) * stage_dt_s_);
      setLane(at[m.index / kLanes], m.index % kLanes, toF(c.p0), toF(c.p1), static_cast<float>(c.radius));
    }
  }
  std::fill(capsule_moved_m_.begin(), capsule_moved_m_.end(), 0.f);
  for (int t = 1; t < stages_; ++t)
    for (const MovingCapsule& m : scene.moving)
      capsule_moved_m_[static_cast<std::size_t>(t) * capsule_capacity_ + m.index] =
          movedBetween(capsulesAt(t - 1)[m.index / kLanes], capsulesAt(t)[m.index / kLanes], m.index % kLanes);
  ++scene_version_;
  for (int i = 0; i < n_spheres_; ++i)
    spheres_[i] = {toF(scene.spheres[i].center), static_cast<float>(scene.spheres[i].radius)};
  for (int i = 0; i < n_boxes_; ++i) {
    const auto& b = scene.boxes[i];
    auto& f = boxes_[i];
    const Eigen::Matrix3d R = b.X_frame_box.linear();
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) f.R[3 * r + c] = static_cast<float>(R(r, c));
    f.center = toF(b.X_frame_box.translation());
    f.half_extents = toF(b.half_extents);
  }
  return {};
}

COSMIK_KERNEL_TARGETS
void CollisionSet::evaluate(int stage, const PoseLanes* X_world_body, float margin, Mode mode, Workspace& ws,
                            float* violation, float* min_clearance, float* min_self_clearance,
                            float* speed_excess) const {
  const int n_robot = robotCapsuleCount();
  const int robot_blocks = (n_robot + kLanes - 1) / kLanes;
  const int robot_lanes = robotLanes();
  const bool cull = mode == Mode::kBroadPhase;
  const Vec3Lanes* const p0_before = ws.p0_world[(stage + 1) % 2];
  const Vec3Lanes* const p1_before = ws.p1_world[(stage + 1) % 2];
  Vec3Lanes* const p0_world = ws.p0_world[stage % 2];
  Vec3Lanes* const p1_world = ws.p1_world[stage % 2];
  for (int i = 0; i < n_robot; ++i) {
    const RobotCapsuleF& c = robot_[i];
    transformPoint(X_world_body[c.body], c.p0_body, p0_world[i]);
    transformPoint(X_world_body[c.body], c.p1_body, p1_world[i]);
  }
  // The robot capsules' enclosures, made when a bound is first needed: a stage whose pairs are
  // all culled by their carried bounds needs none.
  bool enclosed = false;
  const auto encloseAll = [&] {
    if (enclosed) return;
    enclosed = true;
    for (int i = 0; i < n_robot; ++i) {
      const CapsuleF e = enclose(p0_world[i], p1_world[i], robot_[i].radius_m);
      setLane(ws.enclosing[i / kLanes], i % kLanes, e.p0, e.p1, e.radius_m);
    }
  };
  // A pair is culled when its bound, less the slack, still clears the margin; the least bound of
  // the culled pairs goes into the clearances once at the end.
  const float cull_above = margin + kCullSlackM;
  constexpr float kInf = std::numeric_limits<float>::infinity();
  float culled_scene = kInf, culled_self = kInf;
  long exact = 0, culled = 0, carried = 0;
  // Bounds carry over from the workspace's evaluation of the stage before on this scene.
  const bool keep = cull && !ws.carried_bound_m.empty() && stage < stages_;
  const bool carry = keep && stage > 0 && ws.last_stage == stage - 1 && ws.owner == this &&
                     ws.scene_version == scene_version_;
  float* const carried_scene = keep ? ws.carried_bound_m.data() : nullptr;
  float* const carried_self =
      keep ? carried_scene + static_cast<std::size_t>(capsule_capacity_ + static_cast<int>(spheres_.size()) +
                                                      static_cast<int>(boxes_.size())) * robot_lanes
           : nullptr;
  const float self_margin = selfMargin(margin);
  const float self_cull_above = self_margin + kCullSlackM;
  const auto culls = [&](float bound, float& least, float above) {
    if (!cull || !(bound > above)) return false;
    least = bound < least ? bound : least;
    ++culled;
    return true;
  };
  // One obstacle's carried bounds, less the obstacle's and each robot capsule's move, into
  // ws.bound; true when every pair still clears `clear_above`, culled then without more work.
  const auto carriedClear = [&](float* row, float moved_m, float clear_above) {
    float least = kInf, short_of = 0.f;
    for (int k = 0; k < robot_blocks; ++k) {
      float* const b = ws.bound + k * kLanes;
      float* const r = row + k * kLanes;
      const float* const moved = ws.moved_m + k * kLanes;
      alignas(64) float short_by[kLanes];
#pragma GCC ivdep
      for (int l = 0; l < kLanes; ++l) {
        b[l] = r[l] = r[l] - (moved[l] + moved_m);
        short_by[l] = b[l] > clear_above ? 0.f : 1.f;
      }
      least = std::min(least, laneMin(b));
      short_of = std::max(short_of, laneMax(short_by));
    }
    if (short_of > 0.f) return false;
    culled_scene = least < culled_scene ? least : culled_scene;
    culled += n_robot;
    carried += n_robot;
    return true;
  };
  // One obstacle against every robot capsule: the bounds in one vector pass per 16 capsules,
  // kept at least as high as the carried ones.
  const auto boundAll = [&](Vec3f b0, Vec3f b1, float rb, const float* row) {
    if (!cull) return;
    encloseAll();
    for (int k = 0; k < robot_blocks; ++k) capsuleBounds(ws.enclosing[k], b0, b1, rb, ws.bound + k * kLanes);
    if (carry)
      for (int i = 0; i < n_robot; ++i) ws.bound[i] = std::max(ws.bound[i], row[i]);
  };
  // After a pair's stage: what the next stage carries, its exact least clearance or its bound.
  const auto keepExact = [&](float* row, int i) {
    if (row != nullptr) row[i] = -laneMax(ws.depth);
  };
  const auto keepBound = [&](float* row, int i) {
    if (row != nullptr) row[i] = ws.bound[i];
  };
  // The capsules' motion needs the stage before, which stage 0 does not have: its speed is the
  // start state's, which no rollout can change.
  const bool check_speed = speed_excess != nullptr && speed_cap_.check_to_m >= 0.f && stage > 0 &&
                           first_person_ < n_capsules_;
  if ((check_speed || carry) && cull)
    for (int i = 0; i < n_robot; ++i) ws.moved_m[i] = farthestMove(p0_world[i], p1_world[i], p0_before[i], p1_before[i]);
  // A person's pair carried past the speed check's reach needs no check either.
  const float person_clear_above = std::max(cull_above, speed_cap_.check_to_m + kCullSlackM);
  const float inv_dt = 1.f / speed_cap_.stage_dt_s;
  const CapsuleLanes* capsules = capsulesAt(stage < stages_ ? stage : stages_ - 1);
  const float* capsule_moved = capsule_moved_m_.data() + static_cast<std::size_t>(carry ? stage : 0) * capsule_capacity_;
  for (int o = 0; o < n_capsules_; ++o) {
    float* const row = keep ? carried_scene + static_cast<std::size_t>(o) * robot_lanes : nullptr;
    const bool person = check_speed && o >= first_person_;
    if (carry && carriedClear(row, capsule_moved[o], person ? person_clear_above : cull_above)) continue;
    const CapsuleLanes& block = capsules[o / kLanes];
    const Vec3f b0 = laneP0(block, o % kLanes), b1 = laneP1(block, o % kLanes);
    const float rb = block.radius_m[o % kLanes];
    boundAll(b0, b1, rb, row);
    if (person)
      for (int i = 0; i < n_robot; ++i)
        if (!cull || !skipsSpeedCheck(speed_cap_, ws.bound[i], ws.moved_m[i] * inv_dt))
          addSpeedExcessNearPerson(p0_world[i], p1_world[i], p0_before[i], p1_before[i], robot_[i].radius_m, b0, b1,
                                   rb, speed_cap_, speed_excess);
    for (int i = 0; i < n_robot; ++i) {
      if (culls(ws.bound[i], culled_scene, cull_above)) {
        keepBound(row, i);
        continue;
      }
      gl::capsuleCapsuleDepth(p0_world[i], p1_world[i], robot_[i].radius_m, b0, b1, rb, ws.depth);
      accumulate(ws.depth, margin, violation, min_clearance);
      keepExact(row, i);
      ++exact;
    }
  }
  for (int o = 0; o < n_spheres_; ++o) {
    float* const row = keep ? carried_scene + static_cast<std::size_t>(capsule_capacity_ + o) * robot_lanes : nullptr;
    if (carry && carriedClear(row, 0.f, cull_above)) continue;
    const SphereF& s = spheres_[o];
    boundAll(s.center, s.center, s.radius_m, row);
    for (int i = 0; i < n_robot; ++i) {
      if (culls(ws.bound[i], culled_scene, cull_above)) {
        keepBound(row, i);
        continue;
      }
      gl::capsuleSphereDepth(p0_world[i], p1_world[i], robot_[i].radius_m, s.center, s.radius_m, ws.depth);
      accumulate(ws.depth, margin, violation, min_clearance);
      keepExact(row, i);
      ++exact;
    }
  }
  for (int o = 0; o < n_boxes_; ++o) {
    float* const row =
        keep ? carried_scene + static_cast<std::size_t>(capsule_capacity_ + static_cast<int>(spheres_.size()) + o) * robot_lanes
             : nullptr;
    for (int i = 0; i < n_robot; ++i) {
      float bound = 0.f;
      if (cull) {
        // The box bound is one pair's: computed only where the carried one no longer clears.
        bound = carry ? row[i] - ws.moved_m[i] : -kInf;
        if (!(bound > cull_above)) {
          encloseAll();
          const CapsuleLanes& e = ws.enclosing[i / kLanes];
          const int l = i % kLanes;
          bound = std::max(bound, boxDistance({laneP0(e, l), laneP1(e, l), e.radius_m[l]}, boxes_[o]));
        } else {
          ++carried;
        }
      }
      if (culls(bound, culled_scene, cull_above)) {
        if (row != nullptr) row[i] = bound;
        continue;
      }
      gl::capsuleBoxDepth(p0_world[i], p1_world[i], robot_[i].radius_m, boxes_[o], ws.depth);
      accumulate(ws.depth, margin, violation, min_clearance);
      keepExact(row, i);
      ++exact;
    }
  }
  const int n_self = selfPairCount();
  for (int first = 0; first < n_self; first += kLanes) {
    const int n = n_self - first < kLanes ? n_self - first : kLanes;
    float* const row = keep ? carried_self + first : nullptr;
    if (cull) {
      bool clear = carry;
      if (carry)
        for (int k = 0; k < n; ++k) {
          const auto& [a, b] = self_pairs_[static_cast<std::size_t>(first + k)];
          ws.bound[k] = row[k] - (ws.moved_m[a] + ws.moved_m[b]);
          clear &= ws.bound[k] > self_cull_above;
        }
      if (clear) {
        carried += n;
      } else {
        encloseAll();
        alignas(64) float carried_bound[kLanes];
        for (int k = 0; k < n; ++k) {
          const auto& [a, b] = self_pairs_[static_cast<std::size_t>(first + k)];
          const CapsuleLanes& ea = ws.enclosing[a / kLanes];
          const CapsuleLanes& eb = ws.enclosing[b / kLanes];
          setLane(ws.self_a, k, laneP0(ea, a % kLanes), laneP1(ea, a % kLanes), ea.radius_m[a % kLanes]);
          setLane(ws.self_b, k, laneP0(eb, b % kLanes), laneP1(eb, b % kLanes), eb.radius_m[b % kLanes]);
          carried_bound[k] = carry ? ws.bound[k] : -kInf;
        }
        pairBounds(ws.self_a, ws.self_b, ws.bound);
        for (int k = 0; k < n; ++k) ws.bound[k] = std::max(ws.bound[k], carried_bound[k]);
      }
    }
    for (int k = 0; k < n; ++k) {
      if (culls(ws.bound[k], culled_self, self_cull_above)) {
        keepBound(row, k);
        continue;
      }
      const auto& [a, b] = self_pairs_[static_cast<std::size_t>(first + k)];
      gl::capsuleCapsuleDepth(p0_world[a], p1_world[a], robot_[a].radius_m, p0_world[b], p1_world[b],
                              robot_[b].radius_m, ws.depth);
      accumulate(ws.depth, self_margin, violation, min_self_clearance);
      keepExact(row, k);
      ++exact;
    }
  }
  if (culled_scene < kInf) lowerBound(culled_scene - kCullSlackM, min_clearance);
  if (culled_self < kInf) lowerBound(culled_self - kCullSlackM, min_self_clearance);
  ws.last_stage = keep ? stage : -1;
  ws.owner = this;
  ws.scene_version = scene_version_;
  ws.carried_pairs += carried;
  ws.exact_pairs += exact;
  ws.culled_pairs += culled;
}

}  // namespace cosmik::mppi
