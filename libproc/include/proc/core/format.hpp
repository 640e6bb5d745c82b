// Small string helpers: concatenation for messages (GCC 12 has no
// std::format), shortest round-trip number formatting, byte sizes.
#pragma once

#include <cstdint>
#include <sstream>
#include <string>
#include <string_view>
#include <vector>

namespace proc {

/// Concatenates the arguments with operator<< into one string.
template <class... Args>
std::string cat(const Args&... args) {
  std::ostringstream out;
  (out << ... << args);
  return out.str();
}

/// Shortest decimal string that reads back to exactly `value` ("0.1", "1e+300",
/// "nan", "inf", "-inf").
std::string shortest(double value);

/// "1.5 GiB", "312 MiB", "800 B": binary units, three significant digits.
std::string formatBytes(std::uint64_t bytes);

/// Seconds as "12.3 ms", "4.56 s", "2 min 03 s".
std::string formatSeconds(double seconds);

/// Levenshtein distance between two strings.
std::size_t editDistance(std::string_view a, std::string_view b);

/// " (did you mean 'x'?)" for the candidate closest to `key` within edit
/// distance 2, or "" if none is that close.
std::string didYouMean(std::string_view key, const std::vector<std::string_view>& candidates);

}  // namespace proc
