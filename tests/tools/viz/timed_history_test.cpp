#include "tools/viz/timed_history.hpp"

#include <gtest/gtest.h>

#include <vector>

namespace cosmik::viz {
namespace {

TEST(TimedHistory, NewestAtAnInstantAndWindows) {
  TimedHistory<int> h;
  EXPECT_EQ(h.newestAt(100), nullptr);
  h.push(10, 1);
  h.push(20, 2);
  h.push(30, 3);
  EXPECT_EQ(h.newestAt(5), nullptr);
  EXPECT_EQ(h.newestAt(10)->msg, 1);
  EXPECT_EQ(h.newestAt(29)->msg, 2);
  EXPECT_EQ(h.newestAt(1000)->msg, 3);
  std::vector<int> seen;
  h.forEachBetween(10, 30, [&](const auto& e) { seen.push_back(e.msg); });
  EXPECT_EQ(seen, (std::vector<int>{2, 3}));
  seen.clear();
  h.forEachNewest(25, 5, [&](const auto& e) { seen.push_back(e.msg); });
  EXPECT_EQ(seen, (std::vector<int>{1, 2}));
}

TEST(TimedHistory, AClockSteppingBackKeepsTheOrder) {
  TimedHistory<int> h;
  h.push(50, 1);
  h.push(40, 2);  // taken as received at 50
  EXPECT_EQ(h.back().t_us, 50);
  EXPECT_EQ(h.newestAt(50)->msg, 2);
}

TEST(TimedHistory, DroppingKeepsTheNewestBeforeTheCut) {
  TimedHistory<int> h;
  for (int i = 0; i < 10; ++i) h.push(i * 10, i);
  h.dropBefore(45);
  // The message at 40 is what the view shows at 45: it stays.
  EXPECT_EQ(h.front().msg, 4);
  EXPECT_EQ(h.newestAt(45)->msg, 4);
  EXPECT_EQ(h.received(), 10);
}

}  // namespace
}  // namespace cosmik::viz
