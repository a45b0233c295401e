#pragma once
// Whether a pass should run serially: one thread available (the task arena or a
// tbb::global_control limit). Kernels that split only above a size ask this too, so a
// 1-thread run takes no task overhead.
#include <tbb/global_control.h>
#include <tbb/task_arena.h>

namespace scm::kernels {

inline bool serialOnly() {
  return tbb::this_task_arena::max_concurrency() < 2 ||
         tbb::global_control::active_value(tbb::global_control::max_allowed_parallelism) < 2;
}

}  // namespace scm::kernels
