#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include <nlohmann/json.hpp>

#include "proc/core/error.hpp"
#include "proc/core/format.hpp"
#include "proc/core/grid.hpp"
#include "proc/core/memory.hpp"
#include "proc/core/stats.hpp"

namespace proc {
namespace {

TEST(Grid, RowMajorLayoutAndWindows) {
  Grid<int> g(4, 3, 0, 2.5);
  for (std::int64_t y = 0; y < 3; ++y)
    for (std::int64_t x = 0; x < 4; ++x) g(x, y) = int(10 * y + x);
  EXPECT_EQ(g.data()[2 * 4 + 1], 21);
  EXPECT_EQ(g.cellSpacing(), 2.5);
  auto w = g.window(1, 1, 2, 2);
  EXPECT_EQ(w(0, 0), 11);
  EXPECT_EQ(w(1, 1), 22);
  EXPECT_EQ(w.stride(), 4);
  const Grid<int> c = crop(g, 1, 1, 3, 2);
  EXPECT_EQ(c.width(), 3);
  EXPECT_EQ(c(2, 1), 23);
  EXPECT_EQ(c.origin(), dvec2(2.5, 2.5));
  EXPECT_EQ(g.clamped(-5, 99), 20);
  EXPECT_THROW(Grid<int>(-1, 3), Error);
}

TEST(Grid, CopyIsDeep) {
  Grid<float> a(2, 2, 1.0f, 1.0);
  Grid<float> b = a;
  b(0, 0) = 5.0f;
  EXPECT_EQ(a(0, 0), 1.0f);
}

TEST(Memory, ParseByteSize) {
  EXPECT_EQ(parseByteSize("4096"), 4096u);
  EXPECT_EQ(parseByteSize("8G"), 8ull << 30);
  EXPECT_EQ(parseByteSize("512MiB"), 512ull << 20);
  EXPECT_EQ(parseByteSize("1.5GB"), 3ull << 29);
  EXPECT_EQ(parseByteSize("1e9"), 1000000000u);
  for (const char* bad : {"", "abc", "-1", "0", "12Q", "5 GB", "1e40"})
    EXPECT_THROW(parseByteSize(bad), Error) << bad;
}

TEST(Memory, CheckMemoryNamesTheLimit) {
  const auto saved = memoryLimit();
  setMemoryLimit(1 << 20);
  EXPECT_NO_THROW(checkMemory(1 << 19, "small"));
  try {
    checkMemory(3 << 20, "a big thing");
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::kInput);
    EXPECT_NE(std::string(e.what()).find("a big thing needs 3.00 MiB"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("--memory-limit"), std::string::npos);
  }
  setMemoryLimit(saved);
  EXPECT_EQ(mulSat(1ull << 40, 1ull << 40), std::numeric_limits<std::uint64_t>::max());
  EXPECT_GT(physicalMemory(), 0u);
}

TEST(Error, LocationPrefixAndExitCodes) {
  const Error e(ErrorKind::kInput, FileLoc{"g.lsys", 12, 7}, "expected ')'");
  EXPECT_STREQ(e.what(), "g.lsys:12:7: expected ')'");
  EXPECT_EQ(e.message(), "expected ')'");
  EXPECT_EQ(e.exitCode(), 2);
  EXPECT_EQ(Error(ErrorKind::kIo, "x").exitCode(), 1);
  EXPECT_EQ(Error(ErrorKind::kUsage, "x").exitCode(), 2);
  EXPECT_THROW(PROC_CHECK(1 + 1 == 3), Error);
}

TEST(Format, ShortestRoundTrips) {
  for (double v : {0.1, 1.0 / 3.0, 1e300, -2.5e-310, 123456789.125})
    EXPECT_EQ(std::strtod(shortest(v).c_str(), nullptr), v);
  EXPECT_EQ(shortest(0.1), "0.1");
  EXPECT_EQ(shortest(std::nan("")), "nan");
  EXPECT_EQ(formatBytes(3 << 20), "3.00 MiB");
}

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
