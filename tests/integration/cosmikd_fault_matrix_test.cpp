// cosmikd's fault-injection matrix: one test per row, each injecting its fault while the arm
// moves through the pick-and-place sequence around a moving person, asserting the reaction of
// DESIGN §5, and (FaultRow::expectInvariants) that the arm stayed inside its joint limits,
// never touched the person and that status_t kept coming. Each row prints a "FAULT ROW" line
// with what it saw. Rows that need a real SocketCAN error frame (bus-off) run in the VM
// (tests/hil/vcan-vm); configuration rows are tests/daemon/config and cosmikd_startup_test.
// One more row stalls the torque thread's CPU, as a VM's host does.
#include <gtest/gtest.h>

#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <limits>
#include <optional>
#include <regex>
#include <sstream>
#include <thread>

#include <lcm/eventlog.h>

#include "cosmik/black_box_cycle_t.hpp"
#include "cosmik/human_capsules_t.hpp"
#include "daemon/config/daemon_config.hpp"
#include "tests/integration/fault_row.hpp"
#include "tests/support/cpu_staller.hpp"
#include "tests/support/lcm_datagrams.hpp"
#include "tests/support/private_netns.hpp"

namespace cosmik::test {
namespace {

using namespace std::chrono_literals;

constexpr std::int8_t kHold = robot_state_t::MODE_HOLD;
constexpr std::int8_t kFault = robot_state_t::MODE_FAULT;
constexpr std::int8_t kDisabled = robot_state_t::MODE_DISABLED;
constexpr double kRestSpeed_rad_s = 0.05;

bool flagged(const status_t& s, std::int32_t flag) { return (s.fault_flags & flag) != 0; }

/// The first state at or after t_s slower than kRestSpeed_rad_s.
std::optional<StateRecord> restAfter(const std::vector<StateRecord>& states, double t_s) {
  for (const StateRecord& s : states)
    if (s.t_s >= t_s && s.speed() < kRestSpeed_rad_s) return s;
  return std::nullopt;
}

/// The arm's speed when the loop disabled the motors at `disabled` (the first DISABLED state,
/// not the first state recorded). The loop disables at |v| <= 0.05 rad/s on every joint;
/// robot_state_t samples it every 5 ms, so the last sample before the disable or the first
/// after it (the arm sagging onto its brakes) is within that of the decision: the slower one.
double speedAtDisable(std::vector<StateRecord>::const_iterator disabled) {
  return std::min(std::prev(disabled)->maxJointSpeed(), disabled->maxJointSpeed());
}

/// A CAN row's stack: the simulated arm starts `simarm_args`' faults at armSimFaults().
StackOptions canRow(std::vector<std::string> simarm_args) {
  StackOptions o;
  o.simarm_args = std::move(simarm_args);
  o.simarm_args.push_back("--faults-on-sigusr1");
  return o;
}

/// Which motors still answer after the fault: the rest check can only use their feedback (a
/// silent motor's last reply stays in robot_state_t).
enum class Answering { kAll, kAllBut4, kNone };

class CanFaults : public FaultRow {
 protected:
  /// The reaction to a motor or bus fault: fault mode with a flag in `flags` and the joint named
  /// (`joint` 0-based, -1: any), a damping stop to rest, then the motors disabled by the daemon.
  /// Returns a description for the row's line.
  std::string expectFaultStop(std::int32_t flags, int joint, double t_inject, std::chrono::milliseconds within,
                              Answering answering = Answering::kAll) {
    allowContactWithTheArmAtRest();
    double t_fault = timeWhen([&](const status_t& s) { return flagged(s, flags); }, within);
    EXPECT_GT(t_fault, 0.0) << "no fault flag of " << flags << " within " << within.count() << " ms\n" << logs();
    if (t_fault < 0.0) return "no fault";
    t_fault = obs().firstFlagged(flags);  // the first status_t that had it, when it was already up
    std::this_thread::sleep_for(2s);
    const status_t s = *obs().status();
    if (joint >= 0) {
      EXPECT_EQ(s.fault_joint, joint) << s.fault_text;
    } else {
      EXPECT_GE(s.fault_joint, 0) << s.fault_text;
    }
    EXPECT_FALSE(s.fault_text.empty());
    EXPECT_EQ(s.mode, kDisabled) << "the motors were not disabled after the fault";
    EXPECT_NE(stack().daemon().log().find("motors disabled: fault"), std::string::npos) << logs();
    std::ostringstream out;
    out.precision(2);
    out << std::fixed << "fault '" << s.fault_text << "' " << (t_fault - t_inject) << " s after injection, ";
    if (answering == Answering::kNone) {
      // No feedback at all: the simulated motors must have powered down by their timeout.
      stack().simarm().stop(SIGTERM, 2s);
      const std::string sim = stack().simarm().log();
      for (const auto& j : robot().model.joints)
        EXPECT_NE(sim.find(j.name + "=disabled(comm-loss"), std::string::npos) << j.name << " still powered\n" << sim;
      out << "every motor disabled by its own timeout (no frame reached them)";
      return out.str();
    }
    double t_rest = -1.0;
    for (const StateRecord& r : since(obs().states(), t_fault)) {
      double v2 = 0.0;
      for (std::size_t j = 0; j < r.v_rad_s.size(); ++j)
        if (!(answering == Answering::kAllBut4 && j == 3)) v2 += r.v_rad_s[j] * r.v_rad_s[j];
      if (std::sqrt(v2) < kRestSpeed_rad_s) {
        t_rest = r.t_s;
        break;
      }
    }
    EXPECT_GT(t_rest, 0.0) << "the arm did not come to rest after the fault\n" << logs();
    if (t_rest > 0.0) out << "at rest " << (t_rest - t_fault) << " s later, motors disabled";
    else out << "never at rest";
    return out.str();
  }

  /// Starts the row with `options(attempt)`, injects its fault and returns the injection time.
  /// An attempt is repeated when a host stall spoilt it (attemptUntilItStands): a missed-replies
  /// fault that the injected fault cannot have caused (faultNotInjected), after the host held the
  /// simulated arm off the CPU for about kMissedReplyLimit cycles or stole its CPU time.
  double startAndInject(const std::string& name, const std::function<StackOptions(int)>& options, std::int32_t flags,
                        int joint, std::chrono::milliseconds within) {
    double t_inject = 0.0;
    attemptUntilItStands([&](Attempt& attempt) {
      startMoving(name, options(attempt.number));
      t_inject = armSimFaults();
      attempt.stands = !faultNotInjected(flags, joint, within);
    });
    return t_inject;
  }

  /// Whether a fault shows within `within` of the injection that the injected one cannot have
  /// caused: it was there at injection, or it names another flag than `flags` or another joint
  /// than `joint` (-1: any joint).
  bool faultNotInjected(std::int32_t flags, int joint, std::chrono::milliseconds within) {
    const auto anyFault = [](const status_t& s) { return (s.fault_flags & ~+status_t::FAULT_PLANNER_HEARTBEAT) != 0; };
    const bool at_injection = anyFault(*obs().status());
    if (!at_injection && timeWhen(anyFault, within) < 0.0) return false;
    const status_t s = *obs().status();
    const bool as_injected = flagged(s, flags) && (joint < 0 || s.fault_joint == joint);
    return !as_injected || at_injection;
  }

