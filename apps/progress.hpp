#pragma once
// A progress bar on a terminal, nothing when stderr is a file or a pipe.
#include <cstddef>
#include <string>

namespace scm::app {

class Progress {
 public:
  explicit Progress(std::string what, bool enabled = true);  // enabled: shown when stderr is a terminal
  void operator()(std::size_t done, std::size_t total);
  void finish();

 private:
  std::string what_;
  bool tty_;
  int lastPercent_ = -1;
};

}  // namespace scm::app
