// Float lane kernels against the exact double functions, on the float inputs promoted to double
// (so only the kernels' own error is measured), including zero-length and parallel segments; the
// capsule-box kernel also against FCL and on hand-made hard cases.
#include "planner/geometry/lanes.hpp"

#include <gtest/gtest.h>

#include <utility>
#include <vector>

#include "planner/geometry/capsule_box.hpp"
#include "planner/geometry/capsule_capsule.hpp"
#include "planner/geometry/capsule_sphere.hpp"
#include "tests/planner/geometry/error_stats.hpp"
#include "tests/planner/geometry/fcl_comparison.hpp"
#include "tests/planner/geometry/random_shapes.hpp"

namespace cosmik::geometry::test {
namespace {

namespace gl = cosmik::geometry::lanes;
constexpr int kBatches = 20000;  // x 16 lanes = 320,000 samples per kernel
constexpr double kLaneTolerance_m = 1e-4;

Eigen::Vector3d lanePoint(const gl::Vec3Lanes& v, int i) { return {v.x[i], v.y[i], v.z[i]}; }
void setLane(gl::Vec3Lanes& v, int i, const Eigen::Vector3d& p) {
  v.x[i] = static_cast<float>(p.x());
  v.y[i] = static_cast<float>(p.y());
  v.z[i] = static_cast<float>(p.z());
}
gl::Vec3f toF(const Eigen::Vector3d& p) {
  return {static_cast<float>(p.x()), static_cast<float>(p.y()), static_cast<float>(p.z())};
}
Eigen::Vector3d toD(gl::Vec3f p) { return {p.x, p.y, p.z}; }

// Lanes of capsule A with endpoints of a random capsule; B in the same lane from partnerCapsule.
struct CapsuleLanes {
  gl::Vec3Lanes a0{}, a1{}, b0{}, b1{};
};

TEST(Lanes, CapsuleCapsuleBothMovingMatchesDouble) {
  std::printf("lanes: seed %llu, %d batches of %d lanes\n", static_cast<unsigned long long>(kSeed + 5), kBatches,
              gl::kLanes);
  ShapeSampler rng(kSeed + 5);
  WorstError err{"capsuleCapsuleDepth (both moving)"};
  const float ra = 0.08f, rb = 0.05f;
  for (int k = 0; k < kBatches; ++k) {
    CapsuleLanes in;
    for (int i = 0; i < gl::kLanes; ++i) {
      const Capsule a = rng.capsule();
      const Capsule b = rng.partnerCapsule(a);
      setLane(in.a0, i, a.p0), setLane(in.a1, i, a.p1), setLane(in.b0, i, b.p0), setLane(in.b1, i, b.p1);
    }
    alignas(64) float depth[gl::kLanes];
    gl::capsuleCapsuleDepth(in.a0, in.a1, ra, in.b0, in.b1, rb, depth);
    for (int i = 0; i < gl::kLanes; ++i) {
      const Capsule a{lanePoint(in.a0, i), lanePoint(in.a1, i), ra};
      const Capsule b{lanePoint(in.b0, i), lanePoint(in.b1, i), rb};
      err.add(std::abs(depth[i] - capsuleCapsule(a, b).d_sgn), k * gl::kLanes + i);
    }
  }
  err.print();
  EXPECT_LE(err.worst, kLaneTolerance_m);
}

TEST(Lanes, CapsuleCapsuleSharedObstacleMatchesDouble) {
  ShapeSampler rng(kSeed + 6);
  WorstError err{"capsuleCapsuleDepth (shared obstacle)"};
  const float ra = 0.06f, rb = 0.1f;
  for (int k = 0; k < kBatches; ++k) {
    const Capsule obstacle = rng.capsule();
    const gl::Vec3f b0 = toF(obstacle.p0), b1 = toF(obstacle.p1);
    gl::Vec3Lanes a0{}, a1{};
    for (int i = 0; i < gl::kLanes; ++i) {
      // Partner of the obstacle, so parallel / collinear / crossing lanes occur.
      const Capsule a = rng.partnerCapsule(obstacle);
      setLane(a0, i, a.p0), setLane(a1, i, a.p1);
    }
    alignas(64) float depth[gl::kLanes];
    gl::capsuleCapsuleDepth(a0, a1, ra, b0, b1, rb, depth);
    for (int i = 0; i < gl::kLanes; ++i) {
      const Capsule a{lanePoint(a0, i), lanePoint(a1, i), ra};
      const Capsule b{toD(b0), toD(b1), rb};
      err.add(std::abs(depth[i] - capsuleCapsule(a, b).d_sgn), k * gl::kLanes + i);
    }
  }
  err.print();
  EXPECT_LE(err.worst, kLaneTolerance_m);
}

TEST(Lanes, CapsuleSphereMatchesDouble) {
  ShapeSampler rng(kSeed + 7);
  WorstError err{"capsuleSphereDepth"};
  const float ra = 0.07f, rc = 0.15f;
  for (int k = 0; k < kBatches; ++k) {
    const Capsule ref = rng.capsule();
    const Sphere s = rng.sphereNear(ref);
    const gl::Vec3f c = toF(s.center);
    gl::Vec3Lanes a0{}, a1{};
    for (int i = 0; i < gl::kLanes; ++i) {
      const Capsule a = i == 0 ? ref : rng.capsule();
      setLane(a0, i, a.p0), setLane(a1, i, a.p1);
    }
    alignas(64) float depth[gl::kLanes];
    gl::capsuleSphereDepth(a0, a1, ra, c, rc, depth);
    for (int i = 0; i < gl::kLanes; ++i) {
      const Capsule a{lanePoint(a0, i), lanePoint(a1, i), ra};
      err.add(std::abs(depth[i] - capsuleSphere(a, Sphere{toD(c), rc}).d_sgn), k * gl::kLanes + i);
    }
  }
  err.print();
  EXPECT_LE(err.worst, kLaneTolerance_m);
}

// The box kernel is exact up to float rounding (no iteration), so it is held much tighter than the
// others: the worst seen is 2.8e-7 m, on 2..4 m segments (rounding of the box-frame coordinates).
constexpr double kBoxLaneTolerance_m = 1e-6;

// A float box and the double box the references see: exactly the float one (its rotation
// re-orthonormalised).
struct FloatBox {
  gl::BoxF f{};
  Box d;
};
FloatBox floatBox(const Box& box_d) {
  FloatBox out;
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) out.f.R[3 * r + c] = static_cast<float>(box_d.X_frame_box.linear()(r, c));
  }
  out.f.center = toF(box_d.X_frame_box.translation());
  out.f.half_extents = toF(box_d.half_extents);
  Eigen::Matrix3d R;
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) R(r, c) = out.f.R[3 * r + c];
  }
  out.d.X_frame_box.linear() = Eigen::Quaterniond(R).normalized().toRotationMatrix();
  out.d.X_frame_box.translation() = toD(out.f.center);
  out.d.half_extents = toD(out.f.half_extents);
  return out;
}

