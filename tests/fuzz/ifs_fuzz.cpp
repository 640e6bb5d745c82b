// libFuzzer target for the IFS parser: any text parses or throws
// proc::Error; what parses has normalised probabilities.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string_view>

#include "proc/core/error.hpp"
#include "proc/fractal/ifs.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    const proc::fractal::Ifs ifs =
        proc::fractal::parseIfs(std::string_view(reinterpret_cast<const char*>(data), size), "fuzz.ifs");
    double sum = 0;
    for (const auto& m : ifs.maps) sum += m.p;
    if (!(std::abs(sum - 1) < 1e-6)) std::abort();
  } catch (const proc::Error&) {
  }
  return 0;
}
