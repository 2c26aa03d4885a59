#include "planner/mppi/people_speed_cap.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include <fcl/fcl.h>
#include <gtest/gtest.h>

#include "planner/geometry/segment_distance.hpp"
#include "planner/model/kinematics.hpp"
#include "planner/mppi/collision_set.hpp"
#include "planner/mppi/lane_kinematics.hpp"
#include "planner/mppi/mppi_planner.hpp"

namespace cosmik::mppi {
namespace {

PeopleSpeedCap isoCap(bool cap_retreat) {
  PeopleSpeedCap c;
  c.distance_m = 0.2;
  c.speed_m_s = 0.25;
  c.deceleration_m_s2 = 1.25;
  c.cap_retreat = cap_retreat;
  c.reach_m = 0.15;
  return c;
}

/// An FCL capsule on the segment p0 p1 (FCL's capsules lie along their frame's z axis).
struct FclCapsule {
  fcl::Capsuled shape;
  fcl::Transform3d X;
};

FclCapsule fclCapsule(const Eigen::Vector3d& p0, const Eigen::Vector3d& p1, double radius) {
  const Eigen::Vector3d axis = p1 - p0;
  FclCapsule c{fcl::Capsuled(radius, axis.norm()), fcl::Transform3d::Identity()};
  c.X.translation() = 0.5 * (p0 + p1);
  c.X.linear() = Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), axis).toRotationMatrix();
  return c;
}

/// The excess in double: the distance and the direction to the person from FCL's nearest points.
double referenceExcess(const Eigen::Vector3d& a0, const Eigen::Vector3d& a1, const Eigen::Vector3d& a0_before,
                       const Eigen::Vector3d& a1_before, double ra, const Eigen::Vector3d& b0,
                       const Eigen::Vector3d& b1, double rb, const PeopleSpeedCap& cap, double dt_s,
                       double* separation_out) {
  const FclCapsule robot = fclCapsule(a0, a1, ra), person = fclCapsule(b0, b1, rb);
  fcl::DistanceRequestd request(true);
  fcl::DistanceResultd result;
  fcl::distance(&robot.shape, robot.X, &person.shape, person.X, request, result);
  *separation_out = result.min_distance;
  const Eigen::Vector3d n = (result.nearest_points[1] - result.nearest_points[0]).normalized();
  const auto counted = [&](const Eigen::Vector3d& v) {
    const double away = cap.cap_retreat ? 0.0 : std::min(0.0, v.dot(n));
    return (v - away * n).norm();
  };
  const double speed = std::max(counted((a0 - a0_before) / dt_s), counted((a1 - a1_before) / dt_s));
  const double beyond = std::max(0.0, result.min_distance - cap.distance_m);
  const double allowed = std::sqrt(cap.speed_m_s * cap.speed_m_s + 2.0 * cap.deceleration_m_s2 * beyond);
  if (result.min_distance > cap.distance_m + cap.reach_m) return 0.0;
  return dt_s * std::max(0.0, speed - allowed);
}

void setLane(Vec3Lanes& v, int l, const Eigen::Vector3d& p) {
  v.x[l] = static_cast<float>(p.x());
  v.y[l] = static_cast<float>(p.y());
  v.z[l] = static_cast<float>(p.z());
}

Vec3f toF(const Eigen::Vector3d& p) {
  return {static_cast<float>(p.x()), static_cast<float>(p.y()), static_cast<float>(p.z())};
}

