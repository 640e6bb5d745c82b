// libFuzzer target for the RAW16 reader and its JSON sidecar. Input layout:
// the first byte b splits the rest into a sidecar of (b * len / 256) bytes
// followed by the sample data. Anything may throw proc::Error; nothing may
// crash, hang, leak or read out of bounds.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "proc/core/error.hpp"
#include "proc/core/memory.hpp"
#include "proc/io/raw.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  static const bool limited = [] {
    proc::setMemoryLimit(64u << 20);  // a fuzzed sidecar must not allocate gigabytes
    return true;
  }();
  (void)limited;
  const std::string_view rest(reinterpret_cast<const char*>(data + 1), size - 1);
  const std::size_t split = std::size_t(data[0]) * rest.size() / 256;
  try {
    proc::io::parseRaw16(rest.substr(split), rest.substr(0, split), "fuzz.r16");
  } catch (const proc::Error&) {
  }
  return 0;
}
