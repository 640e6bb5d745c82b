// The permutation behind Perlin noise: 256 entries, doubled to 512 so that
// p[i + 1] never needs a wrap. reference() is Ken Perlin's table (151, 160,
// 137, 91, …); a seed gives another permutation by a Fisher–Yates shuffle
// driven by the counter-based hash (rng::hash(seed, i, 0, level)), so the
// same seed gives the same table on every machine.
#pragma once

#include <array>
#include <cstdint>

namespace proc::noise {

class Permutation {
 public:
  /// Perlin's reference permutation.
  static const Permutation& reference();
  /// A shuffled permutation for `seed`.
  explicit Permutation(std::uint64_t seed);

  int operator[](int i) const { return p_[static_cast<std::size_t>(i)]; }
  const std::uint8_t* data() const { return p_.data(); }

 private:
  Permutation() = default;
  std::array<std::uint8_t, 512> p_{};
};

}  // namespace proc::noise
