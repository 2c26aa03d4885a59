// cosmik-bench --report DIR as a process: Table I in the paper's layout with the paper's numbers
// beside ours (markdown and LaTeX), the run records, and the figures drawn from the trials.

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "tests/tools/bench_process.hpp"

namespace cosmik::bench {
namespace {

namespace fs = std::filesystem;

std::string slurp(const fs::path& p) {
  std::ifstream f(p);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

using BenchReport = BenchProcess;

TEST_F(BenchReport, WritesThePapersTableBesideOursAndTheFigures) {
  const fs::path out = dir_ / "report";
  ASSERT_EQ(bench({"--scenario", "s1_free", "--scenario", "s2_capsule", "--method", "cosmik", "--trials", "1",
                   "--latency-ms", "10", "--quiet", "--report", out.string()}),
            0)
      << log_;

  // Our s2 clearance as runs.json records it, then as the table prints it, beside the paper's.
  const nlohmann::json runs = load(out / "runs.json");
  ASSERT_EQ(runs.size(), 2u);
  EXPECT_EQ(runs[1]["scenario"], "s2_capsule");
  char cell[64];
  std::snprintf(cell, sizeof cell, "%.2f (10.65)", runs[1]["aggregate"]["min_dist_cm"].get<double>());
  const std::string md = slurp(out / "table1.md");
  EXPECT_NE(md.find("| s2_capsule | COSMIK-MPPI | 1.00 (1.00) |"), std::string::npos) << md;
  EXPECT_NE(md.find(cell), std::string::npos) << "expected '" << cell << "' in\n" << md;
  EXPECT_NE(md.find("| s1_free | COSMIK-MPPI |"), std::string::npos) << md;
  // s1 has no obstacle of its own but the work cell's (the table and the boxes): the paper prints "--".
  std::snprintf(cell, sizeof cell, "%.2f (–)", runs[0]["aggregate"]["min_dist_cm"].get<double>());
  EXPECT_NE(md.find(cell), std::string::npos) << "expected '" << cell << "' in\n" << md;
  const std::string tex = slurp(out / "table1.tex");
  for (const char* part : {"\\begin{tabular}", "\\toprule", "s2\\_capsule & COSMIK-MPPI", "(10.65)", "\\bottomrule"})
    EXPECT_NE(tex.find(part), std::string::npos) << part << " in\n" << tex;

  // The figures: each scenario's distance over time and the planning-time CDF.
  for (const char* png : {"distance_s1_free.png", "distance_s2_capsule.png", "planning_time_cdf.png"}) {
    const fs::path p = out / png;
    ASSERT_TRUE(fs::exists(p)) << p << "\n" << log_;
    EXPECT_GT(fs::file_size(p), 5000u) << p;
    EXPECT_EQ(slurp(p).substr(1, 3), "PNG") << p;
  }
  const nlohmann::json figures = load(out / "figures.json");
  ASSERT_EQ(figures.size(), 2u);
  EXPECT_GT(figures[1]["plan_ms"].size(), 50u);
  ASSERT_EQ(figures[1]["trajectories"].size(), 1u);
  EXPECT_TRUE(fs::exists(figures[1]["trajectories"][0].get<std::string>()));
}

TEST_F(BenchReport, IsRefusedWithPlannerOnlyTiming) {
  EXPECT_NE(bench({"--scenario", "s1_free", "--planner-only", "--report", (dir_ / "r").string()}), 0);
  EXPECT_NE(log_.find("--report"), std::string::npos) << log_;
}

}  // namespace
}  // namespace cosmik::bench
