// Google Benchmark of one ContactDetector::update for the Panda (mass matrix, RNEA and the
// observer step), over a cycle of random states; the second benchmark times each call and
// reports its p50 / p99 / max as counters [ns].
// Run: build-*/bin/bench_contact_detector --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <random>
#include <string>
#include <vector>

#include "daemon/torque_loop/contact_detector.hpp"
#include "planner/model/robot_description.hpp"

namespace {

using cosmik::daemon::ContactDetector;
using cosmik::daemon::ContactDetectorConfig;

constexpr int kStates = 64;

struct Inputs {
  cosmik::model::RobotDescription desc =
      cosmik::model::loadRobotDescription(std::string(COSMIK_SOURCE_DIR) + "/planner/robots/panda/panda.yaml");
  std::vector<Eigen::VectorXd> q, v, tau;
  Inputs() {
    std::mt19937 rng(5);
    std::uniform_real_distribution<double> unit(-1.0, 1.0);
    for (int k = 0; k < kStates; ++k) {
      Eigen::VectorXd qk(7), vk(7), tk(7);
      for (int j = 0; j < 7; ++j) {
        const auto& l = desc.model.joints[static_cast<std::size_t>(j)].limits;
        qk[j] = 0.5 * (l.q_min_rad + l.q_max_rad) + 0.4 * unit(rng) * (l.q_max_rad - l.q_min_rad);
        vk[j] = 0.5 * l.v_max_rad_s * unit(rng);
        tk[j] = 0.3 * l.tau_max_Nm * unit(rng);
      }
      q.push_back(qk);
      v.push_back(vk);
      tau.push_back(tk);
    }
  }
};

const Inputs& inputs() {
  static const Inputs in;
  return in;
}

void BM_ContactDetectorUpdate(benchmark::State& state) {
  const Inputs& in = inputs();
  ContactDetector detector(in.desc.model, ContactDetectorConfig{});
  detector.reset(in.q[0], in.v[0]);
  int k = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(detector.update(in.q[k], in.v[k], in.tau[k], 0.001));
    benchmark::DoNotOptimize(detector.externalTorque().data());
    k = (k + 1) % kStates;
  }
}
BENCHMARK(BM_ContactDetectorUpdate);

void BM_ContactDetectorUpdatePercentiles(benchmark::State& state) {
  const Inputs& in = inputs();
  ContactDetector detector(in.desc.model, ContactDetectorConfig{});
  detector.reset(in.q[0], in.v[0]);
  std::vector<double> ns;
  ns.reserve(1 << 20);
  int k = 0;
  for (auto _ : state) {
    const auto t0 = std::chrono::steady_clock::now();
    benchmark::DoNotOptimize(detector.update(in.q[k], in.v[k], in.tau[k], 0.001));
    const auto t1 = std::chrono::steady_clock::now();
    if (ns.size() < ns.capacity()) ns.push_back(std::chrono::duration<double, std::nano>(t1 - t0).count());
    k = (k + 1) % kStates;
  }
  std::sort(ns.begin(), ns.end());
  const auto at = [&](double p) { return ns.empty() ? 0.0 : ns[static_cast<std::size_t>(p * static_cast<double>(ns.size() - 1))]; };
  state.counters["p50_ns"] = at(0.50);
  state.counters["p99_ns"] = at(0.99);
  state.counters["max_ns"] = at(1.0);
}
BENCHMARK(BM_ContactDetectorUpdatePercentiles);

}  // namespace

BENCHMARK_MAIN();