// The lane kernel against a double reference whose distances and directions come from FCL, on
// random capsules moving in random directions at up to 2 m/s, both ways of counting retreat.
TEST(PeopleSpeedCap, ExcessMatchesADoubleReferenceWithFclNearestPoints) {
  constexpr double kDt = 0.02;
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const auto point = [&](double half) { return Eigen::Vector3d(half * u(rng), half * u(rng), half * u(rng)); };
  int capped = 0, compared = 0;
  double worst = 0.0;
  for (const bool cap_retreat : {false, true}) {
    const PeopleSpeedCap cap = isoCap(cap_retreat);
    const PeopleSpeedCapF capf = toFloat(cap, kDt);
    for (int batch = 0; batch < 2000; ++batch) {
      const Eigen::Vector3d b0 = point(0.3), b1 = b0 + point(0.2);
      const double rb = 0.03 + 0.03 * (u(rng) + 1.0);
      const double ra = 0.04 + 0.02 * (u(rng) + 1.0);
      Vec3Lanes a0, a1, a0_before, a1_before;
      Eigen::Vector3d p0[kLanes], p1[kLanes], p0_before[kLanes], p1_before[kLanes];
      for (int l = 0; l < kLanes; ++l) {
        p0[l] = point(0.6);
        p1[l] = p0[l] + point(0.15);
        p0_before[l] = p0[l] - point(2.0 / std::sqrt(3.0)) * kDt;
        p1_before[l] = p1[l] - point(2.0 / std::sqrt(3.0)) * kDt;
        setLane(a0, l, p0[l]);
        setLane(a1, l, p1[l]);
        setLane(a0_before, l, p0_before[l]);
        setLane(a1_before, l, p1_before[l]);
      }
      alignas(64) float excess[kLanes] = {};
      addSpeedExcessNearPerson(a0, a1, a0_before, a1_before, static_cast<float>(ra), toF(b0), toF(b1),
                               static_cast<float>(rb), capf, excess);
      for (int l = 0; l < kLanes; ++l) {
        double separation = 0.0;
        const double expected =
            referenceExcess(p0[l], p1[l], p0_before[l], p1_before[l], ra, b0, b1, rb, cap, kDt, &separation);
        // Overlapping capsules have no direction; at the reach's edge the excess steps to 0.
        if (separation < 1e-3 || std::abs(separation - cap.distance_m - cap.reach_m) < 1e-4) continue;
        ++compared;
        capped += expected > 0.0;
        worst = std::max(worst, std::abs(excess[l] - expected));
        ASSERT_NEAR(excess[l], expected, 2e-5) << "retreat capped " << cap_retreat << ", separation " << separation;
      }
    }
  }
  std::printf("compared %d lanes, %d over the limit, worst |float - double| %.2e m\n", compared, capped, worst);
  EXPECT_GT(capped, compared / 20);
}

// Within the zone a point moving straight away from the person is not slowed (it yields), unless
// retreat is capped too; moving along or towards them at the same speed is.
TEST(PeopleSpeedCap, MotionStraightAwayCountsOnlyWhenRetreatIsCapped) {
  constexpr double kDt = 0.02;
  const Eigen::Vector3d b0(0.0, 0.0, 0.0), b1(0.0, 0.0, 0.3);  // a forearm along z
  // A short robot capsule 10 cm from its axis (5 cm clearance with both radii).
  const Eigen::Vector3d a0(0.1, 0.0, 0.1), a1(0.1, 0.0, 0.15);
  const auto excessMoving = [&](const Eigen::Vector3d& v_m_s, bool cap_retreat) {
    Vec3Lanes p0, p1, p0_before, p1_before;
    for (int l = 0; l < kLanes; ++l) {
      setLane(p0, l, a0);
      setLane(p1, l, a1);
      setLane(p0_before, l, a0 - v_m_s * kDt);
      setLane(p1_before, l, a1 - v_m_s * kDt);
    }
    alignas(64) float excess[kLanes] = {};
    addSpeedExcessNearPerson(p0, p1, p0_before, p1_before, 0.025f, toF(b0), toF(b1), 0.025f,
                             toFloat(isoCap(cap_retreat), kDt), excess);
    return excess[0] / kDt;  // [m/s]
  };
  EXPECT_FLOAT_EQ(excessMoving({1.0, 0.0, 0.0}, false), 0.f);             // away
  EXPECT_NEAR(excessMoving({1.0, 0.0, 0.0}, true), 0.75, 1e-4);          // away, capped
  EXPECT_NEAR(excessMoving({0.0, 1.0, 0.0}, false), 0.75, 1e-4);         // along
  EXPECT_NEAR(excessMoving({-1.0, 0.0, 0.0}, false), 0.75, 1e-4);        // towards
  EXPECT_NEAR(excessMoving({0.6, 0.8, 0.0}, false), 0.8 - 0.25, 1e-4);   // away and along: the along part
  EXPECT_FLOAT_EQ(excessMoving({0.0, 0.2, 0.0}, false), 0.f);            // below the cap
}

