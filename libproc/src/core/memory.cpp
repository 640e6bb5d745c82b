#include "proc/core/memory.hpp"

#include <unistd.h>

#include <atomic>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <string>

#include "proc/core/error.hpp"

namespace proc {

namespace {
std::atomic<std::uint64_t> g_limit{0};  // 0 = not set yet
}

std::uint64_t mulSat(std::uint64_t a, std::uint64_t b) {
  std::uint64_t r;
  return __builtin_mul_overflow(a, b, &r) ? std::numeric_limits<std::uint64_t>::max() : r;
}

std::uint64_t addSat(std::uint64_t a, std::uint64_t b) {
  std::uint64_t r;
  return __builtin_add_overflow(a, b, &r) ? std::numeric_limits<std::uint64_t>::max() : r;
}

std::uint64_t physicalMemory() {
  const long pages = ::sysconf(_SC_PHYS_PAGES);
  const long pageSize = ::sysconf(_SC_PAGESIZE);
  std::uint64_t bytes = pages > 0 && pageSize > 0
                            ? static_cast<std::uint64_t>(pages) * static_cast<std::uint64_t>(pageSize)
                            : (std::uint64_t{8} << 30);
  std::ifstream cgroup("/sys/fs/cgroup/memory.max");
  std::string value;
  if (cgroup >> value && !value.empty() && std::isdigit(static_cast<unsigned char>(value[0]))) {
    const std::uint64_t limit = std::strtoull(value.c_str(), nullptr, 10);
    if (limit > 0 && limit < bytes) bytes = limit;
  }
  return bytes;
}

std::uint64_t memoryLimit() {
  std::uint64_t limit = g_limit.load();
  if (limit == 0) {
    limit = physicalMemory();
    g_limit.store(limit);
  }
  return limit;
}

void setMemoryLimit(std::uint64_t bytes) { g_limit.store(bytes); }

void checkMemory(std::uint64_t bytes, std::string_view what) {
  const std::uint64_t limit = memoryLimit();
  if (bytes > limit)
    throwInput(what, " needs ", formatBytes(bytes), ", more than the memory limit of ", formatBytes(limit),
               " (--memory-limit)");
}

std::uint64_t parseByteSize(std::string_view text) {
  const std::string s(text);
  const char* begin = s.c_str();
  char* end = nullptr;
  const double number = std::strtod(begin, &end);
  auto fail = [&]() -> std::uint64_t {
    throw Error(ErrorKind::kUsage, cat("'", s, "' is not a memory size (expected e.g. 8G, 512MiB or 1e9)"));
  };
  if (end == begin || !std::isfinite(number) || number <= 0) fail();
  std::string unit(end);
  for (auto& c : unit) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  double multiplier = 1;
  if (unit.empty() || unit == "B") {
    multiplier = 1;
  } else {
    const char prefix = unit[0];
    const std::string rest = unit.substr(1);
    if (!(rest.empty() || rest == "B" || rest == "IB")) fail();
    switch (prefix) {
      case 'K': multiplier = 0x1p10; break;
      case 'M': multiplier = 0x1p20; break;
      case 'G': multiplier = 0x1p30; break;
      case 'T': multiplier = 0x1p40; break;
      default: fail();
    }
  }
  const double bytes = number * multiplier;
  if (bytes < 1 || bytes >= 0x1p64) fail();
  return static_cast<std::uint64_t>(bytes);
}

}  // namespace proc
