// Colouring of escape-time images and of densities through a colour ramp
// (noise::Ramp): the colour images `proc fractal` writes.
//   smooth     ramp(1 − |2t − 1|), t = frac(0.45·log(1 + ν)): a ramp period per
//              factor e^(1/0.45) of the continuous count ν (the count without one)
//   histogram  ramp(CDF(n)): the fraction of escaped samples with count ≤ n
//   distance   ramp(clamp((d/4)^0.35, 0, 1)), d the exterior distance in pixels
// Inside (count −1) is black. Newton basins colour by root index (the ramp at
// (k + 0.5)/roots), darkened by exp(−0.08·n) to 25 %; no root: black.
#pragma once
#include <cstdint>
#include <optional>
#include <string_view>
#include <vector>

#include "proc/core/grid.hpp"
#include "proc/core/types.hpp"
#include "proc/fractal/escape_time.hpp"
#include "proc/noise/texture.hpp"

namespace proc::fractal {

enum class Colouring { kSmooth, kHistogram, kDistance };
/// "smooth", "histogram", "distance"; nullopt otherwise.
std::optional<Colouring> parseColouring(std::string_view name);

/// Cumulative distribution of the escaped samples' counts: cdf[n] for n = 0 …
/// maxIterations (counts above are binned at maxIterations, −1 ignored); all
/// 0 when nothing escaped. One pass over `count`.
std::vector<float> iterationCdf(const Grid<float>& count, int maxIterations);

/// Linear RGB of sample (i, j) of `image` as the header describes. `cdf`
/// (from iterationCdf) is read only for kHistogram; kDistance needs
/// image.distance. i, j must be inside the image.
vec3 shadeSample(const EscapeImage& image, std::int64_t i, std::int64_t j, const noise::Ramp& ramp,
                 Colouring colouring, const std::vector<float>& cdf, int maxIterations);

/// The colour image of `samples` rendered at n×n samples per pixel
/// (samplesPerSide = n ≥ 1): a (W/n)×(H/n) image, each pixel the mean of its
/// n×n samples' linear colours, as 8-bit sRGB codes (linearToSrgbCode),
/// out[(y·width + x)·3 + c]. Smooth colouring at n = 1 (no Newton roots) is
/// looked up in a 4097-entry table of 8-bit colours over one ramp period
/// (nearest entry) instead of evaluated per pixel. Parallel over rows (TBB);
/// the result does not depend on the thread count.
std::vector<std::uint8_t> colourEscape(const EscapeImage& samples, int samplesPerSide,
                                       const noise::Ramp& ramp, Colouring colouring, int maxIterations);

/// Linear RGB of each cell through the ramp (ramp.at(value), so values are
/// clamped to [0, 1]): out[(y·width + x)·3 + c]. For densities (IFS).
std::vector<float> colourDensity(const Grid<float>& density, const noise::Ramp& ramp);

}  // namespace proc::fractal
