#include "tools/viz/listen_address.hpp"

#include <arpa/inet.h>

#include <charconv>
#include <stdexcept>

namespace cosmik::viz {

ListenAddress parseListenAddress(const std::string& text) {
  const auto fail = [&](const std::string& why) {
    throw std::invalid_argument("--listen: '" + text + "': " + why);
  };
  const auto colon = text.rfind(':');
  if (colon == std::string::npos) fail("expected ADDR:PORT, e.g. 127.0.0.1:8765");
  ListenAddress out;
  out.address = text.substr(0, colon);
  in_addr parsed{};
  if (inet_pton(AF_INET, out.address.c_str(), &parsed) != 1)
    fail("the address must be an IPv4 address like 127.0.0.1");
  const std::string port = text.substr(colon + 1);
  unsigned value = 0;
  const auto [end, ec] = std::from_chars(port.data(), port.data() + port.size(), value);
  if (port.empty() || ec != std::errc() || end != port.data() + port.size() || value > 65535)
    fail("the port must be a number in 0..65535");
  out.port = static_cast<std::uint16_t>(value);
  return out;
}

}  // namespace cosmik::viz
