// mppi::ContactGuard on plans of the Panda swinging about its base joint toward a sphere set
// just beside its path: contact ahead is found within the window only, a plan that stays clear
// or leaves contact passes, one that sinks deeper does not, a moving obstacle is measured where
// it will be, and FCL confirms the clearances the verdict reports.
#include <gtest/gtest.h>

#include <array>
#include <cmath>

#include "planner/control/brake_plan.hpp"
#include "planner/model/kinematics.hpp"
#include "planner/mppi/contact_guard.hpp"
#include "tests/planner/geometry/fcl_reference.hpp"
#include "tests/planner/mppi/sphere_ahead.hpp"

namespace cosmik::mppi {
namespace {

const model::RobotDescription& panda() {
  static const model::RobotDescription robot = model::loadRobotDescription(model::defaultRobotYaml());
  return robot;
}

Eigen::VectorXd qReady() {
  Eigen::VectorXd q(7);
  q << 0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785;
  return q;
}

/// A plan from qReady turning joint 1 at a constant v1 for 0.5 s.
control::Plan swing(double v1_rad_s) {
  const Eigen::VectorXd q = qReady();
  std::array<double, 7> v{};
  v[0] = v1_rad_s;
  const std::array<double, 7> a_max{0, 0, 0, 0, 0, 0, 0};  // no acceleration at all: coasting
  control::Plan plan;
  static_cast<void>(control::brakePlan(plan, 1'000'000'000, {q.data(), 7}, v, a_max, 0.02, 25));
  return plan;
}

/// Robot-sphere clearance by FCL: the smallest distance, negative its penetration depth.
double fclClearance(const Eigen::VectorXd& q, const geometry::Sphere& s) {
  ClearanceProbe probe(panda());
  probe.evaluate(q, {});
  double least = std::numeric_limits<double>::infinity();
  const geometry::test::FclShape sphere = geometry::test::toFcl(s);
  for (const geometry::Capsule& c : probe.robotCapsulesWorld()) {
    const geometry::test::FclShape link = geometry::test::toFcl(c);
    if (const std::optional<double> depth = geometry::test::fclPenetration(link, sphere))
      least = std::min(least, -*depth);
    else
      least = std::min(least, geometry::test::fclDistance(link, sphere).distance);
  }
  return least;
}

/// A 4 cm sphere 5 mm from the arm at qReady on the hand's circle about the base.
test::SphereAhead sphere(double direction) { return test::sphereAhead(panda(), qReady(), direction, 0.04, 0.005); }

Eigen::VectorXd qAt(const control::Plan& p, double t_into_s) {
  const control::PlanSample s = control::samplePlan(p, p.t_start_ns + std::llround(t_into_s * 1e9));
  Eigen::VectorXd q(7);
  for (int j = 0; j < 7; ++j) q[j] = s.q_rad[j];
  return q;
}

TEST(ContactGuard, APlanIntoASphereWithinTheWindowIsFoundAndFclAgrees) {
  const test::SphereAhead ahead = sphere(+1.0);
  ContactGuard guard(panda(), {.window_s = 0.2, .min_deepening_m = 0.005});
  const control::Plan plan = swing(ahead.angle_rad / 0.15);  // the hand's axis through the centre at 0.15 s
  const ContactVerdict v = guard.check(plan, ahead.scene);
  EXPECT_TRUE(v.into_contact);
  EXPECT_NEAR(v.start_clearance_m, 0.005, 1e-6);
  EXPECT_LT(v.least_clearance_m, -0.04);
  EXPECT_GT(v.least_at_s, 0.05);  // the hand's capsule is deepest before its midpoint arrives
  EXPECT_LE(v.least_at_s, 0.2 + 1e-9);
  EXPECT_NEAR(fclClearance(qReady(), ahead.scene.spheres[0]), v.start_clearance_m, 1e-4);
  EXPECT_NEAR(fclClearance(qAt(plan, v.least_at_s), ahead.scene.spheres[0]), v.least_clearance_m, 1e-4);
}

TEST(ContactGuard, ContactBeyondTheWindowOrBehindThePathPasses) {
  const test::SphereAhead ahead = sphere(+1.0);
  ContactGuard guard(panda(), {.window_s = 0.2, .min_deepening_m = 0.005});
  // At 0.05 rad/s the hand turns 0.01 rad in the window, 3 mm at its radius: nearer, not
  // touching (its contact lies beyond the window).
  const ContactVerdict slow = guard.check(swing(0.05), ahead.scene);
  EXPECT_FALSE(slow.into_contact);
  EXPECT_GT(slow.least_clearance_m, 0.0);
  EXPECT_LT(slow.least_clearance_m, 0.005);
  // Turning the other way the arm leaves the sphere behind.
  const ContactVerdict away = guard.check(swing(-2.0), ahead.scene);
  EXPECT_FALSE(away.into_contact);
  EXPECT_GT(away.least_clearance_m, 0.005);
  // Off: nothing is checked.
  ContactGuard off(panda(), {.window_s = 0.0, .min_deepening_m = 0.005});
  EXPECT_FALSE(off.enabled());
  EXPECT_FALSE(off.check(swing(ahead.angle_rad / 0.15), ahead.scene).into_contact);
}

TEST(ContactGuard, FromInsideContactOnlyGoingDeeperCounts) {
  // The sphere behind the arm, grown until the arm at qReady is 1 cm inside it.
  test::SphereAhead behind = sphere(-1.0);
  behind.scene.spheres[0].radius += 0.015;
  ContactGuard guard(panda(), {.window_s = 0.2, .min_deepening_m = 0.005});
  const ContactVerdict out = guard.check(swing(1.0), behind.scene);
  EXPECT_NEAR(out.start_clearance_m, -0.01, 1e-6);
  EXPECT_FALSE(out.into_contact) << "moving out of contact is what the arm should do";
  const ContactVerdict deeper = guard.check(swing(-behind.angle_rad / 0.15), behind.scene);
  EXPECT_TRUE(deeper.into_contact);
  EXPECT_LT(deeper.least_clearance_m, -0.04);
  // Sinking by less than min_deepening over the window still counts when it starts at once:
  // the arm follows the first stages before the next plan, and would sink every step.
  const ContactVerdict slowly = guard.check(swing(-0.02), behind.scene);
  EXPECT_GT(slowly.least_clearance_m, -0.01 - 0.005);
  EXPECT_LT(slowly.least_clearance_m, -0.01);
  EXPECT_TRUE(slowly.into_contact);
  ContactGuard window_only(panda(), {.window_s = 0.2, .min_deepening_m = 0.005, .executed_s = 0.0});
  EXPECT_FALSE(window_only.check(swing(-0.02), behind.scene).into_contact);
}

TEST(ContactGuard, AnApproachingCapsuleIsMeasuredWhereItWillBeAndStoppingCanBeTheWorse) {
  // The sphere ahead as a point capsule that comes at the resting arm along the hand's circle.
  const test::SphereAhead ahead = sphere(+1.0);
  const geometry::Sphere& ball = ahead.scene.spheres[0];
  Scene scene;
  scene.capsules.push_back({ball.center, ball.center, ball.radius});
  const Eigen::Vector3d toward_arm = -Eigen::Vector3d::UnitZ().cross(ball.center).normalized();
  ContactGuard guard(panda(), {.window_s = 0.2, .min_deepening_m = 0.005});

  const ContactVerdict still = guard.check(swing(0.0), scene);
  EXPECT_FALSE(still.into_contact) << "held still, nothing comes";
  scene.moving.push_back({0, 0.5 * toward_arm, 0.5 * toward_arm});
  const ContactVerdict stopped = guard.check(swing(0.0), scene);
  EXPECT_TRUE(stopped.into_contact);
  EXPECT_NEAR(stopped.start_clearance_m, 0.005, 1e-6);
  EXPECT_NEAR(stopped.least_at_s, 0.2, 1e-9) << "it only comes deeper";
  geometry::Sphere there = ball;
  there.center += 0.5 * toward_arm * stopped.least_at_s;
  EXPECT_NEAR(fclClearance(qReady(), there), stopped.least_clearance_m, 1e-4);
  EXPECT_LT(stopped.least_clearance_m, -0.05);

  // 0.1 s old data: the capsule is already 5 cm further on at the plan's start.
  scene.lead_s = 0.1;
  const ContactVerdict late = guard.check(swing(0.0), scene);
  there.center = ball.center + 0.5 * toward_arm * 0.1;
  EXPECT_NEAR(fclClearance(qReady(), there), late.start_clearance_m, 1e-4);

  // Turning away with it keeps more clearance than stopping: the planner loop then keeps the plan.
  scene.lead_s = 0.0;
  const ContactVerdict away = guard.check(swing(-1.5), scene);
  // A motion extrapolated for 0.1 s only: from then on the capsule stays.
  scene.extrapolate_max_s = 0.1;
  const ContactVerdict held = guard.check(swing(0.0), scene);
  there.center = ball.center + 0.5 * toward_arm * 0.1;
  EXPECT_NEAR(fclClearance(qReady(), there), held.least_clearance_m, 1e-4);
  EXPECT_GT(away.least_clearance_m, stopped.least_clearance_m + 0.03);
}

TEST(ContactGuard, AMovingCapsuleIsAlsoJudgedWhereItWasSeen) {
  // The hand swings at the sphere ahead; the fit says the sphere flees faster along the circle.
  // Judged on that prediction alone the plan would pass; where the sphere was seen, it touches.
  const test::SphereAhead ahead = sphere(+1.0);
  const geometry::Sphere& ball = ahead.scene.spheres[0];
  Scene scene;
  scene.capsules.push_back({ball.center, ball.center, ball.radius});
  const Eigen::Vector3d away = Eigen::Vector3d::UnitZ().cross(ball.center).normalized();
  scene.moving.push_back({0, 2.0 * away, 2.0 * away});
  ContactGuard guard(panda(), {.window_s = 0.2, .min_deepening_m = 0.005});
  const control::Plan plan = swing(1.5);
  const ContactVerdict v = guard.check(plan, scene);
  EXPECT_TRUE(v.into_contact);
  EXPECT_NEAR(fclClearance(qAt(plan, v.least_at_s), ball), v.least_clearance_m, 1e-4) << "the sphere as seen";
}

}  // namespace
}  // namespace cosmik::mppi
