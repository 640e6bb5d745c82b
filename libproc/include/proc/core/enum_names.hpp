// Enum ↔ name tables: one constexpr table per enum gives parsing, naming,
// the list of names for help and error text, and did-you-mean suggestions,
// so no module writes the switch statements by hand.
//
//   constexpr auto kShadingNames = enumNames<Shading>(
//       {{Shading::kFlat, "flat"}, {Shading::kGouraud, "gouraud"}, {Shading::kPhong, "phong"}});
//   kShadingNames.parse("phong")   → Shading::kPhong
//   kShadingNames.name(kFlat)      → "flat"
//   kShadingNames.list()           → "flat, gouraud, phong"
//   kShadingNames.suggest("phnog") → " (did you mean 'phong'?)"
//
// A value may have several names (aliases: "ds" for "diamond-square"); the
// first one listed is its name, the others are accepted by parse() only.
#pragma once
#include <array>
#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "proc/core/format.hpp"

namespace proc {

template <class E>
struct EnumName {
  E value;
  std::string_view name;
};

template <class E, std::size_t N>
class EnumNames {
 public:
  constexpr explicit EnumNames(const std::array<EnumName<E>, N>& entries) : entries_(entries) {}

  /// The value named `name` (exact, case-sensitive), or nullopt.
  constexpr std::optional<E> parse(std::string_view name) const {
    for (const EnumName<E>& e : entries_)
      if (e.name == name) return e.value;
    return std::nullopt;
  }
  /// The name of `value` (its first entry), "?" for a value not in the table.
  constexpr std::string_view name(E value) const {
    for (const EnumName<E>& e : entries_)
      if (e.value == value) return e.name;
    return "?";
  }
  /// Every value's name (aliases left out), in table order.
  std::vector<std::string_view> names() const {
    std::vector<std::string_view> out;
    for (const EnumName<E>& e : entries_)
      if (name(e.value) == e.name) out.push_back(e.name);
    return out;
  }
  /// names() joined: "a, b, c".
  std::string list(std::string_view separator = ", ") const {
    std::string out;
    for (std::string_view n : names()) {
      if (!out.empty()) out += separator;
      out += n;
    }
    return out;
  }
  /// " (did you mean 'x'?)" for the name (aliases included) closest to
  /// `unknown` within edit distance 2, else "" (see didYouMean).
  std::string suggest(std::string_view unknown) const {
    std::vector<std::string_view> all;
    for (const EnumName<E>& e : entries_) all.push_back(e.name);
    return didYouMean(unknown, all);
  }
  constexpr const std::array<EnumName<E>, N>& entries() const { return entries_; }

 private:
  std::array<EnumName<E>, N> entries_;
};

/// Builds a table from a braced list: enumNames<E>({{E::kA, "a"}, …}).
template <class E, std::size_t N>
constexpr EnumNames<E, N> enumNames(const EnumName<E> (&entries)[N]) {
  std::array<EnumName<E>, N> a{};
  for (std::size_t i = 0; i < N; ++i) a[i] = entries[i];
  return EnumNames<E, N>(a);
}

}  // namespace proc
