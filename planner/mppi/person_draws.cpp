#include "planner/mppi/person_draws.hpp"

#include <algorithm>

namespace cosmik::mppi {

std::uint64_t personDrawKey(std::uint64_t noise_key, int draw) {
  return mix64(noise_key ^ 0xD1B54A32D192ED03ull) * 64u + static_cast<std::uint64_t>(draw);
}

void drawPeople(const Scene& mean, double clip_sigmas, std::uint64_t key, GaussianLanes& rng, Scene& out) {
  out = mean;
  rng.seed(key);
  alignas(64) float normal[2 * kLanes];
  int used = 2 * kLanes;
  const auto next = [&] {
    if (used == 2 * kLanes) {
      rng.next2(normal, normal + kLanes);
      used = 0;
    }
    return static_cast<double>(normal[used++]);
  };
  // A standard-normal 3-vector, its length clipped to clip_sigmas.
  const auto shift = [&] {
    Eigen::Vector3d s;
    for (int i = 0; i < 3; ++i) s[i] = next();
    const double length = s.norm();
    return length > clip_sigmas ? Eigen::Vector3d(s * (clip_sigmas / length)) : s;
  };
  const int n = static_cast<int>(mean.capsules.size());
  const int first = std::clamp(mean.first_person_capsule, 0, n);
  const int people = std::min(static_cast<int>(mean.person_std_m.size()), n - first);
  for (int i = 0; i < people; ++i) {
    // Every capsule takes its draws whatever its std-dev: capsule i's draw depends on the key alone.
    const double std_m = mean.person_std_m[static_cast<std::size_t>(i)];
    geometry::Capsule& c = out.capsules[static_cast<std::size_t>(first + i)];
    const bool sphere = c.p0 == c.p1;
    const Eigen::Vector3d s0 = shift();
    const Eigen::Vector3d s1 = shift();
    c.p0 += std_m * s0;
    c.p1 += std_m * (sphere ? s0 : s1);
  }
}

}  // namespace cosmik::mppi
