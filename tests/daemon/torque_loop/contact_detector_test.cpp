// The momentum observer against MuJoCo: its estimate is J^T F of a force MuJoCo applies, it
// stays below the default thresholds in the Panda's free motions on the default plant (whose
// model error sets those thresholds), it detects a push and a real contact with a box within a
// few tens of ms, and update() allocates nothing.
#include "daemon/torque_loop/contact_detector.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "drivers/sim/mujoco_arm.hpp"
#include "planner/control/plan.hpp"
#include "planner/control/plan_follower.hpp"
#include "planner/model/dynamics.hpp"
#include "planner/model/kinematics.hpp"
#include "planner/model/robot_description.hpp"
#include "tests/daemon/torque_loop/loop_rig.hpp"
#include "tests/support/allocation_counter.hpp"

namespace cosmik::daemon {
namespace {

constexpr double kDt_s = 0.001;
constexpr double kStage_s = 0.02;          // the planner's stage length
constexpr int kStagesPerPlan = 100;        // a new plan every 2 s, from the reference's state

// The Panda's files and its ready pose, as the torque-loop rig has them.
using cosmik::daemon::testing::qReady;
using cosmik::daemon::testing::urdfPath;
using cosmik::daemon::testing::yamlPath;

const model::RobotDescription& panda() {
  static const model::RobotDescription desc = model::loadRobotDescription(yamlPath());
  return desc;
}

/// The plant without any of the model error: the observer's estimate must then be exact.
sim::PlantConfig exactPlant() {
  sim::PlantConfig c;
  c.damping_Nms_rad.clear();
  c.frictionloss_Nm.clear();
  c.armature_kgm2.clear();
  return c;
}

/// Gains for the exact plant: without the rotor inertia the Panda's wrist (~0.01 kg m^2) rings
/// under the default kd of 15-30 N m s/rad at 1 kHz (kd dt / I > 1).
control::FollowerGains exactPlantGains() {
  control::FollowerGains g = testing::robotGains();
  const double kp[3] = {100, 100, 30}, kd[3] = {5, 5, 2};
  for (int j = 4; j < 7; ++j) {
    g.kp_Nm_rad[static_cast<std::size_t>(j)] = kp[j - 4];
    g.kd_Nms_rad[static_cast<std::size_t>(j)] = kd[j - 4];
  }
  return g;
}

/// tau = J_p^T F: the joint torques of a force `f_world_N` at the point `p_frame_m` of model
/// frame `frame` (J_p: the point's linear Jacobian, world frame), at `q_rad`.
Eigen::VectorXd jacobianTransposeForce(const model::RobotModel& model, const Eigen::VectorXd& q_rad, int frame,
                                       const Eigen::Vector3d& p_frame_m, const Eigen::Vector3d& f_world_N) {
  std::vector<Eigen::Isometry3d> X;
  model::forwardKinematics(model, q_rad, X);
  Eigen::Matrix<double, 6, Eigen::Dynamic> J(6, model.dof());
  model::frameJacobian(model, X, frame, J);
  const Eigen::Isometry3d X_world_frame = model::framePose(model, X, frame);
  const Eigen::Vector3d r = X_world_frame.linear() * p_frame_m;  // origin to point, world axes
  // v_point = v_origin + w x r: J_p = J_v - [r]x J_w, so J_p^T F = J_v^T F + J_w^T (r x F).
  return J.topRows<3>().transpose() * f_world_N + J.bottomRows<3>().transpose() * r.cross(f_world_N);
}

// ---- motions ----------------------------------------------------------------------------------

/// A joint motion as the planner hands it over: one acceleration per 20 ms stage. [rad/s^2]
using Stages = std::vector<Eigen::VectorXd>;

/// Random plan-like motion around `q_center`: every stage draws each joint's acceleration
/// uniformly in +-accel_fraction a_max, then clips it so that |v| stays within
/// speed_fraction v_max and the joint turns back once it is `range_rad` away from q_center.
Stages randomStages(const model::RobotModel& model, const Eigen::VectorXd& q_center, double duration_s,
                    double speed_fraction, double accel_fraction, double range_rad, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  const int n = model.dof();
  Eigen::VectorXd q = q_center, v = Eigen::VectorXd::Zero(n);
  Stages stages;
  const int count = static_cast<int>(std::lround(duration_s / kStage_s));
  for (int s = 0; s < count; ++s) {
    Eigen::VectorXd a(n);
    for (int j = 0; j < n; ++j) {
      const model::JointLimits& l = model.joints[static_cast<std::size_t>(j)].limits;
      const double a_lim = accel_fraction * l.a_max_rad_s2, v_lim = speed_fraction * l.v_max_rad_s;
      a[j] = a_lim * unit(rng);
      const double off = q[j] - q_center[j];
      if (std::abs(off) > range_rad && off * v[j] > 0.0) a[j] = -std::copysign(a_lim, off);  // turn back
      if (s >= count - 10) a[j] = std::clamp(-v[j] / kStage_s, -a_lim, a_lim);               // come to rest
      a[j] = std::clamp(a[j], (-v_lim - v[j]) / kStage_s, (v_lim - v[j]) / kStage_s);
      q[j] += v[j] * kStage_s + 0.5 * a[j] * kStage_s * kStage_s;
      v[j] += a[j] * kStage_s;
    }
    stages.push_back(a);
  }
  return stages;
}

/// Every joint from rest on its own cosine, q_j = q_j(0) -+ A_j (1 - cos w_j t), of peak speed
/// A_j w_j = speed_fraction v_max and peak acceleration A_j w_j^2 = accel_fraction a_max / c_j,
/// c_j = 1 + 0.13 j (so that the frequencies differ), sampled at stage midpoints. The
/// acceleration steps to its peak at the start, as a plan's may.
Stages sinusoidStages(const model::RobotModel& model, double duration_s, double speed_fraction, double accel_fraction) {
  const int n = model.dof();
  Stages stages;
  const int count = static_cast<int>(std::lround(duration_s / kStage_s));
  for (int s = 0; s < count; ++s) {
    const double t = (s + 0.5) * kStage_s;
    Eigen::VectorXd a(n);
    for (int j = 0; j < n; ++j) {
      const model::JointLimits& l = model.joints[static_cast<std::size_t>(j)].limits;
      const double v_peak = speed_fraction * l.v_max_rad_s;
      const double amplitude = v_peak * v_peak / (accel_fraction * l.a_max_rad_s2) * (1.0 + 0.13 * j);
      const double w = v_peak / amplitude;
      a[j] = (j % 2 == 0 ? 1.0 : -1.0) * amplitude * w * w * std::cos(w * t);
    }
    stages.push_back(a);
  }
  return stages;
}

/// Stage accelerations of a move of joint `joint` by `distance_rad` from rest to rest, cosine
/// speed profile over `duration_s`, sampled at stage midpoints.
Stages jointMoveStages(int dof, int joint, double distance_rad, double duration_s) {
  Stages stages;
  const int count = static_cast<int>(std::lround(duration_s / kStage_s));
  for (int s = 0; s < count; ++s) {
    const double t = (s + 0.5) * kStage_s;
    Eigen::VectorXd a = Eigen::VectorXd::Zero(dof);
    const double w = 2.0 * M_PI / duration_s;
    a[joint] = distance_rad / duration_s * w * std::sin(w * t);  // v = d/T (1 - cos wt)
    stages.push_back(a);
  }
  return stages;
}

// ---- the rig: the plant under the torque loop's law, observed -------------------------------

/// The MuJoCo plant following `stages` as plans of kStagesPerPlan stages with the torque loop's
/// law (RNEA feed-forward of the reference plus PD, control::PlanFollower and the Panda gains),
/// with a ContactDetector fed what the motors would report: q, v after each step and the torque
/// that acted during it.
class ObservedArm {
  const model::RobotModel& model_;  // first: arm and detector are built from it

