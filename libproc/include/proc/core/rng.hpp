// Counter-based random numbers: a value is a pure function of
// (seed, x, y, level), so results never depend on thread count, tiling or
// evaluation order — the same world coordinate always draws the same number.
//
// The mixer is Stafford's "Mix13" 64-bit finaliser (the one SplitMix64 uses),
// applied in a chain: levelKey(seed, level) → rowKey(·, y) → cellHash(·, x).
// The chain lets a bulk loop hoist the per-level and per-row work: hash() of
// the same arguments equals cellHash(rowKey(levelKey(seed, level), y), x).
// All arithmetic is unsigned 64-bit (no signed overflow for any coordinate).
#pragma once

#include <cmath>
#include <cstdint>

namespace proc::rng {

inline constexpr std::uint64_t kGolden = 0x9E3779B97F4A7C15ull;

/// Stafford Mix13: a bijective 64-bit avalanche mixer.
constexpr std::uint64_t mix64(std::uint64_t z) {
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

constexpr std::uint64_t levelKey(std::uint64_t seed, std::uint64_t level) {
  return mix64(mix64(seed ^ 0x6A09E667F3BCC909ull) + (level + 1) * kGolden);
}
constexpr std::uint64_t rowKey(std::uint64_t levelKey, std::int64_t y) {
  return mix64(levelKey ^ (static_cast<std::uint64_t>(y) * 0xD6E8FEB86659FD93ull));
}
constexpr std::uint64_t cellHash(std::uint64_t rowKey, std::int64_t x) {
  return mix64(rowKey + static_cast<std::uint64_t>(x) * kGolden);
}
/// 64 random bits for (seed, x, y, level).
constexpr std::uint64_t hash(std::uint64_t seed, std::int64_t x, std::int64_t y, std::uint64_t level) {
  return cellHash(rowKey(levelKey(seed, level), y), x);
}

/// The top 53 bits of h as a double in [0, 1).
constexpr double toUniform(std::uint64_t h) { return static_cast<double>(h >> 11) * 0x1p-53; }

namespace detail {
extern const double kZigX[257];
extern const double kZigF[257];
double gaussianSlow(std::uint64_t h, std::uint64_t bits);
}  // namespace detail

/// A standard normal deviate (mean 0, variance 1) that is a pure function of
/// h: a 256-layer ziggurat (Marsaglia & Tsang 2000, tables after Doornik
/// 2005). About 99% of draws take the fast path (one table load, one multiply,
/// one compare); rejected draws re-mix h deterministically.
inline double gaussianFromHash(std::uint64_t h) {
  const std::uint64_t bits = h;
  const unsigned i = static_cast<unsigned>(bits & 0xFF);
  // 52 bits above the index → a uniform in [-1, 1).
  const double u = static_cast<double>(static_cast<std::int64_t>(bits >> 11) - (1ll << 52)) * 0x1p-52;
  const double x = u * detail::kZigX[i];
  if (std::fabs(x) < detail::kZigX[i + 1]) return x;
  return detail::gaussianSlow(h, bits);
}

/// Uniform in [0, 1) for (seed, x, y, level).
constexpr double uniform(std::uint64_t seed, std::int64_t x, std::int64_t y, std::uint64_t level) {
  return toUniform(hash(seed, x, y, level));
}
/// Standard normal for (seed, x, y, level).
inline double gaussian(std::uint64_t seed, std::int64_t x, std::int64_t y, std::uint64_t level) {
  return gaussianFromHash(hash(seed, x, y, level));
}

// ---- 32-bit streams for SIMD bulk loops --------------------------------------
//
// A row of a bulk kernel draws from two 32-bit hashes per sample (murmur3's
// fmix32 finaliser on key + x·odd constant), which vectorise with 32-bit
// lanes on every x86 target. The row keys come from the 64-bit chain above
// and the high 32 bits of x, so a row never repeats.

constexpr std::uint32_t fmix32(std::uint32_t h) {
  h ^= h >> 16;
  h *= 0x85EBCA6Bu;
  h ^= h >> 13;
  h *= 0xC2B2AE35u;
  h ^= h >> 16;
  return h;
}

struct RowStream {
  std::uint32_t k1 = 0, k2 = 0;
};

/// Keys for the samples of row `rowKey` whose x shares the high 32 bits xHigh.
constexpr RowStream rowStream(std::uint64_t rowKey, std::uint32_t xHigh) {
  const std::uint64_t k = mix64(rowKey + std::uint64_t(xHigh) * kGolden);
  return {std::uint32_t(k), std::uint32_t(k >> 32)};
}
constexpr std::uint32_t streamHash1(RowStream s, std::uint32_t x) { return fmix32(s.k1 + x * 0x9E3779B9u); }
constexpr std::uint32_t streamHash2(RowStream s, std::uint32_t x) { return fmix32(s.k2 + x * 0x7FEB352Du); }

/// Saupe's Gauss() ("The Science of Fractal Images", 1988, ch. 2): the sum of
/// four uniforms, here four 16-bit ones from two hashes, centred. Returns an
/// integer in [−131070, 131070] with variance (2^32 − 1)/3; multiply by
/// kSaupeScale for unit variance. Bounded (|x| ≤ 3.46σ), as Saupe's is.
constexpr std::int32_t saupeSum(std::uint32_t h1, std::uint32_t h2) {
  return std::int32_t((h1 & 0xFFFFu) + (h1 >> 16) + (h2 & 0xFFFFu) + (h2 >> 16)) - 131070;
}
inline constexpr double kSaupeScale = 2.6428997921303014e-05;  // 1 / sqrt((2^32 − 1) / 3)

}  // namespace proc::rng
