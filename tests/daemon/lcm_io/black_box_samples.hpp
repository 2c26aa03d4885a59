#pragma once
// Synthetic 1 kHz telemetry for the black-box tests, every field a function of the cycle number
// (so a decoded cycle can be checked against what was recorded), the prefix of its scratch
// directories, and a reader of the log files the black box writes.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <limits>
#include <string>
#include <vector>

#include <lcm/eventlog.h>

#include "cosmik/black_box_cycle_t.hpp"
#include "daemon/lcm_io/black_box.hpp"
#include "daemon/lcm_io/black_box_cycle.hpp"
#include "lcmtypes/wire_check.hpp"
#include "tests/support/scratch_dir.hpp"

namespace cosmik::test::black_box {

using daemon::BlackBox;
using daemon::BlackBoxConfig;
using daemon::TelemetrySample;

inline constexpr int kDof = 7;
inline constexpr std::chrono::nanoseconds kPeriod = std::chrono::milliseconds(1);
/// CLOCK_MONOTONIC of cycle 0, with 250 ns the microseconds of utime drop. [ns]
inline constexpr std::int64_t kT0Ns = 5'000'000'250;

/// Where the fault and the contact of a synthetic run happen (0: never).
struct Script {
  std::uint64_t fault_cycle = 0;
  std::uint64_t contact_cycle = 0;
};

/// Values are sums of powers of two, so that every compiler's rounding (fused or not) agrees.
inline constexpr double kStep = 1.0 / 1024.0;
inline double expectedQ(std::uint64_t cycle, int j) { return kStep * static_cast<double>(cycle % 1000) + 0.125 * j; }
/// Nobody is seen in the first half of every second.
inline bool personSeen(std::uint64_t cycle) { return cycle % 1000 >= 500; }

inline TelemetrySample syntheticSample(std::uint64_t cycle, const Script& script = {}) {
  TelemetrySample s;
  s.t_ns = kT0Ns + static_cast<std::int64_t>(cycle) * 1'000'000;
  const bool faulted = script.fault_cycle != 0 && cycle >= script.fault_cycle;
  s.mode = faulted ? daemon::LoopMode::kFault : daemon::LoopMode::kTracking;
  s.fault_reason = faulted ? daemon::FaultReason::kEncoderJump : daemon::FaultReason::kNone;
  s.fault_joint = faulted ? 2 : -1;
  if (cycle == script.fault_cycle) s.events |= daemon::kEventFault | daemon::kEventModeChanged;
  if (cycle == script.contact_cycle) s.events |= daemon::kEventContact;
  s.dof = kDof;
  s.pose_known = true;
  const double c = static_cast<double>(cycle % 1000);
  for (int j = 0; j < kDof; ++j) {
    const auto i = static_cast<std::size_t>(j);
    s.q_rad[i] = expectedQ(cycle, j);
    s.v_rad_s[i] = -0.5 + 0.0625 * j + kStep / 8 * c;
    s.tau_measured_Nm[i] = 2.0 * j - 8 * kStep * c;
    s.tau_cmd_Nm[i] = s.tau_measured_Nm[i] + 0.5;
    s.q_ref_rad[i] = s.q_rad[i] + 0.25;
    s.v_ref_rad_s[i] = 0.5 * s.v_rad_s[i];
    s.a_ref_rad_s2[i] = 0.75 * j - 1.0;
    s.safety.external_torque_Nm[i] = kStep * c - j;
  }
  for (int j = kDof; j < static_cast<int>(arm::kMaxJoints); ++j) s.q_rad[static_cast<std::size_t>(j)] = 99.0;  // beyond dof: not written
  s.plan_sequence = faulted ? 0 : 1 + cycle / 20;
  s.safety.separation_m = personSeen(cycle) ? 0.25 + kStep / 8 * c : std::numeric_limits<double>::infinity();
  s.safety.protective_separation_m = 0.375;
  s.safety.approach_speed_m_s = -0.125;
  s.safety.speed_scale = faulted ? 0.0 : 0.75;
  s.safety.near_person_speed_m_s = 0.0625;
  s.safety.contact_joint = script.contact_cycle != 0 && cycle >= script.contact_cycle ? 4 : -1;
  s.counters.cycles = cycle;
  return s;
}

/// Samples of cycles first..last (inclusive) into `box`.
inline void feed(BlackBox& box, std::uint64_t first, std::uint64_t last, const Script& script = {}) {
  for (std::uint64_t c = first; c <= last; ++c) box.record(syntheticSample(c, script));
}

inline BlackBoxConfig configIn(const std::filesystem::path& dir) {
  BlackBoxConfig c;
  c.directory = dir.string();
  return c;
}

/// The name prefix of the tests' scratch folders (tests/support/scratch_dir.hpp):
/// <temp>/cosmik-black-box-XXXXXX.
inline constexpr const char* kScratchPrefix = "cosmik-black-box";

/// Files (not folders) in `dir`, sorted; none when it does not exist.
inline std::vector<std::filesystem::path> filesIn(const std::filesystem::path& dir) {
  std::vector<std::filesystem::path> out;
  std::error_code ec;
  for (const auto& e : std::filesystem::directory_iterator(dir, ec))
    if (e.is_regular_file()) out.push_back(e.path());
  std::sort(out.begin(), out.end());
  return out;
}

/// One event of a log file, decoded.
struct LoggedCycle {
  std::int64_t timestamp_us = 0;  ///< the event's
  std::string channel;
  black_box_cycle_t cycle;
};

/// Every event of the LCM log file at `path`, each checked and decoded as black_box_cycle_t
/// (test failures for what does not decode).
inline std::vector<LoggedCycle> readLog(const std::string& path) {
  std::vector<LoggedCycle> out;
  lcm_eventlog_t* log = lcm_eventlog_create(path.c_str(), "r");
  EXPECT_NE(log, nullptr) << "lcm_eventlog_create(" << path << ", r)";
  if (log == nullptr) return out;
  while (lcm_eventlog_event_t* e = lcm_eventlog_read_next_event(log)) {
    LoggedCycle c;
    c.timestamp_us = e->timestamp;
    c.channel.assign(e->channel, static_cast<std::size_t>(e->channellen));
    const lcmtypes::WireCheck w = lcmtypes::decodeChecked(e->data, e->datalen, c.cycle);
    EXPECT_TRUE(w.ok) << "event " << e->eventnum << ": " << w.reason;
    lcm_eventlog_free_event(e);
    out.push_back(std::move(c));
  }
  lcm_eventlog_destroy(log);
  return out;
}

/// What tools replay: a run with a fault at cycle 3000, the default history and tail, written
/// into `dir`. Returns the file's path.
inline std::string writeFaultLog(const std::filesystem::path& dir) {
  BlackBox box(configIn(dir), kPeriod);
  feed(box, 1, 4000, Script{3000, 0});
  box.waitIdle();
  return box.lastPath();
}

}  // namespace cosmik::test::black_box
