// Row kernels of the terrain subdivisions (internal). Every kernel works on
// compact arrays: element t stands for lattice index x0 + 2t. All arithmetic
// is float, in the order written here, with no fused multiply-add, so the SIMD
// versions (Highway, runtime dispatch) give bit-identical results to the
// scalar ones; --simd scalar only changes the speed.
#pragma once

#include <cstdint>

#include "proc/core/rng.hpp"

namespace proc::terrain::detail {

struct RowNoise {
  rng::RowStream stream;  ///< keys of this row segment
  std::uint32_t mask;     ///< index mask (periodic worlds), all ones otherwise
  std::uint32_t x0;       ///< low 32 bits of the first lattice index
  float sigma;            ///< displacement scale × rng::kSaupeScale
};

/// disp(t) = sigma · saupeSum(hash(x0 + 2t & mask)).
inline float displacement(const RowNoise& n, std::int64_t t) {
  const std::uint32_t x = (n.x0 + 2u * std::uint32_t(t)) & n.mask;
  return float(rng::saupeSum(rng::streamHash1(n.stream, x), rng::streamHash2(n.stream, x))) * n.sigma;
}

/// out[t] = 0.25 · ((p[t] + p[t+1]) + (q[t] + r[t + rOffset])) + disp(t), t < n.
void midpointRow(const float* p, const float* q, const float* r, int rOffset, std::int64_t n,
                 const RowNoise& noise, float* out);

/// out[t] = wy0 · (wa·p0[t] + wb·p0[t+1]) + wy1 · (wa·p1[t] + wb·p1[t+1]) + disp(t).
void weightedRow(const float* p0, const float* p1, float wy0, float wy1, float wa, float wb, std::int64_t n,
                 const RowNoise& noise, float* out);

/// out[2t] = even[t], out[2t + 1] = odd[t], t < pairs.
void interleaveRow(const float* even, const float* odd, std::int64_t pairs, float* out);

}  // namespace proc::terrain::detail
