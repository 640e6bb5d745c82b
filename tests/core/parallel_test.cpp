#include "proc/core/parallel.hpp"

#include <gtest/gtest.h>

#include <tbb/task_arena.h>

namespace proc {
namespace {

TEST(Parallel, WithThreadsRunsInAnArenaOfThatSize) {
  EXPECT_GE(hardwareThreads(), 1);
  for (int n : {1, 2, 3}) {
    int seen = 0;
    withThreads(n, [&] { seen = tbb::this_task_arena::max_concurrency(); });
    EXPECT_EQ(seen, n);
  }
  int all = 0;
  withThreads(0, [&] { all = tbb::this_task_arena::max_concurrency(); });
  EXPECT_EQ(all, hardwareThreads());
}

}  // namespace
}  // namespace proc
