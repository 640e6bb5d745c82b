// Highway versions of the Perlin row kernel; see perlin_rows.hpp.
#include "perlin_rows.hpp"

#include <cstring>

#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "perlin_rows.cpp"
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
  const auto gx =
      hn::Sub(hn::ConvertTo(df, hn::BitCast(di, hn::And(packed, hn::Set(du, 3u)))), hn::Set(df, 1.0f));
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
        const std::uint32_t* t0 = row.corner[0][zc];
        const std::uint32_t* t1 = row.corner[1][zc];
        return Lerp(v, Lerp(u, corner(t0[i], fx), corner(t0[i + 1], fx1)),
                    Lerp(u, corner(t1[i], fx), corner(t1[i + 1], fx1)));
      };
      result = layer(0);
      if (row.layers == 2) result = Lerp(w, result, layer(1));
    } else {
      const auto cell = hn::Floor(t);
      const auto fx = hn::Sub(t, cell), fx1 = hn::Sub(fx, one), u = Fade(df, fx);
      const auto k = hn::ConvertTo(di, cell);
      // Fetch the x0 and x1 corners of every lane from one corner table.
      auto fetch = [&](const std::uint32_t* table, hn::Vec<decltype(du)>& c0, hn::Vec<decltype(du)>& c1) {
#if HWY_TARGET == HWY_AVX3 || HWY_TARGET == HWY_AVX3_DL
        if (ch.span <= 30) {
          // The vector covers at most 31 consecutive entries: two loads and
          // in-register lookups instead of gathers.
          const std::uint32_t base = std::uint32_t(ch.base) & row.indexMask;
          const auto lo = hn::LoadU(du, table + base), hi = hn::LoadU(du, table + base + 16);
          c0 = hn::Vec<decltype(du)>{_mm512_permutex2var_epi32(lo.raw, k.raw, hi.raw)};
          c1 = hn::Vec<decltype(du)>{
              _mm512_permutex2var_epi32(lo.raw, hn::Add(k, hn::Set(di, 1)).raw, hi.raw)};
          return;
        }
#endif
        const auto i0 = hn::And(hn::Add(k, hn::Set(di, ch.base)), mask);
        const auto* t32 = reinterpret_cast<const std::int32_t*>(table);
        c0 = hn::BitCast(du, hn::GatherIndex(di, t32, i0));
        c1 = hn::BitCast(du, hn::GatherIndex(di, t32, hn::Add(i0, hn::Set(di, 1))));
      };
#if HWY_TARGET == HWY_AVX3 || HWY_TARGET == HWY_AVX3_DL
      if (row.codes) {
        // Two gathers fetch the gradient codes of all four (b, c) corners at
        // x0 and x1; 16-entry in-register lookups turn codes into coefficients.
        const auto i0 = hn::And(hn::Add(k, hn::Set(di, ch.base)), mask);
        const auto* c32 = reinterpret_cast<const std::int32_t*>(row.codes);
        const auto codes0 = hn::BitCast(du, hn::GatherIndex(di, c32, i0));
        const auto codes1 = hn::BitCast(du, hn::GatherIndex(di, c32, hn::Add(i0, hn::Set(di, 1))));
        const auto nibble = hn::Set(du, 15u);
        auto coef = [&](int slot, hn::Vec<decltype(du)> code) {
          const auto table = hn::LoadU(du, row.coefficients + 16 * slot);
          return hn::TableLookupLanes(table, hn::IndicesFromVec(du, hn::And(code, nibble)));
        };
        auto pair = [&](int slot, hn::Vec<decltype(du)> a, hn::Vec<decltype(du)> b) {
          return Lerp(u, Corner(df, coef(slot, a), fx), Corner(df, coef(slot, b), fx1));
        };
        // Byte 2b + c: (b, c) = (0, 0) 0, (0, 1) 8, (1, 0) 16, (1, 1) 24.
        const auto y0 = pair(0, codes0, codes1);
        const auto y1 = pair(2, hn::ShiftRight<16>(codes0), hn::ShiftRight<16>(codes1));
        result = Lerp(v, y0, y1);
        if (row.layers == 2) {
          const auto z0 = pair(1, hn::ShiftRight<8>(codes0), hn::ShiftRight<8>(codes1));
          const auto z1 = pair(3, hn::ShiftRight<24>(codes0), hn::ShiftRight<24>(codes1));
          result = Lerp(w, result, Lerp(v, z0, z1));
        }
      } else
#endif
      {
        auto layer = [&](int zc) {
          hn::Vec<decltype(df)> yCorner[2];
          for (int b = 0; b < 2; ++b) {
            hn::Vec<decltype(du)> c0, c1;
            fetch(row.corner[b][zc], c0, c1);
            yCorner[b] = Lerp(u, Corner(df, c0, fx), Corner(df, c1, fx1));
          }
          return Lerp(v, yCorner[0], yCorner[1]);
        };
        result = layer(0);
        if (row.layers == 2) result = Lerp(w, result, layer(1));
      }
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

bool HasCodedImpl() {
#if HWY_TARGET == HWY_AVX3 || HWY_TARGET == HWY_AVX3_DL
  return true;
#else
  return false;
#endif
}

}  // namespace HWY_NAMESPACE
}  // namespace proc::noise::detail
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace proc::noise::detail {
HWY_EXPORT(PerlinRowImpl);
HWY_EXPORT(LanesImpl);
HWY_EXPORT(HasCodedImpl);

void perlinRow(const PerlinRow& row, const Chunk* chunks, int chunkCount, float* out) {
  HWY_DYNAMIC_DISPATCH(PerlinRowImpl)(row, chunks, chunkCount, out);
}
int perlinLanes() { return HWY_DYNAMIC_DISPATCH(LanesImpl)(); }
bool perlinHasCodedPath() { return HWY_DYNAMIC_DISPATCH(HasCodedImpl)(); }
}  // namespace proc::noise::detail
#endif
