#include <gtest/gtest.h>

#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <string>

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

std::uint64_t vmSize() {
  std::ifstream status("/proc/self/status");
  std::string key;
  std::uint64_t kib = 0;
  while (status >> key)
    if (key == "VmSize:") return (status >> kib, kib * 1024);
  return 0;
}

// ulimit -v: the default limit is what the address-space limit leaves after
// what is mapped already (in a child process, so the limit does not stay).
TEST(Memory, DefaultLimitHonoursUlimitV) {
#if defined(__SANITIZE_ADDRESS__)
  // ASan reserves terabytes of address space (its shadow memory): under an
  // address-space or data limit its own allocations fail and the child hangs.
  GTEST_SKIP() << "address-space limits cannot be tested under AddressSanitizer";
#endif
  EXPECT_EXIT(
      {
        // The limit keeps room for the worker threads (72 MiB each, cores + 2).
        const std::uint64_t threads = std::uint64_t(sysconf(_SC_NPROCESSORS_ONLN)) + 2;
        const std::uint64_t headroom = (std::uint64_t{512} << 20) + threads * (std::uint64_t{72} << 20);
        const std::uint64_t used = vmSize();
        struct rlimit r;
        getrlimit(RLIMIT_AS, &r);
        r.rlim_cur = used + headroom;
        if (setrlimit(RLIMIT_AS, &r) != 0) std::exit(3);
        const std::uint64_t limit = defaultMemoryLimit();
        std::exit(limit <= (std::uint64_t{512} << 20) && limit >= (std::uint64_t{448} << 20) ? 0 : 1);
      },
      ::testing::ExitedWithCode(0), "");
  const std::uint64_t unlimited = defaultMemoryLimit();
  EXPECT_EXIT(
      {
        struct rlimit r;
        getrlimit(RLIMIT_DATA, &r);
        r.rlim_cur = std::uint64_t{3} << 30;
        if (setrlimit(RLIMIT_DATA, &r) != 0) std::exit(3);
        std::exit(defaultMemoryLimit() == std::min(unlimited, std::uint64_t{3} << 30) ? 0 : 1);
      },
      ::testing::ExitedWithCode(0), "");
  EXPECT_LE(defaultMemoryLimit(), physicalMemory());
}

}  // namespace
}  // namespace proc
