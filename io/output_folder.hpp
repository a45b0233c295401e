#pragma once
// A run's output folder, written whole or not at all (docs/scenes.md, "Outputs"): the run
// writes into a fresh hidden folder beside --out, and only a run that finishes renames it into
// place, replacing the previous run's folder. A failed run leaves --out as it was.
#include <string>

namespace scm::io {

class OutputFolder {
 public:
  // Refuses (InputError on "--out") a path that is a file, or a non-empty folder that is not a
  // previous scm run's (no summary.json in it): replacing it would delete someone's files.
  explicit OutputFolder(const std::string& out);
  ~OutputFolder();  // not committed: the temporary folder is removed
  OutputFolder(const OutputFolder&) = delete;
  OutputFolder& operator=(const OutputFolder&) = delete;

  const std::string& path() const { return tmp_; }  // where the run writes
  const std::string& final() const { return out_; }
  // Moves the written folder to --out (the old one aside first, then removed).
  void commit();

 private:
  std::string out_, tmp_;
  bool committed_ = false;
};

}  // namespace scm::io
