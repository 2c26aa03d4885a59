// Keypoint frames become capsule messages through the body model, then meet the same checks as
// an estimator's own capsules.
#include <gtest/gtest.h>

#include "daemon/config/daemon_config.hpp"
#include "daemon/inputs/input_validation.hpp"
#include "daemon/inputs/keypoint_capsules.hpp"
#include "tests/daemon/human_input/keypoint_messages.hpp"

namespace cosmik::daemon {
namespace {

using human_input::testing::addPerson;
using human_input::testing::keypointsMessage;

TEST(KeypointCapsules, OnePersonGivesTheBodyModelsCapsulesInACheckableMessage) {
  human_keypoints_t msg = keypointsMessage(1'000'000);
  msg.sequence = 12;
  addPerson(msg, 0, 1.05, 0.0);
  human_input::CapsuleBuilder builder(human_input::defaultBodyModel());
  KeypointScratch scratch;
  human_capsules_t caps;
  ASSERT_EQ(capsulesFromKeypoints(msg, builder, scratch, caps), "");
  EXPECT_EQ(caps.n_capsules, static_cast<int>(human_input::defaultBodyModel().segments.size()));
  EXPECT_EQ(caps.sequence, 12);
  EXPECT_EQ(caps.utime, 1'000'000);
  EXPECT_EQ(caps.frame_id, "world");
  EXPECT_EQ(caps.n_position_std, 0);
  ASSERT_EQ(caps.p_a_m.size(), static_cast<std::size_t>(caps.n_capsules));
  for (int i = 0; i < caps.n_capsules; ++i) EXPECT_GT(caps.radius_m[static_cast<std::size_t>(i)], 0.0);
  // The same checks as any capsule message: fresh, inside the box, sane radii.
  HumanFrame frame;
  EXPECT_EQ(checkHumanCapsules(caps, HumanInputConfig{}, ReceiveTime{1'000'000'000, 1'030'000}, frame), "");
  EXPECT_EQ(frame.n, caps.n_capsules);
}

TEST(KeypointCapsules, RefusesOtherFramesAndTooManyPeople) {
  human_input::CapsuleBuilder builder(human_input::defaultBodyModel());
  KeypointScratch scratch;
  human_capsules_t caps;
  human_keypoints_t camera = keypointsMessage(0);
  camera.frame_id = "camera0";
  addPerson(camera, 0, 1.0, 0.0);
  EXPECT_NE(capsulesFromKeypoints(camera, builder, scratch, caps).find("frame_id"), std::string::npos);
  // Five people of 15 capsules each exceed the 64 a capsule message can carry.
  human_keypoints_t crowd = keypointsMessage(0);
  for (int p = 0; p < 5; ++p) addPerson(crowd, p, 1.0 + 0.5 * p, 0.0);
  EXPECT_NE(capsulesFromKeypoints(crowd, builder, scratch, caps).find("at most 64"), std::string::npos);
}

}  // namespace
}  // namespace cosmik::daemon
