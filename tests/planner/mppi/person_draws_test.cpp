// People drawn from their estimator's uncertainty (person_draws.hpp, MppiConfig::person_draws):
// a draw is reproducible from its key and each key's its own, the shifts have the reported
// spread and keep to their clip, rollout block b sees draw b mod draws, a workspace's carried
// bounds never pass from one draw's collision set to another's, and with a std-dev of 0 the
// planner plans bit for bit as with the scene as given.
#include "planner/mppi/person_draws.hpp"

#include <cmath>

#include <gtest/gtest.h>

#include "planner/model/kinematics.hpp"
#include "planner/mppi/lane_kinematics.hpp"
#include "planner/mppi/mppi_planner.hpp"

namespace cosmik::mppi {
namespace {

const model::RobotDescription& panda() {
  static const model::RobotDescription robot = model::loadRobotDescription(model::defaultRobotYaml());
  return robot;
}

Eigen::VectorXd ready() { return panda().ready_pose_rad; }

Eigen::Vector3d tcpAtReady() {
  std::vector<Eigen::Isometry3d> X;
  model::forwardKinematics(panda().model, ready(), X);
  return model::framePose(panda().model, X, panda().tcp_frame).translation();
}

/// A table capsule, then a person: a forearm (moving) and a hand (a sphere) beside the TCP at
/// the ready pose, within the planner's margin of it, each with `std_m`.
Scene personBesideTheHand(double std_m) {
  const Eigen::Vector3d tcp = tcpAtReady();
  Scene s;
  s.capsules.push_back({Eigen::Vector3d(0.3, -0.5, -0.05), Eigen::Vector3d(0.3, 0.5, -0.05), 0.04});
  s.first_person_capsule = 1;
  s.capsules.push_back({tcp + Eigen::Vector3d(0.10, -0.2, 0.0), tcp + Eigen::Vector3d(0.10, 0.2, 0.0), 0.03});
  s.capsules.push_back({tcp + Eigen::Vector3d(0.0, 0.13, 0.05), tcp + Eigen::Vector3d(0.0, 0.13, 0.05), 0.05});
  s.moving.push_back({1, Eigen::Vector3d(-0.2, 0, 0), Eigen::Vector3d(-0.2, 0, 0), 0.1});
  s.person_std_m = {std_m, std_m};
  return s;
}

TEST(PersonDraws, ADrawIsAFunctionOfItsKeyAndEachKeyIsItsOwn) {
  const Scene mean = personBesideTheHand(0.03);
  GaussianLanes rng;
  Scene a, b;
  drawPeople(mean, 2.0, personDrawKey(7, 0), rng, a);
  drawPeople(mean, 2.0, personDrawKey(7, 0), rng, b);
  for (std::size_t i = 0; i < mean.capsules.size(); ++i) {
    EXPECT_EQ(a.capsules[i].p0, b.capsules[i].p0) << i;
    EXPECT_EQ(a.capsules[i].p1, b.capsules[i].p1) << i;
    EXPECT_EQ(a.capsules[i].radius, mean.capsules[i].radius) << "a draw moves a capsule, never resizes it";
  }
  // The objects stay; every person capsule moves, a sphere as a whole; the motion stays.
  EXPECT_EQ(a.capsules[0].p0, mean.capsules[0].p0);
  EXPECT_NE(a.capsules[1].p0, mean.capsules[1].p0);
  EXPECT_NE(a.capsules[1].p1, mean.capsules[1].p1);
  EXPECT_EQ(a.capsules[2].p0, a.capsules[2].p1);
  EXPECT_NE(a.capsules[2].p0, mean.capsules[2].p0);
  ASSERT_EQ(a.moving.size(), 1u);
  EXPECT_EQ(a.moving[0].v_p0_m_s, mean.moving[0].v_p0_m_s);
  // Other draws of the step, and the same draw of the next step, are other draws.
  for (int d = 1; d < 8; ++d) {
    drawPeople(mean, 2.0, personDrawKey(7, d), rng, b);
    EXPECT_NE(a.capsules[1].p0, b.capsules[1].p0) << "draw " << d;
  }
  drawPeople(mean, 2.0, personDrawKey(8, 0), rng, b);
  EXPECT_NE(a.capsules[1].p0, b.capsules[1].p0);
}

TEST(PersonDraws, ShiftsHaveTheReportedSpreadAndKeepToTheirClip) {
  constexpr double kStd = 0.02;
  const Scene mean = personBesideTheHand(kStd);
  GaussianLanes rng;
  Scene d;
  // Unclipped (10 std-devs), the shifts of one endpoint over many keys: mean 0, std-dev kStd per axis.
  constexpr int kDraws = 20'000;
  Eigen::Vector3d sum = Eigen::Vector3d::Zero(), sum_sq = Eigen::Vector3d::Zero();
  for (int k = 0; k < kDraws; ++k) {
    drawPeople(mean, 10.0, personDrawKey(static_cast<std::uint64_t>(k), 0), rng, d);
    const Eigen::Vector3d s = d.capsules[1].p0 - mean.capsules[1].p0;
    sum += s;
    sum_sq += s.cwiseProduct(s);
  }
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(sum[i] / kDraws, 0.0, 4.0 * kStd / std::sqrt(kDraws)) << "axis " << i;
    EXPECT_NEAR(std::sqrt(sum_sq[i] / kDraws), kStd, 0.03 * kStd) << "axis " << i;
  }
  // Clipped at 2 std-devs: no endpoint further, and about a quarter of them (a 3-D Gaussian's
  // length exceeds 2 sigma with probability 0.26) right at the clip.
  int at_clip = 0;
  for (int k = 0; k < 2'000; ++k) {
    drawPeople(mean, 2.0, personDrawKey(static_cast<std::uint64_t>(k), 3), rng, d);
    for (int i = 1; i <= 2; ++i) {
      const double moved = (d.capsules[i].p0 - mean.capsules[i].p0).norm();
      EXPECT_LE(moved, 2.0 * kStd * (1.0 + 1e-12));
      at_clip += moved > 2.0 * kStd * (1.0 - 1e-9) ? 1 : 0;
    }
  }
  EXPECT_NEAR(at_clip / 4'000.0, 0.261, 0.03);
}

TEST(PersonDraws, AStdDevOfZeroLeavesThePersonWhereTheyAre) {
  const Scene mean = personBesideTheHand(0.0);
  GaussianLanes rng;
  Scene d;
  drawPeople(mean, 2.0, personDrawKey(3, 1), rng, d);
  for (std::size_t i = 0; i < mean.capsules.size(); ++i) {
    EXPECT_EQ(d.capsules[i].p0, mean.capsules[i].p0);
    EXPECT_EQ(d.capsules[i].p1, mean.capsules[i].p1);
  }
}

MppiConfig drawingConfig(int draws) {
  MppiConfig c;
  c.samples = 12 * kLanes;
  c.horizon = 20;
  c.threads = 2;
  c.person_draws.draws = draws;
  return c;
}

JointState atReady() { return {1'000'000'000, ready(), Eigen::VectorXd::Zero(7)}; }

// Without sampling noise every lane of every block follows the mean (the arm at rest at the
// ready pose), so a block's clearance is the clearance to the person as its draw placed them.
TEST(PersonDraws, RolloutBlockBSeesDrawBModDraws) {
  constexpr int kDraws = 4;
  MppiConfig c = drawingConfig(kDraws);
  c.noise_std_rad_s2.assign(7, 0.0);
  MppiPlanner p(panda(), c);
  ASSERT_EQ(p.setScene(personBesideTheHand(0.03)), "");
  static_cast<void>(p.optimize(atReady()));
  const auto clearance = [&](int block) { return p.rollouts().min_clearance[static_cast<std::size_t>(block) * kLanes + 2]; };
  for (int b = kDraws; b < p.blocks(); ++b) EXPECT_EQ(clearance(b), clearance(b % kDraws)) << "block " << b;
  for (int d = 0; d < kDraws; ++d)
    for (int e = d + 1; e < kDraws; ++e) EXPECT_NE(clearance(d), clearance(e)) << "draws " << d << " and " << e;

  // Without draws every block sees the person as given.
  MppiConfig off_config = drawingConfig(0);
  off_config.noise_std_rad_s2.assign(7, 0.0);
  MppiPlanner as_given(panda(), off_config);
  ASSERT_EQ(as_given.setScene(personBesideTheHand(0.03)), "");
  static_cast<void>(as_given.optimize(atReady()));
  for (int b = 1; b < as_given.blocks(); ++b)
    EXPECT_EQ(as_given.rollouts().min_clearance[static_cast<std::size_t>(b) * kLanes + 2],
              as_given.rollouts().min_clearance[2]);
}

/// The means of `steps` closed-loop steps (perfect tracking), one after the other.
std::vector<float> plannedMeans(const MppiConfig& c, const Scene& scene, int steps) {
  MppiPlanner p(panda(), c);
  EXPECT_EQ(p.setScene(scene), "");
  Goal goal;
  goal.p_world_tcp = tcpAtReady() + Eigen::Vector3d(0.0, 0.25, -0.1);
  p.setGoal(goal);
  JointState x = atReady();
  std::vector<float> means;
  for (int k = 0; k < steps; ++k) {
    const control::Plan& plan = p.optimize(x);
    means.insert(means.end(), p.mean().begin(), p.mean().end());
    const control::PlanSample s = control::samplePlan(plan, x.t_ns + 20'000'000);
    x.t_ns += 20'000'000;
    for (int j = 0; j < 7; ++j) x.q_rad[j] = s.q_rad[j], x.v_rad_s[j] = s.v_rad_s[j];
  }
  return means;
}

TEST(PersonDraws, WithAStdDevOfZeroThePlannerPlansExactlyAsWithTheSceneGiven) {
  const Scene scene = personBesideTheHand(0.0);
  EXPECT_EQ(plannedMeans(drawingConfig(8), scene, 6), plannedMeans(drawingConfig(0), scene, 6));
}

TEST(PersonDraws, ASeedGivesTheSamePlansWhateverTheThreadCount) {
  const Scene scene = personBesideTheHand(0.04);
  MppiConfig one = drawingConfig(8);
  one.threads = 1;
  const std::vector<float> drawn = plannedMeans(drawingConfig(8), scene, 4);
  EXPECT_EQ(drawn, plannedMeans(drawingConfig(8), scene, 4));
  EXPECT_EQ(drawn, plannedMeans(one, scene, 4));
  // The draws are seen: the same seed without them plans otherwise.
  EXPECT_NE(drawn, plannedMeans(drawingConfig(0), scene, 4));
}

TEST(PersonDraws, BadStdDevsAndSettingsAreRefusedNamingTheField) {
  MppiPlanner p(panda(), drawingConfig(4));
  Scene s = personBesideTheHand(0.02);
  s.person_std_m[1] = -0.01;
  EXPECT_NE(p.setScene(s).find("person_std_m[1]"), std::string::npos) << p.setScene(s);
  s.person_std_m[1] = std::nan("");
  EXPECT_NE(p.setScene(s).find("person_std_m[1]"), std::string::npos);
  MppiConfig c = drawingConfig(-1);
  EXPECT_NE(c.validate(7).find("person_draws.draws"), std::string::npos) << c.validate(7);
  c = drawingConfig(4);
  c.person_draws.clip_sigmas = 0.0;
  EXPECT_NE(c.validate(7).find("person_draws.clip_sigmas"), std::string::npos) << c.validate(7);
}

// One workspace serves every draw's collision set, and the sets count their scenes alike: a
// bound carried from one set's stage must not cull a pair of another set's next stage.
TEST(PersonDraws, CarriedBoundsStayWithTheirCollisionSet) {
  const model::RobotDescription& robot = panda();
  CollisionSet far_set, near_set;
  for (CollisionSet* s : {&far_set, &near_set}) s->configure(robot.capsules, robot.self_pairs, 4, 0, 0, 4, 0.02);
  const Eigen::Vector3d tcp = tcpAtReady();
  Scene far_scene, near_scene;
  far_scene.capsules.push_back({tcp + Eigen::Vector3d(1.0, -0.1, 0), tcp + Eigen::Vector3d(1.0, 0.1, 0), 0.03});
  near_scene.capsules.push_back({tcp + Eigen::Vector3d(0.0, -0.1, 0), tcp + Eigen::Vector3d(0.0, 0.1, 0), 0.03});
  ASSERT_EQ(far_set.setScene(far_scene), "");
  ASSERT_EQ(near_set.setScene(near_scene), "");

  const LaneKinematics kin(robot.model);
  alignas(64) float q[kMaxDof][kLanes];
  for (int j = 0; j < 7; ++j)
    for (int l = 0; l < kLanes; ++l) q[j][l] = static_cast<float>(ready()[j]);
  std::vector<PoseLanes> X(8);
  kin.forward(q, X.data());
  const auto stage1Violation = [&](bool after_far_stage0) {
    CollisionSet::Workspace ws;
    near_set.prepare(ws);
    alignas(64) float violation[kLanes] = {}, clearance[kLanes], self[kLanes];
    std::fill(clearance, clearance + kLanes, 1e9f);
    std::fill(self, self + kLanes, 1e9f);
    if (after_far_stage0) {
      far_set.evaluate(0, X.data(), 0.05f, CollisionSet::Mode::kBroadPhase, ws, violation, clearance, self);
    } else {
      near_set.evaluate(0, X.data(), 0.05f, CollisionSet::Mode::kBroadPhase, ws, violation, clearance, self);
    }
    std::fill(violation, violation + kLanes, 0.f);
    near_set.evaluate(1, X.data(), 0.05f, CollisionSet::Mode::kBroadPhase, ws, violation, clearance, self);
    return violation[0];
  };
  const float own = stage1Violation(false);
  EXPECT_GT(own, 0.f) << "the near capsule is within the margin of the hand";
  EXPECT_EQ(stage1Violation(true), own);
}

}  // namespace
}  // namespace cosmik::mppi
