#include "tests/hil/candump_log.hpp"

#include <charconv>
#include <cstdint>

namespace cosmik::hil {
namespace {

std::optional<LoggedFrame> fail(std::string* why, const char* reason) {
  if (why != nullptr) *why = reason;
  return std::nullopt;
}

int hexDigit(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  return -1;
}

/// Hex string into bytes; false on odd length, non-hex digits or more than `max` bytes.
bool hexBytes(std::string_view hex, std::uint8_t* out, std::size_t max, std::size_t& len) {
  if (hex.size() % 2 != 0 || hex.size() / 2 > max) return false;
  for (std::size_t i = 0; i < hex.size(); i += 2) {
    const int hi = hexDigit(hex[i]), lo = hexDigit(hex[i + 1]);
    if (hi < 0 || lo < 0) return false;
    out[i / 2] = static_cast<std::uint8_t>(hi << 4 | lo);
  }
  len = hex.size() / 2;
  return true;
}

}  // namespace

std::optional<LoggedFrame> parseCandumpLine(std::string_view line, std::string* why) {
  while (!line.empty() && (line.back() == '\n' || line.back() == '\r')) line.remove_suffix(1);
  LoggedFrame out;
  // "(seconds.micros)"
  if (line.size() < 3 || line.front() != '(') return fail(why, "field 1: no '(timestamp)'");
  const std::size_t close = line.find(')');
  if (close == std::string_view::npos) return fail(why, "field 1: no closing ')'");
  const std::string_view ts = line.substr(1, close - 1);
  if (auto [p, ec] = std::from_chars(ts.data(), ts.data() + ts.size(), out.t_s); ec != std::errc{} || p != ts.data() + ts.size())
    return fail(why, "field 1: timestamp is not a number");
  // " interface "
  std::string_view rest = line.substr(close + 1);
  if (rest.empty() || rest.front() != ' ') return fail(why, "field 2: no interface");
  rest.remove_prefix(1);
  const std::size_t space = rest.find(' ');
  if (space == 0 || space == std::string_view::npos) return fail(why, "field 2: no interface");
  out.interface = std::string(rest.substr(0, space));
  const std::string_view frame = rest.substr(space + 1);
  // "ID#DATA" or "ID##FDATA"
  const std::size_t hash = frame.find('#');
  if (hash == std::string_view::npos) return fail(why, "field 3: no '#' after the id");
  const std::string_view id_hex = frame.substr(0, hash);
  if (id_hex.size() != 3 && id_hex.size() != 8) return fail(why, "field 3: id must have 3 or 8 hex digits");
  std::uint32_t id = 0;
  if (auto [p, ec] = std::from_chars(id_hex.data(), id_hex.data() + id_hex.size(), id, 16);
      ec != std::errc{} || p != id_hex.data() + id_hex.size())
    return fail(why, "field 3: id is not hexadecimal");
  std::string_view data_hex = frame.substr(hash + 1);
  const bool fd = !data_hex.empty() && data_hex.front() == '#';
  std::uint8_t fd_flags = 0;
  if (fd) {
    if (data_hex.size() < 2 || hexDigit(data_hex[1]) < 0) return fail(why, "field 3: FD frame without a flags digit");
    fd_flags = static_cast<std::uint8_t>(hexDigit(data_hex[1]));
    data_hex.remove_prefix(2);
  } else if (!data_hex.empty() && (data_hex.front() == 'R' || data_hex.front() == 'r')) {
    return fail(why, "field 3: remote frames are not used by the motor protocols");
  }

  if (id_hex.size() == 8 && (id & CAN_ERR_FLAG) != 0) {
    if (fd) return fail(why, "field 3: error frames are classic frames");
    std::size_t len = 0;
    if (!hexBytes(data_hex, out.error.data, CAN_MAX_DLEN, len)) return fail(why, "field 3: bad error-frame data");
    out.is_error = true;
    out.error.can_id = id & (CAN_ERR_FLAG | CAN_ERR_MASK);
    out.error.len = static_cast<std::uint8_t>(len);
    return out;
  }
  can::CanFrame& f = out.frame;
  f.extended = id_hex.size() == 8;
  f.id = id;
  f.fd = fd;
  f.brs = (fd_flags & CANFD_BRS) != 0;
  f.esi = (fd_flags & CANFD_ESI) != 0;
  std::size_t len = 0;
  if (!hexBytes(data_hex, f.data.data(), fd ? can::kMaxFdLen : can::kMaxClassicLen, len))
    return fail(why, "field 3: data must be pairs of hex digits within the frame's length");
  f.len = static_cast<std::uint8_t>(len);
  if (!can::isValid(f)) return fail(why, "field 3: not a valid CAN frame (id range or FD length)");
  return out;
}

}  // namespace cosmik::hil