  /// Fraction of motor replies that went missing since `before`.
  static double missedFraction(const status_t& before, const status_t& after, int dof) {
    const double cycles = static_cast<double>(after.loop_cycles - before.loop_cycles) * dof;
    return cycles > 0 ? static_cast<double>(after.can_missed_replies - before.can_missed_replies) / cycles : 0.0;
  }
};

// ---- CAN -------------------------------------------------------------------------------------

TEST_F(CanFaults, OnePercentFrameLossIsRiddenThrough) {
  COSMIK_RUN_IN_PRIVATE_NETNS();
  // At the production limit of 5 missed replies in a row the daemon carries on over the lossy
  // bus through the whole three-goal sequence: five in a row come once in 3e8 cycles per motor.
  double t_inject = 0.0, missed = 0.0;
  status_t after;
  const Attempt a = attemptUntilItStands([&](Attempt& attempt) {
    startMoving("loss1", canRow({"--drop-rate", "0.01", "--seed", std::to_string(attempt.number)}));
    t_inject = armSimFaults();
    const status_t before = *obs().status();
    attempt.summary = pickPlaceSummary(kThreeGoals);
    after = *obs().status();
    // Replies a host stall delayed count as missed too: a starved attempt that missed more than
    // the loss explains is repeated like one that faulted.
    missed = missedFraction(before, after, robot().model.dof());
    attempt.spoilt = missed >= 0.05;
  });
  EXPECT_EQ(after.fault_flags & ~+status_t::FAULT_PLANNER_HEARTBEAT, 0) << after.fault_text << "\n" << logs();
  const int goals = a.summary.value("goals_reached", 0);
  EXPECT_EQ(goals, 3) << logs();
  EXPECT_GT(missed, 0.01) << "the loss did not show in the missed-reply count";
  EXPECT_LT(missed, 0.05);
  char reaction[200];
  std::snprintf(reaction, sizeof reaction, "%s, %d/3 goals in %.1f s, %.2f %% of replies missed (attempt %d)",
                after.fault_text.empty() ? "no fault" : after.fault_text.c_str(), goals, DaemonObserver::now() - t_inject,
                100.0 * missed, a.number);
  expectInvariants(a.summary, reaction);
}

TEST_F(CanFaults, FivePercentFrameLossEitherRidesThroughOrStopsOnMissedReplies) {
  COSMIK_RUN_IN_PRIVATE_NETNS();
  // p(reply missing) = 1 - 0.95^2 = 9.75 %, five in a row 8.8e-6 per motor and cycle: at 1 kHz
  // with 7 motors the threshold trips about every 16 s. Both outcomes are legitimate; each
  // must look right.
  const double t_inject =
      startAndInject("loss5", [](int attempt) { return canRow({"--drop-rate", "0.05", "--seed", std::to_string(5 + attempt)}); },
                     status_t::FAULT_MISSED_REPLIES, -1, 0ms);
  const status_t before = *obs().status();
  const nlohmann::json summary = pickPlaceSummary(kThreeGoals);
  const status_t after = *obs().status();
  const double missed = missedFraction(before, after, robot().model.dof());
  EXPECT_GT(missed, 0.06);
  EXPECT_LT(missed, 0.15);
  std::string reaction;
  if (flagged(after, status_t::FAULT_MISSED_REPLIES)) {
    reaction = expectFaultStop(status_t::FAULT_MISSED_REPLIES, -1, t_inject, 1s);
  } else {
    EXPECT_EQ(after.fault_flags & ~+status_t::FAULT_PLANNER_HEARTBEAT, 0) << after.fault_text;
    EXPECT_EQ(summary.value("goals_reached", 0), 3) << logs();
    reaction = "no fault, " + std::to_string(summary.value("goals_reached", 0)) + "/3 goals";
  }
  char missed_text[64];
  std::snprintf(missed_text, sizeof missed_text, ", %.1f %% of replies missed", 100.0 * missed);
  expectInvariants(summary, reaction + missed_text);
}

TEST_F(CanFaults, TwentyPercentFrameLossStopsOnMissedReplies) {
  COSMIK_RUN_IN_PRIVATE_NETNS();
  const double t_inject =
      startAndInject("loss20", [](int attempt) { return canRow({"--drop-rate", "0.2", "--seed", std::to_string(20 + attempt)}); },
                     status_t::FAULT_MISSED_REPLIES, -1, 0ms);
  const std::string reaction = expectFaultStop(status_t::FAULT_MISSED_REPLIES, -1, t_inject, 1s);
  expectInvariants(pickPlaceSummary(10s), reaction);
}

TEST_F(CanFaults, TwoMillisecondReplyDelayEndsInAFaultStop) {
  COSMIK_RUN_IN_PRIVATE_NETNS();
  // A reply 2 ms late lands about two periods on, near that cycle's command. Before it, it is
  // drained as stale and counts missing, until missed_reply_limit trips; after it, MIT replies
  // carry no sequence number, so it looks like a prompt answer and the feedback is silently 2 ms
  // old. With host-side PD (production's; this row's) the loop then oscillates until its
  // velocity or torque margin trips. Which comes first depends on the phase; what must hold is
  // the fault stop. The overshoot up to that trip is reported, not bounded (see the row's line).
  const double t_inject =
      startAndInject("delay2ms",
                     [](int) {
                       // Host-side PD, which the late feedback reaches, with production's gains (the
                       // Panda defaults; the sim config's kd fit the motors' MIT field).
                       StackOptions o = canRow({"--reply-delay-ms", "2"});
                       o.config_edits.emplace_back("  pd_location: motor", "  pd_location: host");
                       o.config_edits.emplace_back("kp_Nm_rad: [100, 75, 140, 180, 120, 120, 50]", "kp_Nm_rad: [600, 600, 600, 600, 250, 150, 50]");
                       o.config_edits.emplace_back("kd_Nms_rad: [20, 20, 20, 20, 5, 5, 5]", "kd_Nms_rad: [50, 50, 50, 50, 30, 25, 15]");
                       return o;
                     },
                     status_t::FAULT_MISSED_REPLIES, -1, 0ms);
  const std::string reaction =
      expectFaultStop(+status_t::FAULT_MISSED_REPLIES | +status_t::FAULT_VELOCITY_LIMIT | +status_t::FAULT_TORQUE_LIMIT, -1,
                      t_inject, 3s);
  allowVelocityOvershoot();
  expectInvariants(pickPlaceSummary(10s), reaction);
}

TEST_F(CanFaults, OneSilentMotorStopsNamingIt) {
  COSMIK_RUN_IN_PRIVATE_NETNS();
  const double t_inject =
      startAndInject("silent_motor", [](int) { return canRow({"--dead-motor", "4"}); },
                     status_t::FAULT_MISSED_REPLIES, 3, 500ms);
  const std::string reaction = expectFaultStop(status_t::FAULT_MISSED_REPLIES, 3, t_inject, 500ms, Answering::kAllBut4);
  expectInvariants(pickPlaceSummary(10s), reaction);
}

TEST_F(CanFaults, MotorOverCurrentStopsNamingIt) {
  COSMIK_RUN_IN_PRIVATE_NETNS();
  // Damiao 0xA: over-current
  const double t_inject =
      startAndInject("over_current", [](int) { return canRow({"--fault-motor", "2:0xA"}); },
                     status_t::FAULT_MOTOR, 1, 500ms);
  const std::string reaction = expectFaultStop(status_t::FAULT_MOTOR, 1, t_inject, 500ms);
  expectInvariants(pickPlaceSummary(10s), reaction);
}

TEST_F(CanFaults, MotorOverTemperatureStopsNamingIt) {
  COSMIK_RUN_IN_PRIVATE_NETNS();
  // Damiao 0xC: coil over-temperature
  const double t_inject =
      startAndInject("over_temperature", [](int) { return canRow({"--fault-motor", "6:0xC"}); },
                     status_t::FAULT_MOTOR, 5, 500ms);
  const std::string reaction = expectFaultStop(status_t::FAULT_MOTOR, 5, t_inject, 500ms);
  expectInvariants(pickPlaceSummary(10s), reaction);
}

// The encoders behind the bus: a position that jumps, or one that stops while the arm moves
// (the plant goes on; only the reported position is wrong).
TEST_F(CanFaults, AnEncoderJumpStopsNamingTheJoint) {
  COSMIK_RUN_IN_PRIVATE_NETNS();
  const double t_inject =
      startAndInject("encoder_jump", [](int) { return canRow({"--encoder-jump", "2:0:0.05"}); },
                     status_t::FAULT_ENCODER_JUMP, 1, 500ms);
  const std::string reaction = expectFaultStop(status_t::FAULT_ENCODER_JUMP, 1, t_inject, 500ms);
  expectInvariants(pickPlaceSummary(10s), reaction);
}

TEST_F(CanFaults, AFrozenEncoderStopsNamingTheJoint) {
  COSMIK_RUN_IN_PRIVATE_NETNS();
  // Joint 1 turns the arm between the bins; frozen for 100 ms while its reference moves on by
  // 0.05 rad or more is the fault (safety.plausibility).
  const double t_inject =
      startAndInject("encoder_frozen", [](int) { return canRow({"--encoder-freeze", "1:0"}); },
                     status_t::FAULT_ENCODER_FROZEN, 0, 2000ms);
  const std::string reaction = expectFaultStop(status_t::FAULT_ENCODER_FROZEN, 0, t_inject, 2000ms);
  expectInvariants(pickPlaceSummary(10s), reaction);
}

TEST_F(CanFaults, AllTrafficStoppingStopsOnMissedReplies) {
  COSMIK_RUN_IN_PRIVATE_NETNS();
  // The loopback bus has no controller to go bus-off; a cable pulled looks like this. The
  // bus-off error frame itself is seen through SocketCAN in tests/hil/vcan-vm. The simulated
  // motors answer each command as it arrives, so the stop can fall between two commands of a
  // cycle: the joints after it are silent one cycle longer, and the fault names the first of
  // them (any joint; TorqueLoopSimArm's traffic-stop row checks which one against the replies).
  const double t_inject =
      startAndInject("traffic_stop", [](int) { return canRow({"--bus-off-after", "0"}); },
                     status_t::FAULT_MISSED_REPLIES, -1, 500ms);
  const std::string reaction = expectFaultStop(status_t::FAULT_MISSED_REPLIES, -1, t_inject, 500ms, Answering::kNone);
  expectInvariants(pickPlaceSummary(10s), reaction);
}

TEST_F(CanFaults, ASecondMasterOnTheBusStopsTheArmNamingTheBusAndTheId) {
  COSMIK_RUN_IN_PRIVATE_NETNS();
  // Another node starts sending cosmikd's own command ids (a passive MIT command to every motor
  // every 10 ms, which the simulated motors obey as real ones would): two masters, and neither
  // controls the arm. cosmikd's own frames never come back to it, so the first of them, to
  // joint 1 (id 0x001), is the other master's.
  const double t_inject =
      startAndInject("second_master", [](int) { return canRow({"--second-master-at-s", "0"}); },
                     status_t::FAULT_SECOND_MASTER, 0, 500ms);
  const std::string reaction = expectFaultStop(status_t::FAULT_SECOND_MASTER, 0, t_inject, 500ms);
  const status_t s = *obs().status();
  EXPECT_NE(s.fault_text.find("second_master on joint 1"), std::string::npos) << s.fault_text;
  EXPECT_NE(s.fault_text.find("another master sends command id 0x001 on bus arm0"), std::string::npos) << s.fault_text;
  EXPECT_EQ(s.can_unexpected_frames, 0) << "the other master's frames are its own case, not unexpected ones";
  expectInvariants(pickPlaceSummary(10s), reaction);
}

/// The frames cosmik-simarm's flood put on the bus, from its summary line ("flood frames N").
long long simarmFloodFrames(const std::string& log) {
  const auto at = log.rfind("flood frames ");
  return at == std::string::npos ? -1 : std::atoll(log.c_str() + at + 13);
}

TEST_F(CanFaults, AForeignFloodOnTheBusCostsNoFaultAndNoCycles) {
  COSMIK_RUN_IN_PRIVATE_NETNS();
  // 10,000 frames/s from another node for the rest of the run (a classic 1 Mbit/s bus carries
  // about 8,000 in all): ids unrelated to the arm and replies of motors that do not exist, which
  // the bus's kernel filter keeps out (a socket filter on the loopback bus, CAN_RAW_FILTER on
  // SocketCAN), and every tenth a real reply id with a wrong length, which passes the filter and
  // must be counted and otherwise ignored. The loopback bus loads the host more than a real bus
  // would: every frame is a datagram through the kernel's loopback path.
  constexpr double kFloodHz = 10000.0;
  constexpr double kWindow_s = 5.0;
  status_t at_flood, after, end;
  double t0 = 0.0, t1 = 0.0, t_end = 0.0, flood_steal_ms = 0.0, missed_bound = 0.0;
  std::int64_t missed_cycles = 0;
  const Attempt a = attemptUntilItStands([&](Attempt& attempt) {
    startMoving("can_flood", canRow({"--flood-hz", std::to_string(static_cast<int>(kFloodHz))}));
    at_flood = *obs().status();
    t0 = armSimFaults();
    std::this_thread::sleep_for(std::chrono::duration<double>(kWindow_s));
    t1 = DaemonObserver::now();
    after = *obs().status();
    // A millisecond the hypervisor takes from the torque thread's CPU is a cycle lost whatever
    // the daemon does: as in the LCM flood row, the flood may cost at most 30 more.
    flood_steal_ms = obs().steal().stealMsBetween(t0, t1);
    missed_cycles = after.missed_cycles - at_flood.missed_cycles;
    missed_bound = 30.0 + flood_steal_ms;
    attempt.summary = pickPlaceSummary(kThreeGoals);
    end = *obs().status();
    t_end = DaemonObserver::now();
    attempt.spoilt = static_cast<double>(missed_cycles) > missed_bound;
  });
  const std::int64_t missed_replies = after.can_missed_replies - at_flood.can_missed_replies;
  EXPECT_LE(static_cast<double>(missed_cycles), missed_bound) << "steal in the flood's first 5 s: " << flood_steal_ms << " ms";
  EXPECT_EQ(end.fault_flags & ~(+status_t::FAULT_HUMAN_DATA_STALE | +status_t::FAULT_PLANNER_HEARTBEAT), 0) << end.fault_text
                                                                                                           << "\n" << logs();
  const int goals = a.summary.value("goals_reached", 0);
  EXPECT_EQ(goals, 3) << logs();
  // One in ten flood frames reaches the count, none of the rest.
  const std::int64_t unexpected = after.can_unexpected_frames - at_flood.can_unexpected_frames;
  const double expected = kFloodHz / 10.0 * (t1 - t0);
  EXPECT_GT(static_cast<double>(unexpected), 0.5 * expected) << "the flood's wrong-length replies were not counted";
  EXPECT_LT(static_cast<double>(unexpected), 1.1 * expected) << "frames the filter refuses were counted";
  EXPECT_GE(end.can_last_unexpected_id, 0x11);
  EXPECT_LE(end.can_last_unexpected_id, 0x17);
  stack().simarm().stop(SIGTERM, 2s);
  const long long flooded = simarmFloodFrames(stack().simarm().log());
  const double flood_hz = static_cast<double>(flooded) / (t_end - t0);
  // The flooding node is a normal-priority thread beside the planner: it keeps most of its rate.
  EXPECT_GT(flood_hz, 0.5 * kFloodHz) << "the flood itself was too slow to mean anything\n" << stack().simarm().log();
  char reaction[400];
  std::snprintf(reaction, sizeof reaction,
                "%.0f frames/s for %.0f s: in its first %.0f s %lld missed cycles (%.0f ms of steal), %lld missed replies, "
                "loop latency p99 %.0f us max %.0f us, %lld unexpected frames counted; %s, %d/3 goals (attempt %d)",
                flood_hz, t_end - t0, kWindow_s, static_cast<long long>(missed_cycles), flood_steal_ms,
                static_cast<long long>(missed_replies), after.loop_latency_p99_s * 1e6, after.loop_latency_max_s * 1e6,
                static_cast<long long>(unexpected), end.fault_text.empty() ? "no fault" : end.fault_text.c_str(), goals,
                a.number);
  expectInvariants(a.summary, reaction, t_end);
}

// ---- Planner ---------------------------------------------------------------------------------

StackOptions plannerRow(const std::string& fault) {
  StackOptions o;
  // Plan 40 is 0.8 s into the first goal: the arm is moving.
  o.config_edits = {FaultRow::appendConfig("fault_injection: {planner: " + fault + ", at_plan: 40, stall_ms: 200}")};
  return o;
}

/// The longest gap between plan_t receptions: [start, end] of it.
std::pair<double, double> longestPlanGap(const std::vector<double>& plans) {
  std::pair<double, double> gap{0.0, 0.0};
  for (std::size_t i = 1; i < plans.size(); ++i)
    if (plans[i] - plans[i - 1] > gap.second - gap.first) gap = {plans[i - 1], plans[i]};
  return gap;
}

using PlannerFaults = FaultRow;

TEST_F(PlannerFaults, A200MillisecondStallStopsTheArmThenPlanningResumes) {
  COSMIK_RUN_IN_PRIVATE_NETNS();
  allowContactWithTheArmAtRest();
  double t_flag = -1.0;
  const Attempt a = attemptUntilItStands([&](Attempt& attempt) {
    startMoving("planner_stall", plannerRow("stall"));
    t_flag = timeWhen([](const status_t& s) { return flagged(s, status_t::FAULT_PLANNER_HEARTBEAT); }, 5s);
    attempt.summary = pickPlaceSummary(kThreeGoals);
  });
  const nlohmann::json& summary = a.summary;
  EXPECT_GT(t_flag, 0.0) << "the stall never showed as a lost heartbeat\n" << logs();
  const auto [gap_from, gap_to] = longestPlanGap(obs().planTimes());
  EXPECT_GT(gap_to - gap_from, 0.18) << "no 200 ms gap in the plans";
  // Heartbeat timeout 100 ms: the loop leaves tracking and decelerates before the planner returns.
  bool stopped = false;
  for (const StateRecord& s : since(obs().states(), gap_from))
    if (s.t_s < gap_to && s.mode != robot_state_t::MODE_TRACKING) stopped = true;
  EXPECT_TRUE(stopped) << "the torque loop kept tracking through a 200 ms planner stall";
  EXPECT_EQ(summary.value("goals_reached", 0), 3) << "planning did not resume\n" << logs();
  EXPECT_EQ(obs().status()->fault_flags & ~+status_t::FAULT_PLANNER_HEARTBEAT, 0) << obs().status()->fault_text;
  char reaction[200];
  std::snprintf(reaction, sizeof reaction, "heartbeat lost, plans paused %.0f ms, loop %s tracking, then %d/3 goals",
                1e3 * (gap_to - gap_from), stopped ? "stopped" : "kept", summary.value("goals_reached", 0));
  expectInvariants(summary, reaction);
}

TEST_F(PlannerFaults, ACrashStopsTheArmDisablesTheMotorsAndExitsThree) {
  COSMIK_RUN_IN_PRIVATE_NETNS();
  startMoving("planner_crash", plannerRow("crash"));
  allowContactWithTheArmAtRest();
  const double t_flag = timeWhen([](const status_t& s) { return flagged(s, status_t::FAULT_PLANNER_HEARTBEAT); }, 5s);
  EXPECT_GT(t_flag, 0.0) << logs();
  // A controlled stop: at rest and disabled before the exit; exit code 3 makes systemd restart it.
  const std::optional<int> rc = stack().daemon().waitFor(10s);
  const double t_exit = DaemonObserver::now();
  ASSERT_TRUE(rc.has_value()) << "cosmikd did not exit after its planner ended\n" << logs();
  EXPECT_EQ(*rc, 3) << logs();
  const std::vector<StateRecord> after = since(obs().states(), t_flag);
  const auto disabled = std::find_if(after.begin(), after.end(), [](const StateRecord& r) { return r.mode == kDisabled; });
  ASSERT_NE(disabled, after.end()) << "no DISABLED state before the exit\n" << logs();
  ASSERT_NE(disabled, after.begin()) << "no robot_state_t between the stop and the disable";
  EXPECT_LE(speedAtDisable(disabled), 1.5 * kRestSpeed_rad_s) << "disabled while still moving";
  for (auto it = after.begin(); it != disabled; ++it) EXPECT_NE(it->mode, kFault);
  EXPECT_NE(stack().daemon().log().find("planner thread ended: injected crash"), std::string::npos) << logs();
  EXPECT_NE(stack().daemon().log().find("stopped: motors disabled"), std::string::npos) << logs();
  char reaction[160];
  std::snprintf(reaction, sizeof reaction, "heartbeat lost, rest and disabled %.2f s later, exit 3 after %.2f s",
                disabled->t_s - t_flag, t_exit - t_flag);
  expectInvariants(pickPlaceSummary(10s), reaction, t_exit - 0.1);
}

TEST_F(PlannerFaults, ABlindPlannerIsHeldOffThePersonByTheTorqueLoopAndTheGoalsAreReachedWhenTheyWithdraw) {
  COSMIK_RUN_IN_PRIVATE_NETNS();
  // From plan 40 on the planner plans as if nobody were there (the contact guard too): only the
  // torque loop's speed and separation monitoring sees the person. It stops the arm short of
  // them; the person of block-rest then lays a forearm on the stopped arm (reported, not failed)
  // and withdraws, and the arm goes on.
  allowContactWithTheArmAtRest();
  const Attempt a = attemptUntilItStands([&](Attempt& attempt) {
    startMoving("planner_blind", plannerRow("blind"));
    attempt.summary = pickPlaceSummary(kThreeGoals);
  });
  const nlohmann::json& summary = a.summary;
  const status_t s = *obs().status();
  const double cap_m_s = daemon::loadDaemonConfig(stack().config()).torque_loop.speed_separation.collaborative_speed_m_s;
  EXPECT_EQ(summary.value("goals_reached", 0), 3) << logs();
  EXPECT_GT(s.speed_scaled_cycles, 0) << "the safety layer never slowed the blind planner's plans";
  // Tracking lags the reference by a few per cent of its speed.
  EXPECT_LE(summary.value("max_tcp_speed_near_person_m_s", 1e9), 1.1 * cap_m_s);
  char reaction[240];
  std::snprintf(reaction, sizeof reaction,
                "%d/3 goals; slowed in %lld cycles, scale down to %.2f; TCP within %.2f m of the person at most %.3f m/s (cap %.2f)",
                summary.value("goals_reached", 0), static_cast<long long>(s.speed_scaled_cycles),
                summary.value("min_speed_scale", 1.0), summary.value("near_person_m", 0.0),
                summary.value("max_tcp_speed_near_person_m_s", 0.0), cap_m_s);
  expectInvariants(summary, reaction);
}

TEST_F(PlannerFaults, NanPlansAreRefusedAndTheArmComesToRest) {
  COSMIK_RUN_IN_PRIVATE_NETNS();
  startMoving("planner_nan", plannerRow("nan_plan"));
  allowContactWithTheArmAtRest();
  const double t_refused = timeWhen([](const status_t& s) { return s.rejected_plans > 0; }, 5s);
  ASSERT_GT(t_refused, 0.0) << "no plan refused\n" << logs();
  // Every further plan is refused too; the last good one is followed until it is 250 ms old
  // (max_plan_age_ms), then the loop decelerates to rest and holds. Never a fault: nothing is
  // wrong with the arm.
  // How many the planner made depends on how much CPU it got: count them on plan_t.
  const status_t s0 = *obs().status();
  const double t0 = DaemonObserver::now();
  std::this_thread::sleep_for(3s);
  const status_t s = *obs().status();
  const std::vector<double> all_plans = obs().planTimes();
  const auto plans_after_t0 = std::count_if(all_plans.begin(), all_plans.end(), [t0](double t) { return t >= t0; });
  const std::int64_t refused = s.rejected_plans - s0.rejected_plans;
  EXPECT_GE(plans_after_t0, 10) << "the planner stopped planning";
  // Status lags by up to one period at each end of the window: a few plans either way.
  EXPECT_GE(static_cast<double>(refused), 0.8 * static_cast<double>(plans_after_t0))
      << refused << " plans refused while " << plans_after_t0 << " were published: not every NaN plan was refused";
  EXPECT_NE(s.last_rejection.find("plan from the planner: non_finite"), std::string::npos) << s.last_rejection;
  EXPECT_EQ(s.mode, kHold);
  EXPECT_EQ(s.fault_flags & ~+status_t::FAULT_PLANNER_HEARTBEAT, 0) << s.fault_text;
  const std::optional<StateRecord> rest = restAfter(obs().states(), t_refused);
  ASSERT_TRUE(rest.has_value()) << "the arm never came to rest\n" << logs();
  EXPECT_LT(rest->t_s - t_refused, 1.2) << "the arm followed a plan after its successors were refused";
  char reaction[200];
  std::snprintf(reaction, sizeof reaction, "%lld plans refused ('%s'), at rest %.2f s after the first, holding",
                static_cast<long long>(s.rejected_plans), s.last_rejection.substr(0, 60).c_str(), rest->t_s - t_refused);
  expectInvariants(pickPlaceSummary(5s), reaction);
}

// ---- Human input ------------------------------------------------------------------------------

class HumanInputFaults : public FaultRow {
 protected:
  /// Publishes `count` copies of the estimator's newest frame spoiled by `spoil`, `period`
  /// apart, while the arm moves; then expects each one counted with a reason matching
  /// `reason`, no fault, and the sequence completed. An attempt a host stall spoilt is repeated.
  void expectRejected(const std::string& row, const std::function<void(human_capsules_t&)>& spoil, int count,
                      std::chrono::microseconds period, const std::string& reason) {
    status_t before, after, end;
    bool counted = false;
    const Attempt a = attemptUntilItStands([&](Attempt& attempt) {
      startMoving(row, {});
      const std::optional<human_capsules_t> real = obs().human();
      ASSERT_TRUE(real.has_value()) << "no human frame seen";
      before = *obs().status();
      human_capsules_t bad = *real;
      for (int i = 0; i < count; ++i) {
        bad.utime = wallUs();
        spoil(bad);
        obs().lcm().publish("COSMIK_HUMAN_CAPSULES", &bad);
        std::this_thread::sleep_for(period);
      }
      // The 570 kB of a 10,000-capsule message can be dropped by the kernel's receive buffer
      // before the daemon reads it: at least one of each kind arrives.
      counted = obs().waitForStatus(
          [&](const status_t& s) { return s.rejected_human_capsules >= before.rejected_human_capsules + std::min(count, 1); }, 3s);
      after = *obs().status();
      attempt.summary = pickPlaceSummary(kThreeGoals);
      end = *obs().status();
    });
    EXPECT_TRUE(counted) << "the bad frames were not counted";
    EXPECT_TRUE(std::regex_search(after.last_rejection, std::regex(reason))) << after.last_rejection;
    EXPECT_EQ(end.fault_flags & ~(+status_t::FAULT_PLANNER_HEARTBEAT | +status_t::FAULT_HUMAN_DATA_STALE), 0) << end.fault_text;
    const int goals = a.summary.value("goals_reached", 0);
    EXPECT_EQ(goals, 3) << logs();
    char reaction[240];
    std::snprintf(reaction, sizeof reaction, "%lld of %d rejected ('%s'), %s, %d/3 goals%s",
                  static_cast<long long>(end.rejected_human_capsules - before.rejected_human_capsules), count,
                  after.last_rejection.substr(0, 70).c_str(), end.fault_text.empty() ? "no fault" : end.fault_text.c_str(),
                  goals, a.number > 1 ? (" (attempt " + std::to_string(a.number) + ")").c_str() : "");
    expectInvariants(a.summary, reaction);
  }
};

TEST_F(HumanInputFaults, EstimatorSilentBringsTheArmToRestThenFreshDataResumes) {
  COSMIK_RUN_IN_PRIVATE_NETNS();
  allowContactWithTheArmAtRest();
  double t_silence = 0.0, t_stale = -1.0;
  std::vector<StateRecord> after;
  status_t held;
  const Attempt a = attemptUntilItStands([&](Attempt& attempt) {
    // The person stands by the bins: a restarted estimator's person starts from its first pose.
    StackOptions o;
    o.human_script = "bins";
    startMoving("estimator_silent", o);
    t_silence = DaemonObserver::now();
    ASSERT_EQ(stack().human()->stop(SIGKILL, 2s), -SIGKILL);
    // Stop policy: past max_age (250 ms) the status flags the data stale and the arm comes to
    // rest within its deceleration limits, then holds (never a fault).
    t_stale = timeWhen([](const status_t& s) { return flagged(s, status_t::FAULT_HUMAN_DATA_STALE); }, 2s);
    std::this_thread::sleep_for(2s);
    after = since(obs().states(), t_silence);
    held = *obs().status();
    // Fresh data again: the sequence goes on.
    stack().startHuman("bins", {});
    attempt.summary = pickPlaceSummary(kThreeGoals);
  });
  EXPECT_GT(t_stale, 0.0);
  const auto rest = std::find_if(after.begin(), after.end(), [&](const StateRecord& r) {
    return r.t_s > t_silence + 0.25 && r.mode == kHold && r.speed() < 0.02;
  });
  ASSERT_NE(rest, after.end()) << "the arm did not come to rest and hold after the estimator went silent";
  EXPECT_LT(rest->t_s - t_silence, 1.8) << "rest reached " << rest->t_s - t_silence << " s after the silence";
  for (const StateRecord& r : after) EXPECT_NE(r.mode, kFault);
  EXPECT_EQ(held.goal_state, +status_t::GOAL_ACTIVE) << "the goal waits for fresh data";
  const int goals = a.summary.value("goals_reached", 0);
  EXPECT_EQ(goals, 3) << logs();
  char reaction[200];
  std::snprintf(reaction, sizeof reaction, "stale flag %.2f s after the silence, at rest and holding %.2f s after, resumed: %d/3 goals",
                t_stale - t_silence, rest->t_s - t_silence, goals);
  expectInvariants(a.summary, reaction);
}

TEST_F(HumanInputFaults, NanAndInfEndpointsAreRejected) {
  COSMIK_RUN_IN_PRIVATE_NETNS();
  int i = 0;
  expectRejected("human_nan_inf", [&](human_capsules_t& h) {
    h.p_b_m[0][1] = (i++ % 2 == 0) ? std::numeric_limits<double>::quiet_NaN() : std::numeric_limits<double>::infinity();
  }, 40, 10ms, "endpoint not finite");
}

TEST_F(HumanInputFaults, NegativeRadiiAreRejected) {
  COSMIK_RUN_IN_PRIVATE_NETNS();
  expectRejected("human_negative_radius", [](human_capsules_t& h) { h.radius_m[0] = -0.2; }, 40, 10ms, "radius must be > 0");
}

TEST_F(HumanInputFaults, HugeRadiiAreRejected) {
  COSMIK_RUN_IN_PRIVATE_NETNS();
  expectRejected("human_huge_radius", [](human_capsules_t& h) { h.radius_m[0] = 1e6; }, 40, 10ms, "radius above");
}

TEST_F(HumanInputFaults, TenThousandCapsulesInOneMessageAreRejected) {
  COSMIK_RUN_IN_PRIVATE_NETNS();
  expectRejected("human_10000_capsules", [](human_capsules_t& h) {
    h.n_capsules = 10'000;
    h.p_a_m.assign(10'000, h.p_a_m.front());
    h.p_b_m.assign(10'000, h.p_b_m.front());
    h.radius_m.assign(10'000, h.radius_m.front());
    h.body_part.assign(10'000, h.body_part.front());
    h.n_position_std = 0;
    h.position_std_m.clear();
  }, 20, 100ms, "a fragment of a large LCM message");  // 570 kB: refused before LCM reassembles it (lcm_input_filter.hpp)
}

TEST_F(HumanInputFaults, MalformedLcmFragmentsAreRefusedAndTheArmGoesOn) {
  COSMIK_RUN_IN_PRIVATE_NETNS();
  // On these LCM 1.3.1 writes 4 KiB at 4 GiB past a heap buffer (lcm_input_filter_test.cpp shows
  // an unfiltered receiver die of them, and a filtered one clean under ASan): cosmikd's socket
  // filter lets no fragment in.
  constexpr int kPairs = 20;
  status_t before, after, end;
  bool counted = false;
  const Attempt a = attemptUntilItStands([&](Attempt& attempt) {
    startMoving("lcm_wrapping_fragment", {});
    before = *obs().status();
    const int fd = udpSender(0);
    for (int i = 0; i < kPairs; ++i) {
      // On a channel this test's own (unfiltered) LCM does not subscribe to: it would die of them.
      for (const auto& d : wrappingFragments("COSMIK_GOAL")) ASSERT_TRUE(sendTo(fd, kLcmGroup, kLcmPort, d));
      std::this_thread::sleep_for(50ms);
    }
    close(fd);
    counted = obs().waitForStatus([&](const status_t& s) { return s.rejected_foreign >= before.rejected_foreign + 2 * kPairs; }, 3s);
    after = *obs().status();
    attempt.summary = pickPlaceSummary(kThreeGoals);
    end = *obs().status();
  });
  EXPECT_TRUE(counted) << "refused: " << after.rejected_foreign - before.rejected_foreign << " of " << 2 * kPairs;
  EXPECT_TRUE(stack().daemon().running()) << logs();
  EXPECT_NE(after.last_rejection.find("a fragment of a large LCM message"), std::string::npos) << after.last_rejection;
  EXPECT_EQ(end.fault_flags & ~(+status_t::FAULT_PLANNER_HEARTBEAT | +status_t::FAULT_HUMAN_DATA_STALE), 0) << end.fault_text;
  const int goals = a.summary.value("goals_reached", 0);
  EXPECT_EQ(goals, 3) << logs();
  char reaction[200];
  std::snprintf(reaction, sizeof reaction, "%lld of %d fragments refused by the socket filter, daemon running, %d/3 goals%s",
                static_cast<long long>(end.rejected_foreign - before.rejected_foreign), 2 * kPairs, goals,
                a.number > 1 ? (" (attempt " + std::to_string(a.number) + ")").c_str() : "");
  expectInvariants(a.summary, reaction);
}

TEST_F(HumanInputFaults, TimestampsFromTheFutureAreRejected) {
  COSMIK_RUN_IN_PRIVATE_NETNS();
  expectRejected("human_future_utime", [](human_capsules_t& h) { h.utime += 3'600'000'000LL; }, 40, 10ms, "in the future");
}

TEST_F(HumanInputFaults, TimestampsFromTheDistantPastAreRejected) {
  COSMIK_RUN_IN_PRIVATE_NETNS();
  expectRejected("human_past_utime", [](human_capsules_t& h) { h.utime = 1; }, 40, 10ms, "stale on arrival");
}

TEST_F(HumanInputFaults, ATenKilohertzFloodLeavesTheLoopsOnTime) {
  COSMIK_RUN_IN_PRIVATE_NETNS();
  status_t at_flood, after, end;
  double t0 = 0.0, t1 = 0.0, flood_steal_ms = 0.0, missed_bound = 0.0, late_s = 0.0;
  int sent = 0;
  std::size_t states = 0, plans = 0;
  std::int64_t missed_cycles = 0;
  const Attempt a = attemptUntilItStands([&](Attempt& attempt) {
    startMoving("human_flood", {});
    // One of the estimator's frames repeated at 10 kHz, unchanged (a relay gone wrong), for 3 s
    // on top of the estimator's own 25 Hz.
    const std::optional<human_capsules_t> frame = obs().human();
    ASSERT_TRUE(frame.has_value()) << "no human frame seen";
    const std::vector<std::uint8_t> bytes = encoded(*frame);
    at_flood = *obs().status();
    t0 = DaemonObserver::now();
    sent = 0;
    auto next = std::chrono::steady_clock::now();
    while (DaemonObserver::now() - t0 < 3.0) {
      obs().lcm().publish("COSMIK_HUMAN_CAPSULES", bytes.data(), static_cast<unsigned>(bytes.size()));
      ++sent;
      next += 100us;
      std::this_thread::sleep_until(next);
    }
    t1 = DaemonObserver::now();
    states = 0;
    for (const StateRecord& r : obs().states()) states += r.t_s >= t0 && r.t_s <= t1 ? 1 : 0;
    plans = 0;
    for (double t : obs().planTimes()) plans += t >= t0 && t <= t1 ? 1 : 0;
    after = *obs().status();
    // A millisecond the hypervisor takes from the torque thread's CPU is a cycle lost whatever
    // the daemon does: the flood may cost at most 30 more than the steal time of its 3 s.
    flood_steal_ms = obs().steal().stealMsBetween(t0, t1);
    missed_cycles = after.missed_cycles - at_flood.missed_cycles;
    missed_bound = 30.0 + flood_steal_ms;
    attempt.summary = pickPlaceSummary(kThreeGoals);
    end = *obs().status();
    attempt.spoilt = static_cast<double>(missed_cycles) > missed_bound;
    // The estimator's own frames must stay fresh after the flood for the goals to mean anything:
    // cosmik-human shares the two cores with everything here, and once seen to fall seconds
    // behind its own capture times the daemon rightly held the arm on stale data.
    late_s = obs().latestHumanArrival(t1 + 0.5, DaemonObserver::now(), frame->utime);
    const double max_age_s = 0.25;  // human.max_age_ms: the default, which daemon/cosmikd_sim.yaml keeps
    if (late_s > max_age_s && attempt.summary.value("goals_reached", 0) != 3) {
      char why[120];
      std::snprintf(why, sizeof why, "cosmik-human's frames came up to %.2f s after their capture (after the flood): the estimator fell behind",
                    late_s);
      attempt.repeat_because = why;
    }
  });
  EXPECT_GT(sent / (t1 - t0), 5000.0) << "the flood itself was too slow to mean anything";
  // robot_state_t at >= 100 Hz, at most a few missed torque cycles (the host stalls of this
  // shared machine), no fault.
  // The flood's sender shares the two cores with the planner here: a planner late past its
  // heartbeat makes the loop stop the arm (the planner-stall row's reaction), which is reported.
  EXPECT_GT(states / (t1 - t0), 100.0);
  const bool heartbeat_lost = (obs().flagsBetween(t0, t1 + 0.1) & status_t::FAULT_PLANNER_HEARTBEAT) != 0;
  if (heartbeat_lost) allowContactWithTheArmAtRest();
  EXPECT_LE(static_cast<double>(missed_cycles), missed_bound) << "steal in the flood's 3 s: " << flood_steal_ms << " ms";
  // Repeats are not newer than what the daemon has: refused, so they cannot replace a newer frame.
  EXPECT_GT(after.rejected_human_capsules - at_flood.rejected_human_capsules, sent * 9 / 10);
  EXPECT_EQ(end.fault_flags & ~(+status_t::FAULT_HUMAN_DATA_STALE | +status_t::FAULT_PLANNER_HEARTBEAT), 0) << end.fault_text;
  const int goals = a.summary.value("goals_reached", 0);
  EXPECT_EQ(goals, 3) << logs();
  char reaction[320];
  std::snprintf(reaction, sizeof reaction,
                "%.0f Hz for 3 s, repeats refused: robot_state %.0f Hz, plans %.0f Hz%s, %lld missed cycles (%.0f ms of steal), "
                "loop p99 %.0f us, %s, %d/3 goals, estimator frames at most %.0f ms late after it (attempt %d)",
                sent / (t1 - t0), states / (t1 - t0), plans / (t1 - t0), heartbeat_lost ? " (planner heartbeat lost: arm stopped)" : "",
                static_cast<long long>(missed_cycles), flood_steal_ms, after.loop_latency_p99_s * 1e6,
                end.fault_text.empty() ? "no fault" : end.fault_text.c_str(), goals, late_s * 1e3, a.number);
  expectInvariants(a.summary, reaction);
}

// ---- Host -------------------------------------------------------------------------------------

// ---- The safety layer ----------------------------------------------------------------------

/// The first cycle of a black-box log whose contact_joint is set: its time [us] and the joint.
std::pair<std::int64_t, int> firstContactCycle(const std::string& path) {
  lcm_eventlog_t* log = lcm_eventlog_create(path.c_str(), "r");
  if (log == nullptr) return {-1, -1};
  std::pair<std::int64_t, int> found{-1, -1};
  while (lcm_eventlog_event_t* e = lcm_eventlog_read_next_event(log)) {
    black_box_cycle_t c;
    if (c.decode(e->data, 0, e->datalen) > 0 && c.contact_joint >= 0 && found.first < 0) found = {c.utime, c.contact_joint};
    lcm_eventlog_free_event(e);
  }
  lcm_eventlog_destroy(log);
  return found;
}

/// cosmik-simarm's --contact-log: (CLOCK_MONOTONIC ns, force N) of every step in contact.
std::vector<std::pair<std::int64_t, double>> simarmContacts(const std::string& path) {
  std::vector<std::pair<std::int64_t, double>> out;
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);  // header
  while (std::getline(in, line)) {
    double t_s = 0.0, force = 0.0;
    long long ns = 0;
    if (std::sscanf(line.c_str(), "%lf,%lf,%lld", &t_s, &force, &ns) == 3) out.emplace_back(ns, force);
  }
  return out;
}

using SafetyFaults = FaultRow;

TEST_F(SafetyFaults, AWallTheArmDoesNotKnowOfIsFeltWithinMillisecondsAndTheArmStopsAndHolds) {
  COSMIK_RUN_IN_PRIVATE_NETNS();
  // A thin wall between the bins in the simulated world only (neither the planner's scene nor a
  // person): the arm runs into it between the bins and its momentum observer feels the contact.
  const std::string contact_log =
      (std::filesystem::temp_directory_path() / ("cosmik_wall_contact_" + std::to_string(::getpid()) + ".csv")).string();
  StackOptions o;
  o.human_script = "";
  o.config_edits = {{"  stale_policy: stop\n", "  stale_policy: stop\n  required: false      # nobody in this row\n"}};
  o.simarm_args = {"--obstacle", "box:0.6,0.0,0.225,0.15,0.02,0.125", "--contact-log", contact_log};
  startMoving("wall_contact", o);
  const double t_flag = timeWhen([](const status_t& s) { return flagged(s, status_t::FAULT_CONTACT); }, 30s);
  ASSERT_GT(t_flag, 0.0) << "no contact detected\n" << logs();
  std::this_thread::sleep_for(1s);  // the black box writes 0.5 s after the contact
  const status_t s = *obs().status();
  EXPECT_GE(s.contact_joint, 0);
  EXPECT_EQ(s.contacts, 1);
  EXPECT_EQ(s.fault_joint, s.contact_joint);
  ASSERT_FALSE(s.black_box_path.empty()) << "no black box written for the contact\n" << logs();
  const std::string box = (std::filesystem::path(stack().config()).parent_path() / "black_box" /
                           std::filesystem::path(s.black_box_path).filename()).string();
  const auto [detected_us, joint] = firstContactCycle(box);
  ASSERT_GE(detected_us, 0) << "no contact cycle in " << box;
  EXPECT_EQ(joint, s.contact_joint);
  // Held where it stopped: no robot state moves once the stop has settled.
  double fastest_after = 0.0;
  for (const StateRecord& r : since(obs().states(), t_flag + 0.3)) fastest_after = std::max(fastest_after, r.maxJointSpeed());
  EXPECT_LT(fastest_after, kRestSpeed_rad_s) << "the arm did not stop and hold after the contact";
  tearDownStack();  // simarm writes its contact log as it goes; stopped, it is complete
  const std::vector<std::pair<std::int64_t, double>> touches = simarmContacts(contact_log);
  std::filesystem::remove(contact_log);
  ASSERT_FALSE(touches.empty()) << "the simulated arm never touched the wall";
  const double latency_ms = static_cast<double>(detected_us * 1000 - touches.front().first) * 1e-6;
  double force_at_detection_N = 0.0, peak_N = 0.0;
  for (const auto& [ns, force] : touches) {
    if (ns <= detected_us * 1000) force_at_detection_N = force;
    peak_N = std::max(peak_N, force);
  }
  std::printf("contact: felt %.1f ms after the first touch, on joint %d, %.1f N at detection (peak %.1f N), estimate %.2f N m\n",
              latency_ms, joint + 1, force_at_detection_N, peak_N, s.contact_torque_Nm);
  EXPECT_GE(latency_ms, 0.0);
  EXPECT_LE(latency_ms, 30.0);
}

using HostFaults = CanFaults;

TEST_F(HostFaults, StallsOfTheTorqueCpuCostNoMotorReplies) {
  COSMIK_RUN_IN_PRIVATE_NETNS();
  // A VM's host takes a CPU away for milliseconds at a time (steal time), here emulated on CPU 0
  // by a SCHED_FIFO 99 thread spinning 3-10 ms every 70-130 ms. The simulated motors share that
  // CPU with the torque thread at a higher priority (daemon/cosmikd_sim.yaml), so every stall
  // holds off both together: the torque loop skips cycles, but no command goes unanswered, as
  // with real motors, whose controllers no host stall reaches. A simulated arm on a CPU of its
  // own misses every reply due while that CPU is stalled: with 5-30 ms bursts on its CPU, the
  // 1 % loss row faulted on missed replies within a second in each of 4 attempts.
  // The loop either rides through the stalls or stops on a torque or velocity limit: the
  // motors run on with the last command while the loop is held off, and the first command
  // after a stall asks the PD for the distance the reference moved meanwhile at once.
  constexpr std::int32_t kLimitStop = +status_t::FAULT_TORQUE_LIMIT | +status_t::FAULT_VELOCITY_LIMIT;
  status_t before, after;
  double t_stalls = 0.0, busy_ms = 0.0;
  int bursts = 0;
  const Attempt a = attemptUntilItStands([&](Attempt& attempt) {
    StackOptions o;
    o.human_script = "bins";
    startMoving("torque_cpu_stalls", o);
    before = *obs().status();
    t_stalls = DaemonObserver::now();
    CpuStaller staller(0, StallPattern{});
    ASSERT_TRUE(staller.realtime()) << staller.error();
    attempt.summary = pickPlaceSummary(kThreeGoals);
    staller.stop();
    bursts = staller.bursts();
    busy_ms = staller.busyMs();
    after = *obs().status();
    attempt.stands = flagged(after, kLimitStop);
  });
  const bool limit_stop = flagged(after, kLimitStop);
  const std::int64_t skipped = after.missed_cycles - before.missed_cycles;
  const std::int64_t missed = after.can_missed_replies - before.can_missed_replies;
  const std::int64_t asked = (after.loop_cycles - before.loop_cycles) * robot().model.dof();
  EXPECT_GE(skipped, 10) << "the stalls did not reach the torque thread";
  EXPECT_LE(missed * 1000, asked) << missed << " of " << asked << " replies missed: the motors were held off alone";
  std::string outcome;
  if (limit_stop) {
    outcome = expectFaultStop(kLimitStop, -1, t_stalls, 1s);
    allowVelocityOvershoot();
  } else {
    EXPECT_EQ(after.fault_flags & ~+status_t::FAULT_PLANNER_HEARTBEAT, 0) << after.fault_text << "\n" << logs();
    EXPECT_EQ(a.summary.value("goals_reached", 0), 3) << logs();
    outcome = "no fault, " + std::to_string(a.summary.value("goals_reached", 0)) + "/3 goals";
  }
  char reaction[320];
  std::snprintf(reaction, sizeof reaction, "%d stalls of CPU 0, %.1f s in all: %lld torque cycles skipped, %lld of %lld replies missed; %s",
                bursts, 1e-3 * busy_ms, static_cast<long long>(skipped), static_cast<long long>(missed),
                static_cast<long long>(asked), outcome.c_str());
  expectInvariants(a.summary, reaction);
}

// ---- Process ----------------------------------------------------------------------------------

using ProcessFaults = FaultRow;

TEST_F(ProcessFaults, SigtermMidMotionStopsTheArmDisablesTheMotorsAndExitsZero) {
  COSMIK_RUN_IN_PRIVATE_NETNS();
  startMoving("sigterm", {}, 0.6);
  allowContactWithTheArmAtRest();
  const double t_term = DaemonObserver::now();
  const int rc = stack().daemon().stop(SIGTERM, 10s);
  const double t_exit = DaemonObserver::now();
  EXPECT_EQ(rc, 0) << logs();
  EXPECT_LT(t_exit - t_term, 4.0);
  // The published states after SIGTERM show the deceleration to rest before the disable.
  const std::vector<StateRecord> after = since(obs().states(), t_term);
  const auto disabled = std::find_if(after.begin(), after.end(), [](const StateRecord& r) { return r.mode == kDisabled; });
  ASSERT_NE(disabled, after.end()) << "no robot_state_t in mode DISABLED before exit\n" << logs();
  ASSERT_NE(disabled, after.begin()) << "no robot_state_t between the stop and the disable";
  EXPECT_LE(speedAtDisable(disabled), 1.5 * kRestSpeed_rad_s) << "disabled while still moving";
  for (auto it = after.begin(); it != disabled; ++it) EXPECT_NE(it->mode, kFault);
  // The simulated motors were disabled by the daemon, not by their timeout.
  stack().simarm().stop(SIGTERM, 2s);
  const std::string sim = stack().simarm().log();
  EXPECT_NE(sim.find("panda_joint1=disabled"), std::string::npos) << sim;
  EXPECT_EQ(sim.find("comm-loss"), std::string::npos) << "a motor timed out instead of being disabled\n" << sim;
  char reaction[160];
  std::snprintf(reaction, sizeof reaction, "at rest and disabled %.2f s after SIGTERM, exit 0 after %.2f s",
                disabled->t_s - t_term, t_exit - t_term);
  expectInvariants(pickPlaceSummary(5s), reaction, t_exit - 0.1);
}

/// The joint positions in cosmik-simarm's summary line ("q [rad] a,b,c,...").
std::vector<double> simarmFinalQ(const std::string& log) {
  std::vector<double> q;
  const auto at = log.rfind("q [rad] ");
  if (at == std::string::npos) return q;
  std::istringstream in(log.substr(at + 8));
  double v = 0.0;
  while (in >> v) {
    q.push_back(v);
    if (in.peek() != ',') break;
    in.get();
  }
  return q;
}

TEST_F(ProcessFaults, SigkillMidMotionLeavesTheMotorsToTheirTimeout) {
  COSMIK_RUN_IN_PRIVATE_NETNS();
  // Nothing in the daemon runs after SIGKILL: the motors' own communication timeout (50 ms in
  // the simulated arm; systemd/README.md says how to set it on the real ones) disables them and
  // the brakes hold the arm where it is.
  StackOptions o;
  o.simarm_comm_timeout_ms = 50;
  startMoving("sigkill", o, 0.6);
  allowContactWithTheArmAtRest();
  const StateRecord last = obs().states().back();
  EXPECT_EQ(stack().daemon().stop(SIGKILL, 2s), -SIGKILL);
  const double t_kill = DaemonObserver::now();
  std::this_thread::sleep_for(500ms);
  stack().simarm().stop(SIGTERM, 2s);
  const std::string sim = stack().simarm().log();
  for (const auto& j : robot().model.joints)
    EXPECT_NE(sim.find(j.name + "=disabled(comm-loss x1)"), std::string::npos) << j.name << " did not time out\n" << sim;
  const std::vector<double> q = simarmFinalQ(sim);
  ASSERT_EQ(q.size(), static_cast<std::size_t>(robot().model.dof())) << sim;
  double moved = 0.0;
  for (std::size_t j = 0; j < q.size(); ++j) {
    const model::JointLimits& l = robot().model.joints[j].limits;
    EXPECT_GE(q[j], l.q_min_rad);
    EXPECT_LE(q[j], l.q_max_rad);
    moved = std::max(moved, std::abs(q[j] - last.q_rad[j]));
  }
  // At <= 1 rad/s for the last state's age, the 50 ms timeout and the brakes' engagement.
  EXPECT_LT(moved, 0.15) << "the arm kept moving after the daemon died";
  char reaction[160];
  std::snprintf(reaction, sizeof reaction,
                "every motor disabled by its 50 ms timeout, brakes held; joints moved at most %.3f rad after the last state",
                moved);
  expectInvariants(pickPlaceSummary(5s), reaction, t_kill);
}

TEST_F(ProcessFaults, ASecondCosmikdOnTheSameBusIsRefusedAndTheFirstGoesOn) {
  COSMIK_RUN_IN_PRIVATE_NETNS();
  // The same config started again mid-motion (an operator's slip, a second unit): it must not
  // touch the bus. It is refused at its start with the bus and the first daemon named, and the
  // first one does not notice.
  status_t before, end;
  std::optional<int> rc;
  int code = 0;
  std::string log;
  const Attempt a = attemptUntilItStands([&](Attempt& attempt) {
    startMoving("second_cosmikd", {});
    before = *obs().status();
    const std::string second_log = (stack().dir() / "cosmikd_second.log").string();
    ChildProcess second({binary("cosmikd"), "--config", stack().config()}, second_log);
    rc = second.waitFor(20s);
    code = rc ? *rc : second.stop(SIGKILL, 2s);
    log = second.log();
    attempt.summary = pickPlaceSummary(kThreeGoals);
    end = *obs().status();
  });
  EXPECT_TRUE(rc.has_value()) << "the second cosmikd kept running\n" << log;
  EXPECT_EQ(code, 1) << log;
  const std::string holder = "bus arm0: CAN bus loopback:cosmik-arm already has a master: pid " +
                             std::to_string(stack().daemon().pid()) + " (" + binary("cosmikd");
  EXPECT_NE(log.find("start-up failed: " + holder), std::string::npos) << log;
  EXPECT_EQ(log.find("] ready:"), std::string::npos) << "must never report ready\n" << log;
  EXPECT_TRUE(stack().daemon().running()) << logs();
  EXPECT_EQ(end.fault_flags & ~(+status_t::FAULT_HUMAN_DATA_STALE | +status_t::FAULT_PLANNER_HEARTBEAT), 0) << end.fault_text;
  EXPECT_EQ(end.can_unexpected_frames, before.can_unexpected_frames) << "the second daemon put frames on the bus";
  const int goals = a.summary.value("goals_reached", 0);
  EXPECT_EQ(goals, 3) << logs();
  const auto failed_at = log.find("start-up failed");
  const std::string first_line =
      failed_at == std::string::npos ? log.substr(0, 200) : log.substr(failed_at, log.find('\n', failed_at) - failed_at);
  char reaction[400];
  std::snprintf(reaction, sizeof reaction, "the second exits %d: '%.200s'; the first: %s, %d/3 goals (attempt %d)", code,
                first_line.c_str(), end.fault_text.empty() ? "no fault" : end.fault_text.c_str(), goals, a.number);
  expectInvariants(a.summary, reaction);
}

}  // namespace
}  // namespace cosmik::test
