#include "apps/progress.hpp"

#include <unistd.h>

#include <cstdio>

namespace scm::app {

Progress::Progress(std::string what, bool enabled)
    : what_(std::move(what)), tty_(enabled && isatty(STDERR_FILENO) == 1) {}

void Progress::operator()(std::size_t done, std::size_t total) {
  if (!tty_ || total == 0) return;
  const int percent = int(100 * done / total);
  if (percent == lastPercent_) return;
  lastPercent_ = percent;
  constexpr int width = 40;
  const int filled = width * percent / 100;
  std::fprintf(stderr, "\r%s [%.*s%*s] %3d%% (%zu/%zu)", what_.c_str(), filled,
               "########################################", width - filled, "", percent, done, total);
  std::fflush(stderr);
}

void Progress::finish() {
  if (tty_ && lastPercent_ >= 0) std::fprintf(stderr, "\n");
}

}  // namespace scm::app
