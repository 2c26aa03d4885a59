// cosmik-simarm's --push: what it parses to, and a clear error for each malformed value naming
// the option and the reason.
#include "tools/simarm/push.hpp"

#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

namespace cosmik::simarm {
namespace {

std::string errorOf(const std::string& text) {
  try {
    static_cast<void>(parsePush(text));
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(PushOption, IsBodyForceStartAndDuration) {
  const Push p = parsePush("panda_link5:0,-40.5,2:1.25:0.6");
  EXPECT_EQ(p.body, "panda_link5");
  EXPECT_DOUBLE_EQ(p.f_world_N.x(), 0.0);
  EXPECT_DOUBLE_EQ(p.f_world_N.y(), -40.5);
  EXPECT_DOUBLE_EQ(p.f_world_N.z(), 2.0);
  EXPECT_DOUBLE_EQ(p.at_s, 1.25);
  EXPECT_DOUBLE_EQ(p.duration_s, 0.6);
}

TEST(PushOption, MalformedValuesNameTheOptionAndTheReason) {
  EXPECT_EQ(errorOf("panda_link5:0,40,0:1.0"),
            "--push panda_link5:0,40,0:1.0: expected BODY:FX,FY,FZ:AT_S:DURATION_S, e.g. panda_link5:0,40,0:1.0:0.6");
  EXPECT_EQ(errorOf(":0,40,0:1:1"), "--push :0,40,0:1:1: BODY is empty (a link name, e.g. panda_link5)");
  EXPECT_EQ(errorOf("l:0,40:1:1"), "--push l:0,40:1:1: FX,FY,FZ '0,40' needs three numbers [N]");
  EXPECT_EQ(errorOf("l:0,x,0:1:1"), "--push l:0,x,0:1:1: FY 'x' is not a number");
  EXPECT_EQ(errorOf("l:0,0,0:1:1"), "--push l:0,0,0:1:1: FX,FY,FZ must not all be 0 (no push)");
  EXPECT_EQ(errorOf("l:0,1,0:-1:1"),
            "--push l:0,1,0:-1:1: AT_S must be >= 0 (seconds after the start, or after SIGUSR1 with --faults-on-sigusr1)");
  EXPECT_EQ(errorOf("l:0,1,0:1:0"), "--push l:0,1,0:1:0: DURATION_S must be > 0");
  EXPECT_EQ(errorOf("l:0,1,inf:1:1"), "--push l:0,1,inf:1:1: FZ 'inf' is not a number");
}

}  // namespace
}  // namespace cosmik::simarm
