// Progress reporting for long work. A generator creates a Progress for each
// stage with the number of work units it will do and calls advance() from any
// thread; the sink (supplied by the caller, e.g. the CLI's terminal bar) sees
// at most ~1000 updates per stage. With a null sink everything is a no-op.
#pragma once

#include <atomic>
#include <cstdint>
#include <mutex>
#include <string>
#include <string_view>

namespace proc {

class ProgressSink {
 public:
  virtual ~ProgressSink() = default;
  /// fraction in [0, 1]; called from whichever thread crossed a step.
  virtual void update(std::string_view stage, double fraction) = 0;
  /// The stage ended (also called when it is abandoned by an exception).
  virtual void finish(std::string_view stage) = 0;
};

class Progress {
 public:
  Progress(ProgressSink* sink, std::string stage, std::int64_t total);
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;
  ~Progress();

  /// Thread-safe; cheap when no step boundary is crossed.
  void advance(std::int64_t units = 1);

 private:
  ProgressSink* sink_;
  std::string stage_;
  std::int64_t total_;
  std::atomic<std::int64_t> done_{0};
  std::atomic<std::int64_t> reported_{0};  // in thousandths
  std::mutex mutex_;
};

}  // namespace proc
