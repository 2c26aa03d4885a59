// Replay files: both formats read into the same frames; the replay source keeps the recorded
// times; bad files name the place and the reason.
#include "tools/human/recording.hpp"

#include <gtest/gtest.h>

#include <sstream>

#include "cosmik/human_capsules_t.hpp"
#include "tools/human/frame_source.hpp"

namespace cosmik::human {
namespace {

using M = human_capsules_t;

std::string dataFile(const std::string& name) { return std::string(COSMIK_SOURCE_DIR) + "/tests/tools/human/data/" + name; }

std::string csvError(const std::string& text) {
  std::istringstream in(text);
  try {
    (void)parseRecordingCsv(in, "x.csv");
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(Recording, ReadsTheCsvFile) {
  const Recording r = loadRecording(dataFile("replay.csv"));
  ASSERT_EQ(r.frames.size(), 3U);
  EXPECT_DOUBLE_EQ(r.frames[0].t_s, 0.0);
  EXPECT_DOUBLE_EQ(r.frames[1].t_s, 0.10);
  EXPECT_DOUBLE_EQ(r.frames[2].t_s, 0.25);
  ASSERT_EQ(r.frames[0].capsules.size(), 2U);
  ASSERT_EQ(r.frames[1].capsules.size(), 2U);
  ASSERT_EQ(r.frames[2].capsules.size(), 1U);
  const RecordedCapsule& c = r.frames[1].capsules[1];
  EXPECT_EQ(c.part, +M::PART_FOREARM_RIGHT);  // given as the id 9
  EXPECT_EQ(c.p_a_m, Eigen::Vector3d(0.78, 0.10, 0.38));
  EXPECT_EQ(c.p_b_m, Eigen::Vector3d(0.52, 0.03, 0.30));
  EXPECT_DOUBLE_EQ(c.radius_m, 0.06);
  EXPECT_EQ(r.frames[2].capsules[0].person, 1);
  EXPECT_EQ(r.frames[2].capsules[0].part, +M::PART_FOREARM_LEFT);
}

TEST(Recording, ReadsTheJsonFileIncludingEmptyFrames) {
  const Recording r = loadRecording(dataFile("replay.json"));
  ASSERT_EQ(r.frames.size(), 3U);
  EXPECT_DOUBLE_EQ(r.frames[1].t_s, 1.2);
  EXPECT_TRUE(r.frames[1].capsules.empty());
  ASSERT_EQ(r.frames[0].capsules.size(), 2U);
  EXPECT_EQ(r.frames[0].capsules[1].part, +M::PART_FOREARM_RIGHT);
  EXPECT_EQ(r.frames[0].capsules[1].p_b_m, Eigen::Vector3d(0.55, 0.03, 0.33));
  EXPECT_EQ(r.frames[2].capsules[0].part, +M::PART_HAND_LEFT);
  EXPECT_EQ(r.frames[2].capsules[0].person, 2);
}

TEST(Recording, ReplayPublishesAtTheRecordedTimes) {
  ReplayFrameSource src(loadRecording(dataFile("replay.json")), 5'000'000);
  HumanFrame f;
  const double expected_s[] = {0.0, 0.2, 0.5};
  const int expected_n[] = {2, 0, 1};
  for (int i = 0; i < 3; ++i) {
    ASSERT_TRUE(src.next(f));
    EXPECT_FALSE(f.dropped);
    EXPECT_NEAR(f.publish_s, expected_s[i], 1e-12);
    EXPECT_EQ(f.capsules.utime, 5'000'000 + std::llround(expected_s[i] * 1e6));
    EXPECT_EQ(f.capsules.sequence, i);
    EXPECT_EQ(f.capsules.n_capsules, expected_n[i]);
    EXPECT_EQ(f.capsules.n_position_std, 0);
  }
  EXPECT_DOUBLE_EQ(f.capsules.radius_m[0], 0.2);
  EXPECT_FALSE(src.next(f));
}

TEST(Recording, ErrorsNameThePlaceAndTheReason) {
  EXPECT_EQ(csvError("0,0,head,1,2,3,1,2,3\n"),
            "x.csv:1: expected 10 columns t_s,person,part,ax,ay,az,bx,by,bz,radius_m, got 9");
  EXPECT_EQ(csvError("t_s,person,part,ax,ay,az,bx,by,bz,radius_m\n0,0,tail,1,2,3,1,2,3,0.1\n"),
            "x.csv:2 (part): unknown body part 'tail' (a PART_* name such as forearm_right, or its id)");
  EXPECT_EQ(csvError("0,0,head,1,2,x,1,2,3,0.1\n"), "x.csv:1 (az): expected a number, got 'x'");
  EXPECT_EQ(csvError("0,0,head,1,2,3,1,2,3,0\n"), "x.csv:1: radius_m must be > 0, got 0.000000");
  EXPECT_EQ(csvError("0.2,0,head,1,2,3,1,2,3,0.1\n0.1,0,head,1,2,3,1,2,3,0.1\n"),
            "x.csv:2: t_s goes back in time (0.100000 after 0.200000)");
  EXPECT_EQ(csvError("# nothing\n"), "x.csv: no capsule rows");
  try {
    (void)parseRecordingJson(R"({"frames": [{"t_s": 0, "capsules": [{"part": "head", "a": [0, 0], "b": [0, 0, 0], "radius_m": 0.1}]}]})",
                             "x.json");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "x.json: frames[0].capsules[0].a: expected [x, y, z]");
  }
  EXPECT_THROW((void)loadRecording(dataFile("replay.txt")), std::invalid_argument);
}

}  // namespace
}  // namespace cosmik::human
