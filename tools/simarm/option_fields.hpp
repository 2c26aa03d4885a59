#pragma once
// Reads cosmik-simarm's colon-separated fault options ("3:2.5:0.05"): each field checked, errors
// that name the option, the text and the field.
#include <charconv>
#include <cmath>
#include <stdexcept>
#include <string>
#include <system_error>
#include <vector>

namespace cosmik::simarm {

class FieldReader {
 public:
  /// Throws std::invalid_argument("OPTION TEXT: expected FORMAT") unless `text` has `count` fields.
  FieldReader(const char* option, const std::string& text, const char* format, std::size_t count)
      : option_(option), text_(text), fields_(split(text, ':')) {
    if (fields_.size() != count) fail(std::string("expected ") + format);
  }

  [[noreturn]] void fail(const std::string& why) const {
    throw std::invalid_argument(std::string(option_) + " " + text_ + ": " + why);
  }

  [[nodiscard]] const std::string& field(std::size_t i) const { return fields_[i]; }

  /// Field `i` as a 1-based joint number, returned 0-based.
  [[nodiscard]] int joint(std::size_t i) const {
    const std::string& f = fields_[i];
    int value = 0;
    const auto [end, ec] = std::from_chars(f.data(), f.data() + f.size(), value);
    if (ec != std::errc() || end != f.data() + f.size() || value < 1)
      fail("J '" + f + "' is not a joint number (1, 2, ...)");
    return value - 1;
  }

  /// `text` as a finite number; `name` is the field's name in the error.
  [[nodiscard]] double number(const std::string& text, const char* name) const {
    double value = 0.0;
    const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
    if (text.empty() || ec != std::errc() || end != text.data() + text.size() || !std::isfinite(value))
      fail(std::string(name) + " '" + text + "' is not a number");
    return value;
  }
  [[nodiscard]] double number(std::size_t i, const char* name) const { return number(fields_[i], name); }

  /// Field `i` as a time after the faults' start. [s]
  [[nodiscard]] double seconds(std::size_t i, const char* name) const {
    const double s = number(i, name);
    if (s < 0.0)
      fail(std::string(name) + " must be >= 0 (seconds after the start, or after SIGUSR1 with --faults-on-sigusr1)");
    return s;
  }

  /// The pieces of `text` between `separator`s (one piece when there is none).
  [[nodiscard]] static std::vector<std::string> split(const std::string& text, char separator) {
    std::vector<std::string> out;
    std::size_t from = 0;
    for (;;) {
      const std::size_t at = text.find(separator, from);
      out.push_back(text.substr(from, at == std::string::npos ? std::string::npos : at - from));
      if (at == std::string::npos) return out;
      from = at + 1;
    }
  }

 private:
  const char* option_;
  const std::string& text_;
  std::vector<std::string> fields_;
};

}  // namespace cosmik::simarm