 public:
  explicit ObservedArm(const sim::PlantConfig& plant, const control::FollowerGains& gains = testing::robotGains())
      : model_(panda().model), arm(urdfPath(), model_, plant), detector(model_, ContactDetectorConfig{}),
        follower_(model_), gains_(gains), tau_(Eigen::VectorXd::Zero(model_.dof())) {
    const Eigen::VectorXd q0 = qReady();
    arm.reset(q0);
    detector.reset(arm.q(), arm.v());
    q_ref_ = q0;
    v_ref_ = Eigen::VectorXd::Zero(model_.dof());
  }

  /// Follows `stages` (after whatever came before), calling `each(cycle)` after every cycle;
  /// `each` returns false to stop.
  void follow(const Stages& stages, const std::function<bool(int cycle)>& each) {
    const int n = model_.dof();
    const int cycles_per_stage = static_cast<int>(std::lround(kStage_s / kDt_s));
    for (std::size_t first = 0; first < stages.size(); first += kStagesPerPlan) {
      control::Plan plan;
      plan.sequence = ++sequence_;
      plan.t_start_ns = t_ns_;
      plan.dt_s = kStage_s;
      plan.dof = n;
      plan.stages = static_cast<int>(std::min<std::size_t>(kStagesPerPlan, stages.size() - first));
      for (int j = 0; j < n; ++j) {
        plan.q0_rad[static_cast<std::size_t>(j)] = q_ref_[j];
        plan.v0_rad_s[static_cast<std::size_t>(j)] = v_ref_[j];
      }
      for (int s = 0; s < plan.stages; ++s)
        for (int j = 0; j < n; ++j) plan.a_rad_s2[static_cast<std::size_t>(s)][static_cast<std::size_t>(j)] = stages[first + s][j];
      for (int k = 0; k < plan.stages * cycles_per_stage; ++k) {
        const control::PlanReference& ref = follower_.reference(plan, t_ns_);
        for (int j = 0; j < n; ++j) {
          const auto sj = static_cast<std::size_t>(j);
          tau_[j] = ref.tau_ff_Nm[j] + gains_.kp_Nm_rad[sj] * (ref.q_ref_rad[j] - arm.q()[j]) +
                    gains_.kd_Nms_rad[sj] * (ref.v_ref_rad_s[j] - arm.v()[j]);
        }
        arm.step(tau_);
        t_ns_ += static_cast<std::int64_t>(std::lround(kDt_s * 1e9));
        verdict = detector.update(arm.q(), arm.v(), arm.appliedTorque(), kDt_s);
        if (!each(cycle_++)) return;
      }
      const control::PlanReference& end = follower_.reference(plan, plan.t_start_ns + static_cast<std::int64_t>(
                                                                                          std::lround(plan.duration_s() * 1e9)));
      q_ref_ = end.q_ref_rad;
      v_ref_ = end.v_ref_rad_s;
    }
  }

