#pragma once
// `--listen ADDR:PORT`: the one address the viewer binds to (127.0.0.1:8765 unless told). An IPv4
// address, not a name, so what is exposed is exactly what the operator typed.
#include <cstdint>
#include <string>

namespace cosmik::viz {

struct ListenAddress {
  std::string address = "127.0.0.1";  ///< dotted IPv4
  std::uint16_t port = 8765;          ///< 0: any free port (tests)
  [[nodiscard]] std::string text() const { return address + ":" + std::to_string(port); }
};

/// Parses "A.B.C.D:PORT". Throws std::invalid_argument naming the flag and what is wrong, e.g.
/// "--listen: 'localhost:80': the address must be an IPv4 address like 127.0.0.1".
[[nodiscard]] ListenAddress parseListenAddress(const std::string& text);

}  // namespace cosmik::viz
