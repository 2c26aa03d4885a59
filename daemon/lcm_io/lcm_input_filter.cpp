#include "daemon/lcm_io/lcm_input_filter.hpp"

#include <arpa/inet.h>
#include <dirent.h>
#include <linux/if_packet.h>
#include <net/if.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <stdexcept>

namespace cosmik::daemon {
namespace {

// LCM 1.3.1's datagram headers (lcm/udpm_util.h): a whole message starts with "LC02", a
// fragment of a larger one with "LC03".
constexpr std::uint32_t kLcmMagicShort = 0x4c433032;
constexpr std::uint32_t kLcmMagicLong = 0x4c433033;
constexpr std::uint32_t kUdpHeaderBytes = 8;  ///< a UDP socket's filter sees the datagram from its UDP header
constexpr std::uint32_t kKeep = 0xffffffff, kDrop = 0;
constexpr std::size_t kMaxOrigins = 64;       ///< keeps every jump of the program within its 8 bits

sock_filter stmt(std::uint16_t code, std::uint32_t k) { return BPF_STMT(code, k); }
sock_filter jumpIfEqual(std::uint32_t k, std::uint8_t if_true, std::uint8_t if_false) {
  return BPF_JUMP(BPF_JMP | BPF_JEQ | BPF_K, k, if_true, if_false);
}

int loopbackIndex() {
  const unsigned index = if_nametoindex("lo");
  if (index == 0) throw std::runtime_error("LCM input filter: no loopback interface");
  return static_cast<int>(index);
}

std::string describeOrigin(const sockaddr_in& from, int ifindex) {
  char address[INET_ADDRSTRLEN] = "?";
  inet_ntop(AF_INET, &from.sin_addr, address, sizeof address);
  char name[IF_NAMESIZE] = "";
  const bool named = ifindex > 0 && if_indextoname(static_cast<unsigned>(ifindex), name) != nullptr;
  return std::string(address) + ":" + std::to_string(ntohs(from.sin_port)) + " on " +
         (named ? name : "interface " + std::to_string(ifindex));
}

/// The first four bytes, big-endian: LCM's magic (0 when there are fewer).
std::uint32_t magicOf(const std::uint8_t* d, std::size_t n) {
  return n < 4 ? 0 : (std::uint32_t{d[0]} << 24) | (std::uint32_t{d[1]} << 16) | (std::uint32_t{d[2]} << 8) | d[3];
}

/// The channel an LCM datagram names: after the 8-byte short header, or the 20-byte header of
/// a message's first fragment. "" when there is none or it is not terminated.
std::string channelOf(const std::uint8_t* d, std::size_t n) {
  if (n < 8) return "";
  const std::uint32_t magic = magicOf(d, n);
  std::size_t at = 0;
  if (magic == kLcmMagicShort) at = 8;
  else if (magic == kLcmMagicLong && n >= 20 && d[16] == 0 && d[17] == 0) at = 20;  // fragment_no 0
  else return "";
  const void* end = std::memchr(d + at, 0, std::min<std::size_t>(n - at, 64));
  if (end == nullptr) return "";
  return std::string(reinterpret_cast<const char*>(d + at), static_cast<const std::uint8_t*>(end) - (d + at));
}

}  // namespace

LcmEndpoint parseLcmUrl(const std::string& url) {
  const std::string scheme = "udpm://";
  if (url.rfind(scheme, 0) != 0) throw std::invalid_argument("lcm.url: '" + url + "': cosmikd speaks udpm:// (UDP multicast) only");
  const std::size_t colon = url.find(':', scheme.size());
  const std::size_t end = url.find('?', scheme.size());
  if (colon == std::string::npos || (end != std::string::npos && colon > end))
    throw std::invalid_argument("lcm.url: '" + url + "': expected udpm://GROUP:PORT");
  const std::string group = url.substr(scheme.size(), colon - scheme.size());
  const std::string port = url.substr(colon + 1, end == std::string::npos ? std::string::npos : end - colon - 1);
  in_addr a{};
  if (inet_pton(AF_INET, group.c_str(), &a) != 1 || !IN_MULTICAST(ntohl(a.s_addr)))
    throw std::invalid_argument("lcm.url: '" + group + "' is not an IPv4 multicast group");
  if (port.empty() || port.size() > 5 || port.find_first_not_of("0123456789") != std::string::npos || std::stoi(port) < 1 ||
      std::stoi(port) > 65535)
    throw std::invalid_argument("lcm.url: '" + port + "' is not a port");
  return {ntohl(a.s_addr), static_cast<std::uint16_t>(std::stoi(port))};
}

LcmOrigins resolveOrigins(const LcmConfig& config) {
  LcmOrigins o;
  if (config.accept_interfaces.size() + config.accept_peers.size() > kMaxOrigins)
    throw std::invalid_argument("lcm.accept_from: at most " + std::to_string(kMaxOrigins) + " interfaces and peers in all");
  for (const std::string& name : config.accept_interfaces) {
    const unsigned index = if_nametoindex(name.c_str());
    if (index == 0) throw std::invalid_argument("lcm.accept_from.interfaces: '" + name + "': no such interface");
    o.interface_indexes.push_back(static_cast<int>(index));
  }
  o.peers = config.accept_peers;
  return o;
}

std::vector<sock_filter> lcmInputProgram(const LcmOrigins& origins, bool keep_accepted) {
  const std::uint32_t accepted = keep_accepted ? kKeep : kDrop, refused = keep_accepted ? kDrop : kKeep;
  std::vector<sock_filter> p;
  // Each origin test jumps to `from_here` (patched below) on a match.
  std::vector<std::size_t> to_from_here;
  p.push_back(stmt(BPF_LD | BPF_W | BPF_ABS, SKF_AD_OFF + SKF_AD_PKTTYPE));
  to_from_here.push_back(p.size());
  p.push_back(jumpIfEqual(PACKET_LOOPBACK, 0, 0));
  p.push_back(stmt(BPF_LD | BPF_W | BPF_ABS, SKF_AD_OFF + SKF_AD_IFINDEX));
  std::vector<int> interfaces{loopbackIndex()};
  interfaces.insert(interfaces.end(), origins.interface_indexes.begin(), origins.interface_indexes.end());
  for (const int index : interfaces) {
    to_from_here.push_back(p.size());
    p.push_back(jumpIfEqual(static_cast<std::uint32_t>(index), 0, 0));
  }
  for (const Ipv4Network& peer : origins.peers) {
    p.push_back(stmt(BPF_LD | BPF_W | BPF_ABS, static_cast<std::uint32_t>(SKF_NET_OFF) + 12));  // IPv4 source address
    p.push_back(stmt(BPF_ALU | BPF_AND | BPF_K, peer.mask));
    to_from_here.push_back(p.size());
    p.push_back(jumpIfEqual(peer.address, 0, 0));
  }
  p.push_back(stmt(BPF_RET | BPF_K, refused));
  const std::size_t from_here = p.size();
  for (const std::size_t at : to_from_here) p[at].jt = static_cast<std::uint8_t>(from_here - at - 1);
  // A load past the end would end the program with 0 (drop) for the monitor too: check first.
  p.push_back(stmt(BPF_LD | BPF_W | BPF_LEN, 0));
  p.push_back(BPF_JUMP(BPF_JMP | BPF_JGE | BPF_K, kUdpHeaderBytes + 4, 1, 0));
  p.push_back(stmt(BPF_RET | BPF_K, refused));
  p.push_back(stmt(BPF_LD | BPF_W | BPF_ABS, kUdpHeaderBytes));  // the LCM magic
  p.push_back(jumpIfEqual(kLcmMagicShort, 0, 1));
  p.push_back(stmt(BPF_RET | BPF_K, accepted));
  p.push_back(stmt(BPF_RET | BPF_K, refused));
  return p;
}

namespace {

void attach(int fd, const std::vector<sock_filter>& program, const char* what) {
  sock_fprog prog{static_cast<unsigned short>(program.size()), const_cast<sock_filter*>(program.data())};
  if (setsockopt(fd, SOL_SOCKET, SO_ATTACH_FILTER, &prog, sizeof prog) != 0)
    throw std::runtime_error(std::string("LCM input filter: cannot attach to ") + what + ": " + std::strerror(errno));
  // Nothing may be taken that the kernel has not checked.
  if (int lock = 1; setsockopt(fd, SOL_SOCKET, SO_LOCK_FILTER, &lock, sizeof lock) != 0)
    throw std::runtime_error(std::string("LCM input filter: cannot lock on ") + what + ": " + std::strerror(errno));
}

}  // namespace

void confineLcmReceiveSocket(const LcmEndpoint& endpoint, const LcmOrigins& origins) {
  std::vector<int> found;
  DIR* dir = opendir("/proc/self/fd");
  if (dir == nullptr) throw std::runtime_error(std::string("LCM input filter: /proc/self/fd: ") + std::strerror(errno));
  while (const dirent* e = readdir(dir)) {
    const int fd = std::atoi(e->d_name);
    if (e->d_name[0] == '.' || fd == dirfd(dir)) continue;
    int domain = 0, type = 0;
    socklen_t len = sizeof domain;
    if (getsockopt(fd, SOL_SOCKET, SO_DOMAIN, &domain, &len) != 0 || domain != AF_INET) continue;
    len = sizeof type;
    if (getsockopt(fd, SOL_SOCKET, SO_TYPE, &type, &len) != 0 || type != SOCK_DGRAM) continue;
    sockaddr_in bound{};
    len = sizeof bound;
    if (getsockname(fd, reinterpret_cast<sockaddr*>(&bound), &len) != 0) continue;
    if (ntohs(bound.sin_port) == endpoint.port && bound.sin_addr.s_addr == htonl(INADDR_ANY)) found.push_back(fd);
  }
  closedir(dir);
  if (found.size() != 1)
    throw std::runtime_error("LCM input filter: expected one UDP socket of LCM bound to port " + std::to_string(endpoint.port) +
                             ", found " + std::to_string(found.size()));
  attach(found[0], lcmInputProgram(origins, true), "LCM's receive socket");
  // What queued before the filter was not checked: read it away (LCM's own receive thread may
  // take some of it too; the bridge drops every message handled before it is armed).
  std::uint8_t sink[64];
  while (recv(found[0], sink, sizeof sink, MSG_DONTWAIT) >= 0) {
  }
}

ForeignDatagrams::ForeignDatagrams(const LcmEndpoint& endpoint, const LcmOrigins& origins) : buf_(65536) {
  fd_ = socket(AF_INET, SOCK_DGRAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
  if (fd_ < 0) throw std::runtime_error(std::string("LCM monitor socket: ") + std::strerror(errno));
  const auto fail = [this](const char* what) {
    const std::string e = std::string("LCM monitor socket: ") + what + ": " + std::strerror(errno);
    close(fd_);
    throw std::runtime_error(e);
  };
  int on = 1;
  if (setsockopt(fd_, SOL_SOCKET, SO_REUSEADDR, &on, sizeof on) != 0) fail("SO_REUSEADDR");
  if (setsockopt(fd_, IPPROTO_IP, IP_PKTINFO, &on, sizeof on) != 0) fail("IP_PKTINFO");
  // Filter before bind: nothing unchecked can queue.
  try {
    attach(fd_, lcmInputProgram(origins, false), "the monitor socket");
  } catch (...) {
    close(fd_);
    throw;
  }
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_addr.s_addr = htonl(INADDR_ANY);
  addr.sin_port = htons(endpoint.port);
  if (bind(fd_, reinterpret_cast<sockaddr*>(&addr), sizeof addr) != 0) fail("bind");
  ip_mreq mreq{};
  mreq.imr_multiaddr.s_addr = htonl(endpoint.group);
  mreq.imr_interface.s_addr = htonl(INADDR_ANY);
  if (setsockopt(fd_, IPPROTO_IP, IP_ADD_MEMBERSHIP, &mreq, sizeof mreq) != 0) fail("IP_ADD_MEMBERSHIP");
}

ForeignDatagrams::~ForeignDatagrams() {
  if (fd_ >= 0) close(fd_);
}

std::optional<ForeignDatagram> ForeignDatagrams::next() {
  sockaddr_in from{};
  iovec iov{buf_.data(), buf_.size()};
  alignas(cmsghdr) char control[CMSG_SPACE(sizeof(in_pktinfo))];
  msghdr msg{};
  msg.msg_name = &from;
  msg.msg_namelen = sizeof from;
  msg.msg_iov = &iov;
  msg.msg_iovlen = 1;
  msg.msg_control = control;
  msg.msg_controllen = sizeof control;
  const ssize_t n = recvmsg(fd_, &msg, MSG_DONTWAIT);
  if (n < 0) return std::nullopt;
  int ifindex = 0;
  for (cmsghdr* c = CMSG_FIRSTHDR(&msg); c != nullptr; c = CMSG_NXTHDR(&msg, c))
    if (c->cmsg_level == IPPROTO_IP && c->cmsg_type == IP_PKTINFO) {
      in_pktinfo info{};
      std::memcpy(&info, CMSG_DATA(c), sizeof info);
      ifindex = info.ipi_ifindex;
    }
  const auto size = static_cast<std::size_t>(n);
  ForeignDatagram d;
  d.from = describeOrigin(from, ifindex);
  d.channel = channelOf(buf_.data(), size);
  const std::uint32_t magic = magicOf(buf_.data(), size);
  if (magic == kLcmMagicShort) d.why = "not from this host, a named interface or a named peer (lcm.accept_from)";
  else if (magic == kLcmMagicLong) d.why = "a fragment of a large LCM message (no cosmikd input is one)";
  else d.why = "not an LCM datagram";
  return d;
}

}  // namespace cosmik::daemon