  sim::MujocoArm arm;
  ContactDetector detector;
  ContactVerdict verdict;  ///< of the last cycle

 private:
  control::PlanFollower follower_;
  control::FollowerGains gains_;
  Eigen::VectorXd tau_, q_ref_, v_ref_;
  std::int64_t t_ns_ = 0;
  std::uint64_t sequence_ = 0;
  int cycle_ = 0;
};

// ---- the model term the observer needs --------------------------------------------------------

TEST(ContactDetectorModel, MassMatrixEqualsTheRneaColumns) {
  const model::RobotModel& model = panda().model;
  model::RneaWorkspace rnea(7);
  model::CrbaWorkspace crba(7);
  std::mt19937 rng(3);
  Eigen::VectorXd q(7), g(7), column(7);
  Eigen::MatrixXd M(7, 7);
  double worst = 0.0;
  for (int k = 0; k < 200; ++k) {
    for (int j = 0; j < 7; ++j) {
      const model::JointLimits& l = model.joints[static_cast<std::size_t>(j)].limits;
      q[j] = std::uniform_real_distribution<double>(l.q_min_rad, l.q_max_rad)(rng);
    }
    model::massMatrix(model, q, M, crba);
    model::gravityTorque(model, q, g, rnea);
    for (int j = 0; j < 7; ++j) {
      model::inverseDynamics(model, q, Eigen::VectorXd::Zero(7), Eigen::VectorXd::Unit(7, j), column, rnea);
      worst = std::max(worst, (M.col(j) - (column - g)).cwiseAbs().maxCoeff());
    }
    ASSERT_EQ((M - M.transpose()).cwiseAbs().maxCoeff(), 0.0);
  }
  EXPECT_LT(worst, 1e-12);
}

// ---- the observer's filter, exactly ------------------------------------------------------------

// Arm at rest, measured torque g(q) + b: the plant must be pushed by -b to stay at rest, and the
// estimate follows -b as the backward-Euler first-order lag r_k = -b (1 - (1 + K dt)^-k).
TEST(ContactDetector, AtRestTheEstimateIsTheDiscreteFirstOrderLagOfTheTorqueMismatch) {
  const model::RobotModel& model = panda().model;
  ContactDetectorConfig config;
  ContactDetector detector(model, config);
  const Eigen::VectorXd q = qReady(), v = Eigen::VectorXd::Zero(7);
  model::RneaWorkspace ws(7);
  Eigen::VectorXd g(7);
  model::gravityTorque(model, q, g, ws);
  Eigen::VectorXd b(7);
  b << 3.0, -2.0, 1.0, 0.5, -0.25, 0.125, 2.0;
  detector.reset(q, v);
  const double rho = 1.0 / (1.0 + config.observer_gain_per_s * kDt_s);
  double worst = 0.0;
  for (int k = 1; k <= 1000; ++k) {
    static_cast<void>(detector.update(q, v, g + b, kDt_s));
    worst = std::max(worst, (detector.externalTorque() + b * (1.0 - std::pow(rho, k))).cwiseAbs().maxCoeff());
  }
  EXPECT_LT(worst, 1e-12);
}

TEST(ContactDetector, DebouncesReportsIgnoresBadInputAndCanBeDisabled) {
  const model::RobotModel& model = panda().model;
  ContactDetectorConfig config;
  config.threshold_Nm.fill(1.0);
  config.min_cycles_above = 3;
  ContactDetector detector(model, config);
  const Eigen::VectorXd q = qReady(), v = Eigen::VectorXd::Zero(7);
  model::RneaWorkspace ws(7);
  Eigen::VectorXd g(7);
  model::gravityTorque(model, q, g, ws);
  detector.reset(q, v);
  for (int k = 0; k < 100; ++k) ASSERT_FALSE(detector.update(q, v, g, kDt_s).contact());

  // One cycle of a velocity glitch (0.1 rad/s on joint 1, M11 ~ 2 kg m^2: |r| ~ 10 N m for that
  // cycle only): no report.
  Eigen::VectorXd glitch = v;
  glitch[0] = 0.1;
  EXPECT_FALSE(detector.update(q, glitch, g, kDt_s).contact());
  EXPECT_GT(std::abs(detector.externalTorque()[0]), 1.0);
  for (int k = 0; k < 5; ++k) EXPECT_FALSE(detector.update(q, v, g, kDt_s).contact()) << k;

  // A sustained 20 N m mismatch on joint 2 and 10 N m on joint 4 (threshold 1 each): reported
  // on the third cycle above, on joint 2 with its signed estimate.
  Eigen::VectorXd tau = g;
  tau[1] += 20.0;
  tau[3] += 10.0;
  int first = -1;
  ContactVerdict verdict;
  for (int k = 0; k < 200 && first < 0; ++k) {
    verdict = detector.update(q, v, tau, kDt_s);
    if (verdict.contact()) first = k;
  }
  const int first_above = static_cast<int>(std::ceil(std::log(1.0 - 1.0 / 20.0) / std::log(1.0 / (1.0 + config.observer_gain_per_s * kDt_s)))) - 1;
  EXPECT_EQ(first, first_above + 2);
  EXPECT_EQ(verdict.joint, 1);
  EXPECT_DOUBLE_EQ(verdict.torque_Nm, detector.externalTorque()[1]);
  EXPECT_LT(verdict.torque_Nm, -1.0);

  // Bad input leaves the state alone.
  const Eigen::VectorXd before = detector.externalTorque();
  Eigen::VectorXd nan_q = q;
  nan_q[2] = std::nan("");
  EXPECT_FALSE(detector.update(nan_q, v, tau, kDt_s).contact());
  EXPECT_FALSE(detector.update(q, v, tau, 0.0).contact());
  EXPECT_FALSE(detector.update(q, Eigen::VectorXd::Zero(6), tau, kDt_s).contact());
  EXPECT_EQ(detector.externalTorque(), before);
  EXPECT_TRUE(detector.update(q, v, tau, kDt_s).contact());

  // Disabled: the same estimate, never a report.
  config.enabled = false;
  ContactDetector quiet(model, config);
  quiet.reset(q, v);
  for (int k = 0; k < 200; ++k) ASSERT_FALSE(quiet.update(q, v, tau, kDt_s).contact());
  EXPECT_LT(quiet.externalTorque()[1], -19.0);

  config.observer_gain_per_s = 0.0;
  EXPECT_THROW(ContactDetector(model, config), std::invalid_argument);
  config.observer_gain_per_s = 50.0;
  config.threshold_Nm[6] = -1.0;
  EXPECT_THROW(ContactDetector(model, config), std::invalid_argument);
}

// ---- against MuJoCo: the estimate is J^T F --------------------------------------------------

struct Push {
  const char* body;        // MuJoCo body = URDF link = model frame
  Eigen::Vector3d p_frame_m;  // point of application, in that link's frame
  Eigen::Vector3d f_world_N;
};

const Push kPushes[] = {
    {"panda_link4", {0.0, 0.05, 0.0}, {5.0, -8.0, 12.0}},     // at the elbow
    {"panda_hand", {0.0, 0.0, 0.1034}, {10.0, 6.0, -15.0}},  // at the TCP
};

// Exact plant (no armature, damping or friction loss), held at q_ready or moving (cosines at half
// the speed limits), pushed from 0.5 s on. At every cycle the estimate equals J^T F passed
// through the observer's own lag (r_k = rho r_{k-1} + (1 - rho) tau_k, rho = 1 / (1 + K_O dt)):
// held, to 2e-3 N m, and once settled (0.3 s, 15 time constants) J^T F itself to 2e-3 N m; moving,
// to 0.03 N m, which is also the free-motion residual there. That floor is MuJoCo's step, not the
// observer: the implicit-in-velocity step adds dt^2 (df/dv) qacc to each step's momentum change
// (df/dv: the Coriolis terms' velocity derivative), ~1e-2 N m at these speeds; MuJoCo's rounding
// of the inertias (~1e-6 kg m^2, tests/planner/model/dynamics_test.cpp) is far below it.
TEST(ContactDetectorAgainstMujoco, TheEstimateOfAnAppliedForceIsJacobianTransposeForce) {
  const model::RobotModel& model = panda().model;
  const double rho = 1.0 / (1.0 + ContactDetectorConfig{}.observer_gain_per_s * kDt_s);
  for (const Push& push : kPushes) {
    for (const bool moving : {false, true}) {
      ObservedArm rig(exactPlant(), exactPlantGains());
      const int frame = *model.findFrame(push.body);
      const int body = rig.arm.bodyId(push.body);
      double free_worst = 0.0, pushed_worst = 0.0, lagged_worst = 0.0, scale = 0.0;
      Eigen::VectorXd lagged = Eigen::VectorXd::Zero(7);
      const Stages stages = moving ? sinusoidStages(model, 1.5, 0.5, 0.5)
                                   : Stages(75, Eigen::VectorXd::Zero(7));
      rig.follow(stages, [&](int k) {
        const double t = (k + 1) * kDt_s;
        if (k + 1 == 500) {
          std::vector<Eigen::Isometry3d> X;
          model::forwardKinematics(model, rig.arm.q(), X);
          rig.arm.setExternalForce(body, push.f_world_N, model::framePose(model, X, frame) * push.p_frame_m);
        }
        if (t <= 0.5) {
          free_worst = std::max(free_worst, rig.detector.externalTorque().cwiseAbs().maxCoeff());
          return true;
        }
        // The force acted over the step that led to this q: J^T F at the step's start.
        const Eigen::VectorXd expected =
            jacobianTransposeForce(model, rig.arm.q() - kDt_s * rig.arm.v(), frame, push.p_frame_m, push.f_world_N);
        lagged = rho * lagged + (1.0 - rho) * expected;
        lagged_worst = std::max(lagged_worst, (rig.detector.externalTorque() - lagged).cwiseAbs().maxCoeff());
        if (t > 0.8) {
          scale = std::max(scale, expected.cwiseAbs().maxCoeff());
          pushed_worst = std::max(pushed_worst, (rig.detector.externalTorque() - expected).cwiseAbs().maxCoeff());
        }
        return true;
      });
      std::printf("%s %s: |r| before the push <= %.2e N m; pushed, |r - lagged J^T F| <= %.2e N m, after 0.3 s "
                  "|r - J^T F| <= %.2e N m (max |J^T F| %.2f N m)\n",
                  push.body, moving ? "moving" : "held", free_worst, lagged_worst, pushed_worst, scale);
      EXPECT_LT(free_worst, moving ? 0.03 : 1e-6) << push.body;
      EXPECT_LT(lagged_worst, moving ? 0.03 : 2e-3) << push.body;
      if (!moving) {  // moving, J^T F changes faster than the lag lets the raw estimate follow
        EXPECT_LT(pushed_worst, 2e-3) << push.body;
      }
      EXPECT_GT(scale, 1.0);
      EXPECT_EQ(rig.arm.clampCount(), 0);
    }
  }
}

// ---- the default thresholds against the default plant's model error ---------------------------

struct FreeMotion {
  const char* name;
  std::function<Stages(const model::RobotModel&)> stages;
};

std::vector<FreeMotion> freeMotions() {
  return {
      {"cosines at 0.5 v_max, 0.5 a_max", [](const model::RobotModel& m) { return sinusoidStages(m, 8.0, 0.5, 0.5); }},
      {"cosines at 0.5 v_max, 1.0 a_max", [](const model::RobotModel& m) { return sinusoidStages(m, 8.0, 0.5, 1.0); }},
      {"random plans at 0.5 v_max, 0.5 a_max",
       [](const model::RobotModel& m) { return randomStages(m, qReady(), 10.0, 0.5, 0.5, 0.5, 1); }},
      {"random plans at 0.5 v_max, 0.5 a_max (seed 2)",
       [](const model::RobotModel& m) { return randomStages(m, qReady(), 10.0, 0.5, 0.5, 0.5, 2); }},
      {"random plans at 0.5 v_max, 1.0 a_max",
       [](const model::RobotModel& m) { return randomStages(m, qReady(), 10.0, 0.5, 1.0, 0.5, 3); }},
      {"random plans at 0.5 v_max, 1.0 a_max (seed 4)",
       [](const model::RobotModel& m) { return randomStages(m, qReady(), 10.0, 0.5, 1.0, 0.5, 4); }},
  };
}

// Measures the free-motion residual on the default plant (the figures behind the default
// thresholds, see ContactDetectorConfig::threshold_Nm) and checks that no motion makes a report.
TEST(ContactDetectorAgainstMujoco, FreeMotionResidualStaysBelowTheDefaultThresholds) {
  const model::RobotModel& model = panda().model;
  const ContactDetectorConfig defaults;
  Eigen::VectorXd overall = Eigen::VectorXd::Zero(7);
  for (const FreeMotion& motion : freeMotions()) {
    ObservedArm rig(sim::PlantConfig{});
    Eigen::VectorXd worst = Eigen::VectorXd::Zero(7), v_peak = Eigen::VectorXd::Zero(7), a_peak = Eigen::VectorXd::Zero(7);
    int reports = 0;
    const Stages stages = motion.stages(model);
    for (const Eigen::VectorXd& a : stages) a_peak = a_peak.cwiseMax(a.cwiseAbs());
    rig.follow(stages, [&](int) {
      worst = worst.cwiseMax(rig.detector.externalTorque().cwiseAbs());
      v_peak = v_peak.cwiseMax(rig.arm.v().cwiseAbs());
      reports += rig.verdict.contact();
      return true;
    });
    overall = overall.cwiseMax(worst);
    std::printf("%-46s max |r| [N m]:", motion.name);
    for (int j = 0; j < 7; ++j) std::printf(" %.3f", worst[j]);
    std::printf("  (peak |v| / v_max:");
    for (int j = 0; j < 7; ++j) std::printf(" %.2f", v_peak[j] / model.joints[static_cast<std::size_t>(j)].limits.v_max_rad_s);
    std::printf("; planned |a| / a_max:");
    for (int j = 0; j < 7; ++j) std::printf(" %.2f", a_peak[j] / model.joints[static_cast<std::size_t>(j)].limits.a_max_rad_s2);
    std::printf(")\n");
    EXPECT_EQ(reports, 0) << motion.name;
    EXPECT_EQ(rig.arm.clampCount(), 0) << motion.name;
  }
  std::printf("%-46s max |r| [N m]:", "all");
  for (int j = 0; j < 7; ++j) std::printf(" %.3f", overall[j]);
  std::printf("\n%-46s    x 1.5 [N m]:", "");
  for (int j = 0; j < 7; ++j) std::printf(" %.3f", 1.5 * overall[j]);
  std::printf("\n%-46s  thresholds [N m]:", "");
  for (int j = 0; j < 7; ++j) std::printf(" %.3f", defaults.threshold_Nm[static_cast<std::size_t>(j)]);
  std::printf("\n");
  for (int j = 0; j < 7; ++j)
    EXPECT_GE(defaults.threshold_Nm[static_cast<std::size_t>(j)], 1.5 * overall[j]) << "joint " << j + 1;
}

// ---- detection -------------------------------------------------------------------------------

// The default plant and thresholds, the arm moving (cosines at half the speed and acceleration
// limits); at 1 s a push of 20 or 40 N at the elbow or the TCP. Detected within 40 ms, on the
// joint with the largest |J^T F| / threshold (or one whose ratio is within 20 % of it: the
// estimate carries the model error too), with the push's sign.
TEST(ContactDetectorAgainstMujoco, DetectsAPushWithinMillisecondsOnAPlausibleJoint) {
  const model::RobotModel& model = panda().model;
  const ContactDetectorConfig defaults;
  std::vector<Push> pushes;
  for (const double newtons : {20.0, 40.0}) {
    pushes.push_back({"panda_link4", {0.0, 0.05, 0.0}, Eigen::Vector3d(20.0, -20.0, 28.0).normalized() * newtons});
    pushes.push_back({"panda_hand", {0.0, 0.0, 0.1034}, Eigen::Vector3d(0.0, 25.0, -31.0).normalized() * newtons});
  }
  for (const Push& push : pushes) {
    ObservedArm rig(sim::PlantConfig{});
    const int frame = *model.findFrame(push.body);
    const int body = rig.arm.bodyId(push.body);
    int pushed_at = -1, detected_at = -1, false_reports = 0;
    ContactVerdict first;
    Eigen::VectorXd truth;
    rig.follow(sinusoidStages(model, 2.0, 0.5, 0.5), [&](int k) {
      if (pushed_at < 0 && rig.verdict.contact()) ++false_reports;
      if (k == 999) {
        std::vector<Eigen::Isometry3d> X;
        model::forwardKinematics(model, rig.arm.q(), X);
        rig.arm.setExternalForce(body, push.f_world_N, model::framePose(model, X, frame) * push.p_frame_m);
        truth = jacobianTransposeForce(model, rig.arm.q(), frame, push.p_frame_m, push.f_world_N);
        pushed_at = k;
        return true;
      }
      if (pushed_at >= 0 && rig.verdict.contact()) {
        detected_at = k;
        first = rig.verdict;
        return false;
      }
      return true;
    });
    ASSERT_GE(detected_at, 0) << push.body;
    double best_ratio = 0.0;
    int best = -1;
    for (int j = 0; j < 7; ++j) {
      const double ratio = std::abs(truth[j]) / defaults.threshold_Nm[static_cast<std::size_t>(j)];
      if (ratio > best_ratio) best_ratio = ratio, best = j;
    }
    const double reported_ratio =
        std::abs(truth[first.joint]) / defaults.threshold_Nm[static_cast<std::size_t>(first.joint)];
    const double latency_ms = (detected_at - pushed_at) * kDt_s * 1e3;
    std::printf("%s: %.0f N push, J^T F =", push.body, push.f_world_N.norm());
    for (int j = 0; j < 7; ++j) std::printf(" %.1f", truth[j]);
    std::printf(" N m; detected after %.0f ms on joint %d (estimate %.2f N m, true %.2f N m; largest ratio joint %d)\n",
                latency_ms, first.joint + 1, first.torque_Nm, truth[first.joint], best + 1);
    EXPECT_EQ(false_reports, 0) << push.body;
    EXPECT_LE(latency_ms, 40.0) << push.body;
    EXPECT_GE(reported_ratio, 0.8 * best_ratio) << push.body << ": reported joint " << first.joint + 1;
    EXPECT_GT(first.torque_Nm * truth[first.joint], 0.0) << "the estimate has the push's sign";
  }
}

// A real MuJoCo contact: joint 1 swings the arm (0.8 rad in 1.6 s, peak 1 rad/s, the plan
// ignores the box) into a small box beside the upper arm (link3's capsule, body 3). Detected
// within 40 ms of MuJoCo's first contact, on joint 1, 2 or 3 (joints past the touched link feel
// nothing), against the swing.
TEST(ContactDetectorAgainstMujoco, DetectsTheUpperArmHittingABox) {
  const model::RobotDescription& desc = panda();
  const model::RobotModel& model = desc.model;
  // Where link3's capsule will be once joint 1 has turned by 0.3 rad.
  const auto capsule = std::find_if(desc.capsules.begin(), desc.capsules.end(),
                                    [](const model::LinkCapsule& c) { return c.name == "link3"; });
  ASSERT_NE(capsule, desc.capsules.end());
  Eigen::VectorXd q_touch = qReady();
  q_touch[0] += 0.3;
  std::vector<Eigen::Isometry3d> X;
  model::forwardKinematics(model, q_touch, X);
  const Eigen::Vector3d mid =
      X[static_cast<std::size_t>(capsule->body)] * (0.5 * (capsule->capsule_body.p0 + capsule->capsule_body.p1));
  const Eigen::Vector3d swing = Eigen::Vector3d::UnitZ().cross(mid).normalized();  // +q1 motion direction
  const double half = 0.03;
  sim::PlantConfig plant;
  plant.contacts.capsules = desc.capsules;
  geometry::Box box;
  box.X_frame_box.translation() = mid + swing * (capsule->capsule_body.radius + half);
  box.half_extents = Eigen::Vector3d::Constant(half);
  plant.contacts.obstacles = {box};

  ObservedArm rig(plant);
  int contact_at = -1, detected_at = -1;
  ContactVerdict first;
  double v1_at_detection = 0.0;
  rig.follow(jointMoveStages(7, 0, 0.8, 1.6), [&](int k) {
    if (contact_at < 0 && rig.arm.inContact()) contact_at = k;
    if (rig.verdict.contact()) {
      detected_at = k;
      first = rig.verdict;
      v1_at_detection = rig.arm.v()[0];
      return false;
    }
    return true;
  });
  ASSERT_GE(contact_at, 0) << "the arm never reached the box";
  ASSERT_GE(detected_at, 0) << "the contact was not detected";
  const double latency_ms = (detected_at - contact_at) * kDt_s * 1e3;
  std::printf("upper arm into a box: first MuJoCo contact at %.3f s, detected %.0f ms later on joint %d "
              "(estimate %.2f N m, contact force %.1f N, q1 %.3f rad, v1 %.2f rad/s)\n",
              (contact_at + 1) * kDt_s, latency_ms, first.joint + 1, first.torque_Nm, rig.arm.contactForce_N(),
              rig.arm.q()[0], v1_at_detection);
  EXPECT_GE(detected_at, contact_at);
  EXPECT_LE(latency_ms, 40.0);
  EXPECT_LE(first.joint, 2);
  EXPECT_LT(rig.detector.externalTorque()[0] * v1_at_detection, 0.0) << "the box resists the swing";
}

// ---- real-time contract ----------------------------------------------------------------------

TEST(ContactDetector, UpdateAndResetDoNotAllocate) {
  // Record 2 s of a moving, pushed arm first (the plant is not under test here), then replay it.
  ObservedArm rig(sim::PlantConfig{});
  std::vector<Eigen::VectorXd> q, v, tau;
  const int hand = rig.arm.bodyId("panda_hand");
  rig.follow(sinusoidStages(panda().model, 2.0, 0.5, 0.5), [&](int k) {
    if (k == 1000) rig.arm.setExternalForce(hand, Eigen::Vector3d(0.0, 0.0, -40.0), Eigen::Vector3d(0.4, 0.0, 0.4));
    q.push_back(rig.arm.q());
    v.push_back(rig.arm.v());
    tau.push_back(rig.arm.appliedTorque());
    return true;
  });
  ContactDetector detector(panda().model, ContactDetectorConfig{});
  int reports = 0;
  double sink = 0.0;
  std::uint64_t allocations = 0;
  {
    cosmik::test::AllocationCounter counter;
    detector.reset(q[0], v[0]);
    for (std::size_t k = 1; k < q.size(); ++k) {
      const ContactVerdict verdict = detector.update(q[k], v[k], tau[k], kDt_s);
      reports += verdict.contact();
      sink += detector.externalTorque()[3];
    }
    // A Map of the feedback's std::array (what the torque loop holds) binds without a copy.
    std::array<double, arm::kMaxJoints> q_array{}, v_array{}, tau_array{};
    for (int j = 0; j < 7; ++j) q_array[static_cast<std::size_t>(j)] = q.back()[j], tau_array[static_cast<std::size_t>(j)] = tau.back()[j];
    reports += detector
                   .update(Eigen::Map<const Eigen::VectorXd>(q_array.data(), 7), Eigen::Map<const Eigen::VectorXd>(v_array.data(), 7),
                           Eigen::Map<const Eigen::VectorXd>(tau_array.data(), 7), kDt_s)
                   .contact();
    allocations = counter.count();
  }
  EXPECT_EQ(allocations, 0u);
  EXPECT_GT(reports, 0);  // the pushed half took the contact path
  EXPECT_TRUE(std::isfinite(sink));
}

}  // namespace
}  // namespace cosmik::daemon
