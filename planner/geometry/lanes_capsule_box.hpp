#pragma once
// Batched capsule-box depth (float, 16 lanes).
#include <limits>

#include "planner/geometry/lane_types.hpp"

namespace cosmik::geometry::lanes {

namespace detail {

/// Axis j of f(t) = sum_j max(|p_j(t)| - h_j, 0)^2 along p(t) = a + t d: inside the slab
/// |p_j| <= h_j for t in [lo, hi], and its term of F = f' / 2 is w (t - clamp(t, lo, hi)),
/// w = d_j^2. In t rather than in p_j, so that a term is exactly 0 inside its slab and otherwise
/// carries only its own relative rounding: F is then a consistent piecewise-linear function (kinks
/// at the rounded lo, hi), whose root stays accurate where F's slope is small.
struct Slab {
  float lo, hi, w;
};

/// For |d| <= 1e-30 the bounds are some finite values and w (<= 1e-60) is 0: no term, as for an
/// axis along which p_j does not move. The quotients use a guarded denominator.
[[gnu::always_inline]] inline Slab slabOf(float a, float d, float h) {
  const float inv = 1.0f / (std::abs(d) > 1e-30f ? d : 1.0f);
  const float t0 = (-h - a) * inv;
  const float t1 = (h - a) * inv;
  return {std::min(t0, t1), std::max(t0, t1), d * d};
}

[[gnu::always_inline]] inline float slabSlope(const Slab& s, float t) {
  return s.w * (t - std::min(std::max(t, s.lo), s.hi));
}

/// Bracket [t_lo, t_hi] of the root of the monotone F, with F there.
struct RootBracket {
  float t_lo, F_lo, t_hi, F_hi;
};

/// Narrows `b` with t = a bound of the slab of axis j, where axis j's term is 0: F(t) is the sum
/// of the other two axes' terms (u, v). A bound before 0 or after 1 changes nothing (t_lo >= 0,
/// t_hi <= 1, F monotone) unless t* is that end anyway.
[[gnu::always_inline]] inline void bracketAt(RootBracket& b, float t, const Slab& u, const Slab& v) {
  constexpr float kInf = std::numeric_limits<float>::infinity();
  const float F = slabSlope(u, t) + slabSlope(v, t);
  // Plain selects into min / max (F is monotone: the largest t with F <= 0 has the largest such
  // F). Written out, not through a shared bool, or GCC fuses them into long mask chains.
  const float t_lo = F <= 0.0f ? t : 0.0f;
  const float F_lo = F <= 0.0f ? F : -kInf;
  const float t_hi = F <= 0.0f ? 1.0f : t;
  const float F_hi = F <= 0.0f ? kInf : F;
  b.t_lo = std::max(b.t_lo, t_lo);
  b.F_lo = std::max(b.F_lo, F_lo);
  b.t_hi = std::min(b.t_hi, t_hi);
  b.F_hi = std::min(b.F_hi, F_hi);
}

/// Distance from the segment p(t) = a + t d, t in [0, 1], to the box |p_j| <= h_j (box frame);
/// 0 if they meet. f(t) = sum_j max(|p_j| - h_j, 0)^2 is convex and C^1; F = f' / 2 is monotone
/// and piecewise linear, with kinks only at the 6 slab bounds. F at t = 0, t = 1 and at the bounds
/// gives t_lo (the largest with F <= 0) and t_hi (the smallest with F > 0); no kink lies between
/// them, so F is linear there and its root t* is the interpolant. Result sqrt(f(t*)), exact up to
/// float rounding.
[[gnu::always_inline]] inline float segmentBoxDistance(float ax, float ay, float az, float dx, float dy, float dz,
                                                       float hx, float hy, float hz) {
  const Slab sx = slabOf(ax, dx, hx), sy = slabOf(ay, dy, hy), sz = slabOf(az, dz, hz);
  const float f0 = slabSlope(sx, 0.0f) + slabSlope(sy, 0.0f) + slabSlope(sz, 0.0f);
  const float f1 = slabSlope(sx, 1.0f) + slabSlope(sy, 1.0f) + slabSlope(sz, 1.0f);
  RootBracket br{0.0f, std::min(f0, 0.0f), 1.0f, std::max(f1, 0.0f)};  // F_lo = 0 if F(0) >= 0: t* = 0
  bracketAt(br, sx.lo, sy, sz);
  bracketAt(br, sx.hi, sy, sz);
  bracketAt(br, sy.lo, sx, sz);
  bracketAt(br, sy.hi, sx, sz);
  bracketAt(br, sz.lo, sx, sy);
  bracketAt(br, sz.hi, sx, sy);
  // F_hi > 0 >= F_lo unless F(1) <= 0 (then t* = 1), so the fraction is in [0, 1]. The clamp only
  // catches rounding.
  const float den = br.F_hi - br.F_lo;
  const float frac = -br.F_lo / (den > 0.0f ? den : 1.0f);
  const float t = f1 <= 0.0f ? 1.0f : clamp01(br.t_lo + frac * (br.t_hi - br.t_lo));
  // f itself in p: it also holds the constant terms of axes with d_j = 0.
  const float ex = std::max(std::abs(ax + t * dx) - hx, 0.0f);
  const float ey = std::max(std::abs(ay + t * dy) - hy, 0.0f);
  const float ez = std::max(std::abs(az + t * dz) - hz, 0.0f);
  return std::sqrt(ex * ex + ey * ey + ez * ez);
}

/// max of the crossings of the pairs (u_i, v_k) and (u_k, v_i) of lines u(t) = u0 + |d| t,
/// v(t) = v0 - |d| t; -inf for two flat lines (den <= 1e-30), which u_i(0) and v_k(1) cover.
[[gnu::always_inline]] inline float lineCrossings(float ui, float vi, float di, float uk, float vk, float dk) {
  constexpr float kTiny = 1e-30f;
  const float den = di + dk;
  const float inv = 1.0f / std::max(den, kTiny);
  const float c = std::max((dk * ui + di * vk) * inv, (di * uk + dk * vi) * inv);
  return den > kTiny ? c : -std::numeric_limits<float>::infinity();
}

/// min over t in [0, 1] of g(t) = max_j (|p_j(t)| - h_j), p(t) = a + t d (box frame): the box SDF
/// along the segment wherever it is <= 0, and <= 0 iff the segment meets the box. g is the max of
/// the rising lines u_j = s_j p_j - h_j and the falling lines v_j = -s_j p_j - h_j (s_j = sign d_j),
/// so its minimum is a 2-variable LP, equal to the largest of its 2-constraint sub-problems:
/// u_i(0), v_k(1) and, for each pair, the crossing value of u_i and v_k,
/// (|d_k| u_i(0) + |d_i| v_k(0)) / (|d_i| + |d_k|) (-h_i for i = k). A weighted mean of two values,
/// so it stays accurate for nearly parallel lines.
[[gnu::always_inline]] inline float segmentBoxInsideMin(float ax, float ay, float az, float dx, float dy, float dz,
                                                        float hx, float hy, float hz) {
  const float sax = dx < 0.0f ? -ax : ax, say = dy < 0.0f ? -ay : ay, saz = dz < 0.0f ? -az : az;
  const float adx = std::abs(dx), ady = std::abs(dy), adz = std::abs(dz);
  const float ux = sax - hx, uy = say - hy, uz = saz - hz;     // u_j(0)
  const float vx = -sax - hx, vy = -say - hy, vz = -saz - hz;  // v_j(0)
  float g = std::max(std::max(ux, uy), uz);
  g = std::max(g, std::max(std::max(vx - adx, vy - ady), vz - adz));  // v_j(1)
  g = std::max(g, std::max(std::max(-hx, -hy), -hz));
  g = std::max(g, lineCrossings(ux, vx, adx, uy, vy, ady));
  g = std::max(g, lineCrossings(ux, vx, adx, uz, vz, adz));
  g = std::max(g, lineCrossings(uy, vy, ady, uz, vz, adz));
  return g;
}

}  // namespace detail

/// depth[i] = ra - min over the segment of the box SDF: the paper's d_sgn, as in
/// geometry::capsuleBox(). Exact up to float rounding at a fixed cost: no iteration, no branch per
/// lane. In the box frame, the minimum of g = max_j (|p_j| - h_j) along the segment is a 1-D LP
/// solved in closed form (detail::segmentBoxInsideMin()); it is <= 0 iff the segment meets the box,
/// and is then the result. Otherwise the result is the distance, from the root of the piecewise-
/// linear derivative of the squared distance, bracketed between two of its 6 kinks
/// (detail::segmentBoxDistance()). Always inlined, so that each instruction-set clone of the
/// rollouts (planner/mppi/kernel_targets.hpp) gets it at its own width. Unit: [m].
[[gnu::always_inline]] inline void capsuleBoxDepth(const Vec3Lanes& a0, const Vec3Lanes& a1, float ra, const BoxF& box,
                                                   float* depth) {
  const float* R = box.R;
  const float hx = box.half_extents.x;
  const float hy = box.half_extents.y;
  const float hz = box.half_extents.z;
#pragma GCC ivdep
  for (int i = 0; i < kLanes; ++i) {
    // Segment in the box frame: p_box = R^T (p_world - center).
    const float px = a0.x[i] - box.center.x;
    const float py = a0.y[i] - box.center.y;
    const float pz = a0.z[i] - box.center.z;
    const float qx = a1.x[i] - box.center.x;
    const float qy = a1.y[i] - box.center.y;
    const float qz = a1.z[i] - box.center.z;
    const float ax = R[0] * px + R[3] * py + R[6] * pz;
    const float ay = R[1] * px + R[4] * py + R[7] * pz;
    const float az = R[2] * px + R[5] * py + R[8] * pz;
    const float dx = R[0] * qx + R[3] * qy + R[6] * qz - ax;
    const float dy = R[1] * qx + R[4] * qy + R[7] * qz - ay;
    const float dz = R[2] * qx + R[5] * qy + R[8] * qz - az;
    const float g = detail::segmentBoxInsideMin(ax, ay, az, dx, dy, dz, hx, hy, hz);
    const float sd_out = detail::segmentBoxDistance(ax, ay, az, dx, dy, dz, hx, hy, hz);
    depth[i] = ra - (g <= 0.0f ? g : sd_out);
  }
}

}  // namespace cosmik::geometry::lanes
