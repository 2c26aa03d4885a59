// FeedbackPlausibility on scripted joint motion as the Damiao codec reports it: positions and
// velocities quantised to their codes, cycles of 1 ms, replies that go missing.
#include "daemon/torque_loop/feedback_plausibility.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <functional>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include "tests/support/allocation_counter.hpp"

namespace cosmik::daemon {
namespace {

constexpr int kDof = 7;
constexpr std::int64_t kPeriodNs = 1'000'000;
// The Panda's limits.
constexpr std::array<double, kDof> kAMax{15.0, 7.5, 10.0, 12.5, 15.0, 20.0, 20.0};
constexpr std::array<double, kDof> kVMax{2.175, 2.175, 2.175, 2.175, 2.61, 2.61, 2.61};
// One code at the joint (drivers/arm/panda_sim_arm.yaml): DM8009 behind 2:1 on joints 1-4,
// DM4340 direct on 5-7; position 16 bit over +-12.5 rad, velocity 12 bit over +-45 / +-10 rad/s.
constexpr std::array<double, kDof> kPositionCode{25.0 / 65535 / 2, 25.0 / 65535 / 2, 25.0 / 65535 / 2, 25.0 / 65535 / 2,
                                                 25.0 / 65535, 25.0 / 65535, 25.0 / 65535};
constexpr std::array<double, kDof> kVelocityCode{90.0 / 4095 / 2, 90.0 / 4095 / 2, 90.0 / 4095 / 2, 90.0 / 4095 / 2,
                                                 20.0 / 4095, 20.0 / 4095, 20.0 / 4095};

double quantised(double x, double code) { return std::round(x / code) * code; }

/// A joint's true motion at time t: position and velocity. [rad], [rad/s]
struct JointState {
  double q = 0.0, v = 0.0;
};
using Motion = std::function<JointState(int joint, double t_s)>;

/// Cycles a FeedbackPlausibility through `motion` as the motors would report it, with the
/// reference `reference` (same signature; its q is sent).
/// The bounds below are worked out for a 3 mrad jump tolerance (tighter than the default): the
/// edges of the checks, not the defaults, are what these tests pin down.
PlausibilityConfig tight() {
  PlausibilityConfig c;
  c.jump_tolerance_rad = 0.003;
  return c;
}

class Rig {
 public:
  explicit Rig(const PlausibilityConfig& config = tight()) : check(config, kAMax) {}

  FeedbackPlausibility check;
  arm::JointFeedback fb{};
  std::array<double, kDof> q_ref{};
  std::int64_t t_ns = 0;
  std::array<bool, kDof> drop{};          ///< joint's reply missing this cycle
  std::array<double, kDof> q_offset{};    ///< added to the reported position. [rad]
  std::array<bool, kDof> frozen{};        ///< joint's reported position stays where it was
  bool with_reference = true;

  [[nodiscard]] double tS() const { return static_cast<double>(t_ns) * 1e-9; }

  /// One cycle: measure `motion` at t, report it (quantised), check, advance t.
  PlausibilityFault cycle(const Motion& motion, const Motion& reference) {
    for (int j = 0; j < kDof; ++j) {
      const auto s = static_cast<std::size_t>(j);
      const JointState x = motion(j, tS());
      fb.fresh[s] = !drop[s];
      if (drop[s]) continue;  // the driver keeps the last reply's values
      fb.q_rad[s] = frozen[s] ? fb.q_rad[s] : quantised(x.q + q_offset[s], kPositionCode[s]);
      fb.v_rad_s[s] = quantised(x.v, kVelocityCode[s]);
      q_ref[s] = reference(j, tS()).q;
    }
    const PlausibilityFault f =
        check.check(t_ns, fb, with_reference ? std::span<const double>(q_ref.data(), kDof) : std::span<const double>());
    t_ns += kPeriodNs;
    return f;
  }
  PlausibilityFault cycle(const Motion& motion) { return cycle(motion, motion); }

