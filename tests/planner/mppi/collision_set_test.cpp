#include "planner/mppi/collision_set.hpp"

#include <limits>
#include <random>

#include <gtest/gtest.h>

#include "planner/geometry/capsule_box.hpp"
#include "planner/geometry/capsule_capsule.hpp"
#include "planner/geometry/capsule_sphere.hpp"
#include "planner/model/kinematics.hpp"
#include "planner/model/robot_description.hpp"
#include "planner/mppi/clearance_probe.hpp"
#include "planner/mppi/lane_kinematics.hpp"

namespace cosmik::mppi {
namespace {

// The float lane pipeline (lane FK -> capsule endpoints -> lane kernels -> violation sum) against
// the same quantities from double FK and the exact double geometry, on random configurations.
TEST(CollisionSet, ViolationAndClearanceMatchExactDoubleGeometry) {
  const model::RobotDescription robot = model::loadRobotDescription(model::defaultRobotYaml());
  const model::RobotModel& m = robot.model;
  Scene scene;
  scene.capsules.push_back({Eigen::Vector3d(0.3, -0.3, 0.3), Eigen::Vector3d(0.5, 0.3, 0.4), 0.05});
  scene.spheres.push_back({Eigen::Vector3d(0.4, 0.2, 0.6), 0.08});
  geometry::Box box;
  box.X_frame_box.translation() = Eigen::Vector3d(0.5, 0.0, 0.1);
  box.X_frame_box.linear() = Eigen::AngleAxisd(0.4, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  box.half_extents = Eigen::Vector3d(0.2, 0.1, 0.1);
  scene.boxes.push_back(box);

  CollisionSet set;
  set.configure(robot.capsules, robot.self_pairs, 4, 4, 4, 1, 0.02);
  ASSERT_EQ(set.setScene(scene), "");
  EXPECT_EQ(set.pairCount(), static_cast<int>(robot.capsules.size() * 3 + robot.self_pairs.size()));

  const LaneKinematics kin(m);
  std::mt19937 rng(5);
  alignas(64) float q[kMaxDof][kLanes];
  std::vector<PoseLanes> X(static_cast<std::size_t>(m.dof()) + 1);
  CollisionSet::Workspace ws;
  const float margin = 0.05f;
  double worst_violation = 0.0, worst_clearance = 0.0;
  int in_contact = 0;
  for (int batch = 0; batch < 60; ++batch) {
    std::vector<Eigen::VectorXd> qs(kLanes, Eigen::VectorXd(m.dof()));
    for (int l = 0; l < kLanes; ++l)
      for (int j = 0; j < m.dof(); ++j) {
        const auto& lim = m.joints[j].limits;
        q[j][l] = static_cast<float>(std::uniform_real_distribution<double>(lim.q_min_rad, lim.q_max_rad)(rng));
        qs[l][j] = q[j][l];
      }
    kin.forward(q, X.data());
    alignas(64) float violation[kLanes] = {};
    alignas(64) float min_clear[kLanes], min_self[kLanes];
    for (int l = 0; l < kLanes; ++l) min_clear[l] = min_self[l] = std::numeric_limits<float>::infinity();
    set.evaluate(0, X.data(), margin, CollisionSet::Mode::kExact, ws, violation, min_clear, min_self);

    std::vector<Eigen::Isometry3d> Xd;
    for (int l = 0; l < kLanes; ++l) {
      model::forwardKinematics(m, qs[l], Xd);
      std::vector<geometry::Capsule> caps;
      for (const auto& c : robot.capsules)
        caps.push_back({Xd[c.body] * c.capsule_body.p0, Xd[c.body] * c.capsule_body.p1, c.capsule_body.radius});
      double v = 0.0, clear = std::numeric_limits<double>::infinity();
      auto add = [&](const geometry::SignedDistance& d, bool scene_pair) {
        v += std::max(d.d_sgn + margin, 0.0);
        if (scene_pair) clear = std::min(clear, d.clearance());
      };
      for (const auto& c : caps) {
        add(geometry::capsuleCapsule(c, scene.capsules[0]), true);
        add(geometry::capsuleSphere(c, scene.spheres[0]), true);
        add(geometry::capsuleBox(c, scene.boxes[0]), true);
      }
      for (const auto& [a, b] : robot.self_pairs) add(geometry::capsuleCapsule(caps[a], caps[b]), false);
      worst_violation = std::max(worst_violation, std::abs(violation[l] - v));
      worst_clearance = std::max(worst_clearance, std::abs(min_clear[l] - clear));
      in_contact += clear < 0.0;
    }
  }
  std::printf("lane collision pipeline vs exact double: worst violation error %.3g m, clearance %.3g m "
              "(%d of 960 samples in contact)\n",
              worst_violation, worst_clearance, in_contact);
  EXPECT_GT(in_contact, 10);  // the scene is placed so that contact cases are exercised
  EXPECT_LT(worst_violation, 2e-4);
  EXPECT_LT(worst_clearance, 1e-4);
}

// A robot's own self margin (OpenArm's 2.5 cm) replaces the people's margin for its self pairs
// only: both modes give the double-geometry sums with each pair's margin, and the ready pose,
// whose upper arm and forearm lie 39 mm apart, starts free of violation.
TEST(CollisionSet, SelfPairsViolateFromTheRobotsOwnMargin) {
  const model::RobotDescription robot = model::loadRobotDescription(model::robotYaml("openarm"));
  ASSERT_TRUE(robot.self_collision_margin_m.has_value());
  const float margin = 0.05f, self_margin = static_cast<float>(*robot.self_collision_margin_m);
  ASSERT_LT(self_margin, margin);
  const model::RobotModel& m = robot.model;
  Scene scene;
  scene.capsules.push_back({Eigen::Vector3d(0.2, -0.2, 0.1), Eigen::Vector3d(0.3, 0.2, 0.2), 0.04});
  CollisionSet set;
  set.configure(robot.capsules, robot.self_pairs, 4, 0, 0, 1, 0.02);
  set.setSelfMargin(*robot.self_collision_margin_m);
  EXPECT_EQ(set.selfMargin(margin), self_margin);
  ASSERT_EQ(set.setScene(scene), "");
  const LaneKinematics kin(m);
  std::mt19937 rng(9);
  alignas(64) float q[kMaxDof][kLanes];
  std::vector<PoseLanes> X(static_cast<std::size_t>(m.dof()) + 1);
  CollisionSet::Workspace ws;
  double worst = 0.0;
  int self_violating = 0;
  for (int batch = 0; batch < 40; ++batch) {
    std::vector<Eigen::VectorXd> qs(kLanes, Eigen::VectorXd(m.dof()));
    for (int l = 0; l < kLanes; ++l) {
      for (int j = 0; j < m.dof(); ++j) {
        const auto& lim = m.joints[j].limits;
        qs[l][j] = std::uniform_real_distribution<double>(lim.q_min_rad, lim.q_max_rad)(rng);
      }
      if (batch == 0 && l == 0) qs[l] = robot.ready_pose_rad;
      for (int j = 0; j < m.dof(); ++j) q[j][l] = static_cast<float>(qs[l][j]);
    }
    kin.forward(q, X.data());
    for (const CollisionSet::Mode mode : {CollisionSet::Mode::kExact, CollisionSet::Mode::kBroadPhase}) {
      alignas(64) float violation[kLanes] = {};
      alignas(64) float min_clear[kLanes], min_self[kLanes];
      for (int l = 0; l < kLanes; ++l) min_clear[l] = min_self[l] = std::numeric_limits<float>::infinity();
      set.evaluate(0, X.data(), margin, mode, ws, violation, min_clear, min_self);
      std::vector<Eigen::Isometry3d> Xd;
      for (int l = 0; l < kLanes; ++l) {
        model::forwardKinematics(m, qs[l], Xd);
        std::vector<geometry::Capsule> caps;
        model::placeCapsules(robot, Xd, caps);
        double v = 0.0, v_self = 0.0;
        for (const auto& c : caps) v += std::max(geometry::capsuleCapsule(c, scene.capsules[0]).d_sgn + margin, 0.0);
        for (const auto& [a, b] : robot.self_pairs)
          v_self += std::max(geometry::capsuleCapsule(caps[a], caps[b]).d_sgn + self_margin, 0.0);
        worst = std::max(worst, std::abs(violation[l] - (v + v_self)));
        self_violating += v_self > 0.0;
        if (batch == 0 && l == 0) {
          EXPECT_EQ(v_self, 0.0) << "the ready pose";
          EXPECT_NEAR(violation[l], v, 2e-4) << "the ready pose";
        }
      }
    }
  }
  std::printf("self margin %.3f m: worst violation error %.3g m, %d of 1280 lanes with a self violation\n", self_margin,
              worst, self_violating);
  EXPECT_GT(self_violating, 20);  // the sampled configurations do fold the arm onto itself
  EXPECT_LT(worst, 2e-4);
}

/// A scene of a few obstacles of every kind, placed where the arm reaches.
Scene randomScene(std::mt19937& rng) {
  std::uniform_real_distribution<double> xy(-0.8, 0.8), z(-0.1, 1.2), r(0.02, 0.15), half(0.01, 0.4);
  const auto point = [&] { return Eigen::Vector3d(xy(rng), xy(rng), z(rng)); };
  Scene s;
  for (int i = 0; i < 4; ++i) {
    const Eigen::Vector3d p0 = point();
    s.capsules.push_back({p0, p0 + 0.4 * Eigen::Vector3d(xy(rng), xy(rng), xy(rng)), r(rng)});
  }
  for (int i = 0; i < 2; ++i) s.spheres.push_back({point(), r(rng)});
  for (int i = 0; i < 2; ++i) {
    geometry::Box b;
    b.X_frame_box.translation() = point();
    b.X_frame_box.linear() = Eigen::Quaterniond::UnitRandom().toRotationMatrix();
    b.half_extents = Eigen::Vector3d(half(rng), half(rng), half(rng));
    s.boxes.push_back(b);
  }
  // One capsule moves, so stages differ.
  s.moving.push_back({0, Eigen::Vector3d(xy(rng), xy(rng), 0.0), Eigen::Vector3d(xy(rng), 0.0, xy(rng)), 0.05});
  return s;
}

/// One stage of a block evaluated both ways, the broad phase against every pair run exactly: the
/// violation sums agree to the bit; where a lane comes within the margin its clearance is the
/// exact one, elsewhere a lower bound that still clears the margin.
struct BroadAgainstExact {
  static constexpr float kMargin = 0.05f;
  CollisionSet::Workspace broad, exact;
  long violation_mismatch = 0, clearance_mismatch = 0, bound_above_exact = 0, bound_inside_margin = 0;
  long within_margin = 0;

  void evaluate(const CollisionSet& set, int stage, const PoseLanes* X) {
    alignas(64) float v_broad[kLanes] = {}, v_exact[kLanes] = {};
    alignas(64) float c_broad[kLanes], c_exact[kLanes], s_broad[kLanes], s_exact[kLanes];
    for (int l = 0; l < kLanes; ++l)
      c_broad[l] = c_exact[l] = s_broad[l] = s_exact[l] = std::numeric_limits<float>::infinity();
    set.evaluate(stage, X, kMargin, CollisionSet::Mode::kBroadPhase, broad, v_broad, c_broad, s_broad);
    set.evaluate(stage, X, kMargin, CollisionSet::Mode::kExact, exact, v_exact, c_exact, s_exact);
    for (int l = 0; l < kLanes; ++l) {
      violation_mismatch += v_broad[l] != v_exact[l];
      for (const auto& [b, e] : {std::pair{c_broad[l], c_exact[l]}, std::pair{s_broad[l], s_exact[l]}}) {
        if (e < kMargin) {
          ++within_margin;
          clearance_mismatch += b != e;
        } else {
          bound_above_exact += b > e;
          bound_inside_margin += b < kMargin;
        }
      }
    }
  }

  [[nodiscard]] double culledFraction() const {
    return static_cast<double>(broad.culled_pairs) / static_cast<double>(broad.culled_pairs + broad.exact_pairs);
  }

  void expectAgreement() const {
    EXPECT_EQ(exact.culled_pairs, 0);
    EXPECT_EQ(violation_mismatch, 0);
    EXPECT_EQ(clearance_mismatch, 0);
    EXPECT_EQ(bound_above_exact, 0);
    EXPECT_EQ(bound_inside_margin, 0);
    EXPECT_GT(within_margin, 100'000) << "the scenes must bring lanes within the margin";
    EXPECT_GT(culledFraction(), 0.3) << "the broad phase must cull the far pairs";
  }
};

// 10^6 configurations in blocks of 16 that lie as close together as a rollout block's do (the
// lanes spread by 0.001 to 0.5 rad around a random configuration), each block a stage of its own.
TEST(CollisionSet, BroadPhaseKeepsEveryViolationAndBoundsClearanceFromBelow) {
  const model::RobotDescription robot = model::loadRobotDescription(model::defaultRobotYaml());
  const model::RobotModel& m = robot.model;
  constexpr int kStages = 10;
  CollisionSet set;
  set.configure(robot.capsules, robot.self_pairs, 4, 2, 2, kStages, 0.1);
  const LaneKinematics kin(m);
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  alignas(64) float q[kMaxDof][kLanes];
  std::vector<PoseLanes> X(static_cast<std::size_t>(m.dof()) + 1);
  BroadAgainstExact check;
  constexpr int kBlocks = 62'500;  // 10^6 configurations
  for (int block = 0; block < kBlocks; ++block) {
    if (block % 500 == 0) {
      ASSERT_EQ(set.setScene(randomScene(rng)), "");
    }
    const double spread_rad = std::exp(std::log(1e-3) + unit(rng) * (std::log(0.5) - std::log(1e-3)));
    std::normal_distribution<double> lane_noise(0.0, spread_rad);
    for (int j = 0; j < m.dof(); ++j) {
      const auto& lim = m.joints[j].limits;
      const double base = lim.q_min_rad + unit(rng) * (lim.q_max_rad - lim.q_min_rad);
      for (int l = 0; l < kLanes; ++l) q[j][l] = static_cast<float>(base + lane_noise(rng));
    }
    kin.forward(q, X.data());
    check.evaluate(set, block % kStages, X.data());
  }
  std::printf("broad phase: %.1f %% of pairs culled; %ld lane clearances within the margin\n",
              100.0 * check.culledFraction(), check.within_margin);
  check.expectAgreement();
}

// The same on 10^6 configurations along rollouts: blocks of 16 lanes that start spread around a
// random configuration and move on for 50 stages at their own joint speeds (0.05 to 2 rad/s), a
// capsule of the scene moving too, so that each stage carries the bounds of the one before.
TEST(CollisionSet, CarriedBoundsKeepEveryViolationAlongRollouts) {
  const model::RobotDescription robot = model::loadRobotDescription(model::defaultRobotYaml());
  const model::RobotModel& m = robot.model;
  constexpr int kStages = 50;
  constexpr double kDt = 0.02;
  CollisionSet set;
  set.configure(robot.capsules, robot.self_pairs, 4, 2, 2, kStages, kDt);
  const LaneKinematics kin(m);
  std::mt19937 rng(12);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  alignas(64) float q[kMaxDof][kLanes];
  std::vector<PoseLanes> X(static_cast<std::size_t>(m.dof()) + 1);
  BroadAgainstExact check;
  set.prepare(check.broad);
  constexpr int kBlocks = 1'250;  // x 50 stages x 16 lanes: 10^6 configurations
  for (int block = 0; block < kBlocks; ++block) {
    if (block % 25 == 0) {
      ASSERT_EQ(set.setScene(randomScene(rng)), "");
    }
    const auto logUniform = [&](double lo, double hi) { return std::exp(std::log(lo) + unit(rng) * std::log(hi / lo)); };
    std::normal_distribution<double> lane_noise(0.0, logUniform(1e-3, 0.2));
    std::normal_distribution<double> lane_speed(0.0, logUniform(0.05, 2.0));
    double q0[kMaxDof][kLanes], v[kMaxDof][kLanes];
    for (int j = 0; j < m.dof(); ++j) {
      const auto& lim = m.joints[j].limits;
      const double base = lim.q_min_rad + unit(rng) * (lim.q_max_rad - lim.q_min_rad);
      for (int l = 0; l < kLanes; ++l) q0[j][l] = base + lane_noise(rng), v[j][l] = lane_speed(rng);
    }
    for (int stage = 0; stage < kStages; ++stage) {
      for (int j = 0; j < m.dof(); ++j)
        for (int l = 0; l < kLanes; ++l) q[j][l] = static_cast<float>(q0[j][l] + v[j][l] * kDt * (stage + 1));
      kin.forward(q, X.data());
      check.evaluate(set, stage, X.data());
    }
  }
  const double carried = static_cast<double>(check.broad.carried_pairs) / static_cast<double>(check.broad.culled_pairs);
  std::printf("carried bounds: %.1f %% of pairs culled, %.1f %% of those by their carried bound alone; %ld lane "
              "clearances within the margin\n",
              100.0 * check.culledFraction(), 100.0 * carried, check.within_margin);
  check.expectAgreement();
  EXPECT_GT(carried, 0.5) << "most far pairs must be culled by the bound carried from the stage before";
}

TEST(CollisionSet, MovingCapsulesArePlacedAtEachStageAndBadMotionIsRefused) {
  const model::RobotDescription robot = model::loadRobotDescription(model::defaultRobotYaml());
  CollisionSet set;
  set.configure(robot.capsules, {}, 2, 0, 0, 5, 0.1);
  Scene s;
  s.capsules.push_back({Eigen::Vector3d(2.0, 0.0, 0.5), Eigen::Vector3d(2.0, 0.0, 0.6), 0.05});
  s.moving.push_back({0, Eigen::Vector3d(-1.0, 0.0, 0.0), Eigen::Vector3d(-1.0, 0.0, 0.0), 0.1});
  s.lead_s = 0.05;
  s.extrapolate_max_s = 0.3;
  ASSERT_EQ(set.setScene(s), "");
  EXPECT_EQ(set.movingCapsuleCount(), 1);
  const LaneKinematics kin(robot.model);
  alignas(64) float q[kMaxDof][kLanes] = {};
  std::vector<PoseLanes> X(static_cast<std::size_t>(robot.model.dof()) + 1);
  kin.forward(q, X.data());
  ClearanceProbe probe(robot);
  CollisionSet::Workspace ws;
  for (int stage = 0; stage < 5; ++stage) {
    alignas(64) float v[kLanes] = {};
    alignas(64) float c[kLanes], self[kLanes];
    for (int l = 0; l < kLanes; ++l) c[l] = self[l] = std::numeric_limits<float>::infinity();
    set.evaluate(stage, X.data(), 0.05f, CollisionSet::Mode::kExact, ws, v, c, self);
    // Stage t is (t + 1) 0.1 s into the plan, 0.05 s after the capture, and held from 0.3 s on.
    const double since_s = std::min(0.05 + 0.1 * (stage + 1), 0.3);
    Scene there;
    there.capsules.push_back({s.capsules[0].p0 - Eigen::Vector3d(since_s, 0, 0),
                              s.capsules[0].p1 - Eigen::Vector3d(since_s, 0, 0), 0.05 + 0.1 * since_s});
    const double expected = probe.evaluate(Eigen::VectorXd::Zero(robot.model.dof()), there).scene_m;
    EXPECT_NEAR(c[0], expected, 1e-5) << "stage " << stage;
  }
  Scene bad = s;
  bad.moving[0].index = 1;
  EXPECT_EQ(set.setScene(bad), "scene: moving[0].index: 1 is not one of the 1 capsules");
  bad = s;
  bad.moving[0].v_p1_m_s.x() = std::nan("");
  EXPECT_EQ(set.setScene(bad), "scene: moving[0]: velocity not finite");
  bad = s;
  bad.moving[0].radius_rate_m_s = -1.0;
  EXPECT_EQ(set.setScene(bad), "scene: moving[0].radius_rate_m_s: must be finite and >= 0");
}

}  // namespace
}  // namespace cosmik::mppi
