#pragma once
// Structure-of-arrays types for the batched float kernels of the MPPI rollouts (one lane per
// rollout), and the per-lane functions the kernels share. Everything is inline and branch-free so
// that a lane loop compiles to SIMD code (AVX2: 2 x 8 floats per 16 lanes).
#include <algorithm>
#include <cmath>

namespace cosmik::geometry::lanes {

inline constexpr int kLanes = 16;

/// One 3-D point per lane, world frame unless stated otherwise. Unit: [m].
struct alignas(64) Vec3Lanes {
  float x[kLanes];
  float y[kLanes];
  float z[kLanes];
};

/// A point shared by all lanes. Unit: [m].
struct Vec3f {
  float x, y, z;
};

/// Oriented box shared by all lanes. `R` is row-major R_world_box (columns are the box axes in
/// world), so p_world = R p_box + center. Units: [m].
struct BoxF {
  float R[9];
  Vec3f center;
  Vec3f half_extents;
};

namespace detail {

inline float clamp01(float x) { return std::min(std::max(x, 0.0f), 1.0f); }

/// a b - c d to about one rounding (Kahan's fused form); keeps cross products of nearly
/// parallel directions accurate.
inline float diffOfProducts(float a, float b, float c, float d) {
  const float cd = c * d;
  const float err = std::fma(-c, d, cd);
  return std::fma(a, b, -cd) + err;
}

/// Squared distance between segments [a0, a0 + d1] and [b0, b0 + d2] for one lane, and the
/// closest points' parameters: a0 + s_out d1 and b0 + t_out d2 (s_out, t_out in [0, 1]).
/// Interior solution from n = d1 x d2 (accurate even when nearly parallel: the distance error stays
/// at a few float roundings of the coordinates instead of growing like eps / angle), then the
/// clamped parameters are re-projected (Ericson's clamping order). Parallel (sin^2 < 1e-12) and
/// zero-length segments take s = 0 and need no division by a vanishing quantity, so no NaN.
inline float segmentSegmentClosest(float a0x, float a0y, float a0z, float d1x, float d1y, float d1z, float b0x,
                                   float b0y, float b0z, float d2x, float d2y, float d2z, float& s_out, float& t_out) {
  const float rx = a0x - b0x;
  const float ry = a0y - b0y;
  const float rz = a0z - b0z;
  const float a = d1x * d1x + d1y * d1y + d1z * d1z;
  const float e = d2x * d2x + d2y * d2y + d2z * d2z;
  const float b = d1x * d2x + d1y * d2y + d1z * d2z;
  const float c = d1x * rx + d1y * ry + d1z * rz;
  const float f = d2x * rx + d2y * ry + d2z * rz;
  // n = d1 x d2, m = d2 x r; s_interior = (m . n) / |n|^2.
  const float nx = diffOfProducts(d1y, d2z, d1z, d2y);
  const float ny = diffOfProducts(d1z, d2x, d1x, d2z);
  const float nz = diffOfProducts(d1x, d2y, d1y, d2x);
  const float mx = d2y * rz - d2z * ry;
  const float my = d2z * rx - d2x * rz;
  const float mz = d2x * ry - d2y * rx;
  const float nn = nx * nx + ny * ny + nz * nz;
  const float mn = mx * nx + my * ny + mz * nz;
  constexpr float kTiny = 1e-30f;
  // Every quotient is computed unconditionally on a guarded denominator and only then selected,
  // so the compiler can if-convert (it may not speculate a possibly trapping division).
  const float s_skew = clamp01(mn / std::max(nn, kTiny));
  const float inv_e_raw = 1.0f / std::max(e, kTiny);
  const float inv_a_raw = 1.0f / std::max(a, kTiny);
  const bool skew = (nn > 1e-12f * a * e) & (nn > kTiny);
  float s = skew ? s_skew : 0.0f;
  const float inv_e = e > kTiny ? inv_e_raw : 0.0f;
  const float inv_a = a > kTiny ? inv_a_raw : 0.0f;
  const float t = clamp01((b * s + f) * inv_e);
  s = clamp01((b * t - c) * inv_a);
  const float dx = rx + s * d1x - t * d2x;
  const float dy = ry + s * d1y - t * d2y;
  const float dz = rz + s * d1z - t * d2z;
  s_out = s;
  t_out = t;
  return dx * dx + dy * dy + dz * dz;
}

/// Squared distance between segments [a0, a0 + d1] and [b0, b0 + d2] for one lane.
inline float segmentSegmentDistanceSq(float a0x, float a0y, float a0z, float d1x, float d1y, float d1z,
                                      float b0x, float b0y, float b0z, float d2x, float d2y, float d2z) {
  float s, t;
  return segmentSegmentClosest(a0x, a0y, a0z, d1x, d1y, d1z, b0x, b0y, b0z, d2x, d2y, d2z, s, t);
}

/// Squared distance from point c to segment [a0, a0 + d] for one lane (d may be zero).
inline float pointSegmentDistanceSq(float a0x, float a0y, float a0z, float dx, float dy, float dz, float cx,
                                    float cy, float cz) {
  const float rx = a0x - cx;
  const float ry = a0y - cy;
  const float rz = a0z - cz;
  const float dd = dx * dx + dy * dy + dz * dz;
  constexpr float kTiny = 1e-30f;
  const float inv_raw = 1.0f / std::max(dd, kTiny);
  const float inv = dd > kTiny ? inv_raw : 0.0f;
  const float t = clamp01(-(rx * dx + ry * dy + rz * dz) * inv);
  const float ex = rx + t * dx;
  const float ey = ry + t * dy;
  const float ez = rz + t * dz;
  return ex * ex + ey * ey + ez * ez;
}

}  // namespace detail
}  // namespace cosmik::geometry::lanes
