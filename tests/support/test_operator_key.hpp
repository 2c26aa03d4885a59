#pragma once
// The operator key of the daemons that tests start, and signing with it. Fixed: nothing rides
// on a test key, and every test process and tool it starts can sign for the same daemon.
#include <filesystem>
#include <string>

#include "lcmtypes/operator_mac.hpp"

namespace cosmik::test {

[[nodiscard]] lcmtypes::OperatorKey testOperatorKey();

/// Writes the key as `dir`/operator.key (mode 0600; operator.key_file of daemon/cosmikd_sim.yaml)
/// and returns the path.
std::string writeTestOperatorKey(const std::filesystem::path& dir);

}  // namespace cosmik::test
