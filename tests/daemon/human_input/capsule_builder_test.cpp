// CapsuleBuilder: capsule geometry from keypoints, the drop and hold_last policies over a
// sequence of frames, several persons.
#include "daemon/human_input/capsule_builder.hpp"

#include <gtest/gtest.h>

#include <algorithm>

#include "cosmik/human_capsules_t.hpp"
#include "tests/daemon/human_input/keypoint_messages.hpp"

namespace cosmik::human_input {
namespace {

using M = human_capsules_t;
using std::chrono::microseconds;
using testing::addPerson;
using testing::keypointsMessage;
using testing::setConfidence;

KeypointFrame frameOf(const human_keypoints_t& msg) {
  KeypointFrame frame;
  EXPECT_EQ(readKeypointFrame(msg, frame), "");
  return frame;
}

const BodyCapsule* find(const std::vector<BodyCapsule>& capsules, int person, BodyPart part) {
  const auto it = std::find_if(capsules.begin(), capsules.end(),
                               [&](const BodyCapsule& c) { return c.person_id == person && c.part == part; });
  return it == capsules.end() ? nullptr : &*it;
}

void expectCapsule(const BodyCapsule* c, const Eigen::Vector3d& a, const Eigen::Vector3d& b, double radius_m) {
  ASSERT_NE(c, nullptr);
  EXPECT_LT((c->p_a_m - a).norm(), 1e-12) << c->p_a_m.transpose();
  EXPECT_LT((c->p_b_m - b).norm(), 1e-12) << c->p_b_m.transpose();
  EXPECT_DOUBLE_EQ(c->radius_m, radius_m);
}

BodyModel modelWith(LowConfidencePolicy policy) {
  BodyModel m = defaultBodyModel();
  m.low_confidence_policy = policy;
  m.min_confidence = 0.5;
  m.speed_bound_m_s = 2.0;
  m.hold_max = microseconds(300'000);
  return m;
}

TEST(CapsuleBuilder, DefaultModelBuildsHandComputedCapsules) {
  human_keypoints_t msg = keypointsMessage(1'000'000);
  addPerson(msg, 0, 1.0, 0.0);
  CapsuleBuilder builder(defaultBodyModel());
  std::vector<BodyCapsule> capsules;
  const BuildReport r = builder.build(frameOf(msg), capsules);

  EXPECT_EQ(r.built, 15);
  EXPECT_EQ(r.dropped(), 0);
  EXPECT_EQ(r.persons, 1);
  ASSERT_EQ(capsules.size(), 15U);
  // Spheres: head on the nose, hands on the wrists.
  expectCapsule(find(capsules, 0, M::PART_HEAD), {0.9, 0, 1.6}, {0.9, 0, 1.6}, 0.22);
  expectCapsule(find(capsules, 0, M::PART_HAND_LEFT), {1, -0.2, 0.8}, {1, -0.2, 0.8}, 0.20);
  expectCapsule(find(capsules, 0, M::PART_HAND_RIGHT), {1, 0.2, 0.8}, {1, 0.2, 0.8}, 0.20);
  expectCapsule(find(capsules, 0, M::PART_UPPER_ARM_LEFT), {1, -0.2, 1.4}, {1, -0.2, 1.1}, 0.07);
  expectCapsule(find(capsules, 0, M::PART_FOREARM_RIGHT), {1, 0.2, 1.1}, {1, 0.2, 0.8}, 0.06);
  expectCapsule(find(capsules, 0, M::PART_PELVIS), {1, -0.1, 0.9}, {1, 0.1, 0.9}, 0.15);
  expectCapsule(find(capsules, 0, M::PART_THIGH_LEFT), {1, -0.1, 0.9}, {1, -0.1, 0.5}, 0.10);
  expectCapsule(find(capsules, 0, M::PART_SHIN_RIGHT), {1, 0.1, 0.5}, {1, 0.1, 0.1}, 0.07);
  // Torso: shoulder line and the two shoulder-hip sides.
  const int torso = static_cast<int>(std::count_if(capsules.begin(), capsules.end(),
                                                   [](const BodyCapsule& c) { return c.part == M::PART_TORSO; }));
  EXPECT_EQ(torso, 3);
  expectCapsule(find(capsules, 0, M::PART_TORSO), {1, -0.2, 1.4}, {1, 0.2, 1.4}, 0.14);
  for (const BodyCapsule& c : capsules) EXPECT_FALSE(c.held);
}

TEST(CapsuleBuilder, DropPolicyDropsLowConfidenceSegmentsOnlyWhileLow) {
  CapsuleBuilder builder(modelWith(LowConfidencePolicy::kDrop));
  std::vector<BodyCapsule> capsules;
  for (int frame = 0; frame < 4; ++frame) {
    human_keypoints_t msg = keypointsMessage(frame * 40'000);
    addPerson(msg, 0, 1.0, 0.0);
    const bool low = frame == 1 || frame == 2;
    if (low) setConfidence(msg, "left_wrist", 0.3F);  // forearm_left and hand_left lose a keypoint
    const BuildReport r = builder.build(frameOf(msg), capsules);
    EXPECT_EQ(r.built, low ? 13 : 15) << "frame " << frame;
    EXPECT_EQ(r.dropped_low_confidence, low ? 2 : 0) << "frame " << frame;
    EXPECT_EQ(r.held, 0);
    EXPECT_EQ(find(capsules, 0, M::PART_FOREARM_LEFT) == nullptr, low) << "frame " << frame;
    EXPECT_EQ(find(capsules, 0, M::PART_HAND_LEFT) == nullptr, low) << "frame " << frame;
  }
}

TEST(CapsuleBuilder, ConfidenceAtThresholdCounts) {
  CapsuleBuilder builder(modelWith(LowConfidencePolicy::kDrop));
  human_keypoints_t msg = keypointsMessage(0);
  addPerson(msg, 0, 1.0, 0.0, 0.5F);
  std::vector<BodyCapsule> capsules;
  EXPECT_EQ(builder.build(frameOf(msg), capsules).built, 15);
}

TEST(CapsuleBuilder, MissingKeypointsNeverBecomeCapsulesEvenAtZeroThreshold) {
  BodyModel m = modelWith(LowConfidencePolicy::kDrop);
  m.min_confidence = 0.0;
  CapsuleBuilder builder(m);
  human_keypoints_t msg = keypointsMessage(0);
  addPerson(msg, 0, 1.0, 0.0);
  for (std::size_t i = 0; i < msg.name.size(); ++i) {
    if (msg.name[i] == "nose") msg.name[i] = "tail";  // the nose is absent: confidence 0
  }
  std::vector<BodyCapsule> capsules;
  const BuildReport r = builder.build(frameOf(msg), capsules);
  EXPECT_EQ(r.built, 14);
  EXPECT_EQ(find(capsules, 0, M::PART_HEAD), nullptr);
}

TEST(CapsuleBuilder, HoldLastInflatesTheLastConfidentCapsuleThenDropsIt) {
  CapsuleBuilder builder(modelWith(LowConfidencePolicy::kHoldLast));
  std::vector<BodyCapsule> capsules;
  // t = 0: confident. The person then walks 0.5 m while the left wrist is not detected: the held
  // forearm must stay where it was last seen, growing by 2 m/s x elapsed.
  struct Step {
    std::int64_t utime_us;
    bool wrist_low;
    double expected_radius_m;  // forearm_left; < 0: dropped
  };
  const Step steps[] = {{0, false, 0.06},         {100'000, true, 0.06 + 0.2}, {300'000, true, 0.06 + 0.6},
                        {340'000, true, -1.0},     {380'000, false, 0.06}};
  for (const Step& s : steps) {
    human_keypoints_t msg = keypointsMessage(s.utime_us);
    const double x = s.utime_us == 0 ? 1.0 : 1.5;
    addPerson(msg, 0, x, 0.0);
    if (s.wrist_low) setConfidence(msg, "left_wrist", 0.1F);
    const BuildReport r = builder.build(frameOf(msg), capsules);
    const BodyCapsule* forearm = find(capsules, 0, M::PART_FOREARM_LEFT);
    SCOPED_TRACE("utime " + std::to_string(s.utime_us));
    if (s.expected_radius_m < 0) {
      EXPECT_EQ(forearm, nullptr);
      EXPECT_EQ(r.dropped_hold_expired, 2);
      EXPECT_EQ(r.held, 0);
      EXPECT_EQ(r.built, 13);
      continue;
    }
    ASSERT_NE(forearm, nullptr);
    EXPECT_NEAR(forearm->radius_m, s.expected_radius_m, 1e-9);
    EXPECT_EQ(forearm->held, s.wrist_low);
    EXPECT_EQ(r.held, s.wrist_low ? 2 : 0);
    EXPECT_EQ(r.built, s.wrist_low ? 13 : 15);
    EXPECT_EQ(r.dropped(), 0);
    const double expected_x = s.wrist_low ? 1.0 : x;  // held: last confident position
    EXPECT_DOUBLE_EQ(forearm->p_b_m.x(), expected_x);
    // The held hand keeps its own (larger) base radius.
    if (s.wrist_low) {
      EXPECT_NEAR(find(capsules, 0, M::PART_HAND_LEFT)->radius_m, forearm->radius_m + 0.14, 1e-9);
    }
  }
}

TEST(CapsuleBuilder, HoldLastWithoutAConfidentFrameDrops) {
  CapsuleBuilder builder(modelWith(LowConfidencePolicy::kHoldLast));
  human_keypoints_t msg = keypointsMessage(0);
  addPerson(msg, 0, 1.0, 0.0);
  setConfidence(msg, "nose", 0.0F);
  std::vector<BodyCapsule> capsules;
  const BuildReport r = builder.build(frameOf(msg), capsules);
  EXPECT_EQ(r.dropped_no_history, 1);
  EXPECT_EQ(find(capsules, 0, M::PART_HEAD), nullptr);
}

TEST(CapsuleBuilder, EachPersonGetsItsOwnSegmentsAndHistory) {
  CapsuleBuilder builder(modelWith(LowConfidencePolicy::kHoldLast));
  std::vector<BodyCapsule> capsules;
  human_keypoints_t first = keypointsMessage(0);
  addPerson(first, 3, 1.0, -0.5);
  addPerson(first, 7, 1.2, 0.5);
  BuildReport r = builder.build(frameOf(first), capsules);
  EXPECT_EQ(r.persons, 2);
  EXPECT_EQ(r.built, 30);
  ASSERT_EQ(capsules.size(), 30U);
  expectCapsule(find(capsules, 3, M::PART_HEAD), {0.9, -0.5, 1.6}, {0.9, -0.5, 1.6}, 0.22);
  expectCapsule(find(capsules, 7, M::PART_HEAD), {1.1, 0.5, 1.6}, {1.1, 0.5, 1.6}, 0.22);

  // Person 7 leaves the message: held as a whole (inflated), person 3 is rebuilt where it now is.
  human_keypoints_t second = keypointsMessage(100'000);
  addPerson(second, 3, 0.9, -0.5);
  r = builder.build(frameOf(second), capsules);
  EXPECT_EQ(r.persons, 2);
  EXPECT_EQ(r.built, 15);
  EXPECT_EQ(r.held, 15);
  expectCapsule(find(capsules, 3, M::PART_HEAD), {0.8, -0.5, 1.6}, {0.8, -0.5, 1.6}, 0.22);
  expectCapsule(find(capsules, 7, M::PART_HEAD), {1.1, 0.5, 1.6}, {1.1, 0.5, 1.6}, 0.22 + 0.1 * 2.0);

  // Past hold_max person 7 is gone and forgotten; a new person 7 starts without history.
  human_keypoints_t third = keypointsMessage(500'000);
  addPerson(third, 3, 0.9, -0.5);
  r = builder.build(frameOf(third), capsules);
  EXPECT_EQ(r.persons, 1);
  EXPECT_EQ(r.dropped_hold_expired, 15);
  r = builder.build(frameOf(third), capsules);
  EXPECT_EQ(r.dropped_hold_expired, 0) << "an expired person must be forgotten";
  EXPECT_EQ(capsules.size(), 15U);
}

TEST(CapsuleBuilder, RejectsAnInvalidModel) {
  BodyModel m = defaultBodyModel();
  m.segments[3].radius_m = 0.0;
  try {
    CapsuleBuilder builder(m);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "body_model.segments[3].radius_m: must be > 0, got 0.000000");
  }
}

}  // namespace
}  // namespace cosmik::human_input
