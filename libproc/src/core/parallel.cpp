#include "proc/core/parallel.hpp"

#include <tbb/info.h>
#include <tbb/task_arena.h>

namespace proc {

int hardwareThreads() { return tbb::info::default_concurrency(); }

void withThreads(int threads, const std::function<void()>& fn) {
  tbb::task_arena arena(threads > 0 ? threads : hardwareThreads());
  arena.execute(fn);
}

}  // namespace proc
