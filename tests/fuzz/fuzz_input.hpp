#pragma once
// Shared by the fuzz harnesses: the readers take file paths, so each input is written to a
// file of this process (named with the extension the reader dispatches on) and read back.
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <string>

namespace scm::fuzz {

inline std::string writeInput(const std::uint8_t* data, std::size_t size, const std::string& extension) {
  const std::string path =
      (std::filesystem::temp_directory_path() / ("scm-fuzz-" + std::to_string(::getpid()) + extension)).string();
  if (std::FILE* f = std::fopen(path.c_str(), "wb")) {
    if (size) std::fwrite(data, 1, size, f);
    std::fclose(f);
  }
  return path;
}

}  // namespace scm::fuzz
