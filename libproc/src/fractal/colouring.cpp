#include "proc/fractal/colouring.hpp"

#include <algorithm>
#include <array>
#include <cmath>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "proc/core/color.hpp"
#include "proc/core/enum_names.hpp"

namespace proc::fractal {

namespace {
constexpr auto kColouringNames = enumNames<Colouring>({{Colouring::kSmooth, "smooth"},
                                                       {Colouring::kHistogram, "histogram"},
                                                       {Colouring::kDistance, "distance"}});
}  // namespace

std::optional<Colouring> parseColouring(std::string_view name) { return kColouringNames.parse(name); }

std::vector<float> iterationCdf(const Grid<float>& count, int maxIterations) {
  std::vector<double> hist(std::size_t(maxIterations) + 1, 0.0);
  for (std::int64_t k = 0; k < count.size(); ++k)
    if (count.data()[k] >= 0) hist[std::size_t(std::min<float>(count.data()[k], float(maxIterations)))] += 1;
  double acc = 0, all = 0;
  for (double v : hist) all += v;
  std::vector<float> cdf(hist.size());
  for (std::size_t k = 0; k < hist.size(); ++k) acc += hist[k], cdf[k] = all > 0 ? float(acc / all) : 0.0f;
  return cdf;
}

vec3 shadeSample(const EscapeImage& img, std::int64_t i, std::int64_t j, const noise::Ramp& ramp,
                 Colouring colouring, const std::vector<float>& cdf, int maxIterations) {
  const float n = img.count(i, j);
  if (!img.root.empty()) {
    const std::uint8_t r = img.root(i, j);
    if (r == 255) return vec3(0.0f);
    const double t = (double(r) + 0.5) / double(std::max<std::size_t>(img.roots.size(), 1));
    const float shade = float(std::exp(-0.08 * double(n)));
    return ramp.at(t) * (0.25f + 0.75f * shade);
  }
  if (n < 0) return vec3(0.0f);
  if (colouring == Colouring::kHistogram)
    return ramp.at(cdf[std::size_t(std::clamp<int>(int(n), 0, maxIterations))]);
  if (colouring == Colouring::kDistance) {
    const float d = img.distance(i, j);
    return ramp.at(std::clamp(std::pow(double(std::max(d, 0.0f)) / 4.0, 0.35), 0.0, 1.0));
  }
  const double nu = img.smooth.empty() ? double(n) : double(img.smooth(i, j));
  double t = std::log1p(std::max(nu, 0.0)) * 0.45;
  t -= std::floor(t);
  return ramp.at(1.0 - std::abs(2.0 * t - 1.0));
}

std::vector<std::uint8_t> colourEscape(const EscapeImage& src, int n, const noise::Ramp& ramp, Colouring mode,
                                       int maxIterations) {
  const std::int64_t w = src.count.width() / n, h = src.count.height() / n;
  std::vector<float> cdf;
  if (mode == Colouring::kHistogram) cdf = iterationCdf(src.count, maxIterations);
  std::vector<std::uint8_t> bytes(std::size_t(w * h * 3));
  // Smooth colouring at one sample per pixel: the ramp is periodic in
  // log(1 + ν), so its 8-bit colours are tabulated once (4096 steps per
  // period) instead of evaluated per pixel.
  std::vector<std::array<std::uint8_t, 3>> lut;
  const bool tabulated = n == 1 && mode == Colouring::kSmooth && src.root.empty();
  if (tabulated) {
    lut.resize(4097);
    for (std::size_t k = 0; k <= 4096; ++k) {
      const double x = double(k) / 4096;
      const vec3 c = ramp.at(1.0 - std::abs(2.0 * x - 1.0));
      for (int q = 0; q < 3; ++q) lut[k][std::size_t(q)] = linearToSrgbCode(c[q]);
    }
  }
  tbb::parallel_for(tbb::blocked_range<std::int64_t>(0, h), [&](const tbb::blocked_range<std::int64_t>& r) {
    if (tabulated) {
      for (std::int64_t j = r.begin(); j < r.end(); ++j)
        for (std::int64_t i = 0; i < w; ++i) {
          std::uint8_t* out = bytes.data() + std::size_t((j * w + i) * 3);
          if (src.count(i, j) < 0) {
            out[0] = out[1] = out[2] = 0;
            continue;
          }
          const double nu = src.smooth.empty() ? double(src.count(i, j)) : double(src.smooth(i, j));
          double phase = std::log1p(std::max(nu, 0.0)) * 0.45;
          phase -= std::floor(phase);
          const auto& c = lut[std::size_t(phase * 4096 + 0.5)];
          out[0] = c[0], out[1] = c[1], out[2] = c[2];
        }
      return;
    }
    for (std::int64_t j = r.begin(); j < r.end(); ++j)
      for (std::int64_t i = 0; i < w; ++i) {
        vec3 c(0.0f);
        for (int b = 0; b < n; ++b)
          for (int a = 0; a < n; ++a)
            c += shadeSample(src, i * n + a, j * n + b, ramp, mode, cdf, maxIterations);
        c /= float(n * n);
        for (int k = 0; k < 3; ++k) bytes[std::size_t((j * w + i) * 3 + k)] = linearToSrgbCode(c[k]);
      }
  });
  return bytes;
}

std::vector<float> colourDensity(const Grid<float>& density, const noise::Ramp& ramp) {
  std::vector<float> rgb(std::size_t(density.size()) * 3);
  for (std::int64_t i = 0; i < density.size(); ++i) {
    const vec3 c = ramp.at(double(density.data()[i]));
    for (int k = 0; k < 3; ++k) rgb[std::size_t(i * 3 + k)] = c[k];
  }
  return rgb;
}

}  // namespace proc::fractal
