#include <gtest/gtest.h>

#include <limits>

#include "proc/core/error.hpp"
#include "proc/core/memory.hpp"

namespace proc {
namespace {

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

}  // namespace
}  // namespace proc
