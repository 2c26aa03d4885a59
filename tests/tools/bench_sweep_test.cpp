// cosmik-bench as a process: a tiny --sweep writes every configuration, its speed-up and the
// machine to sweep.json and plots a PNG; --planner-only (same timing code) keeps its JSON;
// options that contradict the sweep are refused. Nothing here judges the times themselves.

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "tests/tools/bench_process.hpp"

namespace cosmik::bench {
namespace {

namespace fs = std::filesystem;

using BenchSweep = BenchProcess;

void expectTimes(const nlohmann::json& c) {
  for (const char* key : {"plan_ms_mean", "plan_ms_p50", "plan_ms_p90", "plan_ms_p99", "plan_ms_max"}) {
    ASSERT_TRUE(c.contains(key)) << key << " in " << c.dump();
    EXPECT_TRUE(std::isfinite(c[key].get<double>()) && c[key].get<double>() > 0.0) << key << " in " << c.dump();
  }
  EXPECT_LE(c["plan_ms_p50"].get<double>(), c["plan_ms_p99"].get<double>());
}

TEST_F(BenchSweep, TinyGridWritesEveryConfigurationAndAPlot) {
  const fs::path out = dir_ / "out";
  ASSERT_EQ(bench({"--sweep", "--scenario", "s2_capsule", "--sweep-samples", "256,512", "--sweep-horizons", "25",
                   "--steps", "3", "--warmup", "1", "--sweep-out", out.string(), "--json", (dir_ / "copy.json").string()}),
            0)
      << log_;
  // A progress line per (scenario, K, T) and the table with its speed-up column.
  EXPECT_NE(log_.find("[1/2] s2_capsule"), std::string::npos) << log_;
  EXPECT_NE(log_.find("[2/2] s2_capsule"), std::string::npos) << log_;
  EXPECT_NE(log_.find("speedup"), std::string::npos) << log_;

  const nlohmann::json j = load(out / "sweep.json");
  EXPECT_EQ(j, load(dir_ / "copy.json"));
  EXPECT_EQ(j["kind"], "cosmik-bench sweep");
  EXPECT_EQ(j["method"], "cosmik");
  EXPECT_EQ(j["steps"], 3);
  EXPECT_EQ(j["warmup"], 1);
  EXPECT_GE(j["machine"]["cores"].get<int>(), 1);
  EXPECT_GE(j["machine"]["cores_available"].get<int>(), 1);
  EXPECT_EQ(j["grid"]["threads"], nlohmann::json({1, 2}));

  // One scenario x K {256, 512} x T {25} x threads {1, 2}, scenario-major, then K, T, threads.
  const auto& configs = j["configurations"];
  ASSERT_EQ(configs.size(), 4u) << configs.dump(1);
  ASSERT_EQ(j["scenarios"].size(), 1u);
  const int pairs = j["scenarios"][0]["pairs"];
  EXPECT_GT(pairs, 1);  // robot-scene and self pairs
  const int expected[4][2] = {{256, 1}, {256, 2}, {512, 1}, {512, 2}};
  for (std::size_t i = 0; i < 4; ++i) {
    SCOPED_TRACE(i);
    const auto& c = configs[i];
    EXPECT_EQ(c["scenario"], "s2_capsule");
    EXPECT_EQ(c["pairs"], pairs);
    EXPECT_EQ(c["samples"], expected[i][0]);
    EXPECT_EQ(c["rollouts"], expected[i][0]);  // whole blocks of 16 already
    EXPECT_EQ(c["horizon"], 25);
    EXPECT_EQ(c["threads"], expected[i][1]);
    EXPECT_EQ(c["steps"], 3);
    expectTimes(c);
  }
  const auto& speedups = j["speedups"];
  ASSERT_EQ(speedups.size(), 2u) << speedups.dump(1);
  for (std::size_t i = 0; i < 2; ++i) {
    const auto& s = speedups[i];
    EXPECT_EQ(s["samples"], expected[2 * i][0]);
    EXPECT_EQ(s["pairs"], pairs);
    EXPECT_EQ(s["threads"], 2);
    const double ratio = configs[2 * i]["plan_ms_p50"].get<double>() / configs[2 * i + 1]["plan_ms_p50"].get<double>();
    EXPECT_NEAR(s["speedup_p50"].get<double>(), ratio, 1e-9 * ratio);
  }

  EXPECT_TRUE(fs::exists(out / "sweep.txt"));
  ASSERT_TRUE(fs::exists(out / "sweep.png"));
  EXPECT_GT(fs::file_size(out / "sweep.png"), 1000u);
  std::ifstream png(out / "sweep.png", std::ios::binary);
  char magic[8] = {};
  png.read(magic, sizeof magic);
  EXPECT_EQ(std::string(magic + 1, 3), "PNG");
}

TEST_F(BenchSweep, PlannerOnlyStillTimesBothThreadCounts) {
  const fs::path json = dir_ / "planner_only.json";
  ASSERT_EQ(bench({"--planner-only", "--scenario", "s2_capsule", "--samples", "256", "--horizon", "25", "--threads", "2",
                   "--steps", "3", "--warmup", "1", "--json", json.string()}),
            0)
      << log_;
  const nlohmann::json j = load(json);
  ASSERT_EQ(j.size(), 1u);
  EXPECT_GT(j[0]["pairs"].get<int>(), 1);
  EXPECT_EQ(j[0]["steps"], 3);
  ASSERT_EQ(j[0]["by_threads"].size(), 2u);
  EXPECT_EQ(j[0]["by_threads"][0]["threads"], 2);
  EXPECT_EQ(j[0]["by_threads"][1]["threads"], 1);
  expectTimes(j[0]["by_threads"][0]);
  expectTimes(j[0]["by_threads"][1]);
  EXPECT_TRUE(j[0].contains("speedup_p50"));
}

TEST_F(BenchSweep, RefusesContradictoryOptions) {
  EXPECT_NE(bench({"--sweep", "--samples", "1000"}), 0);
  EXPECT_NE(log_.find("--samples excludes --sweep"), std::string::npos) << log_;
  EXPECT_NE(bench({"--sweep", "--planner-only"}), 0);
  EXPECT_NE(bench({"--sweep-samples", "256"}), 0);
  EXPECT_NE(log_.find("requires --sweep"), std::string::npos) << log_;
  EXPECT_NE(bench({"--sweep", "--method", "both"}), 0);
  EXPECT_NE(log_.find("one --method at a time"), std::string::npos) << log_;
  EXPECT_NE(bench({"--sweep", "--sweep-horizons", "0"}), 0);
}

}  // namespace
}  // namespace cosmik::bench
