#include "lcmtypes/operator_mac.hpp"

#include <sys/stat.h>
#include <time.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include <openssl/crypto.h>
#include <openssl/evp.h>
#include <openssl/hmac.h>

#include "cosmik/operator_auth_t.hpp"

namespace cosmik::lcmtypes {
namespace {

int hexValue(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

[[noreturn]] void fail(const std::string& path, const std::string& why) {
  throw std::runtime_error("operator key " + path + ": " + why);
}

}  // namespace

OperatorKey loadOperatorKey(const std::string& path, bool require_private) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) fail(path, std::strerror(errno));
  if (!S_ISREG(st.st_mode)) fail(path, "not a regular file");
  if (require_private && (st.st_mode & (S_IROTH | S_IWOTH | S_IWGRP)) != 0) {
    char mode[8];
    std::snprintf(mode, sizeof mode, "%04o", static_cast<unsigned>(st.st_mode & 07777));
    fail(path, std::string("mode ") + mode + " lets other users read or change it (chmod 0640, owner root, group cosmik)");
  }
  std::ifstream in(path);
  if (!in) fail(path, "cannot be read (is this user in the key's group?)");
  std::stringstream text;
  text << in.rdbuf();
  std::string s = text.str();
  if (!s.empty() && s.back() == '\n') s.pop_back();
  OperatorKey key;
  if (s.size() != 2 * key.bytes.size())
    fail(path, "expected 64 hexadecimal digits (32 bytes), found " + std::to_string(s.size()) + " characters");
  for (std::size_t i = 0; i < key.bytes.size(); ++i) {
    const int hi = hexValue(s[2 * i]), lo = hexValue(s[2 * i + 1]);
    if (hi < 0 || lo < 0) fail(path, "character " + std::to_string(hi < 0 ? 2 * i + 1 : 2 * i + 2) + " is not a hexadecimal digit");
    key.bytes[i] = static_cast<std::uint8_t>(hi * 16 + lo);
  }
  return key;
}

std::array<std::uint8_t, kOperatorMacBytes> operatorMac(const OperatorKey& key, std::string_view channel,
                                                        const std::uint8_t* encoded, std::size_t size) {
  std::array<std::uint8_t, kOperatorMacBytes> mac{};
  const std::size_t covered = size > kOperatorMacBytes ? size - kOperatorMacBytes : 0;
  // One buffer, one call: HMAC() is OpenSSL 3's one-shot API (the HMAC_CTX functions are deprecated).
  std::vector<std::uint8_t> data(channel.size() + 1 + covered);
  std::copy(channel.begin(), channel.end(), data.begin());
  data[channel.size()] = 0;
  std::copy_n(encoded, covered, data.begin() + static_cast<std::ptrdiff_t>(channel.size() + 1));
  unsigned int mac_len = 0;
  if (HMAC(EVP_sha256(), key.bytes.data(), static_cast<int>(key.bytes.size()), data.data(), data.size(), mac.data(),
           &mac_len) == nullptr ||
      mac_len != mac.size())
    throw std::runtime_error("HMAC-SHA256 failed (OpenSSL)");
  return mac;
}

bool operatorMacValid(const OperatorKey& key, std::string_view channel, const std::uint8_t* encoded, std::size_t size) {
  if (size <= kOperatorMacBytes) return false;
  const auto mac = operatorMac(key, channel, encoded, size);
  return CRYPTO_memcmp(mac.data(), encoded + size - kOperatorMacBytes, kOperatorMacBytes) == 0;
}

OperatorSigner::OperatorSigner(const OperatorKey& key, std::string client)
    : key_(key), client_(client.substr(0, static_cast<std::size_t>(operator_auth_t::MAX_STRING_LENGTH))) {}

std::int64_t OperatorSigner::nextCounter() {
  timespec ts{};
  clock_gettime(CLOCK_REALTIME, &ts);
  const std::int64_t now_us = static_cast<std::int64_t>(ts.tv_sec) * 1'000'000 + ts.tv_nsec / 1000;
  last_counter_ = std::max(now_us, last_counter_ + 1);
  return last_counter_;
}

}  // namespace cosmik::lcmtypes
