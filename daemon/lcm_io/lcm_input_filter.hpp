#pragma once
// Where cosmikd takes LCM datagrams from. LCM joins its multicast group on whatever interface
// the group routes to (on a robot PC, the LAN of the default route) and binds its socket to
// every address, so by itself it takes datagrams from anyone on that network. cosmikd attaches
// a kernel socket filter (classic BPF) to LCM's receive socket that keeps only what
//  - this host sent: multicast looped back to its own sockets, or anything that came in on
//    the loopback interface (the kernel drops packets from outside that claim a local source);
//  - came in on an interface named in lcm.accept_from.interfaces, or from an address in
//    lcm.accept_from.peers;
// and, of those, only unfragmented LCM messages: every cosmikd input fits one datagram, so the
// fragment reassembly of LCM 1.3.1 (whose bounds check wraps, lcm_udpm.c) is never reached.
// The datagrams it refuses reach a second socket instead, which only reads who sent them
// (ForeignDatagrams), so each one is counted and reported.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <linux/filter.h>

#include "daemon/config/daemon_config.hpp"

namespace cosmik::daemon {

/// The group and port of an LCM url "udpm://GROUP:PORT?...".
struct LcmEndpoint {
  std::uint32_t group = 0;  ///< host byte order
  std::uint16_t port = 0;
};
/// Throws std::invalid_argument when `url` is not a udpm:// url with an IPv4 group and a port.
[[nodiscard]] LcmEndpoint parseLcmUrl(const std::string& url);

/// The interfaces and peers besides this host (interface names resolved to indexes).
struct LcmOrigins {
  std::vector<int> interface_indexes;
  std::vector<Ipv4Network> peers;
};
/// Throws std::invalid_argument naming an interface that does not exist.
[[nodiscard]] LcmOrigins resolveOrigins(const LcmConfig& config);

/// The filter program: `keep_accepted` true keeps what cosmikd takes (LCM's socket), false keeps
/// exactly the rest (the monitor's).
[[nodiscard]] std::vector<sock_filter> lcmInputProgram(const LcmOrigins& origins, bool keep_accepted);

/// Attaches the accepting program to LCM's receive socket: the one UDP socket of this process
/// bound to the endpoint's port on every address (LCM opens it at the first subscription), and
/// empties the datagrams queued before. Throws std::runtime_error when there is not exactly one.
void confineLcmReceiveSocket(const LcmEndpoint& endpoint, const LcmOrigins& origins);

/// What a refused datagram was, for status_t and the log.
struct ForeignDatagram {
  std::string from;     ///< "192.0.2.2:41000 on veth0"
  std::string channel;  ///< "" when the datagram does not name one
  std::string why;
};

/// The second socket: bound to the same port and group, keeping exactly what LCM's socket
/// refuses. Reads without blocking; never passes anything on.
class ForeignDatagrams {
 public:
  ForeignDatagrams(const LcmEndpoint& endpoint, const LcmOrigins& origins);
  ~ForeignDatagrams();
  ForeignDatagrams(const ForeignDatagrams&) = delete;
  ForeignDatagrams& operator=(const ForeignDatagrams&) = delete;

  /// The next refused datagram, if one is queued.
  [[nodiscard]] std::optional<ForeignDatagram> next();

 private:
  int fd_ = -1;
  std::vector<std::uint8_t> buf_;
};

}  // namespace cosmik::daemon