// The FCL comparison of capsule_box_test.cpp, on the lane kernel's d_sgn. Apart, FCL's two GJK
// solvers each stop early on some pairs (GST_INDEP by over 0.1 m on long or nearly parallel
// capsules, libccd by up to ~1e-3 m); both are upper bounds of the distance, so the smaller is taken.
void compareBoxLaneWithFcl(PairStats& st, WorstError& deep_lower_bound, long i, const Capsule& a, const Box& b,
                           double d_sgn) {
  // EPA skips the axis' touching boundary as compareWithFcl skips the capsule's: FCL's EPA throws
  // there, and then leaks its GJK objects (a LeakSanitizer failure in the sanitizer tree).
  const bool axis_outside = d_sgn < a.radius - 1e-6;
  const bool axis_inside = d_sgn > a.radius + 1e-6;
  if (d_sgn < -1e-6) {  // compareWithFcl's threshold
    ++st.apart;
    const FclShape fa = toFcl(a), fb = toFcl(b);
    double fcl_dist = fclDistance(fa, fb, fcl::GST_LIBCCD).distance;
    if (!fa.isSphere()) fcl_dist = std::min(fcl_dist, fclDistance(fa, fb, fcl::GST_INDEP).distance);
    st.dist.add(std::abs(-d_sgn - fcl_dist), i);
    st.dist_below.add(std::max(0.0, -d_sgn - fcl_dist), i);
  } else {
    SignedDistance sd;
    sd.d_sgn = d_sgn;
    compareWithFcl(st, i, a, b, sd, [&] { return axis_outside; });
  }
  if (axis_inside && i % kEpaStride == 0) {
    if (const auto depth = fclSignedPenetration(toFcl(a), toFcl(b), fcl::GST_LIBCCD, kEpaTolerance_m)) {
      deep_lower_bound.add(std::max(0.0, d_sgn - *depth), i);
    }
  }
}

