// Signing and checking of operator messages: the MAC covers every byte before it and the
// channel, against OpenSSL's HMAC-SHA256 computed independently here with EVP_MAC; keys are read
// strictly.
#include <gtest/gtest.h>

#include <sys/stat.h>

#include <filesystem>
#include <fstream>

#include <openssl/core_names.h>
#include <openssl/evp.h>
#include <openssl/params.h>

#include "cosmik/goal_t.hpp"
#include "lcmtypes/operator_mac.hpp"
#include "tests/lcmtypes/sample_messages.hpp"

namespace cosmik::lcmtypes {
namespace {

namespace fs = std::filesystem;
using samples::makeCommand;
using samples::makeGoal;

OperatorKey key(std::uint8_t seed) {
  OperatorKey k;
  for (std::size_t i = 0; i < k.bytes.size(); ++i) k.bytes[i] = static_cast<std::uint8_t>(seed + 3 * i);
  return k;
}

/// HMAC-SHA256 of `data` through OpenSSL 3's EVP_MAC interface (the code under test uses HMAC()).
std::vector<std::uint8_t> evpHmac(const OperatorKey& k, const std::vector<std::uint8_t>& data) {
  EVP_MAC* mac = EVP_MAC_fetch(nullptr, "HMAC", nullptr);
  EVP_MAC_CTX* ctx = EVP_MAC_CTX_new(mac);
  char digest[] = "SHA256";
  const OSSL_PARAM params[] = {OSSL_PARAM_construct_utf8_string(OSSL_MAC_PARAM_DIGEST, digest, 0), OSSL_PARAM_construct_end()};
  std::vector<std::uint8_t> out(32);
  std::size_t n = 0;
  EXPECT_EQ(EVP_MAC_init(ctx, k.bytes.data(), k.bytes.size(), params), 1);
  EXPECT_EQ(EVP_MAC_update(ctx, data.data(), data.size()), 1);
  EXPECT_EQ(EVP_MAC_final(ctx, out.data(), &n, out.size()), 1);
  EVP_MAC_CTX_free(ctx);
  EVP_MAC_free(mac);
  out.resize(n);
  return out;
}

TEST(OperatorMac, IsHmacSha256OfTheChannelANulAndTheBytesBeforeIt) {
  goal_t g = makeGoal();
  OperatorSigner signer(key(1), "cosmik-cli@robot");
  const std::vector<std::uint8_t> bytes = signer.sign(g, "COSMIK_GOAL");
  ASSERT_EQ(static_cast<int>(bytes.size()), g.getEncodedSize());
  std::vector<std::uint8_t> covered{'C', 'O', 'S', 'M', 'I', 'K', '_', 'G', 'O', 'A', 'L', 0};
  covered.insert(covered.end(), bytes.begin(), bytes.end() - 32);
  const std::vector<std::uint8_t> expected = evpHmac(key(1), covered);
  EXPECT_EQ(std::vector<std::uint8_t>(bytes.end() - 32, bytes.end()), expected);
  // The message itself holds what was sent: re-encoding gives the same bytes.
  std::vector<std::uint8_t> again(bytes.size());
  g.encode(again.data(), 0, static_cast<int>(again.size()));
  EXPECT_EQ(again, bytes);
  EXPECT_EQ(g.auth.client, "cosmik-cli@robot");
  EXPECT_TRUE(operatorMacValid(key(1), "COSMIK_GOAL", bytes.data(), bytes.size()));
}

TEST(OperatorMac, AnyChangedByteAnotherKeyOrAnotherChannelFails) {
  command_t c = makeCommand();
  OperatorSigner signer(key(2), "test");
  const std::vector<std::uint8_t> bytes = signer.sign(c, "COSMIK_COMMAND");
  EXPECT_FALSE(operatorMacValid(key(3), "COSMIK_COMMAND", bytes.data(), bytes.size()));
  EXPECT_FALSE(operatorMacValid(key(2), "COSMIK_GOAL", bytes.data(), bytes.size()));
  for (std::size_t i = 0; i < bytes.size(); ++i) {
    std::vector<std::uint8_t> flipped = bytes;
    flipped[i] ^= 0x01;
    EXPECT_FALSE(operatorMacValid(key(2), "COSMIK_COMMAND", flipped.data(), flipped.size())) << "byte " << i;
  }
  EXPECT_FALSE(operatorMacValid(key(2), "COSMIK_COMMAND", bytes.data(), 32));
}

TEST(OperatorMac, CountersRiseWithinAndAcrossSigners) {
  command_t c = makeCommand();
  OperatorSigner first(key(4), "a");
  std::int64_t last = 0;
  for (int i = 0; i < 1000; ++i) {  // faster than the microsecond clock
    static_cast<void>(first.sign(c, "COSMIK_COMMAND"));
    EXPECT_GT(c.auth.counter, last);
    last = c.auth.counter;
  }
  OperatorSigner second(key(4), "a");  // a new run of the same client
  static_cast<void>(second.sign(c, "COSMIK_COMMAND"));
  EXPECT_GT(c.auth.counter + 1000, last) << "the wall clock: a new run starts near where the last ended";
  EXPECT_GT(c.auth.counter, 1'600'000'000'000'000) << "microseconds since 1970";
}

class KeyFile : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("operator_mac_test_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string write(const std::string& text, fs::perms perms) {
    const std::string path = (dir_ / "key").string();
    std::ofstream(path, std::ios::trunc) << text;
    fs::permissions(path, perms);
    return path;
  }
  static std::string errorOf(const std::string& path, bool require_private) {
    try {
      static_cast<void>(loadOperatorKey(path, require_private));
    } catch (const std::runtime_error& e) {
      return e.what();
    }
    return "";
  }
  fs::path dir_;
};

constexpr fs::perms kOwnerGroupRead = fs::perms::owner_read | fs::perms::owner_write | fs::perms::group_read;

TEST_F(KeyFile, SixtyFourHexDigitsAreTheKey) {
  const std::string hex = "000102030405060708090a0b0c0d0e0f101112131415161718191A1B1C1D1E1F";
  const OperatorKey k = loadOperatorKey(write(hex + "\n", kOwnerGroupRead), true);
  for (std::size_t i = 0; i < 32; ++i) EXPECT_EQ(k.bytes[i], i);
  EXPECT_EQ(errorOf(write(hex, kOwnerGroupRead), true), "") << "the newline is optional";
}

TEST_F(KeyFile, BadKeysAreRefusedNamingTheFileAndWhy) {
  const std::string hex(64, 'a');
  const std::string open = write(hex, kOwnerGroupRead | fs::perms::others_read);
  EXPECT_NE(errorOf(open, true).find("operator key " + open + ": mode 0644 lets other users read or change it"), std::string::npos)
      << errorOf(open, true);
  EXPECT_EQ(errorOf(open, false), "") << "clients do not judge the file's mode";
  EXPECT_NE(errorOf(write(hex, kOwnerGroupRead | fs::perms::group_write), true).find("mode 0660"), std::string::npos);
  EXPECT_NE(errorOf(write(hex.substr(2), kOwnerGroupRead), true).find("expected 64 hexadecimal digits (32 bytes), found 62"),
            std::string::npos);
  EXPECT_NE(errorOf(write(hex.substr(1) + "g", kOwnerGroupRead), true).find("character 64 is not a hexadecimal digit"),
            std::string::npos);
  EXPECT_NE(errorOf((dir_ / "none").string(), true).find("No such file or directory"), std::string::npos);
  EXPECT_NE(errorOf(dir_.string(), true).find("not a regular file"), std::string::npos);
}

}  // namespace
}  // namespace cosmik::lcmtypes
