#include "daemon/log/log.hpp"

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <mutex>
#include <string>

namespace cosmik::daemon {
namespace {

bool underJournald() {
  static const bool journald = std::getenv("JOURNAL_STREAM") != nullptr;
  return journald;
}

const char* levelName(LogLevel level) {
  switch (level) {
    case LogLevel::kError: return "error: ";
    case LogLevel::kWarning: return "warning: ";
    case LogLevel::kInfo: return "";
  }
  return "";
}

struct RateState {
  std::chrono::steady_clock::time_point last{};
  unsigned long suppressed = 0;
};

}  // namespace

void logV(LogLevel level, const char* tag, const char* format, va_list args) {
  char text[1024];
  std::vsnprintf(text, sizeof text, format, args);
  if (underJournald())
    std::fprintf(stderr, "<%d>[%s] %s\n", static_cast<int>(level), tag, text);
  else
    std::fprintf(stderr, "cosmikd: %s[%s] %s\n", levelName(level), tag, text);
}

void logMessage(LogLevel level, const char* tag, const char* format, ...) {
  va_list args;
  va_start(args, format);
  logV(level, tag, format, args);
  va_end(args);
}

void logRateLimited(LogLevel level, const char* tag, const char* format, ...) {
  static std::mutex mutex;
  static std::map<std::string, RateState> states;
  const auto now = std::chrono::steady_clock::now();
  unsigned long suppressed = 0;
  {
    const std::lock_guard<std::mutex> lock(mutex);
    RateState& s = states[tag];
    if (s.last != std::chrono::steady_clock::time_point{} && now - s.last < std::chrono::seconds(1)) {
      ++s.suppressed;
      return;
    }
    s.last = now;
    suppressed = s.suppressed;
    s.suppressed = 0;
  }
  char text[1024];
  va_list args;
  va_start(args, format);
  std::vsnprintf(text, sizeof text, format, args);
  va_end(args);
  if (suppressed > 0)
    logMessage(level, tag, "%s (%lu similar in the last second not shown)", text, suppressed);
  else
    logMessage(level, tag, "%s", text);
}

}  // namespace cosmik::daemon
