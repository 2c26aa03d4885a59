#pragma once
// Rollouts are processed in blocks of kLanes samples laid out structure-of-arrays: every per-
// sample quantity is a float[kLanes] so the inner loops over lanes vectorise (AVX2: 2 x 8,
// AVX-512: 1 x 16). The lane width is the geometry kernels' width.
#include "planner/geometry/lanes.hpp"

namespace cosmik::mppi {

inline constexpr int kLanes = geometry::lanes::kLanes;
using geometry::lanes::Vec3Lanes;
using geometry::lanes::Vec3f;

/// Rigid poses of kLanes samples: rotation R (row-major 3x3) and translation p, both lanes-minor.
struct alignas(64) PoseLanes {
  float R[9][kLanes];
  float p[3][kLanes];
};

/// p_out = R * p_local + t for a point fixed in the posed frame. The point is read into locals
/// first: p_out could alias it as far as the compiler knows, which keeps the loop scalar.
inline void transformPoint(const PoseLanes& X, const float p_local[3], Vec3Lanes& p_out) {
  const float px = p_local[0], py = p_local[1], pz = p_local[2];
#pragma GCC ivdep
  for (int l = 0; l < kLanes; ++l) {
    p_out.x[l] = X.R[0][l] * px + X.R[1][l] * py + X.R[2][l] * pz + X.p[0][l];
    p_out.y[l] = X.R[3][l] * px + X.R[4][l] * py + X.R[5][l] * pz + X.p[1][l];
    p_out.z[l] = X.R[6][l] * px + X.R[7][l] * py + X.R[8][l] * pz + X.p[2][l];
  }
}

}  // namespace cosmik::mppi
