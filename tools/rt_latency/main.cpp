// cosmik-rt-latency: wake-up latency of the 1 kHz loop while the MPPI planner loads both cores,
// beside cyclictest run the same way in the same invocation. A benchmark, not a test.
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "planner/control/plan_follower.hpp"
#include "planner/model/robot_description.hpp"
#include "planner/mppi/mppi_planner.hpp"
#include "rt/periodic_loop.hpp"
#include "rt/thread_setup.hpp"
#include "tools/bench/scenario.hpp"

using namespace cosmik;

namespace {

struct Latency {
  double p50_us = 0, p99_us = 0, max_us = 0;
  std::uint64_t samples = 0;
};

/// Keeps `threads` planner threads busy on the ring scenario until `stop` (SCHED_OTHER).
class PlannerLoad {
 public:
  PlannerLoad(const model::RobotDescription& robot, int threads) {
    const bench::Scenario s = bench::loadScenario("s5_capsule_ring", robot);
    mppi::MppiConfig c;
    c.threads = threads;
    planner_ = std::make_unique<mppi::MppiPlanner>(robot, c);
    (void)planner_->setScene(s.sceneAt(0.0));
    planner_->setGoal({s.goals.front().p_world_tcp, s.goals.front().R_world_tcp});
    thread_ = std::thread([this, q0 = s.start_q_rad] {
      mppi::JointState x{0, q0, Eigen::VectorXd::Zero(q0.size())};
      while (!stop_.load(std::memory_order_relaxed)) {
        planner_->optimize(x);
        x.t_ns += 20'000'000;
        ++steps_;
      }
    });
  }
  ~PlannerLoad() {
    stop_ = true;
    thread_.join();
  }
  [[nodiscard]] long steps() const { return steps_.load(); }

