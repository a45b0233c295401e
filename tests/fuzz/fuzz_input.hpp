#pragma once
// Shared by the fuzz harnesses: the readers take file paths, so each input is written to a
// file (named with the extension the reader dispatches on) and read back. The name is fixed,
// not per process, so the readers' messages and comparisons, and with them libFuzzer's
// mutations, are the same from run to run (one fuzzer at a time per temporary folder).
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <string>

namespace scm::fuzz {

inline std::string writeInput(const std::uint8_t* data, std::size_t size, const std::string& extension) {
  const std::string path =
      (std::filesystem::temp_directory_path() / ("scm-fuzz-input" + extension)).string();
  if (std::FILE* f = std::fopen(path.c_str(), "wb")) {
    if (size) std::fwrite(data, 1, size, f);
    std::fclose(f);
  }
  return path;
}

}  // namespace scm::fuzz