// Tolerances of capsule_box_test.cpp (FCL's GJK / EPA termination), plus the float kernel's own error.
void expectBoxLaneFclBounds(const PairStats& st, const WorstError& deep_lower_bound) {
  EXPECT_LE(st.dist.worst, 5e-4);
  EXPECT_LE(st.dist_below.worst, kBoxLaneTolerance_m);
  EXPECT_LE(st.pen_sphere.worst, kBoxLaneTolerance_m);
  EXPECT_LE(st.pen_epa.worst, 2.0 * kEpaTolerance_m);
  EXPECT_LE(deep_lower_bound.worst, 2.0 * kEpaTolerance_m);
}

// Also against FCL on the first kSamplesPerPair lanes, as capsule_box_test.cpp does for capsuleBox().
TEST(Lanes, CapsuleBoxMatchesDouble) {
  ShapeSampler rng(kSeed + 8);
  WorstError err{"capsuleBoxDepth"};
  PairStats st;
  WorstError deep_lower_bound{"axis inside: ours above FCL EPA (bound)"};
  const float ra = 0.05f;
  for (int k = 0; k < kBatches; ++k) {
    const FloatBox box = floatBox(rng.box());
    gl::Vec3Lanes a0{}, a1{};
    for (int i = 0; i < gl::kLanes; ++i) {
      const Capsule a = rng.capsuleNear(box.d);
      setLane(a0, i, a.p0), setLane(a1, i, a.p1);
    }
    alignas(64) float depth[gl::kLanes];
    gl::capsuleBoxDepth(a0, a1, ra, box.f, depth);
    for (int i = 0; i < gl::kLanes; ++i) {
      const long sample = static_cast<long>(k) * gl::kLanes + i;
      const Capsule a{lanePoint(a0, i), lanePoint(a1, i), ra};
      err.add(std::abs(depth[i] - capsuleBox(a, box.d).d_sgn), sample);
      if (sample < kSamplesPerPair) compareBoxLaneWithFcl(st, deep_lower_bound, sample, a, box.d, depth[i]);
    }
  }
  err.print();
  st.print("capsuleBoxDepth vs FCL");
  deep_lower_bound.print();
  EXPECT_LE(err.worst, kBoxLaneTolerance_m);
  expectBoxLaneFclBounds(st, deep_lower_bound);
  EXPECT_GT(st.pen_epa.count, 150);
}

// Box-frame segments for the cases the crossing-based solve has to get right.
enum class BoxCase { kCrossing, kParallelToFace, kNearlyParallel, kTouchingEdge, kSlowPastCorner, kTouchingCorner,
                     kPoint, kInside, kThroughCorners, kLong, kCount };
constexpr const char* kBoxCaseNames[] = {"crossing the box", "parallel to a face", "nearly parallel to a face",
                                         "touching or near an edge", "across an edge by a corner, slowly along it",
                                         "touching or near a corner", "zero length", "entirely inside",
                                         "through two corners", "long (2..4 m)"};
static_assert(std::size(kBoxCaseNames) == static_cast<std::size_t>(BoxCase::kCount));

