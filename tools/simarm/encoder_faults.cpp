#include "tools/simarm/encoder_faults.hpp"

#include "tools/simarm/option_fields.hpp"

namespace cosmik::simarm {

EncoderJump parseEncoderJump(const std::string& text) {
  const FieldReader r("--encoder-jump", text, "J:AT_S:RAD, e.g. 3:2.5:0.05", 3);
  EncoderJump j{r.joint(0), r.seconds(1, "AT_S"), r.number(2, "RAD")};
  if (j.offset_rad == 0.0) r.fail("RAD must not be 0 (no jump)");
  return j;
}

EncoderFreeze parseEncoderFreeze(const std::string& text) {
  const FieldReader r("--encoder-freeze", text, "J:AT_S, e.g. 3:2.5", 2);
  return {r.joint(0), r.seconds(1, "AT_S")};
}

}  // namespace cosmik::simarm
