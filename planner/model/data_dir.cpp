#include "planner/model/data_dir.hpp"

#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <system_error>

#include "planner/model/model_error.hpp"

#ifndef COSMIK_SOURCE_DATA_DIR
#error "COSMIK_SOURCE_DATA_DIR must be defined by the build (repository root)"
#endif

namespace cosmik::model {
namespace fs = std::filesystem;

std::string dataDir() {
  if (const char* env = std::getenv("COSMIK_DATA_DIR"); env != nullptr && env[0] != '\0') {
    if (!fs::is_directory(env)) throw ModelError(std::string("COSMIK_DATA_DIR=") + env + ": not a directory");
    return env;
  }
  // An installed binary: <prefix>/bin/NAME with its data in <prefix>/share/cosmik.
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    const fs::path installed = exe.parent_path().parent_path() / "share" / "cosmik";
    if (fs::is_directory(installed / "planner" / "robots", ec)) return installed.string();
  }
  return COSMIK_SOURCE_DATA_DIR;
}

std::string dataPath(const std::string& relative) { return (fs::path(dataDir()) / relative).string(); }

}  // namespace cosmik::model
