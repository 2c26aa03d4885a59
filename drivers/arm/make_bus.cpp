#include "drivers/arm/make_bus.hpp"

#include <map>
#include <mutex>
#include <stdexcept>

#include "drivers/can/loopback_bus.hpp"
#include "drivers/can/socketcan_bus.hpp"

namespace cosmik::arm {
namespace {

[[noreturn]] void badUri(const std::string& uri, const std::string& why) {
  throw std::invalid_argument("bus '" + uri + "': " + why +
                              " (expected socketcan:IFACE, loopback:NAME:INDEX/COUNT or inprocess:NAME)");
}

int parseInt(const std::string& s, const std::string& uri) {
  if (s.empty() || s.find_first_not_of("0123456789") != std::string::npos) badUri(uri, "'" + s + "' is not a number");
  return std::stoi(s);
}

}  // namespace

std::shared_ptr<can::InProcessMedium> inProcessMedium(const std::string& name) {
  static std::mutex mutex;
  static std::map<std::string, std::shared_ptr<can::InProcessMedium>> media;
  std::lock_guard lock(mutex);
  auto& m = media[name];
  if (!m) m = std::make_shared<can::InProcessMedium>();
  return m;
}

std::unique_ptr<can::CanBus> makeBus(const std::string& uri, bool fd, const can::ReceiveFilter& filter) {
  const auto colon = uri.find(':');
  if (colon == std::string::npos) badUri(uri, "no transport");
  const std::string kind = uri.substr(0, colon);
  const std::string rest = uri.substr(colon + 1);
  if (rest.empty()) badUri(uri, "empty name");
  if (kind == "socketcan") {
    can::SocketCanOptions o;
    o.interface = rest;
    o.fd = fd;
    o.filter = filter;
    return std::make_unique<can::SocketCanBus>(o);
  }
  if (kind == "inprocess") return std::make_unique<can::InProcessBus>(inProcessMedium(rest), uri, false, filter);
  if (kind == "loopback") {
    const auto c2 = rest.rfind(':');
    const auto slash = rest.rfind('/');
    if (c2 == std::string::npos || slash == std::string::npos || slash < c2)
      badUri(uri, "missing :INDEX/COUNT");
    can::LoopbackOptions o;
    o.bus_name = rest.substr(0, c2);
    o.node_index = parseInt(rest.substr(c2 + 1, slash - c2 - 1), uri);
    o.node_count = parseInt(rest.substr(slash + 1), uri);
    if (o.bus_name.empty()) badUri(uri, "empty name");
    if (o.node_count < 2 || o.node_count > can::kLoopbackMaxNodes || o.node_index >= o.node_count)
      badUri(uri, "need 0 <= INDEX < COUNT, 2 <= COUNT <= " + std::to_string(can::kLoopbackMaxNodes));
    o.filter = filter;
    return std::make_unique<can::LoopbackBus>(o);
  }
  badUri(uri, "unknown transport '" + kind + "'");
}

std::string busMedium(const std::string& uri) {
  if (uri.rfind("socketcan:", 0) == 0) return uri.substr(10);
  if (uri.rfind("loopback:", 0) == 0) return uri.substr(0, uri.rfind(':'));  // every node of the bus
  return "";
}

std::vector<can::BusMasterLock> lockBuses(const ArmDriverConfig& config) {
  std::vector<can::BusMasterLock> locks;
  for (const BusConfig& b : config.buses) {
    const std::string medium = busMedium(b.uri);
    if (medium.empty()) continue;
    try {
      locks.emplace_back(medium);
    } catch (const can::BusLockedError& e) {
      throw can::BusLockedError("bus " + b.name + ": " + e.what(), e.holderPid());
    }
  }
  return locks;
}

}  // namespace cosmik::arm
