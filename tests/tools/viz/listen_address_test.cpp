#include "tools/viz/listen_address.hpp"

#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

namespace cosmik::viz {
namespace {

std::string errorOf(const std::string& text) {
  try {
    static_cast<void>(parseListenAddress(text));
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(ListenAddress, ParsesAnIpv4AddressAndPort) {
  const ListenAddress a = parseListenAddress("0.0.0.0:9000");
  EXPECT_EQ(a.address, "0.0.0.0");
  EXPECT_EQ(a.port, 9000);
  EXPECT_EQ(parseListenAddress("127.0.0.1:0").port, 0);
  EXPECT_EQ(ListenAddress{}.text(), "127.0.0.1:8765");  // localhost unless told
}

TEST(ListenAddress, BadInputNamesTheFlagAndTheReason) {
  EXPECT_EQ(errorOf("8765"), "--listen: '8765': expected ADDR:PORT, e.g. 127.0.0.1:8765");
  EXPECT_EQ(errorOf("localhost:8765"), "--listen: 'localhost:8765': the address must be an IPv4 address like 127.0.0.1");
  EXPECT_EQ(errorOf("127.0.0.1:http"), "--listen: '127.0.0.1:http': the port must be a number in 0..65535");
  EXPECT_EQ(errorOf("127.0.0.1:70000"), "--listen: '127.0.0.1:70000': the port must be a number in 0..65535");
  EXPECT_EQ(errorOf("127.0.0.1:"), "--listen: '127.0.0.1:': the port must be a number in 0..65535");
}

}  // namespace
}  // namespace cosmik::viz
