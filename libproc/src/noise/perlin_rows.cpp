// Highway versions of the Perlin row kernel; see perlin_rows.hpp.
#include "noise/perlin_rows.hpp"

#include <cstring>

#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "noise/perlin_rows.cpp"
#include <hwy/foreach_target.h>  // IWYU pragma: keep
#include <hwy/highway.h>

HWY_BEFORE_NAMESPACE();
namespace proc::noise::detail {
namespace HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

// The float path may use fused multiply-adds (it is compared with the double
// path within a tolerance, never bit for bit); MulAdd is an FMA where the
// target has one.
template <class DF>
HWY_INLINE hn::Vec<DF> Fade(DF df, hn::Vec<DF> t) {
  const auto inner = hn::MulAdd(t, hn::MulAdd(t, hn::Set(df, 6.0f), hn::Set(df, -15.0f)), hn::Set(df, 10.0f));
  return hn::Mul(hn::Mul(hn::Mul(t, t), t), inner);
}

template <class V>
HWY_INLINE V Lerp(V t, V a, V b) {
  return hn::MulAdd(t, hn::Sub(b, a), a);
}

// Unpacks corner coefficients and evaluates g_x·fx + yz.
template <class DF, class VU>
HWY_INLINE hn::Vec<DF> Corner(DF df, VU packed, hn::Vec<DF> fx) {
  const hn::RebindToUnsigned<DF> du;
  const hn::RebindToSigned<DF> di;
  const auto gx = hn::Sub(hn::ConvertTo(df, hn::BitCast(di, hn::And(packed, hn::Set(du, 3u)))), hn::Set(df, 1.0f));
  const auto yz = hn::BitCast(df, hn::And(packed, hn::Set(du, ~3u)));
  return hn::MulAdd(gx, fx, yz);
}

inline float unpackGx(std::uint32_t p) { return float(int(p & 3u)) - 1.0f; }
inline float unpackYz(std::uint32_t p) {
  p &= ~3u;
  float f;
  std::memcpy(&f, &p, sizeof f);
  return f;
}

void PerlinRowImpl(const PerlinRow& row, const Chunk* chunks, int chunkCount, float* out) {
  const hn::ScalableTag<float> df;
  const hn::RebindToUnsigned<decltype(df)> du;
  const hn::RebindToSigned<decltype(df)> di;
#if HWY_TARGET != HWY_SCALAR
  const hn::Half<decltype(di)> dih;
  const hn::Repartition<std::int64_t, decltype(di)> d64;
#endif
  const int lanes = int(hn::Lanes(df));
  const auto one = hn::Set(df, 1.0f);
  const auto v = hn::Set(df, row.v), w = hn::Set(df, row.w);
  const auto mask = hn::Set(di, std::int32_t(row.indexMask));
  const auto iota = hn::Iota(df, 0.0f);
  HWY_ALIGN float tmp[64];
  for (int c = 0; c < chunkCount; ++c) {
    const Chunk& ch = chunks[c];
    const auto t = hn::Add(hn::Set(df, ch.frac), hn::Mul(iota, hn::Set(df, ch.step)));
    hn::Vec<decltype(df)> result;
    if (ch.singleCell) {
      // One cell for the whole vector: corner coefficients are scalars.
      const std::uint32_t i = std::uint32_t(ch.base) & row.indexMask;
      const auto fx = t, fx1 = hn::Sub(t, one), u = Fade(df, fx);
      auto corner = [&](std::uint32_t p, hn::Vec<decltype(df)> f) {
        return hn::MulAdd(hn::Set(df, unpackGx(p)), f, hn::Set(df, unpackYz(p)));
      };
      auto layer = [&](int zc) {
        const std::uint64_t p0 = row.pair[0][zc][i], p1 = row.pair[1][zc][i];
        return Lerp(v, Lerp(u, corner(std::uint32_t(p0), fx), corner(std::uint32_t(p0 >> 32), fx1)),
                    Lerp(u, corner(std::uint32_t(p1), fx), corner(std::uint32_t(p1 >> 32), fx1)));
      };
      result = layer(0);
      if (row.layers == 2) result = Lerp(w, result, layer(1));
    } else {
      const auto cell = hn::Floor(t);
      const auto fx = hn::Sub(t, cell), fx1 = hn::Sub(fx, one), u = Fade(df, fx);
      const auto i = hn::And(hn::Add(hn::ConvertTo(di, cell), hn::Set(di, ch.base)), mask);
#if HWY_TARGET == HWY_SCALAR
      // One lane: plain loads.
      const std::uint32_t index = std::uint32_t(hn::GetLane(i));
      auto layer = [&](int zc) {
        hn::Vec<decltype(df)> yCorner[2];
        for (int b = 0; b < 2; ++b) {
          const std::uint64_t p = row.pair[b][zc][index];
          yCorner[b] = Lerp(u, Corner(df, hn::Set(du, std::uint32_t(p)), fx), Corner(df, hn::Set(du, std::uint32_t(p >> 32)), fx1));
        }
        return Lerp(v, yCorner[0], yCorner[1]);
      };
#else
      const auto iLo = hn::PromoteTo(d64, hn::LowerHalf(dih, i));
      const auto iHi = hn::PromoteTo(d64, hn::UpperHalf(dih, i));
      auto layer = [&](int zc) {
        // Two 64-bit gathers per corner pair, then split into x0 and x1 corners.
        hn::Vec<decltype(df)> yCorner[2];
        for (int b = 0; b < 2; ++b) {
          const auto* table = reinterpret_cast<const std::int64_t*>(row.pair[b][zc]);
          const auto lo = hn::BitCast(du, hn::GatherIndex(d64, table, iLo));
          const auto hi = hn::BitCast(du, hn::GatherIndex(d64, table, iHi));
          const auto c0 = Corner(df, hn::ConcatEven(du, hi, lo), fx);
          const auto c1 = Corner(df, hn::ConcatOdd(du, hi, lo), fx1);
          yCorner[b] = Lerp(u, c0, c1);
        }
        return Lerp(v, yCorner[0], yCorner[1]);
      };
#endif
      result = layer(0);
      if (row.layers == 2) result = Lerp(w, result, layer(1));
    }
    if (ch.count == lanes) {
      hn::StoreU(result, df, out);
    } else {
      hn::Store(result, df, tmp);
      for (int q = 0; q < ch.count; ++q) out[q] = tmp[q];
    }
    out += ch.count;
  }
}

int LanesImpl() { return int(hn::Lanes(hn::ScalableTag<float>())); }

}  // namespace HWY_NAMESPACE
}  // namespace proc::noise::detail
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace proc::noise::detail {
HWY_EXPORT(PerlinRowImpl);
HWY_EXPORT(LanesImpl);

void perlinRow(const PerlinRow& row, const Chunk* chunks, int chunkCount, float* out) {
  HWY_DYNAMIC_DISPATCH(PerlinRowImpl)(row, chunks, chunkCount, out);
}
int perlinLanes() { return HWY_DYNAMIC_DISPATCH(LanesImpl)(); }
}  // namespace proc::noise::detail
#endif
