#include "proc/core/progress.hpp"

#include <gtest/gtest.h>

#include <stdexcept>
#include <string>
#include <vector>

namespace proc {
namespace {

struct Recorder : ProgressSink {
  std::vector<double> fractions;
  std::vector<std::string> finished;
  void update(std::string_view, double fraction) override { fractions.push_back(fraction); }
  void finish(std::string_view stage) override { finished.emplace_back(stage); }
};

TEST(Progress, ReportsRisingFractionsUpToOneAtMostAThousandTimes) {
  Recorder r;
  {
    Progress p(&r, "terrain", 123457);
    for (int i = 0; i < 123457; ++i) p.advance();
  }
  ASSERT_GE(r.fractions.size(), 2u);
  EXPECT_LE(r.fractions.size(), 1001u);  // the initial 0 and ≤ 1000 steps
  EXPECT_EQ(r.fractions.front(), 0.0);
  EXPECT_EQ(r.fractions.back(), 1.0);
  for (std::size_t i = 1; i < r.fractions.size(); ++i) EXPECT_GT(r.fractions[i], r.fractions[i - 1]);
  EXPECT_EQ(r.finished, std::vector<std::string>{"terrain"});
}

TEST(Progress, FractionIsTheShareOfUnitsDone) {
  Recorder r;
  Progress p(&r, "s", 10);
  p.advance(3);
  EXPECT_NEAR(r.fractions.back(), 0.3, 1e-12);
  p.advance(20);  // past the total: capped
  EXPECT_EQ(r.fractions.back(), 1.0);
}

TEST(Progress, FinishIsCalledWhenAStageIsAbandoned) {
  Recorder r;
  try {
    Progress p(&r, "mesh", 100);
    p.advance(10);
    throw std::runtime_error("abandon");
  } catch (const std::runtime_error&) {
  }
  EXPECT_EQ(r.finished, std::vector<std::string>{"mesh"});
  // A null sink is a no-op, zero totals are allowed.
  Progress quiet(nullptr, "x", 0);
  quiet.advance(5);
}

}  // namespace
}  // namespace proc
