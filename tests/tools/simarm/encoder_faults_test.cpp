// The encoder-fault options of cosmik-simarm: what they parse to, and a clear error for each
// malformed value naming the option and the reason.
#include "tools/simarm/encoder_faults.hpp"

#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

namespace cosmik::simarm {
namespace {

template <class Parse>
std::string errorOf(Parse parse, const std::string& text) {
  try {
    static_cast<void>(parse(text));
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(EncoderFaults, AJumpIsJointAtSecondsAndOffset) {
  const EncoderJump j = parseEncoderJump("3:2.5:-0.05");
  EXPECT_EQ(j.joint, 2);
  EXPECT_DOUBLE_EQ(j.at_s, 2.5);
  EXPECT_DOUBLE_EQ(j.offset_rad, -0.05);
  const EncoderFreeze f = parseEncoderFreeze("7:0");
  EXPECT_EQ(f.joint, 6);
  EXPECT_DOUBLE_EQ(f.at_s, 0.0);
}

TEST(EncoderFaults, MalformedValuesNameTheOptionAndTheReason) {
  const auto jump = [](const std::string& t) { return parseEncoderJump(t); };
  const auto freeze = [](const std::string& t) { return parseEncoderFreeze(t); };
  EXPECT_EQ(errorOf(jump, "3:2.5"), "--encoder-jump 3:2.5: expected J:AT_S:RAD, e.g. 3:2.5:0.05");
  EXPECT_EQ(errorOf(jump, "0:1:0.1"), "--encoder-jump 0:1:0.1: J '0' is not a joint number (1, 2, ...)");
  EXPECT_EQ(errorOf(jump, "x:1:0.1"), "--encoder-jump x:1:0.1: J 'x' is not a joint number (1, 2, ...)");
  EXPECT_EQ(errorOf(jump, "2:soon:0.1"), "--encoder-jump 2:soon:0.1: AT_S 'soon' is not a number");
  EXPECT_NE(errorOf(jump, "2:-1:0.1").find("AT_S must be >= 0"), std::string::npos);
  EXPECT_EQ(errorOf(jump, "2:1:"), "--encoder-jump 2:1:: RAD '' is not a number");
  EXPECT_EQ(errorOf(jump, "2:1:nan"), "--encoder-jump 2:1:nan: RAD 'nan' is not a number");
  EXPECT_EQ(errorOf(jump, "2:1:0"), "--encoder-jump 2:1:0: RAD must not be 0 (no jump)");
  EXPECT_EQ(errorOf(jump, "2:1:0.1rad"), "--encoder-jump 2:1:0.1rad: RAD '0.1rad' is not a number");
  EXPECT_EQ(errorOf(freeze, "2:1:0.1"), "--encoder-freeze 2:1:0.1: expected J:AT_S, e.g. 3:2.5");
  EXPECT_EQ(errorOf(freeze, "2"), "--encoder-freeze 2: expected J:AT_S, e.g. 3:2.5");
  EXPECT_EQ(errorOf(freeze, "2:inf"), "--encoder-freeze 2:inf: AT_S 'inf' is not a number");
}

}  // namespace
}  // namespace cosmik::simarm
