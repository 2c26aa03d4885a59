// readKeypointFrame: unknown names ignored, invalid positions and confidences count as
// undetected, every case counted.
#include "daemon/human_input/keypoint_frame.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "daemon/human_input/capsule_builder.hpp"
#include "tests/daemon/human_input/keypoint_messages.hpp"

namespace cosmik::human_input {
namespace {

using testing::addPerson;
using testing::keypointsMessage;

void addEntry(human_keypoints_t& msg, const std::string& name, int person, std::vector<double> p, float c) {
  msg.name.push_back(name);
  msg.person_id.push_back(static_cast<std::int16_t>(person));
  msg.p_m.push_back(std::move(p));
  msg.confidence.push_back(c);
  msg.n_keypoints = static_cast<std::int32_t>(msg.name.size());
}

std::size_t index(Keypoint k) { return static_cast<std::size_t>(k); }

TEST(KeypointFrame, ReadsPersonsInOrderOfAppearance) {
  human_keypoints_t msg = keypointsMessage(123'456);
  addPerson(msg, 5, 1.0, 0.0);
  addPerson(msg, 2, 2.0, 0.0);
  KeypointFrame frame;
  ASSERT_EQ(readKeypointFrame(msg, frame), "");
  EXPECT_EQ(frame.utime.count(), 123'456);
  ASSERT_EQ(frame.persons.size(), 2U);
  EXPECT_EQ(frame.persons[0].person_id, 5);
  EXPECT_EQ(frame.persons[1].person_id, 2);
  EXPECT_TRUE(frame.persons[1].named.all());
  const KeypointObservation& nose = frame.persons[1].keypoints[index(Keypoint::kNose)];
  EXPECT_EQ(nose.p_frame_m, Eigen::Vector3d(1.9, 0.0, 1.6));
  EXPECT_FLOAT_EQ(static_cast<float>(nose.confidence), 0.9F);
  EXPECT_EQ(frame.validation.entries, 34);
  EXPECT_EQ(frame.validation.unknown_names, 0);
}

TEST(KeypointFrame, CountsAndNeutralisesBadEntries) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  human_keypoints_t msg = keypointsMessage(0);
  addEntry(msg, "left_big_toe", 0, {1, 0, 0}, 0.9F);                                    // unknown: ignored
  addEntry(msg, "nose", 0, {1, nan, 1.6}, 0.9F);                                        // NaN: confidence 0
  addEntry(msg, "left_wrist", 0, {1, std::numeric_limits<double>::infinity(), 1}, 1.0F);  // inf: confidence 0
  addEntry(msg, "right_wrist", 0, {1, 0.2, 1}, 1.5F);                                   // confidence > 1
  addEntry(msg, "right_elbow", 0, {1, 0.2, 1.2}, std::nanf(""));                        // confidence NaN
  addEntry(msg, "left_elbow", 0, {1, -0.2, 1.2}, 0.8F);
  addEntry(msg, "left_elbow", 0, {9, 9, 9}, 0.9F);                                      // duplicate: first kept
  addEntry(msg, "left_elbow", -1, {1, 0, 0}, 0.9F);                                     // negative person
  KeypointFrame frame;
  ASSERT_EQ(readKeypointFrame(msg, frame), "");
  const KeypointValidation& v = frame.validation;
  EXPECT_EQ(v.entries, 8);
  EXPECT_EQ(v.unknown_names, 1);
  EXPECT_EQ(v.nonfinite_positions, 2);
  EXPECT_EQ(v.invalid_confidences, 2);
  EXPECT_EQ(v.duplicate_names, 1);
  EXPECT_EQ(v.invalid_person_ids, 1);
  ASSERT_EQ(frame.persons.size(), 1U);
  const PersonKeypoints& p = frame.persons[0];
  EXPECT_EQ(p.keypoints[index(Keypoint::kNose)].confidence, 0.0);
  EXPECT_EQ(p.keypoints[index(Keypoint::kLeftWrist)].confidence, 0.0);
  EXPECT_EQ(p.keypoints[index(Keypoint::kRightWrist)].confidence, 0.0);
  EXPECT_EQ(p.keypoints[index(Keypoint::kRightElbow)].confidence, 0.0);
  EXPECT_EQ(p.keypoints[index(Keypoint::kLeftElbow)].p_frame_m, Eigen::Vector3d(1, -0.2, 1.2));
  EXPECT_FALSE(p.named.test(index(Keypoint::kLeftHip)));

  // The NaN nose never becomes a capsule, and the counts reach the build report.
  CapsuleBuilder builder(defaultBodyModel());
  std::vector<BodyCapsule> capsules;
  const BuildReport r = builder.build(frame, capsules);
  EXPECT_EQ(r.validation.nonfinite_positions, 2);
  EXPECT_EQ(r.built, 0);
  for (const BodyCapsule& c : capsules) EXPECT_TRUE(c.p_a_m.allFinite() && c.p_b_m.allFinite());
}

TEST(KeypointFrame, RejectsArraysThatDisagreeWithTheCount) {
  human_keypoints_t msg = keypointsMessage(0);
  addPerson(msg, 0, 1.0, 0.0);
  msg.confidence.pop_back();
  KeypointFrame frame;
  EXPECT_EQ(readKeypointFrame(msg, frame),
            "human_keypoints_t: name/person_id/p_m/confidence sizes differ from n_keypoints = 17");
  EXPECT_TRUE(frame.persons.empty());
}

}  // namespace
}  // namespace cosmik::human_input
