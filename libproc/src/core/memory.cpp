#include "proc/core/memory.hpp"

#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <optional>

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

namespace {

// A number in a cgroup file ("max" and absurd values mean no limit).
std::optional<std::uint64_t> cgroupNumber(const std::string& path) {
  std::ifstream in(path);
  std::string value;
  if (!(in >> value) || value.empty() || !std::isdigit(static_cast<unsigned char>(value[0])))
    return std::nullopt;
  const std::uint64_t v = std::strtoull(value.c_str(), nullptr, 10);
  if (v == 0 || v >= (std::uint64_t{1} << 62)) return std::nullopt;
  return v;
}

// The smallest memory limit of this process's cgroup and its ancestors:
// memory.max (v2) or memory.limit_in_bytes (v1), read from /proc/self/cgroup's
// paths under /sys/fs/cgroup (and the mount's root, which is the cgroup itself
// inside a container's namespace).
std::optional<std::uint64_t> cgroupLimit() {
  std::optional<std::uint64_t> best;
  auto take = [&](const std::string& file) {
    if (const auto v = cgroupNumber(file); v && (!best || *v < *best)) best = v;
  };
  std::ifstream self("/proc/self/cgroup");
  std::string line;
  while (std::getline(self, line)) {
    // "0::/a/b" (v2) or "4:memory:/a/b" (v1).
    const std::size_t first = line.find(':');
    const std::size_t second = first == std::string::npos ? first : line.find(':', first + 1);
    if (second == std::string::npos) continue;
    const std::string controllers = line.substr(first + 1, second - first - 1);
    std::string path = line.substr(second + 1);
    const bool v2 = controllers.empty();
    if (!v2 && controllers.find("memory") == std::string::npos) continue;
    const std::string root = v2 ? "/sys/fs/cgroup" : "/sys/fs/cgroup/memory";
    const char* file = v2 ? "/memory.max" : "/memory.limit_in_bytes";
    for (int guard = 0; guard < 64; ++guard) {
      take(root + path + file);
      if (path.empty() || path == "/") break;
      path.erase(path.rfind('/'));
    }
    take(root + file);
  }
  return best;
}

// VmSize of this process now, in bytes (0 if unknown).
std::uint64_t addressSpaceInUse() {
  std::ifstream status("/proc/self/status");
  std::string key;
  while (status >> key) {
    if (key == "VmSize:") {
      std::uint64_t kib = 0;
      status >> kib;
      return kib * 1024;
    }
    status.ignore(std::numeric_limits<std::streamsize>::max(), '\n');
  }
  return 0;
}

}  // namespace

std::uint64_t physicalMemory() {
  const long pages = ::sysconf(_SC_PHYS_PAGES);
  const long pageSize = ::sysconf(_SC_PAGESIZE);
  return pages > 0 && pageSize > 0 ? static_cast<std::uint64_t>(pages) * static_cast<std::uint64_t>(pageSize)
                                   : (std::uint64_t{8} << 30);
}

std::uint64_t defaultMemoryLimit() {
  std::uint64_t bytes = physicalMemory();
  if (const auto cgroup = cgroupLimit()) bytes = std::min(bytes, *cgroup);
  // ulimit -v (RLIMIT_AS) and -d (RLIMIT_DATA) cap the address space, of
  // which the libraries mapped so far already use some, and the worker
  // threads still to come will reserve more (a stack and a 64 MiB malloc
  // arena each).
  const long cores = ::sysconf(_SC_NPROCESSORS_ONLN);
  const std::uint64_t threads = std::uint64_t(cores > 0 ? cores : 1) + 2;
  for (const int resource : {RLIMIT_AS, RLIMIT_DATA}) {
    struct rlimit r;
    if (::getrlimit(resource, &r) == 0 && r.rlim_cur != RLIM_INFINITY) {
      const std::uint64_t used =
          resource == RLIMIT_AS ? addressSpaceInUse() + threads * (std::uint64_t{72} << 20) : 0;
      const std::uint64_t cap = r.rlim_cur > used ? std::uint64_t(r.rlim_cur) - used : 0;
      bytes = std::min(bytes, cap);
    }
  }
  return std::max<std::uint64_t>(bytes, 1);
}

std::uint64_t memoryLimit() {
  std::uint64_t limit = g_limit.load();
  if (limit == 0) {
    limit = defaultMemoryLimit();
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