 private:
  std::unique_ptr<mppi::MppiPlanner> planner_;
  std::atomic<bool> stop_{false};
  std::atomic<long> steps_{0};
  std::thread thread_;
};

/// Our loop: 1 kHz absolute sleeps, each cycle evaluating the plan follower as the torque loop does.
Latency runLoop(const model::RobotDescription& robot, int seconds, int priority, std::uint64_t& missed,
                std::vector<std::string>& warnings) {
  Latency out;
  std::thread t([&] {
    for (auto& w : rt::configureCurrentThread({"cosmik-rt-lat", priority, {}, 256 * 1024}, rt::RealtimePolicy::kIgnore))
      warnings.push_back(w);
    control::PlanFollower follower(robot.model);
    control::Plan plan;
    plan.dof = robot.model.dof();
    plan.stages = 50;
    rt::PeriodicLoopConfig cfg;
    cfg.period = std::chrono::milliseconds(1);
    cfg.max_cycles = static_cast<std::uint64_t>(seconds) * 1000;
    rt::PeriodicLoop loop(cfg);
    double sink = 0.0;
    loop.run([&](const rt::CycleInfo& info) {
      sink += follower.reference(plan, static_cast<std::int64_t>(info.index) * 1'000'000).tau_ff_Nm[0];
    });
    const rt::LatencySummary s = loop.wakeLatency().summary();
    out.p50_us = s.p50.count() / 1e3;
    out.p99_us = s.p99.count() / 1e3;
    out.max_us = s.max.count() / 1e3;
    out.samples = s.count;
    missed = loop.missedCycles();
    if (sink != sink) std::printf("non-finite torque\n");
  });
  t.join();
  return out;
}

/// cyclictest, same period, priority and duration; percentiles from its 1 µs histogram.
std::optional<Latency> runCyclictest(int seconds, int priority, const std::string& hist_path) {
  std::ostringstream cmd;
  cmd << "cyclictest -m -q -p " << priority << " -i 1000 -D " << seconds << " -h 10000 --histfile=" << hist_path
      << " > /dev/null 2>&1";
  if (std::system(cmd.str().c_str()) != 0) return std::nullopt;
  std::ifstream in(hist_path);
  std::vector<std::pair<int, std::uint64_t>> bins;
  std::string line;
  double max_us = 0;
  std::uint64_t overflows = 0;
  while (std::getline(in, line)) {
    if (line.rfind("# Max Latencies:", 0) == 0) max_us = std::stod(line.substr(16));
    if (line.rfind("# Histogram Overflows:", 0) == 0) overflows = std::stoull(line.substr(22));
    if (line.empty() || line[0] == '#') continue;
    std::istringstream ss(line);
    int us;
    std::uint64_t n;
    if (ss >> us >> n) bins.emplace_back(us, n);
  }
  std::uint64_t total = overflows;
  for (const auto& b : bins) total += b.second;
  if (total == 0) return std::nullopt;
  auto quantile = [&](double q) {
    const auto rank = static_cast<std::uint64_t>(q * static_cast<double>(total));
    std::uint64_t acc = 0;
    for (const auto& b : bins) {
      acc += b.second;
      if (acc > rank) return static_cast<double>(b.first);
    }
    return max_us;
  };
  return Latency{quantile(0.5), quantile(0.99), max_us, total};
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"cosmik-rt-latency: 1 kHz loop wake-up latency under planner load, beside cyclictest"};
  int seconds = 30, priority = 80, load_threads = 2;
  std::string json_out;
  bool no_load = false;
  app.add_option("--seconds", seconds, "Duration of each measurement")->check(CLI::Range(1, 3600))->capture_default_str();
  app.add_option("--priority", priority, "SCHED_FIFO priority of the loop and of cyclictest")->check(CLI::Range(1, 99))->capture_default_str();
  app.add_option("--load-threads", load_threads, "Planner rollout threads loading the machine")->check(CLI::Range(1, 64))->capture_default_str();
  app.add_flag("--no-load", no_load, "Measure without the planner load");
  app.add_option("--json", json_out, "Write the figures as JSON");
  CLI11_PARSE(app, argc, argv);
  try {
    for (const auto& w : rt::lockProcessMemory(rt::RealtimePolicy::kIgnore)) std::fprintf(stderr, "warning: %s\n", w.c_str());
    const model::RobotDescription robot = model::loadRobotDescription(model::defaultRobotYaml());
    std::unique_ptr<PlannerLoad> load;
    if (!no_load) load = std::make_unique<PlannerLoad>(robot, load_threads);
    std::fprintf(stderr, "measuring the cosmik loop for %d s%s...\n", seconds, no_load ? "" : " under planner load");
    std::vector<std::string> warnings;
    std::uint64_t missed = 0;
    const Latency loop = runLoop(robot, seconds, priority, missed, warnings);
    for (const auto& w : warnings) std::fprintf(stderr, "warning: %s\n", w.c_str());
    std::fprintf(stderr, "measuring cyclictest for %d s...\n", seconds);
    const std::string hist = "/tmp/cosmik-rt-latency-" + std::to_string(::getpid()) + ".hist";
    const auto ct = runCyclictest(seconds, priority, hist);
    std::remove(hist.c_str());
    const long planner_steps = load ? load->steps() : 0;
    load.reset();
    std::printf("%-12s %10s %10s %10s %8s\n", "", "p50_us", "p99_us", "max_us", "missed");
    std::printf("%-12s %10.0f %10.0f %10.0f %8llu\n", "cosmik loop", loop.p50_us, loop.p99_us, loop.max_us,
                static_cast<unsigned long long>(missed));
    if (ct) std::printf("%-12s %10.0f %10.0f %10.0f %8s\n", "cyclictest", ct->p50_us, ct->p99_us, ct->max_us, "-");
    else std::printf("cyclictest   not available (install rt-tests) or failed\n");
    std::printf("planner load: %ld planning steps over both measurements\n", planner_steps);
    nlohmann::json j = {{"loop", {{"p50_us", loop.p50_us}, {"p99_us", loop.p99_us}, {"max_us", loop.max_us}, {"missed", missed},
                                  {"samples", loop.samples}}},
                        {"seconds", seconds},
                        {"priority", priority},
                        {"planner_load", !no_load},
                        {"realtime_warnings", warnings}};
    if (ct) j["cyclictest"] = {{"p50_us", ct->p50_us}, {"p99_us", ct->p99_us}, {"max_us", ct->max_us}};
    else j["cyclictest"] = nullptr;
    if (!json_out.empty()) std::ofstream(json_out) << j.dump(2) << '\n';
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "cosmik-rt-latency: %s\n", e.what());
    return 2;
  }
}
