// libFuzzer target for the IFS parser and the flame parser (the same files,
// read with `var` and `color` lines): any text parses or throws proc::Error;
// an IFS that parses has normalised probabilities, a flame finite weights.
// The memory limit is 512 MiB, below libFuzzer's -rss_limit_mb.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string_view>

#include "proc/core/error.hpp"
#include "proc/core/memory.hpp"
#include "proc/fractal/ifs.hpp"
#include "proc/fractal/stochastic.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const bool limited = [] {
    proc::setMemoryLimit(std::uint64_t{512} << 20);
    return true;
  }();
  (void)limited;
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    const proc::fractal::Flame flame = proc::fractal::parseFlame(text, "fuzz.ifs");
    for (const auto& m : flame.maps)
      for (const auto& v : m.variations)
        if (!std::isfinite(v.second)) std::abort();
  } catch (const proc::Error&) {
  }
  try {
    const proc::fractal::Ifs ifs = proc::fractal::parseIfs(text, "fuzz.ifs");
    double sum = 0;
    for (const auto& m : ifs.maps) sum += m.p;
    if (!(std::abs(sum - 1) < 1e-6)) std::abort();
  } catch (const proc::Error&) {
  }
  return 0;
}