std::pair<Eigen::Vector3d, Eigen::Vector3d> boxCaseSegment(ShapeSampler& rng, BoxCase c, const Eigen::Vector3d& h) {
  const auto sign = [&] { return rng.pick(2) ? 1.0 : -1.0; };
  const auto inBox = [&] {
    return Eigen::Vector3d(rng.uniform(-h.x(), h.x()), rng.uniform(-h.y(), h.y()), rng.uniform(-h.z(), h.z()));
  };
  // Distance off the surface: exactly on it, just off (either side), or well off.
  const auto offset = [&] {
    switch (rng.pick(4)) {
      case 0: return 0.0;
      case 1: return sign() * std::pow(10.0, rng.uniform(-7.0, -3.0));
      default: return rng.uniform(-0.05, 0.3);
    }
  };
  switch (c) {
    case BoxCase::kCrossing: {
      const Eigen::Vector3d x = inBox(), u = rng.unit();
      return {x - rng.uniform(0.0, 1.0) * u, x + rng.uniform(0.0, 1.0) * u};
    }
    case BoxCase::kParallelToFace:
    case BoxCase::kNearlyParallel: {
      const int k = rng.pick(3);
      Eigen::Vector3d u = rng.unit();
      u[k] = c == BoxCase::kParallelToFace ? 0.0 : sign() * std::pow(10.0, rng.uniform(-9.0, -3.0));
      if (u.norm() < 1e-3) u[(k + 1) % 3] = 1.0;
      Eigen::Vector3d p0 = rng.point(0.6);
      p0[k] = sign() * (h[k] + offset());
      return {p0, p0 + rng.uniform(0.0, 0.8) * u.normalized()};
    }
    case BoxCase::kTouchingEdge:
    case BoxCase::kSlowPastCorner: {
      // Edge along axis k. Touching: the line leaves through face i on one side of the edge and
      // face j on the other. Slow past a corner: it enters slabs i and j at once, at the edge line
      // just before or beyond the edge's end, moving outwards along k by 1e-5 .. 1e-2 of its
      // length: two slab bounds coincide where the slope of F is tiny.
      const bool slow = c == BoxCase::kSlowPastCorner;
      const int k = rng.pick(3), i = (k + 1) % 3, j = (k + 2) % 3;
      const double si = sign(), sj = sign(), sk = sign();
      Eigen::Vector3d e;
      e[i] = si * h[i], e[j] = sj * h[j];
      e[k] = slow ? sk * (h[k] + sign() * std::pow(10.0, rng.uniform(-7.0, -4.0))) : rng.uniform(-h[k], h[k]);
      Eigen::Vector3d n = Eigen::Vector3d::Zero();
      n[i] = si, n[j] = sj;
      e += offset() * n.normalized();
      Eigen::Vector3d u;
      u[i] = si * rng.uniform(0.0, 1.0), u[j] = -sj * rng.uniform(0.0, 1.0), u[k] = rng.uniform(-1.0, 1.0);
      if (slow) {
        u[i] = -si * rng.uniform(0.1, 1.0), u[j] = -sj * rng.uniform(0.1, 1.0);
        u[k] = sk * std::pow(10.0, rng.uniform(-5.0, -2.0));
      }
      if (!slow && rng.pick(4) == 0) u[k] = 0.0;
      if (u.norm() < 1e-3) u[i] = si;
      u.normalize();
      return {e - rng.uniform(0.0, 0.5) * u, e + rng.uniform(0.0, 0.5) * u};
    }
    case BoxCase::kTouchingCorner: {
      const Eigen::Vector3d s(sign(), sign(), sign());
      const Eigen::Vector3d corner = s.cwiseProduct(h) + offset() * s.normalized();
      // Tangent to the corner: perpendicular to the corner's diagonal, else a ray out of it.
      Eigen::Vector3d u = rng.unit();
      if (rng.pick(2)) u = (u - u.dot(s) * s / 3.0).normalized();
      if (!(u.norm() > 0.5)) u = Eigen::Vector3d::UnitX();
      return rng.pick(3) == 0 ? std::pair{corner, Eigen::Vector3d(corner + rng.uniform(0.0, 0.5) * s.normalized())}
                              : std::pair{corner - rng.uniform(0.0, 0.5) * u, corner + rng.uniform(0.0, 0.5) * u};
    }
    case BoxCase::kPoint: {
      Eigen::Vector3d p = rng.pick(2) ? inBox() : rng.point(0.6);
      if (rng.pick(3) == 0) {
        const int k = rng.pick(3);
        p[k] = sign() * h[k];
      }
      return {p, p};
    }
    case BoxCase::kInside: {
      Eigen::Vector3d p0 = inBox(), p1 = inBox();
      if (rng.pick(3) == 0) {  // one end on the surface
        const int k = rng.pick(3);
        p1[k] = sign() * h[k];
      }
      return {p0, p1};
    }
    case BoxCase::kThroughCorners: {
      const Eigen::Vector3d s(sign(), sign(), sign());
      Eigen::Vector3d q = -s;
      q[rng.pick(3)] *= rng.pick(2) ? -1.0 : 1.0;
      const Eigen::Vector3d p0 = s.cwiseProduct(h), p1 = q.cwiseProduct(h);
      const double ext = rng.pick(2) ? 0.0 : rng.uniform(0.0, 0.5);
      return {p0 + ext * (p0 - p1), p1 - ext * (p0 - p1)};
    }
    default: {
      const Eigen::Vector3d x = rng.point(0.8), u = rng.unit();
      const double len = rng.uniform(2.0, 4.0), before = rng.uniform(0.0, 1.0);
      return {x - before * len * u, x + (1.0 - before) * len * u};
    }
  }
}

