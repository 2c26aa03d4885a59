#pragma once
// cosmik-bench run as a process by a test: a scratch directory per test (kept when it fails), the
// run's exit code and output.
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "tests/support/child_process.hpp"

namespace cosmik::bench {

class BenchProcess : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = std::filesystem::temp_directory_path() /
           ("cosmik_bench_" + std::string(info->test_suite_name()) + "_" + info->name() + "_" + std::to_string(::getpid()));
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override {
    if (!HasFailure()) std::filesystem::remove_all(dir_);
  }

  /// Runs cosmik-bench with `args`; returns its exit code, the output in `log_`.
  int bench(std::vector<std::string> args) {
    using namespace std::chrono_literals;
    args.insert(args.begin(), COSMIK_BENCH_BIN);
    test::ChildProcess p(args, (dir_ / "bench.log").string());
    const auto code = p.waitFor(300s);
    log_ = p.log();
    return code ? *code : p.stop(SIGKILL, 1s);
  }

  static nlohmann::json load(const std::filesystem::path& p) {
    std::ifstream f(p);
    EXPECT_TRUE(f.good()) << p;
    return nlohmann::json::parse(f);
  }

  std::filesystem::path dir_;
  std::string log_;
};

}  // namespace cosmik::bench
