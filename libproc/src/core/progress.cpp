#include "proc/core/progress.hpp"

#include <algorithm>

namespace proc {

Progress::Progress(ProgressSink* sink, std::string stage, std::int64_t total)
    : sink_(sink), stage_(std::move(stage)), total_(std::max<std::int64_t>(total, 1)) {
  if (sink_) sink_->update(stage_, 0.0);
}

Progress::~Progress() {
  if (sink_) sink_->finish(stage_);
}

void Progress::advance(std::int64_t units) {
  if (!sink_) return;
  const std::int64_t done = done_.fetch_add(units, std::memory_order_relaxed) + units;
  const std::int64_t permille = std::min<std::int64_t>(done * 1000 / total_, 1000);
  std::int64_t seen = reported_.load(std::memory_order_relaxed);
  if (permille <= seen) return;
  if (!reported_.compare_exchange_strong(seen, permille)) return;
  // A busy sink skips intermediate steps, never the last. Under the lock the
  // furthest step reached so far is sent, which only grows: a thread that
  // lost the race with a later step cannot report an earlier one after it.
  std::unique_lock lock(mutex_, std::defer_lock);
  if (permille == 1000)
    lock.lock();
  else if (!lock.try_lock())
    return;
  sink_->update(stage_, static_cast<double>(reported_.load()) / 1000.0);
}

}  // namespace proc
