/// @file scratch_dir.hpp
/// @brief A test's own folder under the temporary directory, removed with its contents when the test ends.
#pragma once

#include <unistd.h>

#include <filesystem>
#include <string>
#include <system_error>

namespace gransph::test_support {

/// A fresh folder `<tmp>/<name>_<pid>`, removed with everything in it when the object goes (also after a failed
/// assertion returns early). Declare it before anything that still writes into it as it is destroyed.
struct ScratchDir {
  std::filesystem::path path;
  explicit ScratchDir(const std::string& name)
      : path(std::filesystem::temp_directory_path() / (name + "_" + std::to_string(::getpid()))) {
    std::filesystem::remove_all(path);
    std::filesystem::create_directories(path);
  }
  ~ScratchDir() {
    std::error_code ec;
    std::filesystem::remove_all(path, ec);
  }
  ScratchDir(const ScratchDir&) = delete;
  ScratchDir& operator=(const ScratchDir&) = delete;
};

}  // namespace gransph::test_support
