#include "tests/support/test_operator_key.hpp"

#include <sys/stat.h>

#include <fstream>
#include <stdexcept>

namespace cosmik::test {
namespace {

constexpr const char* kKeyHex = "74657374206b6579206f6620636f736d696b27732074657374206461656d6f6e";

}  // namespace

lcmtypes::OperatorKey testOperatorKey() {
  lcmtypes::OperatorKey key;
  for (std::size_t i = 0; i < key.bytes.size(); ++i)
    key.bytes[i] = static_cast<std::uint8_t>(std::stoi(std::string(kKeyHex + 2 * i, 2), nullptr, 16));
  return key;
}

std::string writeTestOperatorKey(const std::filesystem::path& dir) {
  const std::string path = (dir / "operator.key").string();
  std::ofstream(path) << kKeyHex << "\n";
  if (::chmod(path.c_str(), 0600) != 0) throw std::runtime_error("chmod " + path);
  return path;
}

}  // namespace cosmik::test
