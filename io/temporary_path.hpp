#pragma once
// Where a file is written before it is renamed into place: beside it, hidden, per process, so
// a failed write never leaves a half-written file under the final name.
#include <unistd.h>

#include <filesystem>
#include <string>

namespace scm::io {

inline std::filesystem::path temporarySibling(const std::filesystem::path& final) {
  std::string name(".");  // built by appends: GCC 12 warns falsely (-Wrestrict) on "." + string
  name += final.filename().string();
  name += '.';
  name += std::to_string(::getpid());
  name += ".tmp";
  return final.parent_path() / name;
}

}  // namespace scm::io
