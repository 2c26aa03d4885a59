// Two processes: cosmik-simarm on node 1 of a UDP loopback bus, ArmDriver in this process on
// node 0, holding the ready pose at 1 kHz with the shipped 800 us reply deadline for ~3 s.
#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "daemon/torque_loop/torque_loop_config.hpp"
#include "drivers/arm/arm_driver.hpp"
#include "tests/tools/simarm/sim_arm_fixture.hpp"

namespace cosmik::simarm {
namespace {

using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;

struct Child {
  pid_t pid = -1;
  int out_fd = -1;
};

Child spawn(const std::vector<std::string>& args) {
  int fds[2];
  EXPECT_EQ(::pipe(fds), 0);
  Child c;
  c.pid = ::fork();
  if (c.pid == 0) {
    ::dup2(fds[1], STDOUT_FILENO);
    ::close(fds[0]);
    ::close(fds[1]);
    std::vector<char*> argv;
    for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    ::execv(argv[0], argv.data());
    ::_exit(127);
  }
  ::close(fds[1]);
  c.out_fd = fds[0];
  return c;
}

std::string readAll(int fd) {
  std::string s;
  char buf[512];
  for (ssize_t n; (n = ::read(fd, buf, sizeof(buf))) > 0;) s.append(buf, static_cast<std::size_t>(n));
  ::close(fd);
  return s;
}

TEST(SimArmLoopback, TwoProcessHoldAt1kHz) {
  const std::string bus = "simarm-lb-" + std::to_string(::getpid());
  Child child = spawn({COSMIK_SIMARM_BIN, "--bus", "loopback:" + bus + ":1/2", "--config", testing::simArmYaml(),
                       "--q0", "ready", "--seconds", "20"});
  ASSERT_GT(child.pid, 0);

  // Everything is loaded before enabling: an enabled motor without a command applies no torque.
  const model::RobotDescription desc = model::loadRobotDescription(testing::pandaYaml());
  arm::ArmDriverConfig config = arm::loadArmDriverConfigFile(testing::simArmYaml());
  config.buses[0].uri = "loopback:" + bus + ":0/2";
  auto driver = arm::makeArmDriver(config);
  ASSERT_TRUE(driver->enableAll(5s)) << driver->lastError();  // covers the child's start-up

  // The arm sagged under gravity while cosmik-simarm was up but not yet enabled, and is still
  // moving when the motors take over: the first ~0.5 s are the PD catching it.
  arm::JointFeedback fb = driver->latest();
  double sag = 0.0;
  for (int j = 0; j < 7; ++j) sag = std::max(sag, std::abs(fb.q_rad[static_cast<std::size_t>(j)] - testing::qReady()[j]));
  const Eigen::VectorXd q_hold = testing::qReady();
  testing::GravityHold law{desc.model, q_hold};
  arm::JointCommand cmd;
  constexpr int kCycles = 3000;
  int cycles_with_miss = 0, late_wakeups = 0;
  std::uint32_t worst_consecutive = 0;
  double drift = 0.0, transient = 0.0;  // after the first second; over the whole run
  int drift_joint = -1, drift_cycle = -1;
  std::uint64_t replies_before = 0;
  for (int j = 0; j < 7; ++j) replies_before += driver->counters(j).replies;
  auto next = Clock::now();
  for (int k = 0; k < kCycles; ++k) {
    next += 1ms;
    std::this_thread::sleep_until(next);
    if (Clock::now() > next + 500us) ++late_wakeups;
    law.command(fb, cmd);
    ASSERT_TRUE(driver->exchange(cmd, fb, Clock::now() + config.reply_deadline));
    bool all = true;
    for (int j = 0; j < 7; ++j) {
      const auto s = static_cast<std::size_t>(j);
      all = all && fb.fresh[s];
      worst_consecutive = std::max(worst_consecutive, fb.consecutive_missed[s]);
      transient = std::max(transient, std::abs(fb.q_rad[s] - q_hold[j]));
      if (k >= 1000 && std::abs(fb.q_rad[s] - q_hold[j]) > drift) {
        drift = std::abs(fb.q_rad[s] - q_hold[j]);
        drift_joint = j;
        drift_cycle = k;
      }
    }
    cycles_with_miss += all ? 0 : 1;
  }
  std::uint64_t missed = 0, late = 0, replies = 0;
  for (int j = 0; j < 7; ++j) {
    missed += driver->counters(j).missed;
    late += driver->counters(j).late_replies;
    replies += driver->counters(j).replies;
  }
  replies -= replies_before;
  driver->disableAll();
  ASSERT_EQ(::kill(child.pid, SIGTERM), 0);
  int status = 0;
  ASSERT_EQ(::waitpid(child.pid, &status, 0), child.pid);
  const std::string summary = readAll(child.out_fd);
  std::printf("%s", summary.c_str());
  std::printf("loopback 1 kHz, %d cycles, deadline %lld us: cycles with a missed reply %d (%.3f %%), missed replies %llu, "
              "late replies %llu, worst consecutive miss %u, late wake-ups %d, max |q - q_ready| after 1 s %.5f rad (joint %d, cycle %d), over the run %.5f rad, sag before enable %.5f rad\n",
              kCycles, static_cast<long long>(config.reply_deadline.count()), cycles_with_miss,
              100.0 * cycles_with_miss / kCycles, static_cast<unsigned long long>(missed),
              static_cast<unsigned long long>(late), worst_consecutive, late_wakeups, drift, drift_joint + 1, drift_cycle, transient, sag);

  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << "status " << status;
  EXPECT_NE(summary.find("simarm: frames in"), std::string::npos);
  EXPECT_NE(summary.find("panda_joint7=disabled"), std::string::npos) << summary;  // after disableAll
  // Every command was answered: on time, or late and picked up at the start of the next cycle
  // (only the last cycle's late replies are never read). Loopback UDP loses nothing here, so a
  // lost reply is a protocol or routing error, not scheduling.
  EXPECT_GE(replies, 7u * kCycles - 7u);
  // Dry friction against the PD leaves a dead band of 0.3 / 40 = 0.15 / 20 = 0.0075 rad.
  EXPECT_LT(drift, 0.015);
  EXPECT_LT(transient, 0.1);
  // Whether a reply makes the 800 us deadline is decided by the scheduler: both processes run
  // SCHED_OTHER on a shared machine. cosmik-simarm answers each command on arrival; measured on
  // the 2-core build machine at load averages 6-7: 0.1-3 % of cycles had a late reply, up to 8
  // in a row, with this process itself waking 0.5 ms late 340-480 times in the 3 s.
  // This bound only catches replies that are late by construction; the bound a robot PC must
  // meet (SCHED_FIFO, isolated core: under 1 % of cycles, never the torque loop's miss limit in
  // a row) is asserted when COSMIK_STRICT_TIMING=1.
  EXPECT_LT(cycles_with_miss, kCycles * 9 / 10);
  const char* strict = std::getenv("COSMIK_STRICT_TIMING");
  if (strict != nullptr && std::string(strict) == "1") {
    EXPECT_LT(cycles_with_miss, kCycles / 100);
    EXPECT_LT(worst_consecutive, daemon::TorqueLoopConfig{}.missed_reply_limit);
  }
}

TEST(SimArmLoopback, ExitsZeroOnSigintAndRejectsBadArguments) {
  const std::string bus = "simarm-sig-" + std::to_string(::getpid());
  Child child = spawn({COSMIK_SIMARM_BIN, "--bus", "loopback:" + bus + ":1/2", "--config", testing::simArmYaml()});
  std::this_thread::sleep_for(500ms);
  ASSERT_EQ(::kill(child.pid, SIGINT), 0);
  int status = 0;
  ASSERT_EQ(::waitpid(child.pid, &status, 0), child.pid);
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << status;
  EXPECT_NE(readAll(child.out_fd).find("panda_joint1=disabled"), std::string::npos);

  Child bad = spawn({COSMIK_SIMARM_BIN, "--bus", "loopback:x:1/2", "--config", testing::simArmYaml(), "--fault-motor", "9:0xA"});
  ASSERT_EQ(::waitpid(bad.pid, &status, 0), bad.pid);
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 1) << status;
  (void)readAll(bad.out_fd);
}

}  // namespace
}  // namespace cosmik::simarm
