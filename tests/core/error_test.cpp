#include <gtest/gtest.h>

#include "proc/core/error.hpp"

namespace proc {
namespace {

TEST(Error, LocationPrefixAndExitCodes) {
  const Error e(ErrorKind::kInput, FileLoc{"g.lsys", 12, 7}, "expected ')'");
  EXPECT_STREQ(e.what(), "g.lsys:12:7: expected ')'");
  EXPECT_EQ(e.message(), "expected ')'");
  EXPECT_EQ(e.exitCode(), 2);
  EXPECT_EQ(Error(ErrorKind::kIo, "x").exitCode(), 1);
  EXPECT_EQ(Error(ErrorKind::kUsage, "x").exitCode(), 2);
  EXPECT_THROW(PROC_CHECK(1 + 1 == 3), Error);
}

}  // namespace
}  // namespace proc
