// The shipped motion scripts do what their names say, checked on the noise-free capsules of the
// default body model.
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>

#include "cosmik/human_capsules_t.hpp"
#include "tests/tools/human/script_geometry.hpp"
#include "tools/human/start_on_signal.hpp"

namespace cosmik::human {
namespace {

using human_input::Keypoint;
using M = human_capsules_t;
using testing::at;
using testing::capsulesAt;
using testing::clearance;
using testing::part;
using testing::skeletonAt;

const Eigen::Vector3d kBinA(0.45, 0.35, 0.25), kBinB(0.45, -0.35, 0.25);

/// The arm's straight A-B path lifted to height z.
double pathClearance(const std::vector<human_input::BodyCapsule>& capsules, double z_m) {
  double d = 1e9;
  for (const auto& c : capsules) {
    d = std::min(d, clearance(c, {kBinA.x(), kBinA.y(), z_m}, {kBinB.x(), kBinB.y(), z_m}));
  }
  return d;
}

/// Smallest horizontal distance of head and torso keypoints from the robot base's z axis [m].
double headTorsoDistanceFromBaseAxis(const Skeleton& s) {
  double d = 1e9;
  for (Keypoint k : {Keypoint::kNose, Keypoint::kLeftEye, Keypoint::kRightEye, Keypoint::kLeftEar, Keypoint::kRightEar,
                     Keypoint::kLeftShoulder, Keypoint::kRightShoulder, Keypoint::kLeftHip, Keypoint::kRightHip})
    d = std::min(d, at(s, k).head<2>().norm());
  return d;
}

double maxKeypointSpeed(const MotionScript& script, double t0_s, double t1_s) {
  constexpr double dt_s = 0.01;
  double v = 0.0;
  for (double t = t0_s; t < t1_s; t += dt_s) {
    const Skeleton a = skeletonAt(script, t), b = skeletonAt(script, t + dt_s);
    for (std::size_t k = 0; k < a.size(); ++k) v = std::max(v, (b[k] - a[k]).norm() / dt_s);
  }
  return v;
}

void expectBoneLengths(const Skeleton& s, double t_s) {
  EXPECT_NEAR((at(s, Keypoint::kRightShoulder) - at(s, Keypoint::kRightElbow)).norm(), 0.33, 1e-9) << "t " << t_s;
  EXPECT_NEAR((at(s, Keypoint::kRightElbow) - at(s, Keypoint::kRightWrist)).norm(), 0.28, 1e-9) << "t " << t_s;
  EXPECT_NEAR((at(s, Keypoint::kLeftShoulder) - at(s, Keypoint::kLeftElbow)).norm(), 0.33, 1e-9) << "t " << t_s;
  EXPECT_NEAR((at(s, Keypoint::kLeftElbow) - at(s, Keypoint::kLeftWrist)).norm(), 0.28, 1e-9) << "t " << t_s;
  EXPECT_NEAR((at(s, Keypoint::kLeftHip) - at(s, Keypoint::kLeftKnee)).norm(), 0.45, 1e-9) << "t " << t_s;
}

TEST(BlockRestScript, StartsClearThenBlocksThePathThenRestsOnIt) {
  const auto script = makeMotionScript("block-rest", {12.0});
  for (double z : {0.25, 0.30, 0.35}) EXPECT_GT(pathClearance(capsulesAt(*script, 0.5), z), 0.05) << "z " << z;
  // Blocking (3.0-5.5 s): the A-B path at every height 0.25-0.35 m runs into the person.
  for (double t = 3.0; t <= 5.5; t += 0.25) {
    for (double z : {0.25, 0.30, 0.35}) EXPECT_LT(pathClearance(capsulesAt(*script, t), z), 0.0) << "t " << t << " z " << z;
  }
  // Resting (7-10 s): the right forearm lies at z 0.24 +- 0.03, across y = 0, on the path.
  for (double t = 7.0; t <= 10.0; t += 0.5) {
    const auto capsules = capsulesAt(*script, t);
    const human_input::BodyCapsule* forearm = part(capsules, M::PART_FOREARM_RIGHT);
    ASSERT_NE(forearm, nullptr);
    EXPECT_NEAR(forearm->p_a_m.z(), 0.24, 0.03) << "elbow, t " << t;
    EXPECT_NEAR(forearm->p_b_m.z(), 0.24, 0.03) << "wrist, t " << t;
    EXPECT_LT(std::abs(forearm->p_b_m.y()), 0.05) << "t " << t;
    EXPECT_LT(pathClearance(capsules, 0.25), 0.0) << "t " << t;
  }
  // Withdrawn at the end of the cycle, and the cycle repeats.
  EXPECT_GT(pathClearance(capsulesAt(*script, 11.8), 0.30), 0.05);
  EXPECT_LT(pathClearance(capsulesAt(*script, 12.0 + 4.0), 0.30), 0.0);
}

TEST(BlockRestScript, HeadAndTorsoStayOutOfTheArmsReachAndMotionIsHumanPaced) {
  const auto script = makeMotionScript("block-rest", {12.0});
  for (double t = 0.0; t < 24.0; t += 0.05) {
    const Skeleton s = skeletonAt(*script, t);
    EXPECT_GT(headTorsoDistanceFromBaseAxis(s), 0.85) << "t " << t;
    EXPECT_NEAR((at(s, Keypoint::kLeftHip) + at(s, Keypoint::kRightHip)).x() / 2, 1.05, 1e-9);
    expectBoneLengths(s, t);
  }
  // A person swings an arm at about 1 m/s (s7 in the benchmark moves 0.6 m in 0.3 s).
  const double v = maxKeypointSpeed(*script, 0.0, 12.0);
  EXPECT_LT(v, 1.5);
  EXPECT_GT(v, 0.3);
}

TEST(BlockRestScript, PeriodScalesTheCycle) {
  const auto script = makeMotionScript("block-rest", {8.0});
  EXPECT_LT(pathClearance(capsulesAt(*script, 3.0 * 8.0 / 12.0 + 0.1), 0.30), 0.0);
  EXPECT_GT(pathClearance(capsulesAt(*script, 0.5), 0.30), 0.05);
  EXPECT_THROW((void)makeMotionScript("block-rest", {3.0}), std::invalid_argument);
}

TEST(BinsScript, HandsAlternateBetweenTheBinsThroughTheArmsRegion) {
  const auto script = makeMotionScript("bins", {12.0});
  const Eigen::Vector3d bin_right(0.80, 0.25, 0.10), bin_left(0.80, -0.25, 0.10);
  // Time each wrist spends in each bin (within 8 cm of its floor, above it).
  double right_in_right = -1, right_in_left = -1, left_in_left = -1, left_in_right = -1;
  bool crossed_the_middle = false;
  for (double t = 0.0; t < 12.0; t += 0.02) {
    const Skeleton s = skeletonAt(*script, t);
    const Eigen::Vector3d wr = at(s, Keypoint::kRightWrist), wl = at(s, Keypoint::kLeftWrist);
    const auto in = [](const Eigen::Vector3d& w, const Eigen::Vector3d& bin) { return (w - bin).norm() < 0.08; };
    if (in(wr, bin_right) && right_in_right < 0) right_in_right = t;
    if (in(wr, bin_left) && right_in_left < 0) right_in_left = t;
    if (in(wl, bin_left) && left_in_left < 0) left_in_left = t;
    if (in(wl, bin_right) && left_in_right < 0) left_in_right = t;
    for (const Eigen::Vector3d& w : {wr, wl}) {
      if (w.x() < 0.65 && std::abs(w.y()) < 0.1 && w.z() > 0.2 && w.z() < 0.5) crossed_the_middle = true;
    }
    EXPECT_GT(headTorsoDistanceFromBaseAxis(s), 0.85) << "t " << t;
    expectBoneLengths(s, t);
  }
  ASSERT_GE(right_in_right, 0.0);
  ASSERT_GE(right_in_left, 0.0);
  ASSERT_GE(left_in_left, 0.0);
  ASSERT_GE(left_in_right, 0.0);
  EXPECT_LT(right_in_right, right_in_left);  // right hand: own bin, then across
  EXPECT_LT(right_in_left, left_in_left);    // then the left hand takes it back
  EXPECT_LT(left_in_left, left_in_right);
  EXPECT_TRUE(crossed_the_middle) << "a hand must pass through the arm's region in front of the person";
  EXPECT_LT(maxKeypointSpeed(*script, 0.0, 12.0), 1.5);
}

TEST(RingScript, ArmsCloseALoopAroundAFreeDeadEndAtPathHeightAndHoldStill) {
  const auto script = makeMotionScript("ring", {});
  const Skeleton formed = skeletonAt(*script, 2.5);
  for (double t : {3.0, 10.0, 60.0}) {
    const Skeleton s = skeletonAt(*script, t);
    for (std::size_t k = 0; k < s.size(); ++k) EXPECT_EQ(s[k], formed[k]) << "keypoint " << k << " moved at t " << t;
  }
  const auto capsules = capsulesAt(*script, 3.0);
  // Closed: the two hands overlap, so forearm - hand - hand - forearm is one chain.
  const auto* hl = part(capsules, M::PART_HAND_LEFT);
  const auto* hr = part(capsules, M::PART_HAND_RIGHT);
  ASSERT_TRUE(hl != nullptr && hr != nullptr);
  EXPECT_LT((hl->p_a_m - hr->p_a_m).norm(), hl->radius_m + hr->radius_m);
  for (Keypoint w : {Keypoint::kLeftWrist, Keypoint::kRightWrist}) {
    EXPECT_GT(at(formed, w).z(), 0.25);
    EXPECT_LT(at(formed, w).z(), 0.5);
  }
  // Loop seen from above: shoulders, elbows, wrists. Some point inside it, at path height, is
  // free space with >= 3 cm clearance: the pocket the arm must not enter.
  const std::vector<Eigen::Vector2d> loop = {
      at(formed, Keypoint::kLeftShoulder).head<2>(), at(formed, Keypoint::kLeftElbow).head<2>(),
      at(formed, Keypoint::kLeftWrist).head<2>(),    at(formed, Keypoint::kRightWrist).head<2>(),
      at(formed, Keypoint::kRightElbow).head<2>(),   at(formed, Keypoint::kRightShoulder).head<2>()};
  const auto inside = [&](const Eigen::Vector2d& p) {
    bool in = false;
    for (std::size_t i = 0, j = loop.size() - 1; i < loop.size(); j = i++) {
      if ((loop[i].y() > p.y()) != (loop[j].y() > p.y()) &&
          p.x() < (loop[j].x() - loop[i].x()) * (p.y() - loop[i].y()) / (loop[j].y() - loop[i].y()) + loop[i].x())
        in = !in;
    }
    return in;
  };
  int free_inside = 0;
  for (double x = 0.5; x < 1.1; x += 0.01) {
    for (double y = -0.3; y <= 0.3; y += 0.01) {
      for (double z = 0.25; z <= 0.5; z += 0.05) {
        const Eigen::Vector3d p(x, y, z);
        if (!inside(p.head<2>())) continue;
        double d = 1e9;
        for (const auto& c : capsules) d = std::min(d, clearance(c, p, p));
        if (d >= 0.03) ++free_inside;
      }
    }
  }
  EXPECT_GT(free_inside, 0) << "no free space inside the ring at path height";
}

TEST(StandScript, StandsStillClearOfThePath) {
  const auto script = makeMotionScript("stand", {});
  for (double t : {0.0, 5.0, 60.0}) {
    for (double z : {0.25, 0.35}) EXPECT_GT(pathClearance(capsulesAt(*script, t), z), 0.10) << "t " << t << " z " << z;
    EXPECT_GT(headTorsoDistanceFromBaseAxis(skeletonAt(*script, t)), 0.85);
  }
  EXPECT_EQ(maxKeypointSpeed(*script, 0.0, 10.0), 0.0);
}

TEST(RingGapScript, ClosesTheLoopWithBothBinsReachableAndTheDirectPathBlocked) {
  const auto script = makeMotionScript("ring-gap", {});
  const auto capsules = capsulesAt(*script, 3.0);
  const auto* hl = part(capsules, M::PART_HAND_LEFT);
  const auto* hr = part(capsules, M::PART_HAND_RIGHT);
  ASSERT_TRUE(hl != nullptr && hr != nullptr);
  EXPECT_LT((hl->p_a_m - hr->p_a_m).norm(), hl->radius_m + hr->radius_m) << "closed";
  for (const Eigen::Vector3d& bin : {kBinA, kBinB}) {
    double d = 1e9;
    for (const auto& c : capsules) d = std::min(d, clearance(c, bin, bin));
    EXPECT_GT(d, 0.25);
  }
  // The straight path passes the hands at less than the planner's margin plus the inflation by
  // age and the arm's own radius (5 + ~5-10 + ~8 cm): a narrow passage; nearer the base it widens.
  const double path = pathClearance(capsules, 0.30);
  EXPECT_GT(path, 0.0);
  EXPECT_LT(path, 0.20);
  double gap = 1e9;
  for (const auto& c : capsules) gap = std::min(gap, clearance(c, {0.25, 0.35, 0.30}, {0.25, -0.35, 0.30}));
  EXPECT_GT(gap, path + 0.15);
  EXPECT_GT(headTorsoDistanceFromBaseAxis(skeletonAt(*script, 3.0)), 0.85);
  expectBoneLengths(skeletonAt(*script, 3.0), 3.0);
}

TEST(StartOnSignal, KeepsTheFirstPoseUntilStartedThenPlaysTheScriptFromItsBeginning) {
  std::atomic<bool> started{false};
  const StartOnSignal waiting(makeMotionScript("block-rest", {12.0}), started);
  const auto script = makeMotionScript("block-rest", {12.0});
  const auto same = [](const Skeleton& a, const Skeleton& b) {
    for (std::size_t k = 0; k < a.size(); ++k)
      if (a[k] != b[k]) return false;
    return true;
  };
  for (double t : {0.0, 4.0, 8.0}) EXPECT_TRUE(same(skeletonAt(waiting, t), skeletonAt(*script, 0.0))) << "t " << t;
  started.store(true);
  // The first frame after the start is the script's time 0, the next ones follow from it.
  for (double t : {10.0, 12.0, 14.0, 18.5}) EXPECT_TRUE(same(skeletonAt(waiting, t), skeletonAt(*script, t - 10.0))) << "t " << t;
  EXPECT_FALSE(same(skeletonAt(*script, 4.0), skeletonAt(*script, 0.0))) << "the script does move: the checks above can fail";
}

TEST(MotionScripts, UnknownNameIsAnError) {
  EXPECT_THROW((void)makeMotionScript("dance", {}), std::invalid_argument);
}

}  // namespace
}  // namespace cosmik::human
