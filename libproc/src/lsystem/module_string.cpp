// ModuleString's storage and printers: the large-block allocator behind
// PodVector (2 MiB-aligned, huge-page hinted, freed blocks kept for reuse)
// and the string in the grammar's notation.
#include "proc/lsystem/module_string.hpp"

#include <sys/mman.h>

#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <mutex>
#include <new>
#include <sstream>

#include "proc/core/format.hpp"
#include "proc/core/memory.hpp"

namespace proc::lsystem {

using std::uint32_t;
using std::uint64_t;

namespace detail {

namespace {
// Freed large blocks are kept (at most 64 blocks, 512 MiB) for the next
// derivation: their pages are already faulted in, which on a virtual machine
// costs more than the rewriting itself.
constexpr std::size_t kHuge = std::size_t{2} << 20;
constexpr std::size_t kCacheBlocks = 64;
constexpr std::size_t kCacheBytes = std::size_t{512} << 20;
struct Block {
  void* p;
  std::size_t bytes;
};
std::mutex g_cacheMutex;
std::vector<Block> g_cache;
std::size_t g_cachedBytes = 0;

void* mapAligned(std::size_t rounded) {
  void* raw = ::mmap(nullptr, rounded + kHuge, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
  if (raw == MAP_FAILED) throw std::bad_alloc();
  auto* base = static_cast<char*>(raw);
  char* aligned =
      reinterpret_cast<char*>((reinterpret_cast<std::uintptr_t>(base) + kHuge - 1) & ~(kHuge - 1));
  if (aligned > base) ::munmap(base, std::size_t(aligned - base));
  const std::size_t tail = std::size_t(base + rounded + kHuge - (aligned + rounded));
  if (tail) ::munmap(aligned + rounded, tail);
  ::madvise(aligned, rounded, MADV_HUGEPAGE);  // a hint: ignored where THP is off
  return aligned;
}
}  // namespace

void* allocateLarge(std::size_t bytes) {
  if (bytes < kHuge / 8) {
    void* p = std::malloc(bytes ? bytes : 1);
    if (!p) throw std::bad_alloc();
    return p;
  }
  const std::size_t rounded = (bytes + kHuge - 1) / kHuge * kHuge;
  {
    std::lock_guard lock(g_cacheMutex);
    std::size_t best = g_cache.size();
    for (std::size_t i = 0; i < g_cache.size(); ++i)
      if (g_cache[i].bytes == rounded) {  // exact size: the block's size stays known
        best = i;
        break;
      }
    if (best < g_cache.size()) {
      void* p = g_cache[best].p;
      g_cachedBytes -= g_cache[best].bytes;
      g_cache.erase(g_cache.begin() + std::ptrdiff_t(best));
      return p;
    }
  }
  return mapAligned(rounded);
}

void freeLarge(void* p, std::size_t bytes) noexcept {
  if (bytes < kHuge / 8) {
    std::free(p);
    return;
  }
  const std::size_t rounded = (bytes + kHuge - 1) / kHuge * kHuge;
  {
    std::lock_guard lock(g_cacheMutex);
    // The cache counts against the memory limit: at most a quarter of it.
    const std::size_t cap = std::min<std::uint64_t>(kCacheBytes, memoryLimit() / 4);
    if (g_cache.size() < kCacheBlocks && g_cachedBytes + rounded <= cap) {
      g_cache.push_back({p, rounded});
      g_cachedBytes += rounded;
      return;
    }
  }
  ::munmap(p, rounded);
}

std::size_t cachedLargeBytes() noexcept {
  std::lock_guard lock(g_cacheMutex);
  return g_cachedBytes;
}

void releaseLargeCache() noexcept {
  std::lock_guard lock(g_cacheMutex);
  for (const Block& b : g_cache) ::munmap(b.p, b.bytes);
  g_cache.clear();
  g_cachedBytes = 0;
}

}  // namespace detail

std::vector<uint64_t> parikh(const ModuleString& s, std::size_t symbols) {
  std::vector<uint64_t> counts(symbols, 0);
  for (uint32_t w : s.words) ++counts[ModuleString::symbolOf(w)];
  return counts;
}

void writeString(std::ostream& out, const Grammar& g, const ModuleString& s) {
  std::string buffer;
  buffer.reserve(1 << 16);
  for (std::size_t i = 0; i < s.size(); ++i) {
    buffer += g.name(s.symbol(i));
    const int n = s.count(i);
    if (n) {
      buffer += '(';
      for (int p = 0; p < n; ++p) {
        if (p) buffer += ',';
        buffer += shortest(s.paramsOf(i)[p]);
      }
      buffer += ')';
    }
    if (buffer.size() > (1 << 16) - 256) {
      out.write(buffer.data(), std::streamsize(buffer.size()));
      buffer.clear();
    }
  }
  out.write(buffer.data(), std::streamsize(buffer.size()));
}

std::string toString(const Grammar& g, const ModuleString& s) {
  std::ostringstream out;
  writeString(out, g, s);
  return out.str();
}

}  // namespace proc::lsystem
