#include "proc/terrain/analysis.hpp"

#include <algorithm>
#include <cmath>
#include <complex>
#include <vector>

#include <kiss_fftnd.h>
#include <tbb/parallel_for.h>

#include "proc/core/error.hpp"
#include "proc/core/rng.hpp"
#include "proc/core/student_t.hpp"

namespace proc::terrain {

namespace {

// Least-squares slope of y against x.
double fitSlope(const std::vector<double>& x, const std::vector<double>& y) {
  PROC_CHECK(x.size() == y.size() && x.size() >= 2);
  double mx = 0, my = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    mx += x[i];
    my += y[i];
  }
  mx /= double(x.size());
  my /= double(y.size());
  double sxy = 0, sxx = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    sxy += (x[i] - mx) * (y[i] - my);
    sxx += (x[i] - mx) * (x[i] - mx);
  }
  return sxy / sxx;
}

}  // namespace

std::optional<StructureFunctionFit> structureFunctionFit(const Grid<float>& h, std::int64_t pairsPerLag,
                                                         std::uint64_t seed) {
  const std::int64_t side = std::min(h.width(), h.height());
  StructureFunctionFit fit;
  for (std::int64_t r = 2; r <= side / 8; r *= 2) fit.lags.push_back(r);
  if (fit.lags.size() < 3 || pairsPerLag < 2) return std::nullopt;
  fit.pairsPerLag = pairsPerLag;
  std::vector<double> logR, logS;
  // Pairs come in runs of up to 256 consecutive first points along a row, so
  // the reads stream through the cache; runs alternate between the axes.
  // One task per lag, each summed in a fixed order: the same bits for any
  // thread count.
  const std::int64_t runLength = std::min<std::int64_t>(256, side / 2);
  fit.structure.assign(fit.lags.size(), 0.0);
  tbb::parallel_for(std::size_t{0}, fit.lags.size(), [&](std::size_t li) {
    const std::int64_t r = fit.lags[li];
    double sum = 0;
    for (std::int64_t run = 0, done = 0; done < pairsPerLag; ++run) {
      const bool alongX = (run & 1) == 0;
      const std::int64_t n = std::min(runLength, pairsPerLag - done);
      const std::uint64_t bits = rng::hash(seed, r, run, 0x5F);
      // Two 32-bit uniforms → the run's first point, where the run and p + r fit.
      const std::int64_t spanX = h.width() - runLength - (alongX ? r : 0) + 1;
      const std::int64_t spanY = h.height() - (alongX ? 0 : r);
      const auto x0 = std::int64_t(((bits & 0xFFFFFFFFu) * std::uint64_t(spanX)) >> 32);
      const auto y = std::int64_t(((bits >> 32) * std::uint64_t(spanY)) >> 32);
      const float* a = h.row(y) + x0;
      const float* b = alongX ? a + r : h.row(y + r) + x0;
      // Sixteen interleaved float partial sums of at most 16 terms each
      // (vectorisable without reassociation), added up in double per run.
      float lane[16] = {};
      std::int64_t k = 0;
      for (; k + 16 <= n; k += 16)
        for (int l = 0; l < 16; ++l) {
          const float diff = b[k + l] - a[k + l];
          lane[l] += diff * diff;
        }
      double runSum = 0;
      for (; k < n; ++k) runSum += double(b[k] - a[k]) * double(b[k] - a[k]);
      for (const float v : lane) runSum += double(v);
      sum += runSum;
      done += n;
    }
    fit.structure[li] = sum / double(pairsPerLag);
  });
  for (std::size_t li = 0; li < fit.lags.size(); ++li) {
    const double s = fit.structure[li];
    if (!(s > 0) || !std::isfinite(s)) return std::nullopt;
    logR.push_back(std::log(double(fit.lags[li])));
    logS.push_back(std::log(s));
  }
  const double slope = fitSlope(logR, logS);
  const std::size_t m = logR.size();
  double mx = 0, my = 0;
  for (std::size_t i = 0; i < m; ++i) mx += logR[i] / double(m), my += logS[i] / double(m);
  double rss = 0, sxx = 0;
  for (std::size_t i = 0; i < m; ++i) {
    const double e = logS[i] - (my + slope * (logR[i] - mx));
    rss += e * e;
    sxx += (logR[i] - mx) * (logR[i] - mx);
  }
  fit.hurst = 0.5 * slope;
  fit.standardError = 0.5 * std::sqrt(rss / double(m - 2) / sxx);
  fit.confidence = studentT975(int(m) - 2) * fit.standardError;
  return fit;
}

