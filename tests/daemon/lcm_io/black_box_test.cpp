// The black box: a fault or a contact leaves one LCM log file holding the history before it and
// the tail after it, every cycle decodable as black_box_cycle_t with the sample's values; gaps
// show; without a trigger, or disabled, nothing is written.
#include <gtest/gtest.h>

#include <fstream>
#include <regex>
#include <set>
#include <string>
#include <vector>

#include "cosmik/robot_state_t.hpp"
#include "cosmik/status_t.hpp"
#include "tests/daemon/lcm_io/black_box_samples.hpp"

namespace cosmik::test::black_box {
namespace {

namespace fs = std::filesystem;

TEST(BlackBox, FaultLeavesOneFileWithTheHistoryAndTheTail) {
  ScratchDir scratch(kScratchPrefix);
  const fs::path dir = scratch.path() / "black_box";
  testing::internal::CaptureStderr();
  std::string path;
  {
    BlackBox box(configIn(dir), kPeriod);
    feed(box, 1, 5000, Script{3000, 0});
    box.waitIdle();
    path = box.lastPath();
    EXPECT_EQ(box.counters().files_written, 1u);
  }
  const std::string log = testing::internal::GetCapturedStderr();

  const std::vector<fs::path> files = filesIn(dir);
  ASSERT_EQ(files.size(), 1u);
  EXPECT_EQ(path, files[0].string()) << "lastPath() names the file";
  EXPECT_TRUE(std::regex_match(files[0].filename().string(),
                               std::regex(R"(black-box-\d{8}T\d{6}\.\d{3}Z-encoder_jump\.lcmlog)")))
      << files[0];
  // One line per file: its path, the trigger and the number of cycles.
  EXPECT_NE(log.find("wrote " + path + ": fault encoder_jump on joint 3 at cycle 3000, 2501 cycles"), std::string::npos) << log;

  const std::vector<LoggedCycle> cycles = readLog(path);
  ASSERT_EQ(cycles.size(), 2501u) << "2 s before the fault, its cycle, 0.5 s after";
  EXPECT_EQ(cycles.front().cycle.cycle, 1000);
  EXPECT_EQ(cycles.back().cycle.cycle, 3500);
  for (std::size_t i = 0; i < cycles.size(); ++i) {
    const LoggedCycle& c = cycles[i];
    ASSERT_EQ(c.channel, "COSMIK_BLACK_BOX");
    ASSERT_EQ(c.cycle.cycle, 1000 + static_cast<std::int64_t>(i)) << "consecutive";
    ASSERT_EQ(c.timestamp_us, c.cycle.utime) << "the event time is the cycle's";
  }

  // Values and units, before, at and after the fault.
  const black_box_cycle_t& before = cycles[1234 - 1000].cycle;  // nobody seen (first half of a second)
  const TelemetrySample s = syntheticSample(1234, Script{3000, 0});
  EXPECT_EQ(before.utime, s.t_ns / 1000) << "[us]";
  EXPECT_EQ(before.mode, +robot_state_t::MODE_TRACKING);
  EXPECT_EQ(before.fault_flags, 0);
  EXPECT_EQ(before.fault_joint, -1);
  EXPECT_EQ(before.events, 0);
  ASSERT_EQ(before.n_joints, kDof);
  ASSERT_EQ(before.q_rad.size(), static_cast<std::size_t>(kDof)) << "the joints of the robot only";
  for (int j = 0; j < kDof; ++j) {
    const auto i = static_cast<std::size_t>(j);
    EXPECT_EQ(before.q_rad[i], expectedQ(1234, j));
    EXPECT_EQ(before.v_rad_s[i], s.v_rad_s[i]);
    EXPECT_EQ(before.tau_measured_Nm[i], s.tau_measured_Nm[i]);
    EXPECT_EQ(before.q_ref_rad[i], s.q_ref_rad[i]);
    EXPECT_EQ(before.v_ref_rad_s[i], s.v_ref_rad_s[i]);
    EXPECT_EQ(before.a_ref_rad_s2[i], s.a_ref_rad_s2[i]);
    EXPECT_EQ(before.tau_commanded_Nm[i], s.tau_cmd_Nm[i]);
    EXPECT_EQ(before.external_torque_Nm[i], s.safety.external_torque_Nm[i]);
  }
  EXPECT_EQ(before.plan_sequence, 1 + 1234 / 20);
  EXPECT_EQ(before.separation_m, -1.0) << "nobody seen";
  EXPECT_EQ(before.protective_separation_m, 0.375);
  EXPECT_EQ(before.approach_speed_m_s, -0.125);
  EXPECT_EQ(before.speed_scale, 0.75);
  EXPECT_EQ(before.near_person_speed_m_s, 0.0625);
  EXPECT_EQ(before.contact_joint, -1);
  EXPECT_EQ(cycles[2600 - 1000].cycle.separation_m, syntheticSample(2600).safety.separation_m) << "a person seen";

  const black_box_cycle_t& at = cycles[3000 - 1000].cycle;
  EXPECT_EQ(at.mode, +robot_state_t::MODE_FAULT);
  EXPECT_EQ(at.fault_flags, +status_t::FAULT_ENCODER_JUMP);
  EXPECT_EQ(at.fault_joint, 2);
  EXPECT_EQ(at.events, static_cast<std::int32_t>(daemon::kEventFault | daemon::kEventModeChanged));
  const black_box_cycle_t& after = cycles.back().cycle;
  EXPECT_EQ(after.fault_flags, +status_t::FAULT_ENCODER_JUMP) << "latched";
  EXPECT_EQ(after.events, 0);
  EXPECT_EQ(after.speed_scale, 0.0);
  EXPECT_EQ(after.plan_sequence, 0);
}

TEST(BlackBox, ContactTriggersToo) {
  ScratchDir scratch(kScratchPrefix);
  BlackBox box(configIn(scratch.path()), kPeriod);
  feed(box, 1, 3000, Script{0, 2500});
  box.waitIdle();
  const std::vector<fs::path> files = filesIn(scratch.path());
  ASSERT_EQ(files.size(), 1u);
  EXPECT_TRUE(files[0].filename().string().ends_with("-contact.lcmlog")) << files[0];
  const std::vector<LoggedCycle> cycles = readLog(files[0]);
  ASSERT_EQ(cycles.size(), 2501u);
  EXPECT_EQ(cycles.front().cycle.cycle, 500);
  EXPECT_EQ(cycles[2000].cycle.events, static_cast<std::int32_t>(daemon::kEventContact));
  EXPECT_EQ(cycles[2000].cycle.contact_joint, 4);
}

TEST(BlackBox, GapInTheCyclesShowsInTheFileAndTheLog) {
  ScratchDir scratch(kScratchPrefix);
  testing::internal::CaptureStderr();
  std::string path;
  {
    BlackBox box(configIn(scratch.path()), kPeriod);
    const Script script{3000, 0};
    feed(box, 1, 2000, script);
    feed(box, 2038, 3600, script);  // 37 cycles the telemetry ring dropped
    box.waitIdle();
    path = box.lastPath();
  }
  const std::string log = testing::internal::GetCapturedStderr();
  EXPECT_NE(log.find("37 cycles missing in 1 gap (telemetry ring overflow"), std::string::npos) << log;
  const std::vector<LoggedCycle> cycles = readLog(path);
  ASSERT_EQ(cycles.size(), 2501u) << "the history is counted in samples";
  int jumps = 0;
  for (std::size_t i = 1; i < cycles.size(); ++i) {
    const std::int64_t step = cycles[i].cycle.cycle - cycles[i - 1].cycle.cycle;
    if (step != 1) {
      ++jumps;
      EXPECT_EQ(cycles[i - 1].cycle.cycle, 2000);
      EXPECT_EQ(step, 38);
    }
  }
  EXPECT_EQ(jumps, 1);
}

TEST(BlackBox, NoTriggerNoFile) {
  ScratchDir scratch(kScratchPrefix);
  const fs::path dir = scratch.path() / "black_box";
  BlackBox box(configIn(dir), kPeriod);
  feed(box, 1, 6000);
  box.flush();
  box.waitIdle();
  EXPECT_FALSE(fs::exists(dir)) << "not even the directory";
  EXPECT_EQ(box.lastPath(), "");
  EXPECT_EQ(box.counters().files_written, 0u);
}

TEST(BlackBox, DisabledWritesNothing) {
  ScratchDir scratch(kScratchPrefix);
  BlackBoxConfig config = configIn(scratch.path());
  config.enabled = false;
  BlackBox box(config, kPeriod);
  feed(box, 1, 5000, Script{3000, 0});
  box.flush();
  box.waitIdle();
  EXPECT_TRUE(filesIn(scratch.path()).empty());
  EXPECT_EQ(box.lastPath(), "");
}

TEST(BlackBox, TriggerDuringTheTailJoinsThatFileAndALaterOneStartsAnother) {
  ScratchDir scratch(kScratchPrefix);
  testing::internal::CaptureStderr();
  {
    BlackBox box(configIn(scratch.path()), kPeriod);
    // A contact, then the fault it leads to 200 ms later; much later a second fault.
    Script first{2700, 2500};
    feed(box, 1, 4000, first);
    box.waitIdle();
    EXPECT_EQ(box.counters().files_written, 1u);
    feed(box, 4001, 9000, Script{0, 8000});
    box.waitIdle();
    EXPECT_EQ(box.counters().files_written, 2u);
  }
  const std::string log = testing::internal::GetCapturedStderr();
  EXPECT_NE(log.find("contact on joint 5 (+1 more in its tail) at cycle 2500, 2501 cycles"), std::string::npos) << log;
  const std::vector<fs::path> files = filesIn(scratch.path());
  ASSERT_EQ(files.size(), 2u);
  const std::vector<LoggedCycle> a = readLog(files[0]);
  ASSERT_EQ(a.size(), 2501u);
  EXPECT_EQ(a.front().cycle.cycle, 500);
  EXPECT_EQ(a.back().cycle.cycle, 3000) << "not extended by the fault in its tail";
  EXPECT_EQ(a[2700 - 500].cycle.fault_flags, +status_t::FAULT_ENCODER_JUMP);
  const std::vector<LoggedCycle> b = readLog(files[1]);
  ASSERT_EQ(b.size(), 2501u);
  EXPECT_EQ(b.front().cycle.cycle, 6000);
}

TEST(BlackBox, FlushWritesACaptureWhoseTailIsCutShort) {
  ScratchDir scratch(kScratchPrefix);
  BlackBox box(configIn(scratch.path()), kPeriod);
  feed(box, 1, 3100, Script{3000, 0});
  EXPECT_EQ(box.lastPath(), "") << "the tail is still running";
  box.flush();
  box.waitIdle();
  const std::vector<LoggedCycle> cycles = readLog(box.lastPath());
  ASSERT_EQ(cycles.size(), 2101u);
  EXPECT_EQ(cycles.front().cycle.cycle, 1000);
  EXPECT_EQ(cycles.back().cycle.cycle, 3100);
}

TEST(BlackBox, EarlyTriggerWritesWhatThereIs) {
  ScratchDir scratch(kScratchPrefix);
  BlackBox box(configIn(scratch.path()), kPeriod);
  feed(box, 1, 1000, Script{300, 0});
  box.waitIdle();
  const std::vector<LoggedCycle> cycles = readLog(box.lastPath());
  ASSERT_EQ(cycles.size(), 800u);
  EXPECT_EQ(cycles.front().cycle.cycle, 1);
  EXPECT_EQ(cycles.back().cycle.cycle, 800);
}

TEST(BlackBox, KeepsTheNewestFilesOnly) {
  ScratchDir scratch(kScratchPrefix);
  const fs::path foreign = scratch.path() / "notes.txt";
  { std::ofstream(foreign) << "not a black-box file"; }
  BlackBoxConfig config = configIn(scratch.path());
  config.max_files = 2;
  config.history = std::chrono::milliseconds(100);
  config.tail = std::chrono::milliseconds(50);
  BlackBox box(config, kPeriod);
  std::set<std::string> written;
  for (std::uint64_t k = 1; k <= 4; ++k) {
    feed(box, 1000 * k - 999, 1000 * k, Script{1000 * k - 500, 0});
    box.waitIdle();
    written.insert(box.lastPath());
  }
  EXPECT_EQ(written.size(), 4u);
  const std::vector<fs::path> files = filesIn(scratch.path());
  ASSERT_EQ(files.size(), 3u) << "two black-box files and the foreign one";
  EXPECT_EQ(files[2], foreign);
  EXPECT_EQ(files[1].string(), box.lastPath());
  EXPECT_EQ(readLog(files[0]).front().cycle.cycle, 2400) << "the third capture";
}

TEST(BlackBox, UnwritableDirectoryIsReportedAndNothingElseBreaks) {
  ScratchDir scratch(kScratchPrefix);
  const fs::path blocker = scratch.path() / "file";
  { std::ofstream(blocker) << "a file where the directory should be"; }
  testing::internal::CaptureStderr();
  {
    BlackBox box(configIn(blocker / "black_box"), kPeriod);
    feed(box, 1, 4000, Script{3000, 0});
    box.waitIdle();
    EXPECT_EQ(box.lastPath(), "");
    EXPECT_EQ(box.counters().write_failures, 1u);
  }
  const std::string log = testing::internal::GetCapturedStderr();
  EXPECT_NE(log.find("fault encoder_jump on joint 3 at cycle 3000 not written"), std::string::npos) << log;
}

}  // namespace
}  // namespace cosmik::test::black_box
