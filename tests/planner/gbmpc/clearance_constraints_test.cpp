// The distance constraints against FCL (the clearances) and against central differences of
// themselves (the analytic gradients), over random Panda configurations next to a capsule, a
// sphere and a box, plus the self pairs.
#include "planner/gbmpc/clearance_constraints.hpp"

#include <random>

#include <gtest/gtest.h>

#include "planner/model/kinematics.hpp"
#include "tests/planner/geometry/fcl_reference.hpp"
#include "tests/planner/model/test_support.hpp"

namespace cosmik::gbmpc {
namespace {

const model::RobotDescription& panda() {
  static const model::RobotDescription robot = model::loadRobotDescription(model::test::pandaYamlPath());
  return robot;
}

/// Obstacles around the arm's reach, so that random configurations come close to them.
mppi::Scene scene() {
  mppi::Scene s;
  s.capsules.push_back({{0.3, -0.3, 0.3}, {0.3, 0.3, 0.3}, 0.05});
  s.spheres.push_back({{0.0, 0.45, 0.5}, 0.08});
  geometry::Box box;
  box.X_frame_box.translation() = Eigen::Vector3d(0.5, 0.0, 0.6);
  box.X_frame_box.linear() = Eigen::AngleAxisd(0.4, Eigen::Vector3d(1, 1, 0).normalized()).toRotationMatrix();
  box.half_extents = {0.05, 0.15, 0.1};
  s.boxes.push_back(box);
  return s;
}

struct Evaluation {
  std::vector<double> clearance_m;
  std::vector<double> grad;  ///< [pair][joint]
};

Evaluation evaluate(ClearanceConstraints& c, const Eigen::VectorXd& q, bool gradients) {
  std::vector<Eigen::Isometry3d> X;
  model::forwardKinematics(panda().model, q, X);
  BodyJacobians jacobians(panda().model);
  jacobians.update(X);
  Evaluation e;
  e.clearance_m.resize(static_cast<std::size_t>(c.pairCount()));
  e.grad.resize(e.clearance_m.size() * 7);
  c.evaluate(X, 0.0, e.clearance_m.data(), gradients ? &jacobians : nullptr, gradients ? e.grad.data() : nullptr);
  return e;
}

TEST(ClearanceConstraints, PairsAreEveryRobotCapsuleAgainstEveryObstacleThenTheSelfPairs) {
  ClearanceConstraints c(panda());
  c.setScene(scene());
  const int n = static_cast<int>(panda().capsules.size());
  EXPECT_EQ(c.scenePairCount(), 3 * n);
  EXPECT_EQ(c.pairCount(), 3 * n + static_cast<int>(panda().self_pairs.size()));
}

TEST(ClearanceConstraints, ClearancesMatchFclDistance) {
  ClearanceConstraints c(panda());
  const mppi::Scene s = scene();
  c.setScene(s);
  std::vector<geometry::test::FclShape> obstacles;
  for (const auto& o : s.capsules) obstacles.push_back(geometry::test::toFcl(o));
  for (const auto& o : s.spheres) obstacles.push_back(geometry::test::toFcl(o));
  for (const auto& o : s.boxes) obstacles.push_back(geometry::test::toFcl(o));
  std::mt19937 rng(7);
  std::vector<Eigen::Isometry3d> X;
  std::vector<geometry::Capsule> robot_world;
  double worst = 0.0, worst_box = 0.0;
  int compared = 0;
  for (int sample = 0; sample < 300; ++sample) {
    const Eigen::VectorXd q = model::test::randomState(panda().model, rng).q;
    const Evaluation e = evaluate(c, q, false);
    model::forwardKinematics(panda().model, q, X);
    model::placeCapsules(panda(), X, robot_world);
    const std::size_t n = robot_world.size();
    // Capsules and spheres: FCL's closed forms. Boxes: FCL's GJK, which stops up to ~1.5e-4 m
    // above the true distance (tests/planner/geometry/capsule_box_test.cpp), never below it.
    auto check = [&](std::size_t pair, const geometry::test::FclShape& a, const geometry::test::FclShape& b, bool box) {
      const double ours = e.clearance_m[pair];
      if (ours < 1e-3) return;  // FCL's distance is for shapes apart
      const double fcl = geometry::test::fclDistance(a, b, box ? fcl::GST_INDEP : fcl::GST_LIBCCD).distance;
      ++compared;
      if (box) {
        worst_box = std::max(worst_box, fcl - ours);
        ASSERT_LE(ours, fcl + 1e-9) << "sample " << sample << " pair " << pair;
        ASSERT_LE(fcl - ours, 2e-4) << "sample " << sample << " pair " << pair;
      } else {
        worst = std::max(worst, std::abs(ours - fcl));
        ASSERT_NEAR(ours, fcl, 1e-6) << "sample " << sample << " pair " << pair;
      }
    };
    for (std::size_t o = 0; o < obstacles.size(); ++o)
      for (std::size_t i = 0; i < n; ++i)
        check(o * n + i, geometry::test::toFcl(robot_world[i]), obstacles[o], o + 1 == obstacles.size());
    for (std::size_t k = 0; k < panda().self_pairs.size(); ++k) {
      const auto [a, b] = panda().self_pairs[k];
      check(obstacles.size() * n + k, geometry::test::toFcl(robot_world[static_cast<std::size_t>(a)]),
            geometry::test::toFcl(robot_world[static_cast<std::size_t>(b)]), false);
    }
  }
  std::printf("%d clearances compared with FCL, worst difference %.2e m (box: FCL above ours by %.2e m)\n", compared,
              worst, worst_box);
  EXPECT_GT(compared, 10000);
}

TEST(ClearanceConstraints, GradientsMatchCentralDifferences) {
  ClearanceConstraints c(panda());
  c.setScene(scene());
  std::mt19937 rng(11);
  constexpr double h = 1e-6;
  double worst = 0.0;
  int compared = 0;
  for (int sample = 0; sample < 100; ++sample) {
    const Eigen::VectorXd q = model::test::randomState(panda().model, rng).q;
    const Evaluation e = evaluate(c, q, true);
    for (int j = 0; j < 7; ++j) {
      Eigen::VectorXd q_plus = q, q_minus = q;
      q_plus[j] += h;
      q_minus[j] -= h;
      const Evaluation plus = evaluate(c, q_plus, false), minus = evaluate(c, q_minus, false);
      for (std::size_t p = 0; p < e.clearance_m.size(); ++p) {
        // Apart and in penetration while the capsule's axis is outside the obstacle (deeper
        // than the smallest robot radius, 0.02 m, it may not be). At contact the gradient is not
        // defined; with the axis inside a box the distance along the axis is piecewise linear
        // and its minimum sits at a kink, where the active face's normal is a subgradient only.
        if (std::abs(e.clearance_m[p]) < 1e-4 || e.clearance_m[p] < -0.02) continue;
        const double fd = (plus.clearance_m[p] - minus.clearance_m[p]) / (2.0 * h);
        const double analytic = e.grad[p * 7 + static_cast<std::size_t>(j)];
        worst = std::max(worst, std::abs(fd - analytic));
        ++compared;
        ASSERT_NEAR(analytic, fd, 1e-6 + 1e-4 * std::abs(fd))
            << "sample " << sample << " pair " << p << " joint " << j << " clearance " << e.clearance_m[p];
      }
    }
  }
  std::printf("%d gradient entries compared with central differences, worst difference %.2e m/rad\n", compared, worst);
  EXPECT_GT(compared, 10000);
}

TEST(ClearanceConstraints, MovingCapsulesAreWhereTheSceneSaysAtTheEvaluationTime) {
  mppi::Scene moving = scene();
  moving.moving.push_back({0, {0.0, 0.0, 0.4}, {0.0, 0.0, 0.4}, 0.0});
  mppi::Scene moved = scene();
  moved.capsules[0].p0.z() += 0.4 * 0.5;
  moved.capsules[0].p1.z() += 0.4 * 0.5;
  ClearanceConstraints a(panda()), b(panda());
  a.setScene(moving);
  b.setScene(moved);
  std::vector<Eigen::Isometry3d> X;
  model::forwardKinematics(panda().model, model::test::qReady(), X);
  std::vector<double> ca(static_cast<std::size_t>(a.pairCount())), cb(ca.size());
  a.evaluate(X, 0.5, ca.data(), nullptr, nullptr);
  b.evaluate(X, 0.0, cb.data(), nullptr, nullptr);
  for (std::size_t p = 0; p < ca.size(); ++p) EXPECT_DOUBLE_EQ(ca[p], cb[p]) << "pair " << p;
}

}  // namespace
}  // namespace cosmik::gbmpc
