#pragma once
// SIGTERM and SIGINT ask a command-line tool to stop: its loops poll stopRequested() and end
// cleanly (a handler may only set a lock-free flag).
#include <atomic>
#include <csignal>

namespace cosmik::tools {

namespace detail {
inline std::atomic<bool> g_stop_requested{false};
extern "C" inline void onStopSignal(int) { g_stop_requested.store(true); }
}  // namespace detail

inline void installStopSignalHandlers() {
  struct sigaction sa {};
  sa.sa_handler = detail::onStopSignal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGTERM, &sa, nullptr);
  sigaction(SIGINT, &sa, nullptr);
}

[[nodiscard]] inline bool stopRequested() { return detail::g_stop_requested.load(); }
/// The flag itself, for code that polls it without knowing where it comes from.
[[nodiscard]] inline const std::atomic<bool>& stopFlag() { return detail::g_stop_requested; }

}  // namespace cosmik::tools
