// Google Benchmark of the lane kernels: time per call (16 lanes) and per pair-lane.
// Run: build-*/bin/bench_geometry --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <cmath>
#include <random>
#include <vector>

#include "planner/geometry/lanes.hpp"

namespace gl = cosmik::geometry::lanes;

namespace {

constexpr int kBatches = 64;  // distinct inputs cycled through, so the branch-free code sees variety

struct Inputs {
  std::vector<gl::Vec3Lanes> a0, a1, b0, b1;
  Inputs() : a0(kBatches), a1(kBatches), b0(kBatches), b1(kBatches) {
    std::mt19937 rng(7);
    std::uniform_real_distribution<float> u(-0.6f, 0.6f);
    for (auto* v : {&a0, &a1, &b0, &b1}) {
      for (auto& lanes : *v) {
        for (int i = 0; i < gl::kLanes; ++i) lanes.x[i] = u(rng), lanes.y[i] = u(rng), lanes.z[i] = u(rng);
      }
    }
  }
};

const Inputs& inputs() {
  static const Inputs in;
  return in;
}

void setCounters(benchmark::State& state) {
  // Time per pair-lane (printed with an SI prefix, e.g. "2.6ns").
  state.counters["per_lane"] =
      benchmark::Counter(gl::kLanes, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}

void BM_CapsuleCapsuleBothMoving(benchmark::State& state) {
  const Inputs& in = inputs();
  alignas(64) float depth[gl::kLanes];
  int k = 0;
  for (auto _ : state) {
    gl::capsuleCapsuleDepth(in.a0[k], in.a1[k], 0.05f, in.b0[k], in.b1[k], 0.06f, depth);
    benchmark::DoNotOptimize(depth);
    k = (k + 1) % kBatches;
  }
  setCounters(state);
}

void BM_CapsuleCapsuleObstacle(benchmark::State& state) {
  const Inputs& in = inputs();
  alignas(64) float depth[gl::kLanes];
  int k = 0;
  for (auto _ : state) {
    gl::capsuleCapsuleDepth(in.a0[k], in.a1[k], 0.05f, gl::Vec3f{0.1f, 0.2f, 0.3f}, gl::Vec3f{0.1f, 0.2f, 0.9f},
                            0.1f, depth);
    benchmark::DoNotOptimize(depth);
    k = (k + 1) % kBatches;
  }
  setCounters(state);
}

void BM_CapsuleSphere(benchmark::State& state) {
  const Inputs& in = inputs();
  alignas(64) float depth[gl::kLanes];
  int k = 0;
  for (auto _ : state) {
    gl::capsuleSphereDepth(in.a0[k], in.a1[k], 0.05f, gl::Vec3f{0.1f, 0.2f, 0.3f}, 0.15f, depth);
    benchmark::DoNotOptimize(depth);
    k = (k + 1) % kBatches;
  }
  setCounters(state);
}

const gl::BoxF& benchBox() {
  static const gl::BoxF box = [] {
    const float c = 0.8660254f, s = 0.5f;  // 30 deg about z
    return gl::BoxF{{c, -s, 0, s, c, 0, 0, 0, 1}, {0.1f, 0.0f, 0.2f}, {0.3f, 0.1f, 0.5f}};
  }();
  return box;
}

// Link-sized segments (0.05 .. 0.4 m) around the box, most of them clear of it: the planner's
// usual case: about 1 lane in 13 has its axis in the box, 1 in 7 overlaps it (counters axis_in,
// overlap).
struct BoxInputs {
  std::vector<gl::Vec3Lanes> a0, a1;
  BoxInputs() : a0(kBatches), a1(kBatches) {
    std::mt19937 rng(11);
    std::uniform_real_distribution<float> u(-1.0f, 1.0f);
    std::uniform_real_distribution<float> len(0.05f, 0.4f);
    for (int k = 0; k < kBatches; ++k) {
      for (int i = 0; i < gl::kLanes; ++i) {
        float dx, dy, dz, n;
        do {
          dx = u(rng), dy = u(rng), dz = u(rng);
          n = std::sqrt(dx * dx + dy * dy + dz * dz);
        } while (n < 0.1f || n > 1.0f);
        const float l = len(rng) / n;
        a0[k].x[i] = 0.1f + 0.8f * u(rng), a0[k].y[i] = 0.5f * u(rng), a0[k].z[i] = 0.2f + 0.9f * u(rng);
        a1[k].x[i] = a0[k].x[i] + l * dx, a1[k].y[i] = a0[k].y[i] + l * dy, a1[k].z[i] = a0[k].z[i] + l * dz;
      }
    }
  }
};

const BoxInputs& boxInputs() {
  static const BoxInputs in;
  return in;
}

constexpr float kBoxRadius = 0.05f;

// Fractions of lanes whose axis meets the box (depth >= r) and whose capsule does (depth > 0).
template <class Kernel>
void setBoxCounters(benchmark::State& state, const std::vector<gl::Vec3Lanes>& a0,
                    const std::vector<gl::Vec3Lanes>& a1, Kernel kernel) {
  setCounters(state);
  int axis_in = 0, overlap = 0;
  for (int k = 0; k < kBatches; ++k) {
    alignas(64) float depth[gl::kLanes];
    kernel(a0[k], a1[k], kBoxRadius, benchBox(), depth);
    for (float d : depth) axis_in += d >= kBoxRadius, overlap += d > 0.0f;
  }
  state.counters["axis_in"] = static_cast<double>(axis_in) / (kBatches * gl::kLanes);
  state.counters["overlap"] = static_cast<double>(overlap) / (kBatches * gl::kLanes);
}

template <class Kernel>
void runCapsuleBox(benchmark::State& state, const std::vector<gl::Vec3Lanes>& a0, const std::vector<gl::Vec3Lanes>& a1,
                   Kernel kernel) {
  const gl::BoxF& box = benchBox();
  alignas(64) float depth[gl::kLanes];
  int k = 0;
  for (auto _ : state) {
    kernel(a0[k], a1[k], kBoxRadius, box, depth);
    benchmark::DoNotOptimize(depth);
    k = (k + 1) % kBatches;
  }
  setBoxCounters(state, a0, a1, kernel);
}

// A lambda rather than a function pointer, so the compiler may inline the kernel into its loop.
constexpr auto kExact = [](const gl::Vec3Lanes& a0, const gl::Vec3Lanes& a1, float r, const gl::BoxF& b, float* d) {
  gl::capsuleBoxDepth(a0, a1, r, b, d);
};

// Mostly clear of the box.
void BM_CapsuleBox(benchmark::State& state) {
  runCapsuleBox(state, boxInputs().a0, boxInputs().a1, kExact);
}
// The generic inputs: long segments in a 1.2 m cube, about half of them through the box.
void BM_CapsuleBoxCrowded(benchmark::State& state) {
  runCapsuleBox(state, inputs().a0, inputs().a1, kExact);
}

}  // namespace

BENCHMARK(BM_CapsuleCapsuleBothMoving);
BENCHMARK(BM_CapsuleCapsuleObstacle);
BENCHMARK(BM_CapsuleSphere);
BENCHMARK(BM_CapsuleBox);
BENCHMARK(BM_CapsuleBoxCrowded);
BENCHMARK_MAIN();
