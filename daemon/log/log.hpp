#pragma once
// The daemon's log lines on stderr, which journald collects under systemd. Under journald each
// line carries its syslog priority ("<4>" = warning, sd-daemon(3)); on a terminal it reads
// "cosmikd: warning: [tag] text". Never called from the torque thread (it reports through
// telemetry); callable from any other thread.
#include <cstdarg>

namespace cosmik::daemon {

enum class LogLevel { kError = 3, kWarning = 4, kInfo = 6 };

void logMessage(LogLevel level, const char* tag, const char* format, ...) __attribute__((format(printf, 3, 4)));
#define COSMIK_LOG_FORWARD(level)                        \
  va_list args;                                          \
  va_start(args, format);                                \
  logV(level, tag, format, args);                        \
  va_end(args)

void logV(LogLevel level, const char* tag, const char* format, va_list args);

inline void __attribute__((format(printf, 2, 3))) logInfo(const char* tag, const char* format, ...) {
  COSMIK_LOG_FORWARD(LogLevel::kInfo);
}
inline void __attribute__((format(printf, 2, 3))) logWarning(const char* tag, const char* format, ...) {
  COSMIK_LOG_FORWARD(LogLevel::kWarning);
}
inline void __attribute__((format(printf, 2, 3))) logError(const char* tag, const char* format, ...) {
  COSMIK_LOG_FORWARD(LogLevel::kError);
}
#undef COSMIK_LOG_FORWARD

/// At most one line per second per `tag`; the next line says how many were suppressed. For
/// messages an input flood could repeat thousands of times a second.
void logRateLimited(LogLevel level, const char* tag, const char* format, ...) __attribute__((format(printf, 3, 4)));

}  // namespace cosmik::daemon
