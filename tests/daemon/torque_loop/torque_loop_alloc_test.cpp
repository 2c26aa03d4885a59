// Proves that the torque loop's cycle, and runTorqueLoop around it, do not touch the
// heap. The counting operator new (cosmik_test_allocation_counter) affects the whole executable: own binary.
#include <atomic>
#include <cstdint>
#include <optional>
#include <thread>

#include <gtest/gtest.h>

#include "daemon/torque_loop/run_torque_loop.hpp"
#include "tests/daemon/torque_loop/loop_rig.hpp"
#include "tests/support/allocation_counter.hpp"


namespace cosmik::daemon::testing {
namespace {

TEST(TorqueLoopAllocation, TheCounterSeesAnAllocation) {
  std::uint64_t seen = 0;
  std::uint64_t* p = nullptr;
  {
    cosmik::test::AllocationCounter counter;
    p = new std::uint64_t(7);
    seen = counter.count();
  }
  delete p;
  EXPECT_EQ(seen, 1u);
}

TEST(TorqueLoopAllocation, TenThousandCyclesThroughEveryModeAllocateNothing) {
  LoopRig rig;
  const CosineShuttle shuttle{qReady(), 0.3, rig.nowS()};
  std::uint64_t stopping = 0, tracking = 0, fault = 0;
  std::optional<cosmik::test::AllocationCounter> counter;
  counter.emplace();
  for (int k = 0; k < 10'000; ++k) {
    // 0-6 s tracking with replanning, interrupted at 3 s by the planner's stop (stop, hold,
    // then tracking again), then the planner falls silent (stop, hold), then a motor misses
    // replies (fault, disable).
    if (k < 6000 && k % 20 == 0) {
      rig.beat();
      rig.publishPlan(shuttle);
    }
    if (k == 3010) rig.publishStop();
    if (k == 8000) rig.io.drop_reply[3] = true;
    rig.cycle();
    tracking += rig.last.mode == LoopMode::kTracking;
    stopping += rig.last.mode == LoopMode::kStopping;
    fault += rig.last.mode == LoopMode::kFault;
  }
  const std::uint64_t allocations = counter->count();
  counter.reset();
  EXPECT_EQ(allocations, 0u);
  EXPECT_GT(tracking, 5000u);
  EXPECT_GT(stopping, 0u);
  EXPECT_GT(fault, 0u);
  EXPECT_EQ(rig.last.mode, LoopMode::kDisabled);
  EXPECT_EQ(rig.last.counters.cycles, 10'000u);
}

TEST(TorqueLoopAllocation, SpeedAndSeparationMonitoringOfAFullHumanFrameAllocatesNothing) {
  LoopRig rig;
  const CosineShuttle shuttle{qReady(), 0.3, rig.nowS()};
  // The frame's capacity of capsules in a wall beside the arm, close enough to slow it.
  HumanFrame frame;
  frame.n = kMaxHumanCapsules;
  for (int i = 0; i < frame.n; ++i) {
    WorldCapsule& c = frame.capsules[static_cast<std::size_t>(i)];
    c.p_a_m = {0.55, -0.5 + 0.015 * i, 0.1};
    c.p_b_m = {0.55, -0.5 + 0.015 * i, 0.7};
    c.radius_m = 0.03;
  }
  std::optional<cosmik::test::AllocationCounter> counter;
  counter.emplace();
  for (int k = 0; k < 3000; ++k) {
    if (k % 20 == 0) {
      rig.beat();
      rig.publishPlanAlongPath(shuttle);
    }
    if (k % 10 == 0) {
      frame.capture_ns = frame.receive_ns = rig.now();
      rig.humans->writeFromWriter(frame);
    }
    rig.cycle();
  }
  const std::uint64_t allocations = counter->count();
  counter.reset();
  EXPECT_EQ(allocations, 0u);
  EXPECT_GT(rig.last.counters.scaled_cycles, 0u);
  EXPECT_LT(rig.last.safety.separation_m, 0.3);
}

TEST(TorqueLoopAllocation, AContactItsHoldAndItsClearingAllocateNothing) {
  LoopRig rig;
  const CosineShuttle shuttle{qReady(), 0.3, rig.nowS()};
  rig.replan(shuttle, 500);
  std::optional<cosmik::test::AllocationCounter> counter;
  counter.emplace();
  // 10 N m the motor reports and the model cannot explain: the observer's external torque.
  rig.io.tau_bias_Nm[1] = 10.0;
  rig.replan(shuttle, 200);
  rig.io.tau_bias_Nm[1] = 0.0;
  rig.replan(shuttle, 200);
  // Cleared, and a plan that holds the arm where it stopped is followed again.
  rig.loop.requestClearContactFromNonRT();
  const Eigen::VectorXd q_stop = Eigen::Map<const Eigen::VectorXd>(rig.last.q_rad.data(), 7);
  const auto still = [&q_stop](double, RefState& out) {
    out.q = q_stop;
    out.v.setZero();
    out.a.setZero();
  };
  rig.replan(still, 200);
  const std::uint64_t allocations = counter->count();
  counter.reset();
  EXPECT_EQ(allocations, 0u);
  EXPECT_EQ(rig.last.counters.contacts, 1u);
  EXPECT_EQ(rig.last.fault_reason, FaultReason::kNone);
  EXPECT_EQ(rig.last.mode, LoopMode::kTracking);
}

TEST(TorqueLoopAllocation, ASecondMasterFaultAndItsStopAllocateNothing) {
  LoopRig rig;
  const CosineShuttle shuttle{qReady(), 0.3, rig.nowS()};
  rig.replan(shuttle, 500);
  std::optional<cosmik::test::AllocationCounter> counter;
  counter.emplace();
  rig.io.health_state.second_master_joint = 1;
  for (int k = 0; k < 2000; ++k) rig.cycle();
  const std::uint64_t allocations = counter->count();
  counter.reset();
  EXPECT_EQ(allocations, 0u);
  EXPECT_EQ(rig.last.fault_reason, FaultReason::kSecondMaster);
  EXPECT_EQ(rig.last.mode, LoopMode::kDisabled);
}

TEST(TorqueLoopAllocation, RunTorqueLoopDrivesTheLoopFromThePeriodicLoopWithoutAllocating) {
  LoopRig rig;
  rt::PeriodicLoopConfig pc;
  pc.max_cycles = 500;
  rt::PeriodicLoop periodic(pc);
  std::atomic<bool> stop{false};
  std::optional<cosmik::test::AllocationCounter> counter;
  counter.emplace();
  const std::uint64_t cycles = runTorqueLoop(rig.loop, periodic, stop);
  const std::uint64_t allocations = counter->count();
  counter.reset();
  EXPECT_EQ(allocations, 0u);
  EXPECT_EQ(cycles, 500u);
  EXPECT_EQ(rig.loop.cyclesFromAnyThread(), 500u);
  EXPECT_EQ(rig.io.exchanges, 500u);
  EXPECT_EQ(rig.loop.modeFromAnyThread(), LoopMode::kHold);
}

TEST(TorqueLoopAllocation, RunTorqueLoopReturnsWhenTheStopFlagIsSet) {
  LoopRig rig;
  rt::PeriodicLoop periodic(rt::PeriodicLoopConfig{});
  std::atomic<bool> stop{false};
  std::uint64_t cycles = 0;
  std::thread runner([&] { cycles = runTorqueLoop(rig.loop, periodic, stop); });
  while (rig.loop.cyclesFromAnyThread() < 50) std::this_thread::yield();
  stop.store(true);
  runner.join();
  EXPECT_GE(cycles, 50u);
  EXPECT_EQ(cycles, rig.loop.cyclesFromAnyThread());
  // Already set: returns at once without a cycle.
  EXPECT_EQ(runTorqueLoop(rig.loop, periodic, stop), 0u);
}

}  // namespace
}  // namespace cosmik::daemon::testing
