// ModuleString: a derived L-system string, stored compactly — one 32-bit
// word per module (symbol id in the low 24 bits, parameter count in the top
// 8) and, for parametric grammars, a parameter pool with each module's first
// index. A grammar without parameters never allocates the pool.
#pragma once

#include <cstdint>
#include <memory>
#include <ostream>
#include <string>
#include <vector>

#include "proc/lsystem/grammar.hpp"

namespace proc::lsystem {

/// An allocator whose resize() leaves new elements uninitialised: the
/// derivation writes every element, and a zeroing pass would double its
/// memory traffic.
namespace detail {
/// Large blocks (≥ 4 MiB) come 2 MiB-aligned with a transparent-huge-page
/// hint: a growing string then takes one page fault per 2 MiB, not per 4 KiB
/// (page faults dominated parametric derivations on virtual machines).
void* allocateLarge(std::size_t bytes);
void freeLarge(void* p, std::size_t bytes) noexcept;
/// Bytes held by freed blocks kept for reuse (at most a quarter of the
/// memory limit), and a way to give them back before a large step.
std::size_t cachedLargeBytes() noexcept;
void releaseLargeCache() noexcept;
}  // namespace detail

template <class T>
struct DefaultInitAllocator : std::allocator<T> {
  using value_type = T;
  template <class U>
  struct rebind {
    using other = DefaultInitAllocator<U>;
  };
  DefaultInitAllocator() = default;
  template <class U>
  DefaultInitAllocator(const DefaultInitAllocator<U>&) noexcept {}
  T* allocate(std::size_t n) { return static_cast<T*>(detail::allocateLarge(n * sizeof(T))); }
  void deallocate(T* p, std::size_t n) noexcept { detail::freeLarge(p, n * sizeof(T)); }
  template <class U>
  bool operator==(const DefaultInitAllocator<U>&) const noexcept {
    return true;
  }
  template <class U>
  void construct(U* p) noexcept {
    ::new (static_cast<void*>(p)) U;
  }
  template <class U, class... Args>
  void construct(U* p, Args&&... args) {
    ::new (static_cast<void*>(p)) U(std::forward<Args>(args)...);
  }
};
template <class T>
using PodVector = std::vector<T, DefaultInitAllocator<T>>;

struct ModuleString {
  PodVector<std::uint32_t> words;       ///< symbol | count << 24
  PodVector<std::uint32_t> paramStart;  ///< per module (parametric strings only)
  PodVector<double> params;

  static constexpr std::uint32_t kSymbolMask = 0xFFFFFF;
  static std::uint32_t word(SymbolId s, int count) { return s | (std::uint32_t(count) << 24); }
  static SymbolId symbolOf(std::uint32_t w) { return w & kSymbolMask; }
  static int countOf(std::uint32_t w) { return int(w >> 24); }

  std::size_t size() const { return words.size(); }
  bool parametric() const { return !paramStart.empty() || !params.empty(); }
  SymbolId symbol(std::size_t i) const { return symbolOf(words[i]); }
  int count(std::size_t i) const { return countOf(words[i]); }
  const double* paramsOf(std::size_t i) const { return params.data() + paramStart[i]; }
  /// Bytes held (capacity-independent).
  std::uint64_t bytes() const { return words.size() * 4 + paramStart.size() * 4 + params.size() * 8; }
  /// Bytes allocated (capacity, not size).
  std::uint64_t capacityBytes() const {
    return words.capacity() * 4 + paramStart.capacity() * 4 + params.capacity() * 8;
  }
  /// Frees each buffer whose capacity is below what is about to be stored in
  /// it (`modules` words and start offsets, `parameters` values), so growing
  /// it never holds the old and the new storage at once.
  void releaseSmallerThan(std::size_t modules, std::size_t parameters) {
    if (words.capacity() < modules) PodVector<std::uint32_t>().swap(words);
    if (paramStart.capacity() < modules && parameters > 0) PodVector<std::uint32_t>().swap(paramStart);
    if (params.capacity() < parameters) PodVector<double>().swap(params);
  }
};

/// Number of modules per symbol.
std::vector<std::uint64_t> parikh(const ModuleString& s, std::size_t symbols);

/// Writes the string in the grammar's notation: names concatenated,
/// parameters as "(a,b)" in shortest round-trip form.
void writeString(std::ostream& out, const Grammar& g, const ModuleString& s);
std::string toString(const Grammar& g, const ModuleString& s);

}  // namespace proc::lsystem
