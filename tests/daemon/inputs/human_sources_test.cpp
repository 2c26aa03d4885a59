// The named estimators: ordering per source (one source's clock cannot shut out another), gaps
// counted, and the planner follows the first listed source whose data is fresh.
#include <gtest/gtest.h>

#include "daemon/inputs/human_sources.hpp"

namespace cosmik::daemon {
namespace {

constexpr std::int64_t kMs = 1'000'000;  ///< [ns]

HumanInputConfig twoSources() {
  HumanInputConfig c;
  c.sources = {{"cam0", {}}, {"cam1", {}}};
  c.max_age = std::chrono::milliseconds(250);
  return c;
}

TEST(HumanSources, OnlyNamedSourcesAreFound) {
  const HumanSources s(twoSources());
  EXPECT_EQ(s.find("cam0"), 0);
  EXPECT_EQ(s.find("cam1"), 1);
  EXPECT_EQ(s.find("cam2"), -1);
  EXPECT_EQ(s.find(""), -1);
}

TEST(HumanSources, OrderIsKeptPerSource) {
  HumanSources s(twoSources());
  ASSERT_EQ(s.accept(0, 1'000'000, 1, 100 * kMs), "");
  // cam1's clock is behind: its frames are still its own, newer than its last.
  EXPECT_EQ(s.accept(1, 500'000, 1, 101 * kMs), "");
  EXPECT_NE(s.accept(0, 1'000'000, 2, 102 * kMs).find("not newer than the last accepted frame of 'cam0'"), std::string::npos);
  EXPECT_NE(s.accept(0, 999'999, 2, 102 * kMs).find("1 us older"), std::string::npos);
  EXPECT_EQ(s.accept(1, 500'001, 2, 103 * kMs), "");
}

TEST(HumanSources, SequenceGapsAreCountedAndARestartIsNone) {
  HumanSources s(twoSources());
  ASSERT_EQ(s.accept(0, 1, 10, 0), "");
  ASSERT_EQ(s.accept(0, 2, 13, 0), "");  // 11 and 12 lost
  ASSERT_EQ(s.accept(1, 1, 5, 0), "");
  ASSERT_EQ(s.accept(1, 2, 7, 0), "");   // 6 lost
  EXPECT_EQ(s.sequenceGaps(), 3U);
  ASSERT_EQ(s.accept(0, 3, 1, 0), "");   // cam0 restarted
  ASSERT_EQ(s.accept(0, 4, 2, 0), "");
  EXPECT_EQ(s.sequenceGaps(), 3U);
}

TEST(HumanSources, ThePlannerFollowsTheFirstFreshSource) {
  HumanSources s(twoSources());
  EXPECT_EQ(s.followedName(), "");
  ASSERT_EQ(s.accept(1, 1, 1, 0), "");
  EXPECT_TRUE(s.follow(1, 0)) << "cam0 has sent nothing: cam1 is followed";
  EXPECT_EQ(s.followedName(), "cam1");
  ASSERT_EQ(s.accept(0, 1, 1, 10 * kMs), "");
  EXPECT_TRUE(s.follow(0, 10 * kMs));
  ASSERT_EQ(s.accept(1, 2, 2, 20 * kMs), "");
  EXPECT_FALSE(s.follow(1, 20 * kMs)) << "cam0 is fresh: cam1's frame is checked, then left out";
  EXPECT_EQ(s.followedName(), "cam0");
  ASSERT_EQ(s.accept(1, 3, 3, 300 * kMs), "");
  EXPECT_TRUE(s.follow(1, 300 * kMs)) << "cam0 went stale (290 ms > 250 ms): cam1 takes over";
  EXPECT_EQ(s.followedName(), "cam1");
}

}  // namespace
}  // namespace cosmik::daemon