TEST(Lanes, CapsuleBoxHardCasesMatchDoubleAndFcl) {
  ShapeSampler rng(kSeed + 9);
  constexpr int kCases = static_cast<int>(BoxCase::kCount);
  std::vector<WorstError> per_case;
  for (const char* name : kBoxCaseNames) per_case.push_back(WorstError{name});
  WorstError tiny{"box with a half extent < 1e-3 m"};
  WorstError all{"capsuleBoxDepth, all hard cases"};
  PairStats st;
  WorstError deep_lower_bound{"axis inside: ours above FCL EPA (bound)"};
  const float ra = 0.04f;
  long sample = 0, fcl_samples = 0;
  for (int k = 0; k < kBatches; ++k) {
    Box b = rng.box();
    if (k % 3 == 0) b.X_frame_box.linear().setIdentity();  // exact zeros in d: truly parallel
    const bool tiny_box = k % 4 == 1;
    if (tiny_box) {  // plates and rods, down to 1e-7 m thick
      for (int n = rng.pick(2); n >= 0; --n) b.half_extents[rng.pick(3)] = std::pow(10.0, rng.uniform(-7.0, -3.0));
    }
    const FloatBox box = floatBox(b);
    gl::Vec3Lanes a0{}, a1{};
    int kind[gl::kLanes];
    for (int i = 0; i < gl::kLanes; ++i) {
      kind[i] = rng.pick(kCases);
      const auto [p0, p1] = boxCaseSegment(rng, static_cast<BoxCase>(kind[i]), box.d.half_extents);
      setLane(a0, i, box.d.X_frame_box * p0), setLane(a1, i, box.d.X_frame_box * p1);
    }
    alignas(64) float depth[gl::kLanes];
    gl::capsuleBoxDepth(a0, a1, ra, box.f, depth);
    for (int i = 0; i < gl::kLanes; ++i, ++sample) {
      const Capsule a{lanePoint(a0, i), lanePoint(a1, i), ra};
      const double e = std::abs(depth[i] - capsuleBox(a, box.d).d_sgn);
      per_case[kind[i]].add(e, sample);
      all.add(e, sample);
      if (tiny_box) tiny.add(e, sample);
      if (fcl_samples < kSamplesPerPair) {
        ++fcl_samples;
        compareBoxLaneWithFcl(st, deep_lower_bound, sample, a, box.d, depth[i]);
      }
    }
  }
  for (const WorstError& w : per_case) w.print();
  tiny.print();
  all.print();
  st.print("capsuleBoxDepth (hard cases) vs FCL");
  deep_lower_bound.print();
  EXPECT_LE(all.worst, kBoxLaneTolerance_m);
  expectBoxLaneFclBounds(st, deep_lower_bound);
}

TEST(Lanes, DegenerateInputsGiveFiniteExactDepths) {
  gl::Vec3Lanes p{}, q{};  // all lanes: both capsules are the same point at the origin
  alignas(64) float depth[gl::kLanes];
  gl::capsuleCapsuleDepth(p, p, 0.1f, q, q, 0.2f, depth);
  for (float d : depth) EXPECT_FLOAT_EQ(d, 0.3f);
  gl::capsuleCapsuleDepth(p, p, 0.1f, gl::Vec3f{0, 0, 0}, gl::Vec3f{0, 0, 0}, 0.2f, depth);
  for (float d : depth) EXPECT_FLOAT_EQ(d, 0.3f);
  gl::capsuleSphereDepth(p, p, 0.1f, gl::Vec3f{0, 0, 1}, 0.2f, depth);
  for (float d : depth) EXPECT_FLOAT_EQ(d, -0.7f);
  gl::BoxF box{{1, 0, 0, 0, 1, 0, 0, 0, 1}, {0, 0, 0}, {0.5f, 0.5f, 0.5f}};
  gl::capsuleBoxDepth(p, p, 0.1f, box, depth);
  for (float d : depth) EXPECT_FLOAT_EQ(d, 0.6f);
  // Identical parallel segments in every lane.
  gl::Vec3Lanes a1{};
  for (int i = 0; i < gl::kLanes; ++i) a1.x[i] = 1.0f;
  gl::capsuleCapsuleDepth(p, a1, 0.1f, p, a1, 0.1f, depth);
  for (float d : depth) EXPECT_FLOAT_EQ(d, 0.2f);
}

