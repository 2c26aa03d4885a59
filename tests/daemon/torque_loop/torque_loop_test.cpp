#include "daemon/torque_loop/torque_loop.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <random>
#include <stdexcept>
#include <vector>

#include <gtest/gtest.h>

#include "planner/control/brake_plan.hpp"
#include "planner/model/dynamics.hpp"
#include "tests/daemon/torque_loop/loop_rig.hpp"

namespace cosmik::daemon::testing {
namespace {

constexpr int kDof = 7;

/// Constant-acceleration ramp of every joint from `q_start` to velocity `v_peak` at `accel`, then
/// constant velocity.
struct Ramp {
  Eigen::VectorXd q_start;
  double t0_s;
  double accel;
  double v_peak;
  void operator()(double t_s, RefState& out) const {
    const double tau = std::max(0.0, t_s - t0_s);
    const double t_ramp = v_peak / accel;
    for (int j = 0; j < kDof; ++j) {
      if (tau < t_ramp) {
        out.q[j] = q_start[j] + 0.5 * accel * tau * tau;
        out.v[j] = accel * tau;
        out.a[j] = accel;
      } else {
        out.q[j] = q_start[j] + 0.5 * accel * t_ramp * t_ramp + v_peak * (tau - t_ramp);
        out.v[j] = v_peak;
        out.a[j] = 0;
      }
    }
  }
};

Eigen::VectorXd measuredQ(const LoopRig& rig) {
  Eigen::VectorXd q(kDof);
  for (int j = 0; j < kDof; ++j) q[j] = rig.last.q_rad[j];
  return q;
}

/// From a hold, a new plan from where the arm stands is followed at once.
void expectANewPlanResumesTracking(LoopRig& rig) {
  const CosineShuttle shuttle{measuredQ(rig), 0.1, rig.nowS()};
  rig.beat();
  rig.publishPlan(shuttle);
  rig.cycle();
  EXPECT_EQ(rig.last.mode, LoopMode::kTracking);
  EXPECT_EQ(rig.last.plan_sequence, rig.sequence);
}

/// Follows the shuttle with a replanning planner (a plan of 50 x 20 ms every 20 ms, heartbeat
/// with every plan) for `seconds` and returns the largest |q_ref - q| per joint over the run.
Eigen::VectorXd trackShuttle(LoopRig& rig, const CosineShuttle& shuttle, double seconds) {
  Eigen::VectorXd max_err = Eigen::VectorXd::Zero(kDof);
  const int cycles = static_cast<int>(seconds * 1000);
  for (int k = 0; k < cycles; ++k) {
    if (k % 20 == 0) {
      rig.beat();
      rig.publishPlan(shuttle);
    }
    rig.cycle();
    if (k > 0) {
      EXPECT_EQ(rig.last.mode, LoopMode::kTracking) << "cycle " << k;
      for (int j = 0; j < kDof; ++j)
        max_err[j] = std::max(max_err[j], std::abs(rig.last.q_ref_rad[j] - rig.last.q_rad[j]));
    }
  }
  return max_err;
}

/// Tracking error bound from the plant/model mismatch: the rigid-body feed-forward misses the
/// plant's rotor inertia, viscous damping and dry friction, so the PD has to supply
/// d_j = armature a_pk + damping_j v_pk + friction_j; at quasi-static tracking that costs an error
/// of d_j / kp_j. Twice that (plus 0.5 mrad for the zero-order-hold plan sampling) is the bound.
Eigen::VectorXd trackingBound(double amplitude_rad) {
  const sim::PlantConfig plant;
  const control::FollowerGains gains = robotGains();
  const double v_pk = amplitude_rad * M_PI / 4, a_pk = amplitude_rad * M_PI * M_PI / 8;
  Eigen::VectorXd bound(kDof);
  for (int j = 0; j < kDof; ++j) {
    const double d = plant.armature_kgm2[static_cast<std::size_t>(j)] * a_pk + plant.damping_Nms_rad[j] * v_pk + plant.frictionloss_Nm[j];
    bound[j] = 2.0 * d / gains.kp_Nm_rad[j] + 5e-4;
  }
  return bound;
}

class TrackingTest : public ::testing::TestWithParam<PdLocation> {};

TEST_P(TrackingTest, FollowsAScriptedMoveForTenSecondsWithinTheModelMismatchBound) {
  TorqueLoopConfig config;
  config.pd_location = GetParam();
  LoopRig rig(config);
  const CosineShuttle shuttle{qReady(), 0.3, rig.nowS()};
  const Eigen::VectorXd max_err = trackShuttle(rig, shuttle, 10.5);
  const Eigen::VectorXd bound = trackingBound(0.3);
  for (int j = 0; j < kDof; ++j) {
    std::printf("joint %d: max |q_ref - q| = %.3f mrad (bound %.3f mrad)\n", j + 1, 1e3 * max_err[j], 1e3 * bound[j]);
    EXPECT_LT(max_err[j], bound[j]) << "joint " << j;
  }
  EXPECT_EQ(rig.last.counters.rejected_plans, 0u);
  EXPECT_EQ(rig.last.counters.stale_plans, 0u);
  EXPECT_EQ(rig.last.counters.faults, 0u);
  EXPECT_EQ(rig.last.counters.clamps, 0u);
  EXPECT_EQ(rig.last.counters.cycles, 10500u);
  EXPECT_EQ(rig.last.plan_sequence, rig.sequence);
  // The PD location decides what reaches the motor.
  const arm::JointCommand& cmd = rig.io.last_command;
  for (int j = 0; j < kDof; ++j) {
    if (GetParam() == PdLocation::kHost) {
      EXPECT_EQ(cmd.kp_Nm_rad[j], 0.0);
      EXPECT_EQ(cmd.kd_Nms_rad[j], 0.0);
    } else {
      EXPECT_EQ(cmd.kp_Nm_rad[j], robotGains().kp_Nm_rad[j]);
      EXPECT_EQ(cmd.kd_Nms_rad[j], robotGains().kd_Nms_rad[j]);
    }
  }
}

INSTANTIATE_TEST_SUITE_P(PdLocations, TrackingTest, ::testing::Values(PdLocation::kHost, PdLocation::kMotor),
                         [](const auto& info) { return info.param == PdLocation::kHost ? "Host" : "Motor"; });

TEST(TorqueLoop, HoldsWhereItStartedWithoutAPlan) {
  LoopRig rig;
  for (int k = 0; k < 2000; ++k) rig.cycle();
  EXPECT_EQ(rig.last.mode, LoopMode::kHold);
  for (int j = 0; j < kDof; ++j) {
    EXPECT_NEAR(rig.arm.q()[j], qReady()[j], 2e-3) << "joint " << j;
    EXPECT_NEAR(rig.last.q_ref_rad[j], qReady()[j], 2e-3) << "the hold latched the first feedback";
    EXPECT_NEAR(rig.arm.v()[j], 0.0, 1e-3);
  }
  // The hold torque is the gravity torque at the hold position (independent RNEA call).
  model::RneaWorkspace ws(kDof);
  Eigen::VectorXd q_hold(kDof), g(kDof);
  for (int j = 0; j < kDof; ++j) q_hold[j] = rig.last.q_ref_rad[j];
  model::gravityTorque(rig.desc.model, q_hold, g, ws);
  for (int j = 0; j < kDof; ++j) EXPECT_NEAR(rig.last.tau_cmd_Nm[j], g[j], 1.0) << "joint " << j;
}

struct StopRecord {
  double max_ref_decel_ratio = 0;       ///< max_j |a_ref_j| / a_max_j while stopping
  double max_measured_decel_ratio = 0;  ///< same for the measured acceleration over 10 ms windows
  int stopping_cycles = 0;
  bool reached_hold = false;
};

/// Runs until `cycles` and records the stop. `keep_beating`: heartbeat continues.
StopRecord runStop(LoopRig& rig, int cycles, bool keep_beating) {
  StopRecord r;
  std::vector<Eigen::VectorXd> v_hist;
  std::vector<LoopMode> modes;
  const auto& limits = rig.desc.model.joints;
  for (int k = 0; k < cycles; ++k) {
    if (keep_beating) rig.beat();
    rig.cycle();
    Eigen::VectorXd v(kDof);
    for (int j = 0; j < kDof; ++j) v[j] = rig.last.v_rad_s[j];
    v_hist.push_back(v);
    modes.push_back(rig.last.mode);
    if (rig.last.mode == LoopMode::kStopping) {
      ++r.stopping_cycles;
      for (int j = 0; j < kDof; ++j)
        r.max_ref_decel_ratio =
            std::max(r.max_ref_decel_ratio, std::abs(rig.last.a_ref_rad_s2[j]) / limits[j].limits.a_max_rad_s2);
    }
    if (rig.last.mode == LoopMode::kHold && r.stopping_cycles > 0) r.reached_hold = true;
    EXPECT_NE(rig.last.mode, LoopMode::kFault);
  }
  // Measured acceleration from the stop's first cycle on, over 10 ms windows (the PD transients
  // of single cycles are not what the joint limits are about).
  const auto first = std::find(modes.begin(), modes.end(), LoopMode::kStopping) - modes.begin();
  for (std::size_t k = static_cast<std::size_t>(first); k + 10 < v_hist.size(); ++k)
    for (int j = 0; j < kDof; ++j)
      r.max_measured_decel_ratio = std::max(
          r.max_measured_decel_ratio, std::abs(v_hist[k + 10][j] - v_hist[k][j]) / 0.01 / limits[j].limits.a_max_rad_s2);
  return r;
}

// The one PD law, closed by the loop: tau = RNEA(q*, v*, a*) + Kp (q* - q) + Kd (v* - v) from
// this cycle's reference and measurement. Host PD sends it as the torque; motor PD sends the
// feed-forward with the gains, and the loop's tau_cmd is the same law evaluated.
TEST(TorqueLoop, TheTorqueIsTheFeedForwardPlusThePdOfThisCyclesError) {
  for (const PdLocation where : {PdLocation::kHost, PdLocation::kMotor}) {
    TorqueLoopConfig config;
    config.pd_location = where;
    LoopRig rig(config);
    const CosineShuttle shuttle{qReady(), 0.3, rig.nowS()};
    rig.replan(shuttle, 500);
    ASSERT_EQ(rig.last.mode, LoopMode::kTracking);
    Eigen::VectorXd q_ref(kDof), v_ref(kDof), a_ref(kDof), tau_ff(kDof);
    for (int j = 0; j < kDof; ++j) {
      q_ref[j] = rig.last.q_ref_rad[j];
      v_ref[j] = rig.last.v_ref_rad_s[j];
      a_ref[j] = rig.last.a_ref_rad_s2[j];
    }
    model::RneaWorkspace ws(kDof);
    model::inverseDynamics(rig.desc.model, q_ref, v_ref, a_ref, tau_ff, ws);
    const control::FollowerGains g = robotGains();
    const arm::JointCommand& cmd = rig.loop.pendingCommand();
    for (int j = 0; j < kDof; ++j) {
      const double law = tau_ff[j] + g.kp_Nm_rad[j] * (q_ref[j] - rig.last.q_rad[j]) +
                         g.kd_Nms_rad[j] * (v_ref[j] - rig.last.v_rad_s[j]);
      EXPECT_NEAR(rig.last.tau_cmd_Nm[j], law, 1e-9) << "joint " << j;
      if (where == PdLocation::kHost) {
        EXPECT_NEAR(cmd.tau_ff_Nm[j], law, 1e-9) << "joint " << j;
        EXPECT_EQ(cmd.kp_Nm_rad[j], 0.0);
      } else {
        EXPECT_NEAR(cmd.tau_ff_Nm[j], tau_ff[j], 1e-9) << "joint " << j;
        EXPECT_EQ(cmd.kp_Nm_rad[j], g.kp_Nm_rad[j]);
      }
    }
  }
}

class StopTest : public ::testing::TestWithParam<PdLocation> {};

TEST_P(StopTest, StalePlanStopsWithinTheAccelerationLimitsThenHolds) {
  TorqueLoopConfig config;
  config.pd_location = GetParam();
  LoopRig rig(config);
  // One plan: 0.2 s at 5 rad/s^2 to 1 rad/s, then 0.2 s at 1 rad/s; nothing after it.
  const Ramp ramp{qReady(), rig.nowS(), 5.0, 1.0};
  rig.beat();
  rig.publishPlan(ramp, 20);
  const StopRecord r = runStop(rig, 1500, /*keep_beating=*/true);
  std::printf("stale stop: %d cycles, max |a_ref|/a_max = %.3f, max measured |a|/a_max = %.3f\n", r.stopping_cycles,
              r.max_ref_decel_ratio, r.max_measured_decel_ratio);
  EXPECT_EQ(rig.last.counters.stale_plans, 1u);
  EXPECT_EQ(rig.last.counters.heartbeat_losses, 0u);
  EXPECT_TRUE(r.reached_hold);
  EXPECT_GT(r.stopping_cycles, 50);  // 1 rad/s at 0.8 x 7.5 rad/s^2 takes 167 ms on joint 2
  EXPECT_LE(r.max_ref_decel_ratio, rig.loop.config().stop_accel_fraction + 1e-12);
  EXPECT_LE(r.max_measured_decel_ratio, 1.0);
  EXPECT_EQ(rig.last.mode, LoopMode::kHold);
  for (int j = 0; j < kDof; ++j) EXPECT_NEAR(rig.arm.v()[j], 0.0, 5e-3) << "joint " << j;
}

INSTANTIATE_TEST_SUITE_P(PdLocations, StopTest, ::testing::Values(PdLocation::kHost, PdLocation::kMotor),
                         [](const auto& info) { return info.param == PdLocation::kHost ? "Host" : "Motor"; });

TEST(TorqueLoop, HeartbeatLossStopsTheArmThenANewPlanResumesTracking) {
  LoopRig rig;
  const Ramp ramp{qReady(), rig.nowS(), 5.0, 1.0};
  rig.replan(ramp, 200);  // 0.2 s of replanning: at 1 rad/s now
  ASSERT_EQ(rig.last.mode, LoopMode::kTracking);
  // The planner falls silent; its last plan is good for another ~1 s, the heartbeat is not.
  const StopRecord r = runStop(rig, 1000, /*keep_beating=*/false);
  std::printf("heartbeat stop: %d cycles, max |a_ref|/a_max = %.3f, max measured |a|/a_max = %.3f\n",
              r.stopping_cycles, r.max_ref_decel_ratio, r.max_measured_decel_ratio);
  EXPECT_EQ(rig.last.counters.heartbeat_losses, 1u);
  EXPECT_EQ(rig.last.counters.stale_plans, 0u);
  EXPECT_TRUE(r.reached_hold);
  EXPECT_LE(r.max_ref_decel_ratio, rig.loop.config().stop_accel_fraction + 1e-12);
  EXPECT_LE(r.max_measured_decel_ratio, 1.0);
  for (int j = 0; j < kDof; ++j) EXPECT_NEAR(rig.arm.v()[j], 0.0, 5e-3);

  // The heartbeat alone does not restart the old plan; a new plan from the current state does.
  rig.beat();
  for (int k = 0; k < 10; ++k) rig.cycle();
  EXPECT_EQ(rig.last.mode, LoopMode::kHold);
  expectANewPlanResumesTracking(rig);
}

// The planner's stop and the loop's own stops are one stop: control::brakePlan from the
// reference being followed, at stop_accel_fraction of the limits; then the hold where it rests.
// Plans numbered up to the stop are not followed any more, a newer one is.
TEST(TorqueLoop, APlannerStopFollowsTheBrakePlanAndOnlyANewerPlanResumes) {
  LoopRig rig;
  const Ramp ramp{qReady(), rig.nowS(), 5.0, 1.0};
  rig.replan(ramp, 200);
  ASSERT_EQ(rig.last.mode, LoopMode::kTracking);
  const std::uint64_t followed = rig.sequence;

  const std::int64_t t_stop = rig.now();
  RefState from{Eigen::VectorXd::Zero(kDof), Eigen::VectorXd::Zero(kDof), Eigen::VectorXd::Zero(kDof)};
  ramp(rig.nowS(), from);
  std::array<double, kDof> a_stop{};
  for (int j = 0; j < kDof; ++j)
    a_stop[j] = rig.loop.config().stop_accel_fraction * rig.desc.model.joints[static_cast<std::size_t>(j)].limits.a_max_rad_s2;
  control::Plan brake;
  const int rest_after = control::brakePlan(brake, t_stop, {from.q.data(), kDof}, {from.v.data(), kDof}, a_stop, 0.02,
                                            control::kPlanMaxStages);
  ASSERT_GT(rest_after, 1);
  rig.publishStop();
  int stopping = 0;
  double worst_ref_error = 0.0;
  for (int k = 0; k < 1000 && (k == 0 || rig.last.mode == LoopMode::kStopping); ++k) {
    rig.beat();
    const std::int64_t t = rig.now();
    rig.cycle();
    if (rig.last.mode != LoopMode::kStopping) break;
    ++stopping;
    const control::PlanSample ref = control::samplePlan(brake, t);
    for (int j = 0; j < kDof; ++j) worst_ref_error = std::max(worst_ref_error, std::abs(rig.last.q_ref_rad[j] - ref.q_rad[j]));
  }
  EXPECT_LT(worst_ref_error, 1e-9) << "the stop's reference is the brake plan";
  EXPECT_NEAR(stopping, rest_after * 20, 1) << "stopping until the brake plan rests";
  ASSERT_EQ(rig.last.mode, LoopMode::kHold);
  const control::PlanSample rest = control::samplePlan(brake, t_stop + rest_after * 20'000'000);
  for (int j = 0; j < kDof; ++j) EXPECT_NEAR(rig.last.q_ref_rad[j], rest.q_rad[j], 1e-9) << "held where it rests, joint " << j;

  // The plan numbered before the stop (republished) is not followed; a newer one is.
  const Eigen::VectorXd q_now = measuredQ(rig);
  control::Plan old;
  old.sequence = followed;
  old.t_start_ns = rig.now();
  old.dof = kDof;
  old.stages = 50;
  for (int j = 0; j < kDof; ++j) old.q0_rad[j] = q_now[j];
  rig.publishRaw(old);
  for (int k = 0; k < 20; ++k) {
    rig.beat();
    rig.cycle();
  }
  EXPECT_EQ(rig.last.mode, LoopMode::kHold);
  expectANewPlanResumesTracking(rig);
}

/// Publishes a ramp plan from `q_start` at rest whose start lies `age_s` in the past (a planner
/// step that long), with a heartbeat.
void publishLateRamp(LoopRig& rig, const Eigen::VectorXd& q_start, double age_s) {
  const std::int64_t now_ns = rig.t_ns;
  rig.t_ns -= static_cast<std::int64_t>(age_s * 1e9);
  rig.publishPlan(Ramp{q_start, rig.nowS(), 5.0, 1.0});
  rig.t_ns = now_ns;
  rig.beat();
}

/// Runs 0.3 s without a plan: the loop holds the arm at rest; returns the measured q.
Eigen::VectorXd holdAtRest(LoopRig& rig) {
  for (int k = 0; k < 300; ++k) rig.cycle();
  EXPECT_EQ(rig.last.mode, LoopMode::kHold);
  return measuredQ(rig);
}

/// A loop that re-times plans up to 0.4 s old (a slow planner's steps).
TorqueLoopConfig slowPlannerConfig() {
  TorqueLoopConfig config;
  config.max_retime = std::chrono::milliseconds(400);
  return config;
}

// Sampled at its age of 0.3 s, the ramp would be 0.2 rad along at 1 rad/s: beyond
// max_plan_deviation, and a step the PD would answer with an overshoot.
TEST(TorqueLoop, ALatePlanFromRestWhereTheArmHoldsIsFollowedFromItsStart) {
  LoopRig rig(slowPlannerConfig());
  const Eigen::VectorXd q0 = holdAtRest(rig);
  publishLateRamp(rig, q0, 0.3);
  rig.cycle();
  EXPECT_EQ(rig.last.mode, LoopMode::kTracking);
  EXPECT_EQ(rig.last.counters.retimed_plans, 1u);
  EXPECT_EQ(rig.last.counters.rejected_plans, 0u);
  for (int j = 0; j < kDof; ++j) {
    EXPECT_NEAR(rig.last.q_ref_rad[j], q0[j], 1e-9) << "the reference starts where the plan does";
    EXPECT_NEAR(rig.last.v_ref_rad_s[j], 0.0, 1e-9) << "and at rest";
  }
  // 0.1 s on, the reference is the ramp's at 0.1 s: 0.5 * 5 * 0.1^2 = 25 mrad along, at 0.5 rad/s.
  double max_v = 0.0;
  for (int k = 0; k < 100; ++k) {
    rig.beat();
    rig.cycle();
    for (int j = 0; j < kDof; ++j) max_v = std::max(max_v, std::abs(rig.last.v_rad_s[j]));
  }
  for (int j = 0; j < kDof; ++j) {
    EXPECT_NEAR(rig.last.q_ref_rad[j] - q0[j], 0.025, 1e-6) << "joint " << j;
    EXPECT_NEAR(rig.last.v_ref_rad_s[j], 0.5, 1e-6) << "joint " << j;
  }
  std::printf("late plan from rest: max measured |v| %.3f rad/s over 0.1 s (reference 0.5)\n", max_v);
  EXPECT_LT(max_v, 0.6) << "no overshoot from a step in the reference";
}

TEST(TorqueLoop, ALatePlanIsRefusedWhileMovingAndWhenItStartsElsewhere) {
  LoopRig rig(slowPlannerConfig());
  // Held at rest, but the plan starts 0.15 rad away on joint 2.
  Eigen::VectorXd elsewhere = holdAtRest(rig);
  elsewhere[1] += 0.15;
  publishLateRamp(rig, elsewhere, 0.3);
  rig.cycle();
  EXPECT_EQ(rig.last.mode, LoopMode::kHold);
  EXPECT_EQ(rig.last.last_reject_reason, PlanRejectReason::kFarFromState);
  // Tracking at speed: a late plan from rest at the measured q would be a step, so it is refused.
  const CosineShuttle shuttle{measuredQ(rig), 0.3, rig.nowS()};
  static_cast<void>(trackShuttle(rig, shuttle, 0.8));
  ASSERT_EQ(rig.last.mode, LoopMode::kTracking);
  const std::uint64_t followed = rig.last.plan_sequence;
  publishLateRamp(rig, measuredQ(rig), 0.3);
  rig.cycle();
  EXPECT_EQ(rig.last.last_reject_reason, PlanRejectReason::kFarFromState);
  EXPECT_EQ(rig.last.plan_sequence, followed);
  EXPECT_EQ(rig.last.counters.rejected_plans, 2u);
  EXPECT_EQ(rig.last.counters.retimed_plans, 1u) << "only the shuttle's first plan, from rest";
}

TEST(TorqueLoop, APlanFromRestIsReTimedOnlyUpToMaxRetimeAndNeverOnceStale) {
  {  // By default a plan is never re-timed: 40 ms old, it is followed from its age.
    LoopRig rig;
    const Eigen::VectorXd q0 = holdAtRest(rig);
    publishLateRamp(rig, q0, 0.04);
    rig.cycle();
    EXPECT_EQ(rig.last.mode, LoopMode::kTracking);
    EXPECT_EQ(rig.last.counters.retimed_plans, 0u);
    for (int j = 0; j < kDof; ++j) EXPECT_NEAR(rig.last.q_ref_rad[j] - q0[j], 0.5 * 5.0 * 0.04 * 0.04, 2e-4);
  }
  {  // A bound of 50 ms: a plan 0.3 s old is sampled at its age and refused, one 40 ms old re-timed.
    TorqueLoopConfig config;
    config.max_retime = std::chrono::milliseconds(50);
    LoopRig rig(config);
    publishLateRamp(rig, holdAtRest(rig), 0.3);
    rig.cycle();
    EXPECT_EQ(rig.last.mode, LoopMode::kHold);
    EXPECT_EQ(rig.last.last_reject_reason, PlanRejectReason::kFarFromState);
    const Eigen::VectorXd q0 = measuredQ(rig);
    publishLateRamp(rig, q0, 0.04);
    rig.cycle();
    EXPECT_EQ(rig.last.mode, LoopMode::kTracking);
    EXPECT_EQ(rig.last.counters.retimed_plans, 1u);
    for (int j = 0; j < kDof; ++j) EXPECT_NEAR(rig.last.q_ref_rad[j], q0[j], 1e-9);
  }
  {  // A plan past max_plan_age is stale: re-timing would make it young again.
    TorqueLoopConfig config = slowPlannerConfig();
    config.max_plan_age = std::chrono::milliseconds(250);
    LoopRig rig(config);
    const Eigen::VectorXd q0 = holdAtRest(rig);
    publishLateRamp(rig, q0, 0.3);
    for (int k = 0; k < 50; ++k) {
      rig.beat();
      rig.cycle();
    }
    EXPECT_EQ(rig.last.mode, LoopMode::kHold);
    EXPECT_EQ(rig.last.counters.retimed_plans, 0u);
    for (int j = 0; j < kDof; ++j) EXPECT_NEAR(rig.last.q_ref_rad[j], q0[j], 2e-3) << "still holding";
    publishLateRamp(rig, measuredQ(rig), 0.2);
    rig.cycle();
    EXPECT_EQ(rig.last.mode, LoopMode::kTracking);
    EXPECT_EQ(rig.last.counters.retimed_plans, 1u);
  }
}

/// Tracks the shuttle for 0.5 s so that the arm is moving when a fault is injected.
void moveForHalfASecond(LoopRig& rig) {
  const CosineShuttle shuttle{qReady(), 0.3, rig.nowS()};
  static_cast<void>(trackShuttle(rig, shuttle, 0.5));
}

/// Checks the damping stop of one fault cycle against an independent gravity computation.
void expectDampingCommand(LoopRig& rig, int lost_joint) {
  model::RneaWorkspace ws(kDof);
  Eigen::VectorXd q(kDof), g(kDof);
  for (int j = 0; j < kDof; ++j) q[j] = rig.last.q_rad[j];
  model::gravityTorque(rig.desc.model, q, g, ws);
  const arm::JointCommand& cmd = rig.loop.pendingCommand();
  const control::FollowerGains gains = robotGains();
  for (int j = 0; j < kDof; ++j) {
    EXPECT_EQ(cmd.kp_Nm_rad[j], 0.0);
    if (j == lost_joint) {
      // Damping on the motor (the host has no velocity for it) and the gravity of its last
      // known position: a lost reply must not let the joint fall.
      EXPECT_EQ(cmd.kd_Nms_rad[j], gains.kd_Nms_rad[j]) << "motor-side damping on the lost joint";
      EXPECT_NEAR(cmd.tau_ff_Nm[j], g[j], 1e-9) << "gravity on the lost joint";
    } else {
      EXPECT_EQ(cmd.kd_Nms_rad[j], 0.0);
      EXPECT_NEAR(cmd.tau_ff_Nm[j], g[j] - gains.kd_Nms_rad[j] * rig.last.v_rad_s[j], 1e-9) << "joint " << j;
    }
  }
}

void expectDisabledAfterDamping(LoopRig& rig) {
  for (int k = 0; k < 400; ++k) rig.cycle();
  EXPECT_EQ(rig.last.mode, LoopMode::kDisabled);
  const arm::JointCommand& cmd = rig.loop.pendingCommand();
  for (int j = 0; j < kDof; ++j) {
    EXPECT_EQ(cmd.kp_Nm_rad[j], 0.0);
    EXPECT_EQ(cmd.kd_Nms_rad[j], 0.0);
    EXPECT_EQ(cmd.tau_ff_Nm[j], 0.0);
  }
  // Plans are ignored once disabled.
  rig.beat();
  const CosineShuttle shuttle{qReady(), 0.0, rig.nowS()};
  rig.publishPlan(shuttle);
  rig.cycle();
  EXPECT_EQ(rig.last.mode, LoopMode::kDisabled);
}

TEST(TorqueLoop, MissedRepliesFaultDampsTheOtherJointsThenDisables) {
  TorqueLoopConfig config;
  config.missed_reply_limit = 5;
  LoopRig rig(config);
  moveForHalfASecond(rig);
  double speed_at_fault = 0;
  rig.io.drop_reply[2] = true;
  for (int k = 0; k < 4; ++k) {
    rig.cycle();
    EXPECT_EQ(rig.last.mode, LoopMode::kTracking) << "fewer than 5 missed replies are tolerated";
  }
  rig.cycle();
  ASSERT_EQ(rig.last.mode, LoopMode::kFault);
  EXPECT_EQ(rig.last.fault_reason, FaultReason::kMissedReplies);
  EXPECT_EQ(rig.last.fault_joint, 2);
  EXPECT_EQ(rig.last.counters.missed_replies, 5u);
  expectDampingCommand(rig, 2);
  speed_at_fault = std::abs(rig.arm.v()[0]);
  for (int k = 0; k < 100; ++k) {
    rig.cycle();
    expectDampingCommand(rig, 2);
  }
  EXPECT_LT(std::abs(rig.arm.v()[0]), 0.5 * speed_at_fault + 1e-3) << "damping slows the healthy joints";
  expectDisabledAfterDamping(rig);
  EXPECT_EQ(rig.last.fault_reason, FaultReason::kMissedReplies) << "the reason stays latched";
}

/// Tracks the shuttle with every reply lost at random with probability `p_missing` (seeded, in
/// simulated time: no host stall can add to the losses) until a fault or `seconds`; returns the
/// cycles run.
int trackWithRandomReplyLoss(LoopRig& rig, double p_missing, double seconds, unsigned seed) {
  const CosineShuttle shuttle{qReady(), 0.3, rig.nowS()};
  std::mt19937 rng(seed);
  std::bernoulli_distribution lost(p_missing);
  const int cycles = static_cast<int>(seconds * 1000);
  for (int k = 0; k < cycles; ++k) {
    if (k % 20 == 0) {
      rig.beat();
      rig.publishPlan(shuttle);
    }
    for (int j = 0; j < kDof; ++j) rig.io.drop_reply[static_cast<std::size_t>(j)] = lost(rng);
    rig.cycle();
    if (rig.last.mode == LoopMode::kFault) return k + 1;
  }
  return cycles;
}

// The fault matrix's frame-loss rows run on the wall clock of a shared host; here, in simulated
// time, the loss is the only cause of a missing reply and the rates are exact. At the production
// limit of 5 in a row: 1 % frame loss each way (a reply missing with
// p = 1 - 0.99^2) is ridden through, 20 % (p = 0.36) faults within a fraction of a second.
TEST(TorqueLoop, OnePercentFrameLossIsRiddenThroughAndTwentyPercentFaultsAtTheProductionLimit) {
  TorqueLoopConfig config;
  config.missed_reply_limit = 5;
  {
    LoopRig rig(config);
    const double p = 1.0 - 0.99 * 0.99;
    EXPECT_EQ(trackWithRandomReplyLoss(rig, p, 30.0, 1), 30000) << toString(rig.last.fault_reason) << " on joint " << static_cast<int>(rig.last.fault_joint);
    EXPECT_EQ(rig.last.counters.faults, 0u);
    const double missed = static_cast<double>(rig.last.counters.missed_replies) / (30000.0 * kDof);
    EXPECT_NEAR(missed, p, 0.002) << "the loss was not what was asked";
  }
  {
    LoopRig rig(config);
    const int cycles = trackWithRandomReplyLoss(rig, 1.0 - 0.8 * 0.8, 5.0, 2);
    ASSERT_EQ(rig.last.mode, LoopMode::kFault);
    EXPECT_EQ(rig.last.fault_reason, FaultReason::kMissedReplies);
    EXPECT_LT(cycles, 300) << "20 % loss ran " << cycles << " cycles before its fault";
  }
}

TEST(TorqueLoop, BusOffFaults) {
  LoopRig rig;
  moveForHalfASecond(rig);
  rig.io.health_state.bus_off = true;
  rig.cycle();
  EXPECT_EQ(rig.last.mode, LoopMode::kFault);
  EXPECT_EQ(rig.last.fault_reason, FaultReason::kBusOff);
  EXPECT_EQ(rig.last.fault_joint, -1);
  EXPECT_TRUE(rig.last.events & kEventFault);
  expectDampingCommand(rig, -1);
  expectDisabledAfterDamping(rig);
}

TEST(TorqueLoop, SecondMasterFaultsNamingTheJointWhoseCommandIdCameIn) {
  // Like bus-off: another master on the bus means neither controls the arm.
  LoopRig rig;
  moveForHalfASecond(rig);
  rig.io.health_state.second_master_joint = 2;
  rig.io.health_state.second_master_bus = 0;
  rig.io.health_state.second_master_id = 0x03;
  rig.cycle();
  EXPECT_EQ(rig.last.mode, LoopMode::kFault);
  EXPECT_EQ(rig.last.fault_reason, FaultReason::kSecondMaster);
  EXPECT_EQ(rig.last.fault_joint, 2);
  EXPECT_TRUE(rig.last.events & kEventFault);
  expectDampingCommand(rig, -1);
  expectDisabledAfterDamping(rig);
  EXPECT_STREQ(toString(FaultReason::kSecondMaster), "second_master");
}

TEST(TorqueLoop, MotorFaultFlagFaults) {
  LoopRig rig;
  moveForHalfASecond(rig);
  rig.io.motor_fault[5] = true;
  rig.cycle();
  EXPECT_EQ(rig.last.mode, LoopMode::kFault);
  EXPECT_EQ(rig.last.fault_reason, FaultReason::kMotorFault);
  EXPECT_EQ(rig.last.fault_joint, 5);
  expectDampingCommand(rig, 5);
  expectDisabledAfterDamping(rig);
  // Back to hold once the operator asks (after the motors were re-enabled).
  rig.io.motor_fault[5] = false;
  rig.loop.requestHoldFromNonRT();
  rig.cycle();
  EXPECT_EQ(rig.last.mode, LoopMode::kHold);
  EXPECT_EQ(rig.last.fault_reason, FaultReason::kNone);
}

TEST(TorqueLoop, NonFiniteFeedbackFaultsAndCommandsStayFinite) {
  LoopRig rig;
  moveForHalfASecond(rig);
  rig.io.nan_velocity[4] = true;
  rig.cycle();
  EXPECT_EQ(rig.last.mode, LoopMode::kFault);
  EXPECT_EQ(rig.last.fault_reason, FaultReason::kNonFiniteFeedback);
  EXPECT_EQ(rig.last.fault_joint, 4);
  for (int k = 0; k < 50; ++k) {
    const arm::JointCommand& cmd = rig.loop.pendingCommand();
    for (int j = 0; j < kDof; ++j) {
      EXPECT_TRUE(std::isfinite(cmd.tau_ff_Nm[j]));
      EXPECT_TRUE(std::isfinite(cmd.q_rad[j]));
      EXPECT_TRUE(std::isfinite(cmd.v_rad_s[j]));
    }
    rig.cycle();
  }
  expectDampingCommand(rig, 4);
}

TEST(TorqueLoop, BadPlansAreRejectedCountedAndTheLastGoodPlanIsKept) {
  LoopRig rig;
  const CosineShuttle shuttle{qReady(), 0.3, rig.nowS()};
  static_cast<void>(trackShuttle(rig, shuttle, 0.3));
  const std::uint64_t good2 = rig.sequence;
  ASSERT_EQ(rig.last.plan_sequence, good2);

  control::Plan bad{};
  auto candidate = [&] {
    bad.sequence = ++rig.sequence;
    bad.t_start_ns = rig.now();
    bad.dt_s = 0.02;
    bad.dof = kDof;
    bad.stages = 50;
    for (int j = 0; j < kDof; ++j) {
      bad.q0_rad[j] = rig.last.q_ref_rad[j];
      bad.v0_rad_s[j] = rig.last.v_ref_rad_s[j];
    }
    for (auto& a : bad.a_rad_s2) a.fill(0.0);
  };
  const auto check = [&](PlanRejectReason reason, std::uint64_t count) {
    rig.publishRaw(bad);
    rig.cycle();
    EXPECT_EQ(rig.last.counters.rejected_plans, count);
    EXPECT_EQ(rig.last.last_reject_reason, reason);
    EXPECT_TRUE(rig.last.events & kEventPlanRejected);
    EXPECT_EQ(rig.last.mode, LoopMode::kTracking);
    EXPECT_EQ(rig.last.plan_sequence, good2) << "the last good plan is still followed";
  };
  candidate();
  bad.a_rad_s2[3][2] = std::numeric_limits<double>::quiet_NaN();
  check(PlanRejectReason::kNonFinite, 1);
  candidate();
  bad.v0_rad_s[6] = std::numeric_limits<double>::infinity();
  check(PlanRejectReason::kNonFinite, 2);
  candidate();
  bad.dof = 6;
  check(PlanRejectReason::kWrongDof, 3);
  candidate();
  bad.stages = control::kPlanMaxStages + 1;
  check(PlanRejectReason::kBadTiming, 4);
  candidate();
  bad.dt_s = 0.0;
  check(PlanRejectReason::kBadTiming, 5);
  candidate();
  bad.q0_rad[1] += 0.5;
  check(PlanRejectReason::kFarFromState, 6);
  candidate();
  bad.a_rad_s2[10][0] = 1e308;  // finite, but RNEA of it is not
  check(PlanRejectReason::kOutOfRange, 7);
  candidate();
  bad.v0_rad_s[3] = 1e3;
  check(PlanRejectReason::kOutOfRange, 8);
  // A good plan after all that is taken.
  candidate();
  rig.publishRaw(bad);
  rig.cycle();
  EXPECT_EQ(rig.last.plan_sequence, rig.sequence);
  EXPECT_EQ(rig.last.counters.rejected_plans, 8u);
  EXPECT_EQ(rig.last.counters.faults, 0u);
}

TEST(TorqueLoop, PositionLimitClampsTheReferenceAndTheArmStopsAtTheLimit) {
  Eigen::VectorXd q0 = qReady();
  q0[0] = 2.75;  // joint 1 limit 2.8973
  // This scripted planner ignores the measured state, so its plans start up to 0.15 rad beyond
  // the clamped arm: let them through to keep the clamp engaged.
  TorqueLoopConfig config;
  config.max_plan_deviation_rad = 0.5;
  LoopRig rig(config, q0);
  const double q_max = rig.desc.model.joints[0].limits.q_max_rad;
  // 0.3 rad in 2 s would end 0.15 rad beyond the limit.
  const CosineShuttle shuttle{q0, 0.3, rig.nowS()};
  double max_q_ref = -1e9, max_q = -1e9;
  for (int k = 0; k < 2500; ++k) {
    if (k % 20 == 0) {
      rig.beat();
      rig.publishPlan(shuttle);
    }
    rig.cycle();
    max_q_ref = std::max(max_q_ref, rig.last.q_ref_rad[0]);
    max_q = std::max(max_q, rig.arm.q()[0]);
  }
  std::printf("limit %.4f: max q_ref %.4f, max q %.4f, clamps %llu\n", q_max, max_q_ref, max_q,
              static_cast<unsigned long long>(rig.last.counters.clamps));
  EXPECT_LE(max_q_ref, q_max);
  EXPECT_LT(max_q, q_max + 0.01);
  EXPECT_GT(rig.last.counters.clamps, 100u);
  EXPECT_EQ(rig.last.counters.faults, 0u);
  EXPECT_EQ(rig.last.counters.rejected_plans, 0u);
  EXPECT_EQ(rig.last.mode, LoopMode::kTracking);
}

/// A config whose encoder-jump check lets the step offsets of these tests through (the
/// plausibility tests show that it would fault on them first).
TorqueLoopConfig offsetsPass() {
  TorqueLoopConfig c;
  c.plausibility.jump_tolerance_rad = 1.0;
  return c;
}

TEST(TorqueLoop, PositionBeyondTheMarginFaults) {
  Eigen::VectorXd q0 = qReady();
  q0[0] = 2.85;
  LoopRig rig(offsetsPass(), q0);
  for (int k = 0; k < 100; ++k) rig.cycle();
  ASSERT_EQ(rig.last.mode, LoopMode::kHold);
  rig.io.q_bias_rad[0] = 0.04;  // reads 2.89: inside the limit
  for (int k = 0; k < 10; ++k) rig.cycle();
  EXPECT_EQ(rig.last.mode, LoopMode::kHold);
  rig.io.q_bias_rad[0] = 0.12;  // reads ~2.97: 0.07 beyond, margin 0.05
  rig.cycle();
  EXPECT_EQ(rig.last.mode, LoopMode::kFault);
  EXPECT_EQ(rig.last.fault_reason, FaultReason::kPositionLimit);
  EXPECT_EQ(rig.last.fault_joint, 0);
}

TEST(TorqueLoop, VelocityReferenceIsClampedAndAnExcessBeyondTheMarginFaults) {
  Eigen::VectorXd q0 = qReady();
  q0[0] = -2.5;
  LoopRig rig({}, q0);
  const double v_max = rig.desc.model.joints[0].limits.v_max_rad_s;
  // Joint 1 only: ramp at 10 rad/s^2 towards 3.5 rad/s (v_max 2.175, fault at 2.61).
  struct Joint1Ramp {
    Eigen::VectorXd q_start;
    double t0_s;
    void operator()(double t_s, RefState& out) const {
      const Ramp r{q_start, t0_s, 10.0, 3.5};
      r(t_s, out);
      for (int j = 1; j < kDof; ++j) {
        out.q[j] = q_start[j];
        out.v[j] = 0;
        out.a[j] = 0;
      }
    }
  } plan{q0, rig.nowS()};
  rig.beat();
  rig.publishPlan(plan, 100);
  double max_v_ref = 0;
  int k = 0;
  for (; k < 1000 && rig.last.mode != LoopMode::kFault; ++k) {
    rig.beat();
    rig.cycle();
    max_v_ref = std::max(max_v_ref, std::abs(rig.last.v_ref_rad_s[0]));
  }
  std::printf("velocity fault after %d cycles, max |v_ref| %.3f, v at fault %.3f\n", k, max_v_ref, rig.last.v_rad_s[0]);
  EXPECT_LE(max_v_ref, v_max);
  EXPECT_GT(rig.last.counters.clamps, 0u);
  EXPECT_EQ(rig.last.mode, LoopMode::kFault);
  EXPECT_EQ(rig.last.fault_reason, FaultReason::kVelocityLimit);
  EXPECT_EQ(rig.last.fault_joint, 0);
  EXPECT_GT(std::abs(rig.last.v_rad_s[0]), 1.2 * v_max);
}

TEST(TorqueLoop, TorqueIsClampedAndAMeasuredExcessBeyondTheMarginFaults) {
  LoopRig rig(offsetsPass());
  for (int k = 0; k < 100; ++k) rig.cycle();
  const double tau_max = rig.desc.model.joints[6].limits.tau_max_Nm;
  // A 0.3 rad encoder offset on the wrist asks kp 50 x 0.3 = 15 N m > 12 N m of the hold.
  rig.io.q_bias_rad[6] = 0.3;
  double max_cmd = 0;
  for (int k = 0; k < 1000; ++k) {
    rig.cycle();
    for (int j = 0; j < kDof; ++j)
      EXPECT_LE(std::abs(rig.loop.pendingCommand().tau_ff_Nm[j]), rig.desc.model.joints[j].limits.tau_max_Nm);
    max_cmd = std::max(max_cmd, std::abs(rig.last.tau_cmd_Nm[6]));
  }
  EXPECT_GT(rig.last.counters.clamps, 0u);
  EXPECT_DOUBLE_EQ(max_cmd, tau_max);
  EXPECT_EQ(rig.last.mode, LoopMode::kHold);
  EXPECT_EQ(rig.last.counters.faults, 0u);
  rig.io.tau_bias_Nm[6] = 1.3 * tau_max;
  rig.cycle();
  EXPECT_EQ(rig.last.mode, LoopMode::kFault);
  EXPECT_EQ(rig.last.fault_reason, FaultReason::kTorqueLimit);
  EXPECT_EQ(rig.last.fault_joint, 6);
}

TEST(TorqueLoop, AStartPoseAwayFromTheLastKnownPoseFaultsNamingTheJointUntilAcknowledged) {
  TorqueLoopConfig config;
  std::array<double, arm::kMaxJoints> last{};
  for (int j = 0; j < kDof; ++j) last[static_cast<std::size_t>(j)] = qReady()[j];
  last[2] += 0.2;  // joint 3 was left 0.2 rad from where the arm now is
  config.plausibility.expected_start_q_rad = last;
  LoopRig rig(config);
  for (int k = 0; k < 5; ++k) rig.cycle();
  EXPECT_EQ(rig.last.fault_reason, FaultReason::kStartPoseMismatch);
  EXPECT_EQ(rig.last.fault_joint, 2);
  for (int k = 0; k < 400 && rig.last.mode != LoopMode::kDisabled; ++k) rig.cycle();
  EXPECT_EQ(rig.last.mode, LoopMode::kDisabled);
  // The operator's ENABLE acknowledges it (at once: this simulated arm has no brakes and sags
  // while disabled): the loop holds where the arm is.
  rig.loop.requestHoldFromNonRT();
  for (int k = 0; k < 10; ++k) rig.cycle();
  EXPECT_EQ(rig.last.mode, LoopMode::kHold);
  EXPECT_EQ(rig.last.fault_reason, FaultReason::kNone);

  // Within the tolerance: no fault.
  last[2] = qReady()[2] + 0.5 * config.plausibility.start_pose_tolerance_rad;
  config.plausibility.expected_start_q_rad = last;
  LoopRig near(config);
  for (int k = 0; k < 50; ++k) near.cycle();
  EXPECT_EQ(near.last.fault_reason, FaultReason::kNone);
  EXPECT_EQ(near.last.mode, LoopMode::kHold);
}

TEST(TorqueLoop, FailedExchangesFaultAfterTheLimit) {
  LoopRig rig;
  for (int k = 0; k < 10; ++k) rig.cycle();
  rig.io.fail_exchange = true;
  for (int k = 0; k < 4; ++k) rig.cycle();
  EXPECT_EQ(rig.last.mode, LoopMode::kHold);
  rig.cycle();
  EXPECT_EQ(rig.last.mode, LoopMode::kFault);
  EXPECT_EQ(rig.last.fault_reason, FaultReason::kExchangeFailed);
  EXPECT_EQ(rig.last.counters.failed_exchanges, 5u);
}

/// True when the pending command is motor-side damping only: no position gain, no torque.
bool dampingOnlyCommand(const arm::JointCommand& cmd) {
  const control::FollowerGains gains = robotGains();
  bool damping = true;
  for (int j = 0; j < kDof; ++j)
    damping = damping && cmd.kp_Nm_rad[j] == 0.0 && cmd.kd_Nms_rad[j] == gains.kd_Nms_rad[j] && cmd.tau_ff_Nm[j] == 0.0;
  return damping;
}

TEST(TorqueLoop, HoldLatchesAtTheFirstCompleteFeedbackNotBefore) {
  LoopRig rig;
  rig.io.drop_reply[3] = true;  // joint 4 (q_ready -3 pi / 4) unheard: the loop's q is 0 there
  for (int k = 0; k < 3; ++k) {
    rig.cycle();
    EXPECT_EQ(rig.last.mode, LoopMode::kHold);
    for (int j = 0; j < kDof; ++j) {
      EXPECT_EQ(rig.last.q_ref_rad[j], 0.0) << "no hold reference before a complete feedback, joint " << j;
      // The enabled motors damp (kd on the motor), they neither hold a guessed pose nor let go.
      EXPECT_DOUBLE_EQ(rig.last.tau_cmd_Nm[j], -robotGains().kd_Nms_rad[j] * rig.last.v_rad_s[j]) << "joint " << j;
    }
    EXPECT_TRUE(dampingOnlyCommand(rig.loop.pendingCommand())) << "cycle " << k;
    EXPECT_FALSE(rig.last.pose_known) << "joint 4's 0 rad is no measurement (robot_state_t is not published)";
    const RobotStateSample* st = rig.link->states.tryReadFromReader();
    ASSERT_NE(st, nullptr);
    EXPECT_FALSE(st->valid) << "the planner must not plan from joint 4 at 0 rad";
  }
  rig.io.drop_reply[3] = false;
  rig.cycle();
  ASSERT_EQ(rig.last.mode, LoopMode::kHold);
  EXPECT_TRUE(rig.last.pose_known);
  Eigen::VectorXd q_hold(kDof);
  for (int j = 0; j < kDof; ++j) {
    EXPECT_EQ(rig.last.q_ref_rad[j], rig.last.q_rad[j]) << "held where the first complete feedback put it, joint " << j;
    q_hold[j] = rig.last.q_ref_rad[j];
  }
  EXPECT_NEAR(q_hold[3], qReady()[3], 0.01);
  for (int k = 0; k < 200; ++k) {
    rig.cycle();
    for (int j = 0; j < kDof; ++j) ASSERT_EQ(rig.last.q_ref_rad[j], q_hold[j]) << "latched once, cycle " << k;
  }
  EXPECT_EQ(rig.last.counters.faults, 0u);
  // From then on a missed reply leaves the joint's last measurement in the planner's state.
  const double q4 = rig.last.q_rad[3];
  rig.io.drop_reply[3] = true;
  rig.cycle();
  const RobotStateSample* st = rig.link->states.tryReadFromReader();
  ASSERT_NE(st, nullptr);
  EXPECT_TRUE(st->valid);
  EXPECT_EQ(st->q_rad[3], q4);
}

TEST(TorqueLoop, FaultBeforeTheFirstCompleteFeedbackCommandsNoGravityTorque) {
  TorqueLoopConfig config;
  config.missed_reply_limit = 5;
  LoopRig rig(config);
  rig.io.drop_reply[3] = true;  // never heard
  for (int k = 0; k < 4; ++k) rig.cycle();
  EXPECT_EQ(rig.last.mode, LoopMode::kHold);
  rig.cycle();
  ASSERT_EQ(rig.last.mode, LoopMode::kFault);
  EXPECT_EQ(rig.last.fault_reason, FaultReason::kMissedReplies);
  EXPECT_EQ(rig.last.fault_joint, 3);
  // The loop's pose has q = 0 on joint 4: gravity torque of that pose would be wrong on every
  // joint, so all of them get motor-side damping only.
  const control::FollowerGains gains = robotGains();
  for (int k = 0; k < 20; ++k) {
    const arm::JointCommand& cmd = rig.loop.pendingCommand();
    for (int j = 0; j < kDof; ++j) {
      EXPECT_EQ(cmd.kp_Nm_rad[j], 0.0);
      EXPECT_EQ(cmd.kd_Nms_rad[j], gains.kd_Nms_rad[j]) << "joint " << j;
      EXPECT_EQ(cmd.tau_ff_Nm[j], 0.0) << "joint " << j;
    }
    EXPECT_EQ(rig.last.tau_cmd_Nm[3], 0.0) << "the unheard joint's velocity is unknown: no host torque";
    rig.cycle();
    ASSERT_EQ(rig.last.mode, LoopMode::kFault);
  }
  // Once every joint has answered, the damping stop compensates gravity on the healthy joints.
  rig.io.drop_reply[3] = false;
  rig.cycle();
  ASSERT_EQ(rig.last.mode, LoopMode::kFault);
  expectDampingCommand(rig, -1);
  expectDisabledAfterDamping(rig);
  EXPECT_EQ(rig.last.fault_reason, FaultReason::kMissedReplies);
}

TEST(TorqueLoop, DisableRequestStopsHoldsUntilTheArmIsAtRestThenDisables) {
  LoopRig rig;
  moveForHalfASecond(rig);
  rig.loop.requestDisableFromNonRT();
  std::vector<LoopMode> seen;
  double speed_at_disable = -1.0;
  int hold_cycles = 0;
  for (int k = 0; k < 1500; ++k) {
    rig.beat();
    rig.cycle();
    if (seen.empty() || seen.back() != rig.last.mode) {
      seen.push_back(rig.last.mode);
      if (rig.last.mode == LoopMode::kDisabled) {
        speed_at_disable = 0.0;
        for (int j = 0; j < kDof; ++j) speed_at_disable = std::max(speed_at_disable, std::abs(rig.last.v_rad_s[j]));
      }
    }
    hold_cycles += rig.last.mode == LoopMode::kHold ? 1 : 0;
  }
  ASSERT_EQ(seen.size(), 3u);
  EXPECT_EQ(seen[0], LoopMode::kStopping);
  EXPECT_EQ(seen[1], LoopMode::kHold);
  EXPECT_EQ(seen[2], LoopMode::kDisabled);
  // The hold lasts until the measured arm has settled, and never past the settle timeout.
  const TorqueLoopConfig defaults;
  EXPECT_LE(speed_at_disable, defaults.rest_speed_rad_s);
  EXPECT_LE(hold_cycles, std::chrono::duration_cast<std::chrono::milliseconds>(defaults.disable_settle_timeout).count() + 1);
  EXPECT_EQ(rig.last.fault_reason, FaultReason::kNone);
  EXPECT_EQ(rig.loop.modeFromAnyThread(), LoopMode::kDisabled);
}

TEST(TorqueLoop, PublishesTheMeasuredStateEveryCycle) {
  LoopRig rig;
  for (int k = 0; k < 3; ++k) rig.cycle();
  const RobotStateSample* s = rig.link->states.tryReadFromReader();
  ASSERT_NE(s, nullptr);
  EXPECT_TRUE(s->valid);
  EXPECT_EQ(s->dof, kDof);
  EXPECT_EQ(s->t_ns, rig.t_ns - rig.period_ns);
  for (int j = 0; j < kDof; ++j) EXPECT_EQ(s->q_rad[j], rig.arm.q()[j]);
}

TEST(TorqueLoop, EveryModeAndReasonHasAName) {
  for (LoopMode m : {LoopMode::kHold, LoopMode::kTracking, LoopMode::kStopping, LoopMode::kFault, LoopMode::kDisabled})
    EXPECT_STRNE(toString(m), "unknown");
  for (int r = 0; r <= static_cast<int>(FaultReason::kNonFiniteCommand); ++r)
    EXPECT_STRNE(toString(static_cast<FaultReason>(r)), "unknown");
  for (int r = 0; r <= static_cast<int>(PlanRejectReason::kFarFromState); ++r)
    EXPECT_STRNE(toString(static_cast<PlanRejectReason>(r)), "unknown");
}

class SixJointArm final : public arm::ArmIo {
 public:
  int dof() const override { return 6; }
  bool exchange(const arm::JointCommand&, arm::JointFeedback&, std::chrono::steady_clock::time_point) override {
    return false;
  }
  bool enableAll(std::chrono::milliseconds) override { return true; }
  void disableAll() override {}
  arm::BusHealth health() const override { return {}; }
};

TEST(TorqueLoop, RejectsAnArmWithADifferentJointCount) {
  const model::RobotDescription desc = model::loadRobotDescription(yamlPath());
  SixJointArm io;
  auto link = std::make_unique<PlannerLink>();
  auto humans = std::make_unique<rt::TripleBuffer<HumanFrame>>();
  auto telemetry = std::make_unique<TelemetryRing>();
  EXPECT_THROW(TorqueLoop(desc, robotGains(), TorqueLoopConfig{},
                          TorqueLoopPorts{io, *link, *humans, *telemetry}),
               std::invalid_argument);
}

}  // namespace
}  // namespace cosmik::daemon::testing
