#pragma once
// sd_notify(3) for Type=notify services: READY, WATCHDOG, STOPPING and a STATUS line. Without
// $NOTIFY_SOCKET (not started by systemd) every call does nothing.
#include <string>

namespace cosmik::daemon {

void notifyReady(const std::string& status);
void notifyWatchdog();
void notifyStopping(const std::string& status);
void notifyStatus(const std::string& status);
/// The watchdog interval systemd asked for (WatchdogSec), 0 when none.
[[nodiscard]] double watchdogIntervalS();

}  // namespace cosmik::daemon
