#include "tools/bench/sweep.hpp"

#include <sched.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "tools/bench/planner_timing.hpp"

namespace cosmik::bench {
namespace {

double loadAverage1() {
  double l[1];
  return ::getloadavg(l, 1) == 1 ? l[0] : -1.0;
}

nlohmann::json percentilesJson(const Percentiles& q) {
  return {{"plan_ms_mean", q.mean}, {"plan_ms_p50", q.p50}, {"plan_ms_p90", q.p90}, {"plan_ms_p99", q.p99},
          {"plan_ms_max", q.max}};
}

}  // namespace

MachineInfo machineInfo() {
  MachineInfo m;
  m.cores = std::thread::hardware_concurrency();
  cpu_set_t set;
  CPU_ZERO(&set);
  if (::sched_getaffinity(0, sizeof set, &set) == 0) m.cores_available = CPU_COUNT(&set);
  std::ifstream cpuinfo("/proc/cpuinfo");
  for (std::string line; std::getline(cpuinfo, line);) {
    if (line.rfind("model name", 0) != 0) continue;
    const auto value = line.find_first_not_of(" \t", line.find(':') + 1);
    if (value != std::string::npos) m.cpu_model = line.substr(value);
    break;
  }
  m.loadavg_start = loadAverage1();
  return m;
}

std::vector<int> sweepThreadCounts(std::vector<int> threads) {
  for (const int n : threads)
    if (n < 1) throw std::invalid_argument("--sweep-threads: counts must be at least 1, got " + std::to_string(n));
  threads.push_back(1);
  std::sort(threads.begin(), threads.end());
  threads.erase(std::unique(threads.begin(), threads.end()), threads.end());
  return threads;
}

SweepResult runSweep(const SweepGrid& grid, const model::RobotDescription& robot,
                     const std::function<mppi::MppiConfig(const Scenario&)>& base_config, std::FILE* progress) {
  if (grid.scenarios.empty() || grid.samples.empty() || grid.horizons.empty())
    throw std::invalid_argument("--sweep: empty grid (scenarios, samples and horizons need one value each at least)");
  const auto start = std::chrono::steady_clock::now();
  SweepResult r;
  r.grid = grid;
  r.grid.threads = sweepThreadCounts(grid.threads);
  r.machine = machineInfo();
  // Load and validate everything before the first timing, so a typo fails at once.
  std::vector<Scenario> scenarios;
  for (const auto& name : grid.scenarios) scenarios.push_back(loadScenario(name, robot, grid.workspace));
  const std::size_t total = scenarios.size() * grid.samples.size() * grid.horizons.size();
  std::size_t done = 0;
  for (const Scenario& s : scenarios) {
    SweepScenario info{s.name, 0, base_config(s)};
    r.method = mppi::toString(info.config.scoring);
    for (const int k : grid.samples) {
      for (const int t : grid.horizons) {
        mppi::MppiConfig cfg = info.config;
        cfg.samples = k;
        cfg.horizon = t;
        const auto t0 = std::chrono::steady_clock::now();
        const PlannerTiming timing = timePlannerSteps(s, robot, cfg, r.grid.threads, grid.steps, grid.warmup);
        const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        info.pairs = timing.pairs;
        const double base_p50 = timing.step_ms.front().p50;  // threads[0] == 1
        std::ostringstream line;
        char buf[160];
        std::snprintf(buf, sizeof buf, "[%*zu/%zu] %s (%d pairs) K=%d T=%d:", static_cast<int>(std::to_string(total).size()),
                      ++done, total, s.name.c_str(), timing.pairs, k, t);
        line << buf;
        for (std::size_t i = 0; i < timing.threads.size(); ++i) {
          SweepPoint p;
          p.scenario = s.name;
          p.pairs = timing.pairs;
          p.samples = k;
          p.rollouts = timing.rollouts;
          p.horizon = t;
          p.threads = timing.threads[i];
          p.step_ms = timing.step_ms[i];
          if (p.threads > 1) p.speedup_p50 = base_p50 / p.step_ms.p50;
          std::snprintf(buf, sizeof buf, "%s threads %d p50 %.2f p99 %.2f ms", i == 0 ? "" : " |", p.threads,
                        p.step_ms.p50, p.step_ms.p99);
          line << buf;
          if (p.threads > 1) {
            std::snprintf(buf, sizeof buf, " (%.2fx)", p.speedup_p50);
            line << buf;
          }
          r.points.push_back(p);
        }
        std::snprintf(buf, sizeof buf, "  [%.1f s]", wall);
        line << buf;
        if (progress != nullptr) {
          std::fprintf(progress, "%s\n", line.str().c_str());
          std::fflush(progress);
        }
      }
    }
    r.scenarios.push_back(std::move(info));
  }
  r.machine.loadavg_end = loadAverage1();
  r.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return r;
}

std::string formatSweepTable(const SweepResult& r) {
  std::ostringstream os;
  char line[256];
  std::snprintf(line, sizeof line, "%-22s %6s %6s %4s %8s %9s %9s %8s\n", "scenario", "pairs", "K", "T", "threads",
                "p50_ms", "p99_ms", "speedup");
  os << line;
  for (const SweepPoint& p : r.points) {
    std::snprintf(line, sizeof line, "%-22s %6d %6d %4d %8d %9.2f %9.2f", p.scenario.c_str(), p.pairs, p.samples,
                  p.horizon, p.threads, p.step_ms.p50, p.step_ms.p99);
    os << line;
    if (std::isfinite(p.speedup_p50)) {
      std::snprintf(line, sizeof line, " %7.2fx", p.speedup_p50);
      os << line;
    }
    os << '\n';
  }
  std::snprintf(line, sizeof line,
                "method %s; %d timed steps per configuration after %d discarded; %u cores (%d available), "
                "1-min load %.2f -> %.2f; %.1f s\n",
                r.method.c_str(), r.grid.steps, r.grid.warmup, r.machine.cores, r.machine.cores_available,
                r.machine.loadavg_start, r.machine.loadavg_end, r.wall_s);
  os << line;
  os << "p50/p99: planner wall time per step [ms]; speedup: p50 at 1 thread / p50 at N threads for the same\n"
        "scenario, K and T, steps alternating between the two planners in the same run\n";
  return os.str();
}

nlohmann::json toJson(const SweepResult& r) {
  nlohmann::json scenarios = nlohmann::json::array();
  for (const auto& s : r.scenarios) scenarios.push_back({{"name", s.name}, {"pairs", s.pairs}, {"config", toJson(s.config)}});
  nlohmann::json configurations = nlohmann::json::array(), speedups = nlohmann::json::array();
  for (const SweepPoint& p : r.points) {
    nlohmann::json c = {{"scenario", p.scenario}, {"pairs", p.pairs},     {"samples", p.samples},
                        {"rollouts", p.rollouts}, {"horizon", p.horizon}, {"threads", p.threads},
                        {"steps", r.grid.steps}};
    c.update(percentilesJson(p.step_ms));
    configurations.push_back(c);
    if (std::isfinite(p.speedup_p50))
      speedups.push_back({{"scenario", p.scenario},
                          {"pairs", p.pairs},
                          {"samples", p.samples},
                          {"horizon", p.horizon},
                          {"threads", p.threads},
                          {"speedup_p50", p.speedup_p50}});
  }
  return {{"kind", "cosmik-bench sweep"},
          {"method", r.method},
          {"steps", r.grid.steps},
          {"warmup", r.grid.warmup},
          {"machine",
           {{"cores", r.machine.cores},
            {"cores_available", r.machine.cores_available},
            {"cpu_model", r.machine.cpu_model},
            {"loadavg_1min_start", r.machine.loadavg_start},
            {"loadavg_1min_end", r.machine.loadavg_end}}},
          {"grid",
           {{"scenarios", r.grid.scenarios},
            {"samples", r.grid.samples},
            {"horizons", r.grid.horizons},
            {"threads", r.grid.threads}}},
          {"scenarios", scenarios},
          {"configurations", configurations},
          {"speedups", speedups},
          {"wall_s", r.wall_s}};
}

}  // namespace cosmik::bench
