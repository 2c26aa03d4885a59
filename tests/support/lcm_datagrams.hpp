#pragma once
// LCM 1.3.1's UDP datagrams built by hand (lcm/udpm_util.h), for tests that must send what no
// LCM publisher would: a message from another network namespace's socket, a replayed datagram,
// a malformed fragment.
#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cstdint>
#include <string>
#include <vector>

namespace cosmik::test {

inline void appendBigEndian(std::vector<std::uint8_t>& out, std::uint64_t v, int bytes) {
  for (int i = bytes - 1; i >= 0; --i) out.push_back(static_cast<std::uint8_t>(v >> (8 * i)));
}

/// A whole message: "LC02", sequence number, channel, NUL, the encoded message.
inline std::vector<std::uint8_t> shortDatagram(const std::string& channel, const std::vector<std::uint8_t>& encoded,
                                               std::uint32_t seqno = 1) {
  std::vector<std::uint8_t> d;
  appendBigEndian(d, 0x4c433032, 4);
  appendBigEndian(d, seqno, 4);
  d.insert(d.end(), channel.begin(), channel.end());
  d.push_back(0);
  d.insert(d.end(), encoded.begin(), encoded.end());
  return d;
}

/// One fragment of a large message: "LC03", sequence number, message size, this fragment's
/// offset, number and count, then (first fragment only) the channel and a NUL, then `payload`.
inline std::vector<std::uint8_t> fragmentDatagram(std::uint32_t seqno, std::uint32_t msg_size, std::uint32_t offset,
                                                  std::uint16_t fragment_no, std::uint16_t fragments,
                                                  const std::string& channel, std::size_t payload_bytes) {
  std::vector<std::uint8_t> d;
  appendBigEndian(d, 0x4c433033, 4);
  appendBigEndian(d, seqno, 4);
  appendBigEndian(d, msg_size, 4);
  appendBigEndian(d, offset, 4);
  appendBigEndian(d, fragment_no, 2);
  appendBigEndian(d, fragments, 2);
  if (fragment_no == 0) {
    d.insert(d.end(), channel.begin(), channel.end());
    d.push_back(0);
  }
  d.insert(d.end(), payload_bytes, 0xAB);
  return d;
}

/// The fragments that make LCM 1.3.1 write out of bounds: a first fragment of a 1000-byte
/// message on `channel`, then one whose offset plus size wraps in uint32 to 256, under the
/// message size, so `fragment_offset + frag_size > data_size` lets it through (lcm_udpm.c) and
/// memcpy writes 4 KiB at 4 GiB past the buffer.
inline std::vector<std::vector<std::uint8_t>> wrappingFragments(const std::string& channel) {
  return {fragmentDatagram(7, 1000, 0, 0, 2, channel, 10), fragmentDatagram(7, 1000, 0xFFFFF000u, 1, 2, channel, 0x1100)};
}

/// A UDP socket that sends multicast with `ttl` (0: this host only) out of its namespace's route.
inline int udpSender(int ttl) {
  const int fd = socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0);
  if (fd >= 0) {
    const unsigned char t = static_cast<unsigned char>(ttl);
    setsockopt(fd, IPPROTO_IP, IP_MULTICAST_TTL, &t, sizeof t);
  }
  return fd;
}

/// Sends `datagram` to group:port (host byte order). True when the kernel took it.
inline bool sendTo(int fd, std::uint32_t group, std::uint16_t port, const std::vector<std::uint8_t>& datagram) {
  sockaddr_in to{};
  to.sin_family = AF_INET;
  to.sin_addr.s_addr = htonl(group);
  to.sin_port = htons(port);
  return sendto(fd, datagram.data(), datagram.size(), 0, reinterpret_cast<const sockaddr*>(&to), sizeof to) ==
         static_cast<ssize_t>(datagram.size());
}

inline constexpr std::uint32_t kLcmGroup = 0xEFFF4C43;  ///< 239.255.76.67
inline constexpr std::uint16_t kLcmPort = 7667;

}  // namespace cosmik::test
