// A temporary folder of the fuzz process's own (under $TMPDIR or /tmp), removed at exit, for
// targets whose parser reads files: several fuzz processes can run side by side.
#pragma once

#include <stdlib.h>

#include <cstdlib>
#include <filesystem>
#include <string>
#include <system_error>

namespace mocap::fuzz {

class ScratchDir {
 public:
  explicit ScratchDir(const char* prefix) {
    std::string name = std::filesystem::temp_directory_path() / (std::string(prefix) + "-XXXXXX");
    if (::mkdtemp(name.data()) == nullptr) std::abort();
    path_ = name;
  }
  ~ScratchDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  ScratchDir(const ScratchDir&) = delete;
  ScratchDir& operator=(const ScratchDir&) = delete;

  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

}  // namespace mocap::fuzz
