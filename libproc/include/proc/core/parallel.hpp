// Thread control. Every parallel loop in libproc runs on TBB; the thread count
// is set once per call tree with withThreads(), which runs `fn` inside a TBB
// arena of that many threads. Results never depend on the thread count
// (random numbers are hashed from coordinates).
#pragma once

#include <functional>

namespace proc {

/// Logical cores available to this process (affinity mask aware).
int hardwareThreads();

/// Runs fn with at most `threads` worker threads (0 = hardwareThreads()).
void withThreads(int threads, const std::function<void()>& fn);

}  // namespace proc
