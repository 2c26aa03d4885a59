#include "tools/simarm/encoder_faults.hpp"

#include <charconv>
#include <cmath>
#include <stdexcept>
#include <system_error>
#include <vector>

namespace cosmik::simarm {
namespace {

/// The fields of `text` between colons.
std::vector<std::string> fields(const std::string& text) {
  std::vector<std::string> out;
  std::size_t from = 0;
  for (;;) {
    const std::size_t colon = text.find(':', from);
    out.push_back(text.substr(from, colon == std::string::npos ? std::string::npos : colon - from));
    if (colon == std::string::npos) return out;
    from = colon + 1;
  }
}

class FieldReader {
 public:
  FieldReader(const char* option, const std::string& text, const char* format, std::size_t count)
      : option_(option), text_(text), fields_(fields(text)) {
    if (fields_.size() != count) fail(std::string("expected ") + format);
  }

  [[noreturn]] void fail(const std::string& why) const {
    throw std::invalid_argument(std::string(option_) + " " + text_ + ": " + why);
  }

  /// Field `i` as a 1-based joint number, returned 0-based.
  int joint(std::size_t i) const {
    const std::string& f = fields_[i];
    int value = 0;
    const auto [end, ec] = std::from_chars(f.data(), f.data() + f.size(), value);
    if (ec != std::errc() || end != f.data() + f.size() || value < 1)
      fail("J '" + f + "' is not a joint number (1, 2, ...)");
    return value - 1;
  }

  /// Field `i` as a finite number.
  double number(std::size_t i, const char* name) const {
    const std::string& f = fields_[i];
    double value = 0.0;
    const auto [end, ec] = std::from_chars(f.data(), f.data() + f.size(), value);
    if (f.empty() || ec != std::errc() || end != f.data() + f.size() || !std::isfinite(value))
      fail(std::string(name) + " '" + f + "' is not a number");
    return value;
  }

  double seconds(std::size_t i) const {
    const double s = number(i, "AT_S");
    if (s < 0.0) fail("AT_S must be >= 0 (seconds after the start, or after SIGUSR1 with --faults-on-sigusr1)");
    return s;
  }

 private:
  const char* option_;
  const std::string& text_;
  std::vector<std::string> fields_;
};

}  // namespace

EncoderJump parseEncoderJump(const std::string& text) {
  const FieldReader r("--encoder-jump", text, "J:AT_S:RAD, e.g. 3:2.5:0.05", 3);
  EncoderJump j{r.joint(0), r.seconds(1), r.number(2, "RAD")};
  if (j.offset_rad == 0.0) r.fail("RAD must not be 0 (no jump)");
  return j;
}

EncoderFreeze parseEncoderFreeze(const std::string& text) {
  const FieldReader r("--encoder-freeze", text, "J:AT_S, e.g. 3:2.5", 2);
  return {r.joint(0), r.seconds(1)};
}

}  // namespace cosmik::simarm
