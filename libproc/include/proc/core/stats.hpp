// Stats: what a run cost and how accurate it was. Every generator and the
// renderer fill one: named stage times (seconds), counts (samples, triangles,
// rays…) and metrics (error estimates, with a unit). Entries keep insertion
// order. The CLI prints toText() and emits toJson() for --json.
#pragma once

#include <chrono>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace proc {

class Stats {
 public:
  /// Version of the JSON layout produced by toJson(); bumped on breaking change.
  static constexpr int kSchema = 1;

  struct Time {
    std::string stage;
    double seconds = 0.0;
  };
  struct Count {
    std::string name;
    std::int64_t value = 0;
  };
  struct Metric {
    std::string name;
    double value = 0.0;
    std::string unit;
  };

  /// Adds `seconds` to the stage (created on first use).
  void addTime(std::string_view stage, double seconds);
  void setCount(std::string_view name, std::int64_t value);
  void addCount(std::string_view name, std::int64_t delta);
  void setMetric(std::string_view name, double value, std::string_view unit = "");
  /// Appends every entry of `other`, names prefixed with `prefix` (e.g. "mesh.").
  void merge(const Stats& other, std::string_view prefix = "");

  const std::vector<Time>& times() const { return times_; }
  const std::vector<Count>& counts() const { return counts_; }
  const std::vector<Metric>& metrics() const { return metrics_; }
  double time(std::string_view stage) const;        ///< 0 if absent
  std::int64_t count(std::string_view name) const;  ///< 0 if absent
  double metric(std::string_view name) const;       ///< NaN if absent
  bool hasMetric(std::string_view name) const;
  double totalTime() const;

  /// Human-readable summary, one entry per line, for stderr.
  std::string toText() const;
  /// {"times": {...}, "counts": {...}, "metrics": {name: {"value":, "unit":}}}
  std::string toJson() const;

 private:
  std::vector<Time> times_;
  std::vector<Count> counts_;
  std::vector<Metric> metrics_;
};

/// Wall-clock stopwatch (steady clock).
class Timer {
 public:
  Timer() : start_(std::chrono::steady_clock::now()) {}
  double seconds() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  }
  void reset() { start_ = std::chrono::steady_clock::now(); }

 private:
  std::chrono::steady_clock::time_point start_;
};

/// Adds the time between construction and destruction (or stop()) to a stage.
class StageTimer {
 public:
  StageTimer(Stats* stats, std::string_view stage) : stats_(stats), stage_(stage) {}
  StageTimer(const StageTimer&) = delete;
  StageTimer& operator=(const StageTimer&) = delete;
  ~StageTimer() { stop(); }
  double stop();

 private:
  Stats* stats_;
  std::string stage_;
  Timer timer_;
  bool stopped_ = false;
};

}  // namespace proc
