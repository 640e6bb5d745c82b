// Row kernels for improved Perlin noise slices (internal): one octave of
// perlin3 (or perlin2 = the z = 0 slice) along a row where y and z are
// constant, in float, SIMD through Highway with runtime dispatch.
//
// The row's lattice split is done in double by the caller: y and z per row,
// x per vector-sized chunk (cell base + fraction), so the float work only
// ever sees fractions and small offsets and huge coordinates stay exact.
// The y and z part of every corner's gradient dot product is tabulated per
// row, so a corner costs one table load (or none, when a whole vector lies
// in one cell).
#pragma once

#include <cstdint>
#include <cstring>

namespace proc::noise::detail {

/// A corner coefficient packed in 32 bits: the float g_y·dy + g_z·dz with its
/// two lowest mantissa bits replaced by g_x + 1 ∈ {0, 1, 2} (the float loses
/// 2^-22 of relative precision, below the path's stated tolerance).
inline std::uint32_t packCorner(double gx, double yz) {
  const float f = float(yz);
  std::uint32_t bits;
  std::memcpy(&bits, &f, sizeof bits);
  return (bits & ~3u) | std::uint32_t(int(gx) + 1);
}

/// Entries every corner table holds beyond its last index, so that a chunk
/// can read 32 consecutive entries (and index + 1) without wrapping.
inline constexpr int kTablePadding = 48;

struct PerlinRow {
  // corner[b][c][i]: packed coefficient of x lattice index i (see indexMask)
  // for the y corner b and z corner c. Masked tables repeat their first
  // kTablePadding entries after entry 255.
  const std::uint32_t* corner[2][2];
  // Coded layout (AVX-512, octaves too busy for in-register tables): codes[i]
  // holds h & 15 of the four (b, c) corners of x index i in bytes 2b + c, and
  // coefficients[16 (2b + c) + h] the packed coefficient of gradient h.
  const std::uint32_t* codes = nullptr;
  const std::uint32_t* coefficients = nullptr;
  std::uint32_t indexMask;  ///< 255: index = (base + k) & 255; else the index is direct
  int layers;               ///< 2 for 3D, 1 for the z = 0 slice (2D)
  float v, w;               ///< fade(fy), fade(fz)
};

/// One chunk of at most one vector: out[j] = noise at x = base + frac + j·step.
struct Chunk {
  std::int32_t base;  ///< lattice index of the cell holding the first sample
  float frac;
  float step;
  int count;
  int singleCell;  ///< 1 if every sample of the chunk lies in the first cell
  int span;        ///< cells the chunk's vector covers, idle lanes included (≤ 30: in-register lookup)
};

/// Evaluates the chunks one after the other into out.
void perlinRow(const PerlinRow& row, const Chunk* chunks, int chunkCount, float* out);

/// Lanes per vector of the dispatched target.
int perlinLanes();
/// True if the dispatched target evaluates the coded layout (16-entry
/// in-register lookups: AVX-512).
bool perlinHasCodedPath();

}  // namespace proc::noise::detail
