#include "io/output_folder.hpp"

#include <unistd.h>

#include <filesystem>

#include "engine/errors.hpp"

namespace scm::io {
namespace {

namespace fs = std::filesystem;

// A hidden sibling of `out` named for this process and a purpose.
fs::path sibling(const fs::path& out, const char* what) {
  const fs::path& base = out;
  std::string name(".");
  name += base.filename().string();
  name += '.';
  name += what;
  name += '-';
  name += std::to_string(::getpid());
  return base.parent_path() / name;
}

}  // namespace

OutputFolder::OutputFolder(const std::string& out) : out_(out) {
  std::error_code ec;
  if (out.empty()) throwInput("", "--out", "\"\"", "names no output folder");
  fs::path p = fs::path(out).lexically_normal();
  if (!p.has_filename()) p = p.parent_path();  // "dir/" is dir
  if (p.empty() || p == "." || p == ".." || p == p.root_path())
    throwInput("", "--out", out, "must name a folder of its own (not the current, parent or root folder)");
  out_ = p.string();
  if (fs::exists(p, ec)) {
    if (!fs::is_directory(p, ec)) throwInput("", "--out", out, "is a file, not a folder");
    const bool empty = fs::is_empty(p, ec);
    if (!empty && !fs::exists(p / "summary.json", ec))
      throwInput("", "--out", out,
                 "is a folder that holds files but no summary.json (not an earlier scm run's): "
                 "the run would replace it; choose a new or empty folder");
  }
  const fs::path parent = fs::absolute(p, ec).parent_path();
  fs::create_directories(parent, ec);
  if (ec || !fs::is_directory(parent, ec)) throwInput("", "--out", out, "cannot create its parent folder: " + ec.message());
  const fs::path tmp = sibling(p, "running");
  fs::remove_all(tmp, ec);  // a leftover of a killed run with this process id
  fs::create_directory(tmp, ec);
  if (ec) throwInput("", "--out", out, "cannot create the folder to write into (" + tmp.string() + "): " + ec.message());
  tmp_ = tmp.string();
}

OutputFolder::~OutputFolder() {
  if (committed_) return;
  std::error_code ec;
  fs::remove_all(tmp_, ec);
}

void OutputFolder::commit() {
  std::error_code ec;
  const fs::path p(out_);
  const fs::path old = sibling(p, "replaced");
  const bool had = fs::exists(p, ec);
  if (had) {
    fs::remove_all(old, ec);
    fs::rename(p, old, ec);
    if (ec) throwInput("", "--out", out_, "cannot move the earlier run's folder aside: " + ec.message());
  }
  fs::rename(tmp_, p, ec);
  if (ec) {
    std::error_code back;
    if (had) fs::rename(old, p, back);  // put the earlier run back
    throwInput("", "--out", out_, "cannot move the finished run into place: " + ec.message());
  }
  committed_ = true;
  if (had) fs::remove_all(old, ec);
}

}  // namespace scm::io
