// Highway SIMD versions of the subdivision row kernels, compiled for every
// x86 target and chosen at run time; the scalar versions below are the
// reference and the --simd scalar path. Both give identical bits.
#include "subdivision_kernels.hpp"

#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "subdivision_kernels.cpp"
#include <hwy/foreach_target.h>  // IWYU pragma: keep
#include <hwy/highway.h>

HWY_BEFORE_NAMESPACE();
namespace proc::terrain::detail {
namespace HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

template <class DU>
HWY_INLINE hn::Vec<DU> Fmix32(DU du, hn::Vec<DU> h) {
  h = hn::Xor(h, hn::ShiftRight<16>(h));
  h = hn::Mul(h, hn::Set(du, 0x85EBCA6Bu));
  h = hn::Xor(h, hn::ShiftRight<13>(h));
  h = hn::Mul(h, hn::Set(du, 0xC2B2AE35u));
  return hn::Xor(h, hn::ShiftRight<16>(h));
}

// Displacements for lanes t .. t + N − 1.
template <class DF>
HWY_INLINE hn::Vec<DF> Displacement(DF df, const RowNoise& n, std::int64_t t) {
  const hn::RebindToUnsigned<DF> du;
  const hn::RebindToSigned<DF> di;
  const auto lane2 = hn::Add(hn::Iota(du, 0), hn::Iota(du, 0));
  const auto x = hn::And(hn::Add(hn::Set(du, n.x0 + 2u * std::uint32_t(t)), lane2), hn::Set(du, n.mask));
  const auto h1 = Fmix32(du, hn::Add(hn::Set(du, n.stream.k1), hn::Mul(x, hn::Set(du, 0x9E3779B9u))));
  const auto h2 = Fmix32(du, hn::Add(hn::Set(du, n.stream.k2), hn::Mul(x, hn::Set(du, 0x7FEB352Du))));
  const auto lo = hn::Set(du, 0xFFFFu);
  const auto sum = hn::Add(hn::Add(hn::And(h1, lo), hn::ShiftRight<16>(h1)),
                           hn::Add(hn::And(h2, lo), hn::ShiftRight<16>(h2)));
  const auto centred = hn::Sub(hn::BitCast(di, sum), hn::Set(di, 131070));
  return hn::Mul(hn::ConvertTo(df, centred), hn::Set(df, n.sigma));
}

void MidpointRow(const float* p, const float* q, const float* r, int rOffset, std::int64_t n,
                 const RowNoise& noise, float* out) {
  const hn::ScalableTag<float> df;
  const std::int64_t lanes = std::int64_t(hn::Lanes(df));
  const auto quarter = hn::Set(df, 0.25f);
  std::int64_t t = 0;
  for (; t + lanes <= n; t += lanes) {
    const auto a = hn::Add(hn::LoadU(df, p + t), hn::LoadU(df, p + t + 1));
    const auto b = hn::Add(hn::LoadU(df, q + t), hn::LoadU(df, r + t + rOffset));
    const auto mean = hn::Mul(quarter, hn::Add(a, b));
    hn::StoreU(hn::Add(mean, Displacement(df, noise, t)), df, out + t);
  }
  for (; t < n; ++t) out[t] = 0.25f * ((p[t] + p[t + 1]) + (q[t] + r[t + rOffset])) + displacement(noise, t);
}

void WeightedRow(const float* p0, const float* p1, float wy0, float wy1, float wa, float wb, std::int64_t n,
                 const RowNoise& noise, float* out) {
  const hn::ScalableTag<float> df;
  const std::int64_t lanes = std::int64_t(hn::Lanes(df));
  const auto vy0 = hn::Set(df, wy0), vy1 = hn::Set(df, wy1), va = hn::Set(df, wa), vb = hn::Set(df, wb);
  std::int64_t t = 0;
  for (; t + lanes <= n; t += lanes) {
    const auto top = hn::Add(hn::Mul(va, hn::LoadU(df, p0 + t)), hn::Mul(vb, hn::LoadU(df, p0 + t + 1)));
    const auto bottom = hn::Add(hn::Mul(va, hn::LoadU(df, p1 + t)), hn::Mul(vb, hn::LoadU(df, p1 + t + 1)));
    const auto mean = hn::Add(hn::Mul(vy0, top), hn::Mul(vy1, bottom));
    hn::StoreU(hn::Add(mean, Displacement(df, noise, t)), df, out + t);
  }
  for (; t < n; ++t)
    out[t] =
        (wy0 * (wa * p0[t] + wb * p0[t + 1]) + wy1 * (wa * p1[t] + wb * p1[t + 1])) + displacement(noise, t);
}

void InterleaveRow(const float* even, const float* odd, std::int64_t pairs, float* out) {
  const hn::ScalableTag<float> df;
  const std::int64_t lanes = std::int64_t(hn::Lanes(df));
  std::int64_t t = 0;
  for (; t + lanes <= pairs; t += lanes)
    hn::StoreInterleaved2(hn::LoadU(df, even + t), hn::LoadU(df, odd + t), df, out + 2 * t);
  for (; t < pairs; ++t) {
    out[2 * t] = even[t];
    out[2 * t + 1] = odd[t];
  }
}

}  // namespace HWY_NAMESPACE
}  // namespace proc::terrain::detail
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
#include "proc/core/simd.hpp"

namespace proc::terrain::detail {

HWY_EXPORT(MidpointRow);
HWY_EXPORT(WeightedRow);
HWY_EXPORT(InterleaveRow);

namespace {
bool useSimd() { return simdMode() != SimdMode::kScalar; }
}  // namespace

void midpointRow(const float* p, const float* q, const float* r, int rOffset, std::int64_t n,
                 const RowNoise& noise, float* out) {
  if (useSimd()) return HWY_DYNAMIC_DISPATCH(MidpointRow)(p, q, r, rOffset, n, noise, out);
  for (std::int64_t t = 0; t < n; ++t)
    out[t] = 0.25f * ((p[t] + p[t + 1]) + (q[t] + r[t + rOffset])) + displacement(noise, t);
}

void weightedRow(const float* p0, const float* p1, float wy0, float wy1, float wa, float wb, std::int64_t n,
                 const RowNoise& noise, float* out) {
  if (useSimd()) return HWY_DYNAMIC_DISPATCH(WeightedRow)(p0, p1, wy0, wy1, wa, wb, n, noise, out);
  for (std::int64_t t = 0; t < n; ++t)
    out[t] =
        (wy0 * (wa * p0[t] + wb * p0[t + 1]) + wy1 * (wa * p1[t] + wb * p1[t + 1])) + displacement(noise, t);
}

void interleaveRow(const float* even, const float* odd, std::int64_t pairs, float* out) {
  if (useSimd()) return HWY_DYNAMIC_DISPATCH(InterleaveRow)(even, odd, pairs, out);
  for (std::int64_t t = 0; t < pairs; ++t) {
    out[2 * t] = even[t];
    out[2 * t + 1] = odd[t];
  }
}

}  // namespace proc::terrain::detail
#endif  // HWY_ONCE
