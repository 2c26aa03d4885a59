#pragma once
// One draw of the people's poses from their estimator's uncertainty (Scene::person_std_m): each
// person capsule's endpoints shifted by an isotropic Gaussian vector of the reported std-dev per
// axis, the shift's length clipped to clip_sigmas std-devs; a sphere (both endpoints one point,
// one keypoint) moves as a whole. Radii, objects and the fitted motion stay as they are. A draw
// is a pure function of its key, so a seed gives the same draws whatever the thread count.
#include <cstdint>

#include "planner/mppi/gaussian_lanes.hpp"
#include "planner/mppi/scene.hpp"

namespace cosmik::mppi {

/// The key of draw `draw` in the step whose rollout noise is keyed by `noise_key`: its stream
/// is apart from every block's.
[[nodiscard]] std::uint64_t personDrawKey(std::uint64_t noise_key, int draw);

/// `out` = `mean` with its people drawn as above. `out`'s vectors are assigned, so once they
/// hold the scene's sizes nothing is allocated. `rng` is scratch.
void drawPeople(const Scene& mean, double clip_sigmas, std::uint64_t key, GaussianLanes& rng, Scene& out);

}  // namespace cosmik::mppi
