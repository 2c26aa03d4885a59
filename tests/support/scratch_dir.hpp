#pragma once
// A private temporary folder, <temp>/<prefix>-XXXXXX, removed with everything in it when the
// object is destroyed. The fuzz targets whose loader reads a file path write each input there (a
// static one: removed when the process exits normally, libFuzzer's -max_total_time end being a
// normal exit; a crashed run leaves /tmp/cosmik-fuzz-* behind); the black-box tests give it to
// the black box as its directory.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>
#include <system_error>

namespace cosmik::test {

class ScratchDir {
 public:
  /// `prefix`: the folder's name before its random suffix, e.g. "cosmik-fuzz".
  explicit ScratchDir(const std::string& prefix) {
    std::string templ = (std::filesystem::temp_directory_path() / (prefix + "-XXXXXX")).string();
    if (::mkdtemp(templ.data()) == nullptr) throw std::runtime_error("mkdtemp(" + templ + ") failed");
    path_ = templ;
  }
  ~ScratchDir() {
    std::error_code ignored;
    std::filesystem::remove_all(path_, ignored);
  }
  ScratchDir(const ScratchDir&) = delete;
  ScratchDir& operator=(const ScratchDir&) = delete;

  [[nodiscard]] const std::filesystem::path& path() const { return path_; }

  /// Writes `size` bytes to `name` in the folder (replacing it) and returns the file's path.
  std::string write(const std::string& name, const std::uint8_t* data, std::size_t size) const {
    const std::filesystem::path file = path_ / name;
    std::ofstream out(file, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
    if (!out) throw std::runtime_error("cannot write " + file.string());
    return file.string();
  }

 private:
  std::filesystem::path path_;
};

}  // namespace cosmik::test
