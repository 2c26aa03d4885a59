// Speed and separation monitoring: the monitor's geometry against FCL and its approach speeds
// against finite differences of that geometry, and the torque loop that follows a plan at the
// monitor's pace on the MuJoCo plant: slowing and stopping before a person on the path, keeping
// the path, capping the speed near them, resuming when they leave, and stopping from the
// collaborative speed within the configured stopping time and distance.
#include "daemon/torque_loop/speed_separation.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "planner/geometry/capsule_capsule.hpp"
#include "planner/model/kinematics.hpp"
#include "tests/daemon/torque_loop/loop_rig.hpp"
#include "tests/planner/geometry/fcl_reference.hpp"

namespace cosmik::daemon::testing {
namespace {

constexpr std::int64_t kNowNs = 5'000'000'000;

HumanFrame frameOf(const std::vector<geometry::Capsule>& capsules, std::int64_t capture_ns) {
  HumanFrame f;
  f.sequence = 1;
  f.receive_ns = capture_ns;
  f.capture_ns = capture_ns;
  f.n = static_cast<int>(capsules.size());
  for (std::size_t i = 0; i < capsules.size(); ++i) {
    WorldCapsule& c = f.capsules[i];
    for (int k = 0; k < 3; ++k) {
      c.p_a_m[static_cast<std::size_t>(k)] = capsules[i].p0[k];
      c.p_b_m[static_cast<std::size_t>(k)] = capsules[i].p1[k];
    }
    c.radius_m = capsules[i].radius;
  }
  return f;
}

/// The robot's capsules in the world at q, from the kinematics and the description.
std::vector<geometry::Capsule> robotCapsules(const model::RobotDescription& robot, const Eigen::VectorXd& q) {
  std::vector<Eigen::Isometry3d> X;
  model::forwardKinematics(robot.model, q, X);
  std::vector<geometry::Capsule> out;
  for (const model::LinkCapsule& c : robot.capsules) {
    const Eigen::Isometry3d& Xb = X[static_cast<std::size_t>(c.body)];
    out.push_back({Xb * c.capsule_body.p0, Xb * c.capsule_body.p1, c.capsule_body.radius});
  }
  return out;
}

double fclSeparation(const model::RobotDescription& robot, const Eigen::VectorXd& q,
                     const std::vector<geometry::Capsule>& humans) {
  double least = std::numeric_limits<double>::infinity();
  for (const geometry::Capsule& r : robotCapsules(robot, q))
    for (const geometry::Capsule& h : humans)
      least = std::min(least, geometry::test::fclDistance(geometry::test::toFcl(r), geometry::test::toFcl(h)).distance);
  return least;
}

Eigen::VectorXd randomPose(std::mt19937& rng, const model::RobotModel& m) {
  Eigen::VectorXd q(m.dof());
  for (int j = 0; j < m.dof(); ++j) {
    const model::JointLimits& l = m.joints[static_cast<std::size_t>(j)].limits;
    q[j] = std::uniform_real_distribution<double>(l.q_min_rad, l.q_max_rad)(rng);
  }
  return q;
}

TEST(SpeedSeparation, TheSeparationIsFclsDistanceLessTheDistanceThePersonCanHaveMovedSinceCapture) {
  const model::RobotDescription robot = model::loadRobotDescription(yamlPath());
  SpeedSeparationConfig config;
  SpeedSeparationMonitor monitor(robot, config);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> coord(-0.8, 0.8), radius(0.03, 0.08);
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(7);
  int compared = 0;
  for (int trial = 0; trial < 200; ++trial) {
    const Eigen::VectorXd q = randomPose(rng, robot.model);
    std::vector<geometry::Capsule> humans;
    for (int k = 0; k < 3; ++k)
      humans.push_back({Eigen::Vector3d(coord(rng), coord(rng), coord(rng) + 0.6),
                        Eigen::Vector3d(coord(rng), coord(rng), coord(rng) + 0.6), radius(rng)});
    const double fcl = fclSeparation(robot, q, humans);
    if (!(fcl > 1e-3)) continue;  // FCL's distance is meaningful only apart
    const double age_s = 0.001 * (trial % 60);
    monitor.setHumans(frameOf(humans, kNowNs - std::llround(age_s * 1e9)));
    const SeparationReading& r = monitor.evaluate(q, zero, zero, kNowNs);
    EXPECT_NEAR(r.separation_m, fcl - config.human_speed_m_s * age_s, 1e-6) << "trial " << trial;
    ++compared;
  }
  EXPECT_GT(compared, 100);
}

TEST(SpeedSeparation, TheApproachSpeedIsTheRateAtWhichTheFclSeparationShrinks) {
  const model::RobotDescription robot = model::loadRobotDescription(yamlPath());
  SpeedSeparationMonitor monitor(robot, SpeedSeparationConfig{});
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> coord(-0.6, 0.6), speed(-1.0, 1.0);
  int compared = 0;
  for (int trial = 0; trial < 200 && compared < 60; ++trial) {
    const Eigen::VectorXd q = randomPose(rng, robot.model);
    Eigen::VectorXd v(7);
    for (int j = 0; j < 7; ++j) v[j] = speed(rng);
    // One human capsule near a random robot capsule, so the closest pair is well defined.
    const std::vector<geometry::Capsule> r = robotCapsules(robot, q);
    const geometry::Capsule& target = r[static_cast<std::size_t>(trial) % r.size()];
    const Eigen::Vector3d offset(coord(rng), coord(rng), coord(rng));
    const Eigen::Vector3d mid = 0.5 * (target.p0 + target.p1) + 0.25 * offset.normalized();
    const std::vector<geometry::Capsule> humans{{mid, mid + Eigen::Vector3d(0.0, 0.0, 0.2), 0.04}};
    const double h = 1e-5;
    const double ahead = fclSeparation(robot, q + h * v, humans), behind = fclSeparation(robot, q - h * v, humans);
    if (!(std::min(ahead, behind) > 0.01)) continue;
    monitor.setHumans(frameOf(humans, kNowNs));
    const SeparationReading& reading = monitor.evaluate(q, v, Eigen::VectorXd::Zero(7), kNowNs);
    EXPECT_NEAR(reading.approach_speed_m_s, -(ahead - behind) / (2 * h), 2e-3) << "trial " << trial;
    ++compared;
  }
  EXPECT_GE(compared, 40);
}

TEST(SpeedSeparation, TheProtectiveSeparationIsTheIsoFormulaWithTheStoppingTermsAtTheSpeed) {
  const model::RobotDescription robot = model::loadRobotDescription(yamlPath());
  SpeedSeparationConfig c;
  c.human_speed_m_s = 2.0;
  c.reaction_time_s = 0.002;
  c.stopping_time_s = 0.1;
  c.stopping_distance_m = 0.0125;
  c.intrusion_distance_m = 0.01;
  c.position_uncertainty_m = 0.02;
  c.collaborative_speed_m_s = 0.25;
  const SpeedSeparationMonitor monitor(robot, c);
  // At the collaborative speed, straight at the person: v_h (T_r + T_s) + v_r T_r + B + C + Z.
  EXPECT_NEAR(monitor.protectiveSeparation(0.25, 0.25), 2.0 * (0.002 + 0.1) + 0.25 * 0.002 + 0.0125 + 0.01 + 0.02, 1e-12);
  // Half the speed: half the stopping time, a quarter of the stopping distance.
  EXPECT_NEAR(monitor.protectiveSeparation(0.125, 0.125), 2.0 * (0.002 + 0.05) + 0.125 * 0.002 + 0.0125 / 4 + 0.03, 1e-12);
  // Moving away: the person's approach during the stop remains, the robot's own terms go.
  EXPECT_NEAR(monitor.protectiveSeparation(0.25, -0.25), 2.0 * (0.002 + 0.1) + 0.03, 1e-12);
  EXPECT_NEAR(monitor.protectiveSeparation(0.0, 0.0), 2.0 * 0.002 + 0.03, 1e-12);
}

TEST(SpeedSeparation, NobodySeenOrMonitoringOffAllowsThePlannedSpeed) {
  const model::RobotDescription robot = model::loadRobotDescription(yamlPath());
  const Eigen::VectorXd q = qReady(), v = Eigen::VectorXd::Constant(7, 1.0);
  SpeedSeparationMonitor monitor(robot, SpeedSeparationConfig{});
  EXPECT_EQ(monitor.evaluate(q, v, v, kNowNs).allowed_scale, 1.0);
  EXPECT_TRUE(std::isinf(monitor.reading().separation_m));
  monitor.setHumans(frameOf({}, kNowNs));
  EXPECT_EQ(monitor.evaluate(q, v, v, kNowNs).allowed_scale, 1.0);

  const std::vector<geometry::Capsule> touching{{robotCapsules(robot, q)[5].p0, robotCapsules(robot, q)[5].p1, 0.05}};
  monitor.setHumans(frameOf(touching, kNowNs));
  EXPECT_EQ(monitor.evaluate(q, v, v, kNowNs).allowed_scale, 0.0);
  SpeedSeparationConfig off;
  off.enabled = false;
  SpeedSeparationMonitor disabled(robot, off);
  disabled.setHumans(frameOf(touching, kNowNs));
  EXPECT_EQ(disabled.evaluate(q, v, v, kNowNs).allowed_scale, 1.0);
}

TEST(SpeedSeparation, AtTheAllowedScaleNoPointNearThePersonIsFasterThanTheCollaborativeSpeed) {
  const model::RobotDescription robot = model::loadRobotDescription(yamlPath());
  SpeedSeparationConfig c;
  c.human_speed_m_s = 0.0;  // isolate the zone limit from S_p
  c.position_uncertainty_m = 0.0;
  c.reaction_time_s = 0.0;
  c.stopping_distance_m = 0.0;
  c.stopping_time_s = 1e-6;
  c.cap_retreat = true;  // every direction counts: the measured speed is what the cap bounds
  SpeedSeparationMonitor monitor(robot, c);
  SpeedSeparationConfig lenient = c;
  lenient.cap_retreat = false;
  SpeedSeparationMonitor yielding(robot, lenient);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> speed(-2.0, 2.0);
  int capped = 0;
  for (int trial = 0; trial < 100; ++trial) {
    const Eigen::VectorXd q = randomPose(rng, robot.model);
    Eigen::VectorXd v(7);
    for (int j = 0; j < 7; ++j) v[j] = speed(rng);
    const Eigen::Vector3d wrist = robotCapsules(robot, q)[6].p0;
    const std::vector<geometry::Capsule> humans{{wrist + Eigen::Vector3d(0.0, 0.15, 0.0), wrist + Eigen::Vector3d(0.0, 0.15, 0.2), 0.03}};
    monitor.setHumans(frameOf(humans, kNowNs));
    const double s = monitor.evaluate(q, v, v, kNowNs).allowed_scale;
    yielding.setHumans(frameOf(humans, kNowNs));
    EXPECT_GE(yielding.evaluate(q, v, v, kNowNs).allowed_scale, s) << "motion away from the person counts less, never more";
    // Moving at that scale, the measured speed of every point within the zone is at the cap.
    const Eigen::VectorXd scaled = s * v;
    const double near = monitor.evaluate(q, scaled, scaled, kNowNs).near_person_speed_m_s;
    EXPECT_LE(near, c.collaborative_speed_m_s + 1e-3) << "trial " << trial;
    capped += s < 1.0;
  }
  EXPECT_GT(capped, 50);
}

// ---- the torque loop at the monitor's pace -------------------------------------------------------

/// One shuttle move's TCP positions, to put a person on the path.
Eigen::Vector3d tcpAt(const model::RobotDescription& robot, const Eigen::VectorXd& q) {
  std::vector<Eigen::Isometry3d> X;
  model::forwardKinematics(robot.model, q, X);
  return model::framePose(robot.model, X, robot.tcp_frame).translation();
}

double tcpSpeed(const model::RobotDescription& robot, const TelemetrySample& s) {
  Eigen::VectorXd q(7), v(7);
  for (int j = 0; j < 7; ++j) {
    q[j] = s.q_rad[static_cast<std::size_t>(j)];
    v[j] = s.v_rad_s[static_cast<std::size_t>(j)];
  }
  std::vector<Eigen::Isometry3d> X;
  model::forwardKinematics(robot.model, q, X);
  Eigen::Matrix<double, 6, Eigen::Dynamic> J;
  model::frameJacobian(robot.model, X, robot.tcp_frame, J);
  return (J.topRows<3>() * v).norm();
}

double trueSeparation(const model::RobotDescription& robot, const TelemetrySample& s, const geometry::Capsule& person) {
  Eigen::VectorXd q(7);
  for (int j = 0; j < 7; ++j) q[j] = s.q_rad[static_cast<std::size_t>(j)];
  double least = std::numeric_limits<double>::infinity();
  for (const geometry::Capsule& r : robotCapsules(robot, q)) least = std::min(least, geometry::capsuleCapsule(r, person).clearance());
  return least;
}

TEST(TorqueLoopSpeedSeparation, APersonOnThePathSlowsTheArmToAStopOnItsPathAndItGoesOnWhenTheyLeave) {
  TorqueLoopConfig config;
  config.speed_separation.human_speed_m_s = 1.0;
  LoopRig rig(config);
  const CosineShuttle shuttle{qReady(), 0.4, rig.nowS() + 0.2};
  // A forearm across the TCP's path, three quarters of the way through the first move.
  RefState at{Eigen::VectorXd::Zero(7), Eigen::VectorXd::Zero(7), Eigen::VectorXd::Zero(7)};
  shuttle(shuttle.t0_s + 1.3, at);
  const Eigen::Vector3d p = tcpAt(rig.desc, at.q);
  const Eigen::Vector3d across = (p - tcpAt(rig.desc, qReady())).cross(Eigen::Vector3d::UnitZ()).normalized();
  const geometry::Capsule forearm{p - 0.12 * across, p + 0.12 * across, 0.04};
  const SpeedSeparationConfig& c = rig.loop.config().speed_separation;

  double least_true = std::numeric_limits<double>::infinity(), fastest_near = 0.0, least_scale = 1.0;
  bool off_path = false;
  for (int k = 0; k < 4000; ++k) {
    if (k % 20 == 0) {
      rig.beat();
      rig.publishPlanAlongPath(shuttle);
    }
    // Seen by the estimator every 10 ms, 20 ms after the capture.
    if (k % 10 == 0) rig.humans->writeFromWriter(frameOf({forearm}, rig.now() - 20'000'000));
    rig.cycle();
    const TelemetrySample& s = rig.last;
    if (k > 10) {
      ASSERT_EQ(s.mode, LoopMode::kTracking) << "cycle " << k;
    }
    least_true = std::min(least_true, trueSeparation(rig.desc, s, forearm));
    least_scale = std::min(least_scale, s.safety.speed_scale);
    if (s.safety.separation_m <= c.collaborative_distance_m) fastest_near = std::max(fastest_near, tcpSpeed(rig.desc, s));
    // The shuttle moves every joint by the same amount: its path is the line q_start + x (1..1).
    for (int j = 1; j < 7; ++j)
      off_path = off_path || std::abs((s.q_ref_rad[j] - qReady()[j]) - (s.q_ref_rad[0] - qReady()[0])) > 1e-9;
  }
  EXPECT_FALSE(off_path);
  EXPECT_LT(least_scale, 0.01);                     // a category-2 stop (the pace eases into 0)
  EXPECT_GT(least_true, c.position_uncertainty_m);  // never reached the person
  EXPECT_LE(fastest_near, c.collaborative_speed_m_s + 0.02);
  EXPECT_GT(rig.last.counters.scaled_cycles, 1000u);
  // Stopped short of the forearm, 0.73 of the way (at 1.3 s of the 2 s cosine move).
  EXPECT_LT(rig.last.q_ref_rad[0] - qReady()[0], 0.4 * 0.72);
  EXPECT_LT(tcpSpeed(rig.desc, rig.last), 0.01);
  std::printf("closest %.1f mm, fastest within %.2f m %.3f m/s\n", least_true * 1e3, c.collaborative_distance_m, fastest_near);

  // The person leaves: the arm resumes by itself and completes the move.
  rig.humans->writeFromWriter(frameOf({}, rig.now()));
  double furthest = 0.0;
  for (int k = 0; k < 6000; ++k) {
    if (k % 20 == 0) {
      rig.beat();
      rig.publishPlanAlongPath(shuttle);
    }
    rig.cycle();
    furthest = std::max(furthest, rig.last.q_ref_rad[0] - qReady()[0]);
  }
  EXPECT_EQ(rig.last.safety.speed_scale, 1.0);
  EXPECT_NEAR(furthest, 0.4, 1e-3);
}

TEST(TorqueLoopSpeedSeparation, AStopFromTheCollaborativeSpeedTakesAtMostTheConfiguredStoppingTimeAndDistance) {
  LoopRig rig;
  // A slow shuttle: the TCP near the collaborative speed in mid-move.
  const CosineShuttle shuttle{qReady(), 0.7, rig.nowS() + 0.2};
  const SpeedSeparationConfig& c = rig.loop.config().speed_separation;
  int k = 0;
  double v0 = 0.0;
  for (; k < 3000; ++k) {
    if (k % 20 == 0) {
      rig.beat();
      rig.publishPlanAlongPath(shuttle);
    }
    rig.cycle();
    v0 = tcpSpeed(rig.desc, rig.last);
    if (v0 > 0.8 * c.collaborative_speed_m_s) break;
  }
  ASSERT_GT(v0, 0.8 * c.collaborative_speed_m_s);
  ASSERT_LE(v0, 1.2 * c.collaborative_speed_m_s);
  // Someone right ahead of the tool: the pace goes to 0 at once, as fast as the joints may decelerate.
  const Eigen::Map<const Eigen::VectorXd> q_now(rig.last.q_rad.data(), 7), v_now(rig.last.v_rad_s.data(), 7);
  const Eigen::Vector3d p = tcpAt(rig.desc, q_now);
  const Eigen::Vector3d ahead = (tcpAt(rig.desc, q_now + 1e-3 * v_now) - p).normalized();
  const Eigen::Vector3d across = ahead.cross(Eigen::Vector3d::UnitZ()).normalized();
  const Eigen::Vector3d centre = p + 0.1 * ahead;
  rig.humans->writeFromWriter(frameOf({{centre - 0.1 * across, centre + 0.1 * across, 0.04}}, rig.now()));
  Eigen::Vector3d last_tcp = p;
  double travelled = 0.0, stop_time = -1.0;
  for (int n = 1; n <= 1000; ++n) {
    if ((k + n) % 20 == 0) {
      rig.beat();
      rig.publishPlanAlongPath(shuttle);
    }
    rig.cycle();
    const Eigen::Vector3d tcp = tcpAt(rig.desc, Eigen::Map<const Eigen::VectorXd>(rig.last.q_rad.data(), 7));
    travelled += (tcp - last_tcp).norm();
    last_tcp = tcp;
    if (tcpSpeed(rig.desc, rig.last) < 0.005) {
      stop_time = n * 1e-3;
      break;
    }
  }
  ASSERT_GT(stop_time, 0.0) << "the arm did not stop";
  // Scaled to the collaborative speed as the monitor scales them (constant deceleration).
  const double ratio = c.collaborative_speed_m_s / v0;
  std::printf("stop from %.3f m/s: %.1f ms, %.1f mm (at %.2f m/s: %.1f ms, %.1f mm; configured %.0f ms, %.1f mm)\n", v0,
              stop_time * 1e3, travelled * 1e3, c.collaborative_speed_m_s, stop_time * ratio * 1e3,
              travelled * ratio * ratio * 1e3, c.stopping_time_s * 1e3, c.stopping_distance_m * 1e3);
  EXPECT_LE(stop_time * ratio, c.stopping_time_s);
  EXPECT_LE(travelled * ratio * ratio, c.stopping_distance_m);
}

}  // namespace
}  // namespace cosmik::daemon::testing
