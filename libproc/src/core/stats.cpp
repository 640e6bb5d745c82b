#include "proc/core/stats.hpp"

#include <cmath>
#include <limits>

#include <nlohmann/json.hpp>

#include "proc/core/format.hpp"

namespace proc {

namespace {
template <class V>
auto* findEntry(V& entries, std::string_view name, auto member) {
  for (auto& e : entries)
    if (e.*member == name) return &e;
  return static_cast<decltype(&entries[0])>(nullptr);
}
}  // namespace

void Stats::addTime(std::string_view stage, double seconds) {
  if (auto* t = findEntry(times_, stage, &Time::stage))
    t->seconds += seconds;
  else
    times_.push_back({std::string(stage), seconds});
}

void Stats::setCount(std::string_view name, std::int64_t value) {
  if (auto* c = findEntry(counts_, name, &Count::name))
    c->value = value;
  else
    counts_.push_back({std::string(name), value});
}

void Stats::addCount(std::string_view name, std::int64_t delta) {
  if (auto* c = findEntry(counts_, name, &Count::name))
    c->value += delta;
  else
    counts_.push_back({std::string(name), delta});
}

void Stats::setMetric(std::string_view name, double value, std::string_view unit) {
  if (auto* m = findEntry(metrics_, name, &Metric::name)) {
    m->value = value;
    m->unit = unit;
  } else {
    metrics_.push_back({std::string(name), value, std::string(unit)});
  }
}

void Stats::merge(const Stats& other, std::string_view prefix) {
  const std::string p(prefix);
  for (const auto& t : other.times_) addTime(p + t.stage, t.seconds);
  for (const auto& c : other.counts_) addCount(p + c.name, c.value);
  for (const auto& m : other.metrics_) setMetric(p + m.name, m.value, m.unit);
}

double Stats::time(std::string_view stage) const {
  for (const auto& t : times_)
    if (t.stage == stage) return t.seconds;
  return 0.0;
}

std::int64_t Stats::count(std::string_view name) const {
  for (const auto& c : counts_)
    if (c.name == name) return c.value;
  return 0;
}

double Stats::metric(std::string_view name) const {
  for (const auto& m : metrics_)
    if (m.name == name) return m.value;
  return std::numeric_limits<double>::quiet_NaN();
}

bool Stats::hasMetric(std::string_view name) const {
  for (const auto& m : metrics_)
    if (m.name == name) return true;
  return false;
}

double Stats::totalTime() const {
  double total = 0.0;
  for (const auto& t : times_) total += t.seconds;
  return total;
}

std::string Stats::toText() const {
  std::string out;
  for (const auto& t : times_) out += cat("  time   ", t.stage, ": ", formatSeconds(t.seconds), "\n");
  for (const auto& c : counts_) out += cat("  count  ", c.name, ": ", c.value, "\n");
  for (const auto& m : metrics_)
    out += cat("  metric ", m.name, ": ", shortest(m.value), m.unit.empty() ? "" : " ", m.unit, "\n");
  return out;
}

std::string Stats::toJson() const {
  nlohmann::ordered_json j;
  j["times"] = nlohmann::ordered_json::object();
  j["counts"] = nlohmann::ordered_json::object();
  j["metrics"] = nlohmann::ordered_json::object();
  for (const auto& t : times_) j["times"][t.stage] = t.seconds;
  for (const auto& c : counts_) j["counts"][c.name] = c.value;
  for (const auto& m : metrics_) {
    // JSON has no NaN or infinity: such a metric is written as null.
    nlohmann::ordered_json v =
        std::isfinite(m.value) ? nlohmann::ordered_json(m.value) : nlohmann::ordered_json(nullptr);
    j["metrics"][m.name] = {{"value", v}, {"unit", m.unit}};
  }
  return j.dump();
}

double StageTimer::stop() {
  if (stopped_) return 0.0;
  stopped_ = true;
  const double s = timer_.seconds();
  if (stats_) stats_->addTime(stage_, s);
  return s;
}

}  // namespace proc