const model::RobotDescription& panda() {
  static const model::RobotDescription robot = model::loadRobotDescription(model::defaultRobotYaml());
  return robot;
}

// In a CollisionSet the limit holds near the capsules that are people only, from the second stage
// on, and the broad phase (which skips pairs beyond reach) adds exactly what every pair adds.
TEST(PeopleSpeedCap, CollisionSetCountsPeopleOnlyAndTheBroadPhaseKeepsTheSum) {
  const model::RobotModel& m = panda().model;
  Scene scene;
  scene.capsules.push_back({Eigen::Vector3d(0.45, -0.3, 0.45), Eigen::Vector3d(0.45, 0.3, 0.45), 0.04});  // a bar
  scene.capsules.push_back({Eigen::Vector3d(0.35, -0.3, 0.6), Eigen::Vector3d(0.35, 0.3, 0.6), 0.04});   // a forearm
  CollisionSet set;
  set.configure(panda().capsules, panda().self_pairs, 4, 0, 0, 2, 0.02);
  set.setPeopleSpeedCap(isoCap(false));
  const LaneKinematics kin(m);
  std::mt19937 rng(11);
  std::normal_distribution<double> spread(0.0, 0.3);
  std::vector<PoseLanes> X(static_cast<std::size_t>(m.dof()) + 1);
  const Eigen::VectorXd q_mid = (Eigen::VectorXd(7) << 0.0, 0.2, 0.0, -1.8, 0.0, 2.0, 0.8).finished();
  double people_excess = 0.0;
  for (const int first_person : {1, 2}) {  // 2: no capsule is a person
    scene.first_person_capsule = first_person;
    ASSERT_EQ(set.setScene(scene), "");
    for (int batch = 0; batch < 300; ++batch) {
      alignas(64) float q[kMaxDof][kLanes];
      alignas(64) float dq[kMaxDof][kLanes];
      for (int j = 0; j < m.dof(); ++j)
        for (int l = 0; l < kLanes; ++l) {
          q[j][l] = static_cast<float>(q_mid[j] + spread(rng));
          dq[j][l] = static_cast<float>(0.04 * spread(rng));  // up to a few rad/s over 20 ms
        }
      float excess_of[2][kLanes];
      for (const CollisionSet::Mode mode : {CollisionSet::Mode::kBroadPhase, CollisionSet::Mode::kExact}) {
        CollisionSet::Workspace ws;
        alignas(64) float violation[kLanes] = {}, excess[kLanes] = {};
        alignas(64) float min_clear[kLanes], min_self[kLanes];
        std::fill(min_clear, min_clear + kLanes, std::numeric_limits<float>::infinity());
        std::fill(min_self, min_self + kLanes, std::numeric_limits<float>::infinity());
        for (int stage = 0; stage < 2; ++stage) {
          if (stage == 1)
            for (int j = 0; j < m.dof(); ++j)
              for (int l = 0; l < kLanes; ++l) q[j][l] += dq[j][l];
          kin.forward(q, X.data());
          set.evaluate(stage, X.data(), 0.05f, mode, ws, violation, min_clear, min_self, excess);
          if (stage == 0) {
            for (int l = 0; l < kLanes; ++l) ASSERT_EQ(excess[l], 0.f) << "stage 0 has no motion to check";
          }
        }
        std::copy(excess, excess + kLanes, excess_of[mode == CollisionSet::Mode::kExact]);
        for (int j = 0; j < m.dof(); ++j)
          for (int l = 0; l < kLanes; ++l) q[j][l] -= dq[j][l];
      }
      for (int l = 0; l < kLanes; ++l) {
        // The same sum up to the rounding of two compiled copies of the kernel.
        ASSERT_NEAR(excess_of[0][l], excess_of[1][l], 1e-6f * (1.f + excess_of[1][l]))
            << "broad phase against every pair, lane " << l;
        if (first_person == 2) {
          ASSERT_EQ(excess_of[0][l], 0.f) << "no person, no limit";
        }
        people_excess += excess_of[0][l];
      }
    }
  }
  EXPECT_GT(people_excess, 0.0) << "the random motions never exceeded the limit near the forearm";
}

