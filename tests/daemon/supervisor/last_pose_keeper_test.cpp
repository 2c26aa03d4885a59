// cosmikd's keeping of the last known pose: the pose tap passes everything through and publishes
// complete feedback without allocating; the keeper writes what the arm measured a tick ago, at
// most every 0.5 s and only when it moved, never while a start-pose mismatch waits for the
// operator, and once more at shutdown.
#include "daemon/supervisor/last_pose_keeper.hpp"

#include <unistd.h>

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "daemon/supervisor/pose_tap.hpp"
#include "tests/support/allocation_counter.hpp"

namespace cosmik::daemon {
namespace {

namespace fs = std::filesystem;
using Clock = LastPoseKeeper::Clock;
using std::chrono::milliseconds;

const std::vector<std::string> kJoints{"a", "b", "c"};

/// Three joints answering with `q` (fresh unless `silent`).
class FakeArm final : public arm::ArmIo {
 public:
  std::array<double, 3> q{0.1, 0.2, 0.3};
  int silent = -1;
  int exchanges = 0, enables = 0, disables = 0;
  [[nodiscard]] int dof() const override { return 3; }
  bool exchange(const arm::JointCommand&, arm::JointFeedback& fb, std::chrono::steady_clock::time_point) override {
    ++exchanges;
    for (int j = 0; j < 3; ++j) {
      fb.q_rad[static_cast<std::size_t>(j)] = q[static_cast<std::size_t>(j)];
      fb.fresh[static_cast<std::size_t>(j)] = j != silent;
    }
    return true;
  }
  bool enableAll(std::chrono::milliseconds) override { return ++enables > 0; }
  void disableAll() override { ++disables; }
  [[nodiscard]] arm::BusHealth health() const override { return {.bus_off = true}; }
};

class LastPoseKeeperTest : public ::testing::Test {
 protected:
  fs::path dir = fs::temp_directory_path() / ("last_pose_keeper_test_" + std::to_string(::getpid()));
  std::string file = (dir / "last_pose.yaml").string();
  FakeArm arm;
  PoseTap tap{arm};
  LastPoseKeeper keeper{file, kJoints, tap};
  Clock::time_point t = Clock::now();

  void SetUp() override { fs::create_directories(dir); }
  void TearDown() override { fs::remove_all(dir); }

  void cycle() {
    arm::JointFeedback fb;
    ASSERT_TRUE(tap.exchange({}, fb, {}));
  }
  /// One supervision tick (10 ms) after a torque-loop cycle.
  void tick(bool hold_back = false) {
    cycle();
    t += milliseconds(10);
    keeper.keepFromMain(t, hold_back);
  }
  [[nodiscard]] std::optional<double> writtenB() const {
    const std::optional<JointPose> p = readLastPose(file, kJoints);
    return p ? std::optional<double>((*p)[1]) : std::nullopt;
  }
};

TEST_F(LastPoseKeeperTest, TheTapPassesEverythingThroughAndPublishesOnlyCompleteFeedback) {
  EXPECT_EQ(tap.dof(), 3);
  EXPECT_TRUE(tap.enableAll(milliseconds(1)));
  tap.disableAll();
  EXPECT_TRUE(tap.health().bus_off);
  EXPECT_EQ(arm.enables, 1);
  EXPECT_EQ(arm.disables, 1);
  EXPECT_FALSE(tap.newestPoseFromReader());
  arm.silent = 2;
  cycle();
  EXPECT_FALSE(tap.newestPoseFromReader()) << "joint c not heard: no pose";
  arm.silent = -1;
  cycle();
  ASSERT_TRUE(tap.newestPoseFromReader());
  EXPECT_DOUBLE_EQ((*tap.newestPoseFromReader())[2], 0.3);
  arm.silent = 0;
  arm.q[2] = 9.0;
  cycle();
  EXPECT_DOUBLE_EQ((*tap.newestPoseFromReader())[2], 0.3) << "the newest complete one stays";
}

TEST_F(LastPoseKeeperTest, TheTapAllocatesNothing) {
  arm::JointFeedback fb;
  std::optional<test::AllocationCounter> counter;
  counter.emplace(test::AllocationCounter::Scope::kThisThread);
  for (int k = 0; k < 1000; ++k) {
    arm.silent = k % 7 == 0 ? 1 : -1;
    static_cast<void>(tap.exchange({}, fb, {}));
  }
  const std::uint64_t allocations = counter->count();
  counter.reset();
  EXPECT_EQ(allocations, 0u);
}

TEST_F(LastPoseKeeperTest, WritesThePoseOfThePreviousTickThenOnlyWhenItMovedAtMostEveryHalfSecond) {
  tick();
  EXPECT_FALSE(fs::exists(file)) << "the torque loop has not judged this pose yet";
  tick();
  ASSERT_EQ(writtenB(), 0.2);
  arm.q[1] = 0.25;
  for (int k = 0; k < 40; ++k) tick();  // 0.4 s: not yet
  EXPECT_EQ(writtenB(), 0.2);
  for (int k = 0; k < 20; ++k) tick();
  EXPECT_EQ(writtenB(), 0.25);
  // At rest nothing is written again (the file's time stays).
  const auto written_at = fs::last_write_time(file);
  arm.q[1] = 0.2505;  // less than 1 mrad
  for (int k = 0; k < 200; ++k) tick();
  EXPECT_EQ(fs::last_write_time(file), written_at);
  EXPECT_EQ(writtenB(), 0.25);
}

TEST_F(LastPoseKeeperTest, AnUnacknowledgedStartPoseMismatchKeepsTheFileAsEvidence) {
  writeLastPose(file, kJoints, std::array<double, 3>{0.1, 1.5, 0.3});
  ASSERT_EQ(keeper.load().value()[1], 1.5);
  for (int k = 0; k < 100; ++k) tick(/*hold_back=*/true);
  keeper.writeFinal(/*hold_back=*/true);
  EXPECT_EQ(writtenB(), 1.5);
  // Acknowledged (ENABLE): written from then on.
  tick();
  tick();
  EXPECT_EQ(writtenB(), 0.2);
}

TEST_F(LastPoseKeeperTest, ShutdownWritesTheNewestPose) {
  keeper.writeFinal(false);
  EXPECT_FALSE(fs::exists(file)) << "never measured: nothing to write";
  tick();
  tick();
  arm.q[1] = 0.7;
  cycle();
  keeper.writeFinal(false);
  EXPECT_EQ(writtenB(), 0.7);
}

TEST_F(LastPoseKeeperTest, WithoutAPathNothingIsReadOrWritten) {
  LastPoseKeeper none("", kJoints, tap);
  EXPECT_FALSE(none.load());
  cycle();
  none.keepFromMain(t, false);
  none.keepFromMain(t + milliseconds(600), false);
  none.writeFinal(false);
  EXPECT_TRUE(fs::is_empty(dir));
}

TEST_F(LastPoseKeeperTest, AFailedWriteIsTriedAgainLater) {
  fs::remove_all(dir);  // nowhere to write
  tick();
  tick();
  EXPECT_FALSE(fs::exists(file));
  fs::create_directories(dir);
  for (int k = 0; k < 40; ++k) tick();
  EXPECT_FALSE(fs::exists(file)) << "not before a period has passed";
  for (int k = 0; k < 20; ++k) tick();
  EXPECT_EQ(writtenB(), 0.2);
}

}  // namespace
}  // namespace cosmik::daemon
