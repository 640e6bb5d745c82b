#include <gtest/gtest.h>

#include <cmath>

#include <nlohmann/json.hpp>

#include "proc/core/stats.hpp"

namespace proc {
namespace {

TEST(Stats, AccumulatesAndSerialises) {
  Stats s;
  s.addTime("terrain", 0.5);
  s.addTime("terrain", 0.25);
  s.addCount("samples", 10);
  s.addCount("samples", 5);
  s.setMetric("rms", 0.125, "m");
  s.setMetric("nan", std::nan(""));
  EXPECT_DOUBLE_EQ(s.time("terrain"), 0.75);
  EXPECT_EQ(s.count("samples"), 15);
  const auto j = nlohmann::json::parse(s.toJson());
  EXPECT_DOUBLE_EQ(j["times"]["terrain"].get<double>(), 0.75);
  EXPECT_EQ(j["counts"]["samples"].get<int>(), 15);
  EXPECT_EQ(j["metrics"]["rms"]["unit"], "m");
  EXPECT_TRUE(j["metrics"]["nan"]["value"].is_null());
  Stats t;
  t.merge(s, "mesh.");
  EXPECT_EQ(t.count("mesh.samples"), 15);
}

}  // namespace
}  // namespace proc
