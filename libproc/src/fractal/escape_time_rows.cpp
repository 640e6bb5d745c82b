// SIMD rows of the Mandelbrot and Julia iterations (Highway, runtime
// dispatch). Bit-identical to the scalar loop: the same operations in the
// same order, no fused multiply-add.
#include "escape_time_rows.hpp"

#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "escape_time_rows.cpp"
#include <hwy/foreach_target.h>  // IWYU pragma: keep
#include <hwy/highway.h>

HWY_BEFORE_NAMESPACE();
namespace proc::fractal {
namespace HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

void EscapeRowImpl(const EscapeRow& row, RowOutput& out) {
  const hn::ScalableTag<double> d;
  const std::int64_t N = std::int64_t(hn::Lanes(d));
  const auto four = hn::Set(d, 4.0), two = hn::Set(d, 2.0), quarter = hn::Set(d, 0.25);
  const auto sixteenth = hn::Set(d, 1.0 / 16), one = hn::Set(d, 1.0), minusOne = hn::Set(d, -1.0);
  HWY_ALIGN double lane[HWY_MAX_BYTES / 8];
  for (std::int64_t i = 0; i < N; ++i) lane[i] = double(i);
  const auto laneIndex = hn::Load(d, lane);
  std::int64_t iterations = 0;
  for (std::int64_t x0 = 0; x0 < row.width; x0 += N) {
    // Pixel centres of this chunk (lanes past the row's end repeat the last pixel).
    const auto ix = hn::Min(hn::Add(hn::Set(d, double(x0)), laneIndex), hn::Set(d, double(row.width - 1)));
    // c = centre + (i + 0.5 − W/2)·step, in that order.
    const auto px =
        hn::Add(hn::Set(d, row.cx),
                hn::Mul(hn::Sub(hn::Add(ix, hn::Set(d, 0.5)), hn::Set(d, row.halfW)), hn::Set(d, row.step)));
    const auto py = hn::Set(d, row.y);
    auto cx = row.julia ? hn::Set(d, row.jx) : px;
    auto cy = row.julia ? hn::Set(d, row.jy) : py;
    auto x = row.julia ? px : hn::Zero(d);
    auto y = row.julia ? py : hn::Zero(d);
    auto count = minusOne;
    auto ex = hn::Zero(d), ey = hn::Zero(d);
    auto active = hn::Gt(one, hn::Zero(d));  // all true
    auto period = hn::Lt(one, hn::Zero(d));  // all false
    if (row.julia) {
      // n = 0 counts for Julia sets: |z_0| > 2.
      const auto esc = hn::Gt(hn::Add(hn::Mul(x, x), hn::Mul(y, y)), four);
      count = hn::IfThenElse(esc, hn::Zero(d), count);
      ex = hn::IfThenElse(esc, x, ex), ey = hn::IfThenElse(esc, y, ey);
      active = hn::AndNot(esc, active);
    } else if (row.interiorChecks) {
      // Main cardioid and period-2 bulb.
      const auto xq = hn::Sub(cx, quarter);
      const auto q = hn::Add(hn::Mul(xq, xq), hn::Mul(cy, cy));
      const auto inCardioid = hn::Le(hn::Mul(q, hn::Add(q, xq)), hn::Mul(quarter, hn::Mul(cy, cy)));
      const auto x1 = hn::Add(cx, one);
      const auto inBulb = hn::Le(hn::Add(hn::Mul(x1, x1), hn::Mul(cy, cy)), sixteenth);
      const auto inside = hn::Or(inCardioid, inBulb);
      active = hn::AndNot(inside, active);
      HWY_ALIGN double m[HWY_MAX_BYTES / 8];
      hn::Store(hn::IfThenElseZero(inside, one), d, m);
      for (std::int64_t i = 0; i < N && x0 + i < row.width; ++i) out.interiorByTest += m[i] != 0;
    }
    auto sx = x, sy = y;
    std::int64_t checkAt = 1;
    for (std::int64_t n = 1; n <= row.maxIterations && !hn::AllFalse(d, active); ++n) {
      const auto nx = hn::Add(hn::Sub(hn::Mul(x, x), hn::Mul(y, y)), cx);
      y = hn::Add(hn::Mul(hn::Mul(two, x), y), cy);
      x = nx;
      const auto esc = hn::And(hn::Gt(hn::Add(hn::Mul(x, x), hn::Mul(y, y)), four), active);
      count = hn::IfThenElse(esc, hn::Set(d, double(n)), count);
      ex = hn::IfThenElse(esc, x, ex), ey = hn::IfThenElse(esc, y, ey);
      active = hn::AndNot(esc, active);
      iterations += N;
      if (row.interiorChecks) {
        // Brent's periodicity check: an orbit that returns exactly to a
        // saved point is periodic, never escapes.
        const auto same = hn::And(hn::And(hn::Eq(x, sx), hn::Eq(y, sy)), active);
        period = hn::Or(period, same);
        active = hn::AndNot(same, active);
        if (n == checkAt) {
          sx = x, sy = y;
          checkAt *= 2;
        }
      }
    }
    HWY_ALIGN double c[HWY_MAX_BYTES / 8], zx[HWY_MAX_BYTES / 8], zy[HWY_MAX_BYTES / 8],
        pm[HWY_MAX_BYTES / 8];
    hn::Store(count, d, c);
    hn::Store(ex, d, zx);
    hn::Store(ey, d, zy);
    hn::Store(hn::IfThenElseZero(period, one), d, pm);
    for (std::int64_t i = 0; i < N && x0 + i < row.width; ++i) {
      out.count[x0 + i] = float(c[i]);
      out.zx[x0 + i] = zx[i];
      out.zy[x0 + i] = zy[i];
      out.interiorByPeriod += pm[i] != 0;
    }
  }
  out.iterations += iterations;
}

int LanesImpl() { return int(hn::Lanes(hn::ScalableTag<double>())); }

}  // namespace HWY_NAMESPACE
}  // namespace proc::fractal
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace proc::fractal {
HWY_EXPORT(EscapeRowImpl);
HWY_EXPORT(LanesImpl);
void escapeRowSimd(const EscapeRow& row, RowOutput& out) { HWY_DYNAMIC_DISPATCH(EscapeRowImpl)(row, out); }
int escapeLanes() { return HWY_DYNAMIC_DISPATCH(LanesImpl)(); }
}  // namespace proc::fractal
#endif
