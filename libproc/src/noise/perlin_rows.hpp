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

struct PerlinRow {
  // pair[b][c][i]: packed coefficients of the cell with x lattice index i
  // (see indexMask) for the y corner b and z corner c — its x0 corner in the
  // low 32 bits and its x1 corner in the high 32 bits, so one 64-bit load
  // serves both corners.
  const std::uint64_t* pair[2][2];
  std::uint32_t indexMask;  ///< 255: index = (base + k) & 255 into tables of 256; else direct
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
};

/// Evaluates the chunks one after the other into out.
void perlinRow(const PerlinRow& row, const Chunk* chunks, int chunkCount, float* out);

/// Lanes per vector of the dispatched target.
int perlinLanes();

}  // namespace proc::noise::detail
