#include "daemon/supervisor/systemd_notify.hpp"

#include <systemd/sd-daemon.h>

#include <cstdint>

namespace cosmik::daemon {

void notifyReady(const std::string& status) { sd_notify(0, ("READY=1\nSTATUS=" + status).c_str()); }
void notifyWatchdog() { sd_notify(0, "WATCHDOG=1"); }
void notifyStopping(const std::string& status) { sd_notify(0, ("STOPPING=1\nSTATUS=" + status).c_str()); }
void notifyStatus(const std::string& status) { sd_notify(0, ("STATUS=" + status).c_str()); }

double watchdogIntervalS() {
  std::uint64_t usec = 0;
  return sd_watchdog_enabled(0, &usec) > 0 ? static_cast<double>(usec) * 1e-6 : 0.0;
}

}  // namespace cosmik::daemon