Eigen::Vector3d tcpPosition(const Eigen::VectorXd& q) {
  std::vector<Eigen::Isometry3d> X;
  model::forwardKinematics(panda().model, q, X);
  return model::framePose(panda().model, X, panda().tcp_frame).translation();
}

struct PassResult {
  double max_tcp_speed_near_m_s = 0.0;  ///< TCP speed while within the zone of the forearm
  double final_goal_error_m = 0.0;
};

// Closed loop with perfect tracking past a forearm 8 cm beside the straight path.
PassResult passTheForearm(bool with_cap) {
  MppiConfig c;
  c.samples = 512;
  c.horizon = 40;
  c.threads = 2;
  c.seed = 4;
  if (with_cap) c.people_speed_cap = isoCap(false);
  MppiPlanner planner(panda(), c);
  Eigen::VectorXd q(7);
  q << -0.6, 0.1, 0.0, -2.0, 0.0, 2.1, 0.8;
  Eigen::Vector3d start = tcpPosition(q);
  const Eigen::Vector3d goal = start + Eigen::Vector3d(0.0, 0.6, 0.0);
  Scene scene;
  // Upright, 14 cm in front of the path's middle (away from the robot's base): only the hand passes it.
  const Eigen::Vector3d mid = 0.5 * (start + goal) + Eigen::Vector3d(0.14, 0.0, 0.0);
  scene.capsules.push_back({mid + Eigen::Vector3d(0.0, 0.0, -0.15), mid + Eigen::Vector3d(0.0, 0.0, 0.15), 0.04});
  scene.first_person_capsule = 0;
  EXPECT_EQ(planner.setScene(scene), "");
  planner.setGoal({goal, std::nullopt});
  const std::int64_t period_ns = std::llround(c.dt_s * 1e9);
  JointState x{0, q, Eigen::VectorXd::Zero(7)};
  PassResult r;
  Eigen::Vector3d p_before = start;
  for (int i = 0; i < 250; ++i) {
    const control::Plan& plan = planner.optimize(x);
    const control::PlanSample s = control::samplePlan(plan, x.t_ns + period_ns);
    x.t_ns += period_ns;
    for (int j = 0; j < 7; ++j) {
      x.q_rad[j] = s.q_rad[j];
      x.v_rad_s[j] = s.v_rad_s[j];
    }
    const Eigen::Vector3d p = tcpPosition(x.q_rad);
    const double to_axis =
        std::sqrt(geometry::closestPointsSegmentSegment(p, p, scene.capsules[0].p0, scene.capsules[0].p1).distance_sq);
    if (to_axis - scene.capsules[0].radius <= 0.2)
      r.max_tcp_speed_near_m_s = std::max(r.max_tcp_speed_near_m_s, (p - p_before).norm() / c.dt_s);
    p_before = p;
  }
  r.final_goal_error_m = (tcpPosition(x.q_rad) - goal).norm();
  return r;
}

// The planner that knows the limit passes the forearm at about the collaborative speed and still
// reaches the goal; without it the same pass is several times faster. About: the limit is a
// termination hazard in the rollouts, not a clamp (the torque loop clamps), and it counts the
// capsules' endpoints where this measures the TCP.
TEST(PeopleSpeedCap, ThePlannerPassesAPersonAtTheCollaborativeSpeed) {
  const PassResult free = passTheForearm(false);
  const PassResult capped = passTheForearm(true);
  std::printf("TCP speed within 0.2 m of the forearm: %.3f m/s without the limit, %.3f m/s with it; goal error "
              "%.1f / %.1f mm\n",
              free.max_tcp_speed_near_m_s, capped.max_tcp_speed_near_m_s, 1e3 * free.final_goal_error_m,
              1e3 * capped.final_goal_error_m);
  EXPECT_GT(free.max_tcp_speed_near_m_s, 0.5);
  EXPECT_LT(capped.max_tcp_speed_near_m_s, 0.35);
  EXPECT_LT(capped.final_goal_error_m, 0.02);
}

}  // namespace
}  // namespace cosmik::mppi