  /// Runs `cycles` cycles; returns the first fault (and the cycle it came in, in `at`).
  PlausibilityFault run(int cycles, const Motion& motion, const Motion& reference, int* at = nullptr) {
    for (int k = 0; k < cycles; ++k) {
      const PlausibilityFault f = cycle(motion, reference);
      if (f.any()) {
        if (at != nullptr) *at = k;
        return f;
      }
    }
    return {};
  }
  PlausibilityFault run(int cycles, const Motion& motion, int* at = nullptr) { return run(cycles, motion, motion, at); }
};

constexpr std::array<double, kDof> kReady{0.0, -M_PI / 4, 0.0, -3 * M_PI / 4, 0.0, M_PI / 2, M_PI / 4};

JointState still(int j, double) { return {kReady[static_cast<std::size_t>(j)], 0.0}; }

/// Every joint swings about the ready pose at its limits: peak speed v_max, peak acceleration a_max.
JointState swingAtLimits(int j, double t) {
  const auto s = static_cast<std::size_t>(j);
  const double w = kAMax[s] / kVMax[s];
  const double a = kVMax[s] / w;
  return {kReady[s] + a * std::sin(w * t), kVMax[s] * std::cos(w * t)};
}

/// Every joint at constant speed v from the ready pose.
Motion ramp(double v_rad_s, double t0_s = 0.0) {
  return [=](int j, double t) {
    return JointState{kReady[static_cast<std::size_t>(j)] + v_rad_s * std::max(0.0, t - t0_s), t >= t0_s ? v_rad_s : 0.0};
  };
}

std::string describe(const PlausibilityFault& f) {
  return std::string(toString(f.reason)) + " joint " + std::to_string(f.joint) + " value " + std::to_string(f.value_rad) +
         " limit " + std::to_string(f.limit_rad);
}

// ---- encoder jump ------------------------------------------------------------------------------

TEST(FeedbackPlausibility, AJumpOfAFewMilliradiansBeyondWhatTheVelocityAllowsFaultsNamingTheJoint) {
  for (const double v : {0.0, 0.5, 2.0}) {
    Rig rig;
    const Motion motion = ramp(v);
    ASSERT_FALSE(rig.run(200, motion).any()) << v;
    // Allowed per 1 ms cycle: (v + a_max dt)(dt + 1 ms of slack) + 3 mrad, about 2 v dt + 3 mrad:
    // a step of v dt (the motion) plus 4 mrad + 2 v dt faults.
    rig.q_offset[3] = 0.004 + 0.002 * v;
    const PlausibilityFault f = rig.cycle(motion);
    EXPECT_EQ(f.reason, FaultReason::kEncoderJump) << v << ": " << describe(f);
    EXPECT_EQ(f.joint, 3) << v;
    EXPECT_GT(f.value_rad, f.limit_rad);
  }
}

TEST(FeedbackPlausibility, TheJumpBoundIsTheFasterVelocityTimesTheIntervalWithSlackPlusTheTolerance) {
  // Unquantised: the bound is exact. dt = 1 ms, v0 = 1, v1 = 2 rad/s, a_max 12.5 (joint 4):
  // (2 + 12.5 x 0.001)(0.001 + 0.001) + 0.003 = 7.025 mrad.
  const double allowed = (2.0 + 12.5 * 0.001) * 0.002 + 0.003;
  for (const double margin : {-1e-5, 1e-5}) {
    FeedbackPlausibility check(tight(), kAMax);
    arm::JointFeedback fb{};
    for (int j = 0; j < kDof; ++j) fb.fresh[static_cast<std::size_t>(j)] = true;
    fb.v_rad_s[3] = 1.0;
    ASSERT_FALSE(check.check(0, fb, {}).any());
    fb.q_rad[3] = allowed + margin;
    fb.v_rad_s[3] = 2.0;
    const PlausibilityFault f = check.check(kPeriodNs, fb, {});
    EXPECT_EQ(f.any(), margin > 0) << describe(f);
    if (f.any()) {
      EXPECT_EQ(f.joint, 3);
      EXPECT_NEAR(f.limit_rad, allowed, 1e-12);
    }
  }
}

TEST(FeedbackPlausibility, MotionAtTheJointLimitsWithQuantisedFeedbackIsPlausible) {
  Rig rig;
  int at = -1;
  const PlausibilityFault f = rig.run(5000, swingAtLimits, &at);
  EXPECT_FALSE(f.any()) << "cycle " << at << ": " << describe(f);
}

TEST(FeedbackPlausibility, MotionAtVmaxAfterOneToFourMissedRepliesIsPlausible) {
  for (int missed = 1; missed <= 4; ++missed) {
    Rig rig;
    const Motion motion = swingAtLimits;
    // Each joint in turn loses `missed` replies, at every phase of its swing over the run.
    for (int k = 0; k < 4000; ++k) {
      for (int j = 0; j < kDof; ++j) rig.drop[static_cast<std::size_t>(j)] = (k / 10) % 50 == j && k % 10 < missed;
      const PlausibilityFault f = rig.cycle(motion);
      ASSERT_FALSE(f.any()) << missed << " missed, cycle " << k << ": " << describe(f);
    }
  }
}

TEST(FeedbackPlausibility, MissedRepliesWidenTheBoundButAJumpBeyondItStillFaults) {
  Rig rig;
  const Motion motion = ramp(kVMax[1]);
  ASSERT_FALSE(rig.run(100, motion).any());
  rig.drop[1] = true;
  for (int k = 0; k < 4; ++k) ASSERT_FALSE(rig.cycle(motion).any());
  rig.drop[1] = false;
  // 5 ms since the last reply at 2.175 rad/s: 10.9 mrad of motion, 16 mrad allowed; 25 mrad more faults.
  rig.q_offset[1] = 0.025;
  const PlausibilityFault f = rig.cycle(motion);
  EXPECT_EQ(f.reason, FaultReason::kEncoderJump) << describe(f);
  EXPECT_EQ(f.joint, 1);
}

TEST(FeedbackPlausibility, ResetForgetsThePreviousPositions) {
  Rig rig;
  ASSERT_FALSE(rig.run(100, still).any());
  rig.check.reset();
  rig.q_offset[5] = 0.3;  // e.g. the arm moved while the loop was disabled
  EXPECT_FALSE(rig.run(100, still).any());
}

// ---- frozen encoder ----------------------------------------------------------------------------

TEST(FeedbackPlausibility, APositionFrozenWhileTheReferenceMovesFaultsAfterTheWindow) {
  const PlausibilityConfig config = tight();
  Rig rig(config);
  const Motion motion = ramp(0.8, 0.2);  // from rest, then at 0.8 rad/s
  ASSERT_FALSE(rig.run(400, motion).any());
  rig.frozen[2] = true;  // the reported position stops; velocity goes on as measured
  const std::int64_t frozen_at_ns = rig.t_ns;
  int at = -1;
  const PlausibilityFault f = rig.run(1000, motion, &at);
  ASSERT_EQ(f.reason, FaultReason::kEncoderFrozen) << describe(f);
  EXPECT_EQ(f.joint, 2);
  const std::int64_t after_ns = rig.t_ns - kPeriodNs - frozen_at_ns;
  // The stretch began where the position last left the band: up to band / v = 2.5 ms earlier.
  EXPECT_GE(after_ns + 3 * kPeriodNs, config.frozen_window.count()) << "not before the window";
  // At 0.8 rad/s the reference spans 0.05 rad in 63 ms: the window decides.
  EXPECT_LE(after_ns, config.frozen_window.count() + 2 * kPeriodNs);
  EXPECT_GE(f.value_rad, config.frozen_min_reference_motion_rad);
}

TEST(FeedbackPlausibility, ASlowJointWhosePositionCodeStaysPutForManyCyclesIsNotFrozen) {
  // 0.02 rad/s: one code of a direct DM4340 joint (0.38 mrad) every 19 cycles; 0.005 rad/s: one
  // every 76 cycles. The reference runs 5 mrad ahead (a tracking error).
  for (const double v : {0.02, 0.005}) {
    Rig rig;
    const Motion motion = ramp(v);
    const Motion reference = [&](int j, double t) { return JointState{motion(j, t).q + 0.005, v}; };
    int at = -1;
    const PlausibilityFault f = rig.run(10'000, motion, reference, &at);
    EXPECT_FALSE(f.any()) << v << " rad/s, cycle " << at << ": " << describe(f);
  }
}

TEST(FeedbackPlausibility, AnArmHoldingStillUnderGravityIsNotFrozen) {
  Rig rig;
  // A code of noise on every joint now and then; the reference is the hold pose.
  const Motion noisy = [](int j, double t) {
    const auto s = static_cast<std::size_t>(j);
    return JointState{kReady[s] + kPositionCode[s] * std::sin(37.0 * t + j), 0.0};
  };
  int at = -1;
  const PlausibilityFault f = rig.run(10'000, noisy, still, &at);
  EXPECT_FALSE(f.any()) << "cycle " << at << ": " << describe(f);
}

TEST(FeedbackPlausibility, AReferenceThatStopsIsNotFrozen) {
  // 1 rad/s for 0.3 s, then at rest; the joint follows 20 ms behind (a lag as a PD gives).
  const Motion reference = [](int j, double t) {
    const double moving = std::clamp(t, 0.0, 0.3);
    return JointState{kReady[static_cast<std::size_t>(j)] + moving, t >= 0.0 && t < 0.3 ? 1.0 : 0.0};
  };
  const Motion joint = [&](int j, double t) { return reference(j, t - 0.02); };
  Rig rig;
  int at = -1;
  const PlausibilityFault f = rig.run(5000, joint, reference, &at);
  EXPECT_FALSE(f.any()) << "cycle " << at << ": " << describe(f);
}

TEST(FeedbackPlausibility, AJointBlockedForLessThanTheWindowIsLeftToContactDetection) {
  // The reference goes on at v_max while joint 1 is blocked from 0.5 s for 90 ms (contact
  // detection reacts within 30), then the joint moves again, 90 ms behind.
  const Motion reference = ramp(kVMax[0]);
  const Motion blocked = [&](int j, double t) {
    const double held_s = std::clamp(t - 0.5, 0.0, 0.09);
    if (j != 0) return reference(j, t);
    return JointState{reference(j, t - held_s).q, held_s > 0.0 && held_s < 0.09 ? 0.0 : kVMax[0]};
  };
  Rig rig;
  int at = -1;
  const PlausibilityFault f = rig.run(700, blocked, reference, &at);
  EXPECT_FALSE(f.any()) << "cycle " << at << ": " << describe(f);
}

TEST(FeedbackPlausibility, WithoutAReferenceNothingCountsAsFrozen) {
  Rig rig;
  rig.with_reference = false;
  const Motion motion = ramp(1.0);
  ASSERT_FALSE(rig.run(100, motion).any());
  for (int j = 0; j < kDof; ++j) rig.frozen[static_cast<std::size_t>(j)] = true;
  EXPECT_FALSE(rig.run(1000, still, motion).any());
}

// ---- start pose --------------------------------------------------------------------------------

PlausibilityConfig expecting(const std::array<double, kDof>& q) {
  PlausibilityConfig c = tight();
  c.expected_start_q_rad.emplace();
  for (int j = 0; j < kDof; ++j) (*c.expected_start_q_rad)[static_cast<std::size_t>(j)] = q[static_cast<std::size_t>(j)];
  return c;
}

TEST(FeedbackPlausibility, AStartPoseWithinTheToleranceOfTheLastKnownPosePasses) {
  std::array<double, kDof> last = kReady;
  for (double& q : last) q += 0.04;
  Rig rig(expecting(last));
  EXPECT_FALSE(rig.cycle(still).any());
  EXPECT_TRUE(rig.check.startPoseChecked());
}

TEST(FeedbackPlausibility, AStartPoseBeyondTheToleranceFaultsNamingTheJointFurthestOff) {
  std::array<double, kDof> last = kReady;
  last[2] += 0.08;
  last[4] -= M_PI / 2;  // a lost encoder turn behind a 4:1 stage
  Rig rig(expecting(last));
  const PlausibilityFault f = rig.cycle(still);
  EXPECT_EQ(f.reason, FaultReason::kStartPoseMismatch) << describe(f);
  EXPECT_EQ(f.joint, 4);
  EXPECT_NEAR(f.value_rad, M_PI / 2, 1e-3);
  EXPECT_DOUBLE_EQ(f.limit_rad, 0.05);
}

TEST(FeedbackPlausibility, TheStartPoseIsComparedAtTheFirstCompleteFeedbackOnly) {
  std::array<double, kDof> last = kReady;
  last[6] += 0.2;
  Rig rig(expecting(last));
  rig.drop[0] = true;  // joint 1 not heard yet: no comparison
  EXPECT_FALSE(rig.cycle(still).any());
  EXPECT_FALSE(rig.check.startPoseChecked());
  rig.drop[0] = false;
  const PlausibilityFault f = rig.cycle(still);
  EXPECT_EQ(f.reason, FaultReason::kStartPoseMismatch);
  EXPECT_EQ(f.joint, 6);
  // Once compared, never again (the operator's ENABLE clears the fault).
  rig.check.reset();
  EXPECT_FALSE(rig.run(100, still).any());
}

TEST(FeedbackPlausibility, WithoutALastKnownPoseAnyStartPosePasses) {
  Rig rig;
  EXPECT_FALSE(rig.cycle(still).any());
  EXPECT_TRUE(rig.check.startPoseChecked());
}

// ---- configuration and the real-time contract --------------------------------------------------

TEST(FeedbackPlausibility, InconsistentSettingsAreRefused) {
  const auto refused = [](const std::function<void(PlausibilityConfig&)>& edit) {
    PlausibilityConfig c;
    edit(c);
    EXPECT_THROW(FeedbackPlausibility(c, kAMax), std::invalid_argument);
  };
  refused([](PlausibilityConfig& c) { c.jump_tolerance_rad = 0.0; });
  refused([](PlausibilityConfig& c) { c.jump_timing_slack = std::chrono::nanoseconds(-1); });
  refused([](PlausibilityConfig& c) { c.frozen_window = {}; });
  refused([](PlausibilityConfig& c) { c.frozen_band_rad = 0.06; });
  refused([](PlausibilityConfig& c) { c.start_pose_tolerance_rad = NAN; });
  refused([](PlausibilityConfig& c) { c.expected_start_q_rad.emplace().fill(INFINITY); });
  const std::array<double, 2> bad_a{1.0, 0.0};
  EXPECT_THROW(FeedbackPlausibility(PlausibilityConfig{}, bad_a), std::invalid_argument);
  EXPECT_THROW(FeedbackPlausibility(PlausibilityConfig{}, std::span<const double>()), std::invalid_argument);
  const std::array<double, arm::kMaxJoints + 1> too_many{1, 1, 1, 1, 1, 1, 1, 1, 1};
  EXPECT_THROW(FeedbackPlausibility(PlausibilityConfig{}, too_many), std::invalid_argument);
}

TEST(FeedbackPlausibility, CheckAllocatesNothing) {
  std::array<double, kDof> last = kReady;
  last[0] += 1.0;
  Rig rig(expecting(last));
  const Motion motion = swingAtLimits;
  std::uint64_t faults = 0;
  std::optional<test::AllocationCounter> counter;
  counter.emplace();
  for (int k = 0; k < 10'000; ++k) {
    // The start-pose fault, motion with missed replies, a jump, a frozen joint: every path.
    for (int j = 0; j < kDof; ++j) rig.drop[static_cast<std::size_t>(j)] = k % 97 == j;
    rig.q_offset[3] = k >= 3000 ? 0.1 : 0.0;
    rig.frozen[5] = k >= 6000;
    rig.with_reference = k % 1000 != 0;
    if (rig.cycle(motion).any()) {
      ++faults;
      rig.check.reset();
    }
  }
  const std::uint64_t allocations = counter->count();
  counter.reset();
  EXPECT_EQ(allocations, 0u);
  EXPECT_GE(faults, 3u);
}

}  // namespace
}  // namespace cosmik::daemon