double hurstFromStructureFunction(const Grid<float>& h, std::int64_t minLag, std::int64_t maxLag) {
  if (minLag < 1 || maxLag <= minLag || maxLag >= std::min(h.width(), h.height()))
    throwInput("structure function lags ", minLag, "…", maxLag, " do not fit a ", h.width(), "x", h.height(),
               " grid");
  // Lags spaced evenly in log d (four per octave), so every scale weighs the same.
  std::vector<std::int64_t> lags;
  for (double d = double(minLag); d <= double(maxLag) + 0.5; d *= std::pow(2.0, 0.25)) {
    const auto lag = static_cast<std::int64_t>(std::lround(d));
    if (lags.empty() || lag != lags.back()) lags.push_back(lag);
  }
  std::vector<double> logD, logS;
  for (const std::int64_t d : lags) {
    double sum = 0;
    std::int64_t count = 0;
    for (std::int64_t y = 0; y < h.height(); ++y) {
      const float* row = h.row(y);
      for (std::int64_t x = 0; x + d < h.width(); ++x) {
        const double diff = double(row[x + d]) - double(row[x]);
        sum += diff * diff;
      }
      count += h.width() - d;
    }
    for (std::int64_t y = 0; y + d < h.height(); ++y) {
      const float* a = h.row(y);
      const float* b = h.row(y + d);
      for (std::int64_t x = 0; x < h.width(); ++x) {
        const double diff = double(b[x]) - double(a[x]);
        sum += diff * diff;
      }
      count += h.width();
    }
    logD.push_back(std::log(double(d)));
    logS.push_back(std::log(sum / double(count)));
  }
  return 0.5 * fitSlope(logD, logS);
}

double hurstFromSpectrum(const Grid<float>& h, double kMin, double kMax) {
  std::int64_t m = 1;
  while (m * 2 <= std::min(h.width(), h.height())) m *= 2;
  if (m < 16 || kMin < 1 || kMax > double(m) / 2 || kMax <= kMin)
    throwInput("spectrum range ", kMin, "…", kMax, " does not fit a ", m, "² window");
  const std::int64_t x0 = (h.width() - m) / 2;
  const std::int64_t y0 = (h.height() - m) / 2;
  double mean = 0;
  for (std::int64_t y = 0; y < m; ++y)
    for (std::int64_t x = 0; x < m; ++x) mean += h(x0 + x, y0 + y);
  mean /= double(m * m);

  std::vector<double> hann(static_cast<std::size_t>(m));
  for (std::int64_t i = 0; i < m; ++i)
    hann[i] = 0.5 - 0.5 * std::cos(2.0 * M_PI * (double(i) + 0.5) / double(m));
  std::vector<kiss_fft_cpx> in(static_cast<std::size_t>(m * m)), out(in.size());
  for (std::int64_t y = 0; y < m; ++y)
    for (std::int64_t x = 0; x < m; ++x)
      in[y * m + x] = {float((h(x0 + x, y0 + y) - mean) * hann[x] * hann[y]), 0.0f};
  const int dims[2] = {int(m), int(m)};
  kiss_fftnd_cfg cfg = kiss_fftnd_alloc(dims, 2, 0, nullptr, nullptr);
  PROC_CHECK(cfg != nullptr);
  kiss_fftnd(cfg, in.data(), out.data());
  kiss_fft_free(cfg);

  const auto bins = static_cast<std::size_t>(m / 2 + 1);
  std::vector<double> power(bins, 0.0), counts(bins, 0.0);
  for (std::int64_t ky = 0; ky < m; ++ky) {
    const double fy = double(ky < m / 2 ? ky : ky - m);
    for (std::int64_t kx = 0; kx < m; ++kx) {
      const double fx = double(kx < m / 2 ? kx : kx - m);
      const auto bin = static_cast<std::size_t>(std::lround(std::sqrt(fx * fx + fy * fy)));
      if (bin >= bins) continue;
      const kiss_fft_cpx c = out[ky * m + kx];
      power[bin] += double(c.r) * c.r + double(c.i) * c.i;
      counts[bin] += 1;
    }
  }
  std::vector<double> logK, logP;
  for (std::size_t k = 1; k < bins; ++k) {
    if (double(k) < kMin || double(k) > kMax || counts[k] == 0 || power[k] <= 0) continue;
    logK.push_back(std::log(double(k)));
    logP.push_back(std::log(power[k] / counts[k]));
  }
  const double beta = -fitSlope(logK, logP);
  return (beta - 2.0) / 2.0;
}

double creaseScore(const Grid<float>& h, std::int64_t worldX0, std::int64_t worldY0) {
  auto onLine = [](std::int64_t world) { return world != 0 && (world & 7) == 0; };
  double lineSum = 0, allSum = 0;
  std::int64_t lineCount = 0, allCount = 0;
  // Across rows: second difference in y at interior rows.
  for (std::int64_t y = 1; y + 1 < h.height(); ++y) {
    const float* a = h.row(y - 1);
    const float* b = h.row(y);
    const float* c = h.row(y + 1);
    double sum = 0;
    for (std::int64_t x = 0; x < h.width(); ++x) {
      const double d2 = double(a[x]) - 2.0 * double(b[x]) + double(c[x]);
      sum += d2 * d2;
    }
    allSum += sum;
    allCount += h.width();
    if (onLine(worldY0 + y)) {
      lineSum += sum;
      lineCount += h.width();
    }
  }
  // Across columns: second difference in x at interior columns.
  for (std::int64_t y = 0; y < h.height(); ++y) {
    const float* r = h.row(y);
    for (std::int64_t x = 1; x + 1 < h.width(); ++x) {
      const double d2 = double(r[x - 1]) - 2.0 * double(r[x]) + double(r[x + 1]);
      allSum += d2 * d2;
      ++allCount;
      if (onLine(worldX0 + x)) {
        lineSum += d2 * d2;
        ++lineCount;
      }
    }
  }
  if (lineCount == 0 || allSum == 0) return 1.0;
  return (lineSum / double(lineCount)) / (allSum / double(allCount));
}

}  // namespace proc::terrain