// Axis-aligned boxes, so every box-frame quantity is exact: closed-form depths, one case per lane,
// with zero and denormal direction components and a box of zero thickness.
TEST(Lanes, CapsuleBoxHandCases) {
  struct Case {
    Eigen::Vector3d p0, p1;
    double depth;
  };
  const float r = 0.1f;
  const double k = 0.5 / std::sqrt(2.0);
  const std::vector<Case> cases = {
      {{0, 0, 0}, {0, 0, 0}, r + 0.25},                   // point at the centre: nearest face z
      {{-2, 0, 1}, {2, 0, 1}, r - 0.75},                  // parallel to the top face, above it
      {{-3, 0, 0}, {3, 0, 0}, r + 0.25},                  // through the box along x
      {{-3, 0, 0.25}, {3, 0, 0.25}, r},                   // lying in the top face's plane
      {{0.5, 1, 0}, {1.5, 0, 0}, r},                      // touching the edge x = 1, y = 0.5
      {{2, 0, 0}, {0, 2, 0}, r - k},                      // diagonal past the edge
      {{2, 1, 0.5}, {1, 0.5, 0.25}, r},                   // ending on the corner
      {{1.5, 1, 0.75}, {1.5, 1, 0.75}, r - std::sqrt(0.25 + 0.25 + 0.25)},  // point off the corner
      {{0, 0.7, -2}, {0, 0.7, 2}, r - 0.2},               // parallel to two faces (d_x = d_y = 0)
      {{0, 0.7, 0}, {1e-40, 0.7, 0}, r - 0.2},            // denormal direction
      {{0.9, 0.4, 0.2}, {0.5, 0.1, 0.15}, r + 0.1},       // entirely inside: deepest at p1
      {{-1, -0.5, -0.25}, {1, 0.5, 0.25}, r + 0.25},      // corner to corner through the centre
      {{0.2, 0.1, 0}, {0.4, 0.1, 0}, r + 0.25},           // inside, parallel to x
      {{1, 0.5, 0.25}, {1, 0.5, 0.25}, r},                // point on the corner
      {{1.5, 0.2, -0.3}, {1.5, 0.2, 0.3}, r - 0.5},       // parallel to the x face, beside it
      {{0.99, 0.49, 0.24}, {0.99, 0.49, 0.24}, r + 0.01}, // point just inside the corner
  };
  ASSERT_EQ(static_cast<int>(cases.size()), gl::kLanes);
  gl::Vec3Lanes a0{}, a1{};
  for (int i = 0; i < gl::kLanes; ++i) setLane(a0, i, cases[i].p0), setLane(a1, i, cases[i].p1);
  const gl::BoxF box{{1, 0, 0, 0, 1, 0, 0, 0, 1}, {0, 0, 0}, {1.0f, 0.5f, 0.25f}};
  alignas(64) float depth[gl::kLanes];
  gl::capsuleBoxDepth(a0, a1, r, box, depth);
  for (int i = 0; i < gl::kLanes; ++i) EXPECT_NEAR(depth[i], cases[i].depth, 1e-6) << "lane " << i;

  // A plate of zero thickness (h_z = 0): the same segments, against the double reference.
  const gl::BoxF plate{{1, 0, 0, 0, 1, 0, 0, 0, 1}, {0, 0, 0}, {1.0f, 0.5f, 0.0f}};
  Box plate_d;
  plate_d.half_extents = {1.0, 0.5, 0.0};
  gl::capsuleBoxDepth(a0, a1, r, plate, depth);
  for (int i = 0; i < gl::kLanes; ++i) {
    const Capsule a{lanePoint(a0, i), lanePoint(a1, i), r};
    EXPECT_NEAR(depth[i], capsuleBox(a, plate_d).d_sgn, 1e-6) << "lane " << i;
  }
}

}  // namespace
}  // namespace cosmik::geometry::test
