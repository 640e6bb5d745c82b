#include "proc/fractal/drawing.hpp"

#include <algorithm>
#include <cmath>
#include <tuple>
#include <type_traits>

#include <glm/common.hpp>
#include <glm/geometric.hpp>

#include "proc/core/error.hpp"
#include "proc/fractal/geometric.hpp"

namespace proc::fractal {

std::optional<Drawing> drawGeometric(std::string_view kind, int level) {
  Drawing d;
  auto polyline = [&](std::vector<dvec2> line) {
    d.points = samplePolyline(line, 2);
    DrawnPath p;
    p.points = std::move(line);
    d.paths.push_back(std::move(p));
  };
  auto polygons = [&](const auto& shapes) {
    for (const auto& sh : shapes) {
      DrawnPath p;
      p.filled = true;
      if constexpr (std::tuple_size_v<std::decay_t<decltype(sh)>> == 3) {
        p.points = {sh[0], sh[1], sh[2]};
      } else {
        p.points = {sh[0], {sh[1].x, sh[0].y}, sh[1], {sh[0].x, sh[1].y}};
      }
      for (const dvec2& q : p.points) d.points.push_back(q);
      d.paths.push_back(std::move(p));
    }
  };
  if (kind == "koch")
    polyline(kochCurve(level));
  else if (kind == "snowflake")
    polyline(kochSnowflake(level));
  else if (kind == "dragon")
    polyline(heighwayDragon(level));
  else if (kind == "levy")
    polyline(levyCurve(level));
  else if (kind == "sierpinski")
    polygons(sierpinskiTriangle(level));
  else if (kind == "carpet")
    polygons(sierpinskiCarpet(level));
  else if (kind == "cantor")
    polygons(cantorDust(level));
  else
    return std::nullopt;
  return d;
}

Grid<float> rasterise(const Drawing& drawing, std::int64_t w, std::int64_t h) {
  const std::vector<dvec2>& points = drawing.points;
  dvec2 lo = points[0], hi = points[0];
  for (const dvec2& q : points) lo = glm::min(lo, q), hi = glm::max(hi, q);
  const double scale =
      0.96 * std::min(double(w) / std::max(hi.x - lo.x, 1e-300), double(h) / std::max(hi.y - lo.y, 1e-300));
  Grid<float> img(w, h, 1.0f, 1.0);
  const dvec2 mid = (lo + hi) / 2.0;
  auto plot = [&](dvec2 q) {
    const auto x = std::int64_t(std::floor(double(w) / 2 + (q.x - mid.x) * scale));
    const auto y = std::int64_t(std::floor(double(h) / 2 - (q.y - mid.y) * scale));
    if (x >= 0 && y >= 0 && x < w && y < h) img(x, y) = 0.0f;
  };
  for (const DrawnPath& p : drawing.paths) {
    if (p.filled) {
      // Fill by sampling the shape's bounding box in pixel steps.
      dvec2 a = p.points[0], b = p.points[0];
      for (const dvec2& q : p.points) a = glm::min(a, q), b = glm::max(b, q);
      const double step = 0.5 / scale;
      for (double yy = a.y; yy <= b.y; yy += step)
        for (double xx = a.x; xx <= b.x; xx += step) {
          bool inside = true;
          for (std::size_t k = 0; k < p.points.size(); ++k) {
            const dvec2 e = p.points[(k + 1) % p.points.size()] - p.points[k],
                        r = dvec2(xx, yy) - p.points[k];
            inside &= e.x * r.y - e.y * r.x >= -1e-12;
          }
          if (inside) plot({xx, yy});
        }
    } else {
      for (std::size_t k = 0; k + 1 < p.points.size(); ++k) {
        const dvec2 a = p.points[k], b = p.points[k + 1];
        const int n = std::max(1, int(glm::length(b - a) * scale * 2));
        for (int s = 0; s <= n; ++s) plot(a + (b - a) * (double(s) / n));
      }
    }
  }
  return img;
}

std::optional<DimensionCheck> checkDimension(std::string_view kind, int level, const Drawing& drawing,
                                             const DimensionOptions& options) {
  (void)level;  // the drawing is the level's: its finest detail sets the scales
  const bool binary = kind == "sierpinski" || kind == "dragon" || kind == "levy";
  const bool drawn = binary || kind == "koch" || kind == "snowflake" || kind == "carpet" || kind == "cantor";
  if (!drawn || drawing.paths.empty()) return std::nullopt;
  if (!(options.margin > 0) || !(options.largest > 0) || options.sizesPerPeriod < 1 || options.offsets < 1)
    throwInput("dimension check needs a positive margin and fraction, sizes and offsets");
  const double base = binary ? 2.0 : 3.0;
  DimensionCheck c;
  c.similarity = kind == "sierpinski"                   ? std::log(3.0) / std::log(2.0)
                 : kind == "carpet"                     ? std::log(8.0) / std::log(3.0)
                 : (kind == "dragon" || kind == "levy") ? 2.0
                                                        : std::log(4.0) / std::log(3.0);
  dvec2 lo(1e300), hi(-1e300);
  double finest = 1e300;
  for (const DrawnPath& p : drawing.paths) {
    const std::size_t n = p.points.size();
    for (std::size_t k = 0; k < n; ++k) {
      lo = glm::min(lo, p.points[k]), hi = glm::max(hi, p.points[k]);
      if (k + 1 < n || (p.filled && n > 2)) {
        const double len = glm::length(p.points[(k + 1) % n] - p.points[k]);
        if (len > 0) finest = std::min(finest, len);
      }
    }
  }
  const double extent = std::max(hi.x - lo.x, hi.y - lo.y);
  if (!(finest < 1e300) || !(extent > 0)) return std::nullopt;
  c.finestDetail = finest;
  c.boxMax = options.largest * extent;
  const double ratio = c.boxMax / (options.margin * finest);
  c.periods = ratio >= 1 ? int(std::floor(std::log(ratio) / std::log(base) + 1e-9)) : 0;
  if (c.periods < 1) return std::nullopt;
  c.boxMin = c.boxMax / std::pow(base, c.periods);
  c.scales = options.sizesPerPeriod * c.periods + 1;
  const BoxCount b =
      boxCountingDimension(drawing.paths, c.boxMin, c.boxMax, c.scales, options.offsets, options.reduce);
  c.boxCounting = b.dimension;
  c.standardError = b.standardError;
  c.confidence = b.confidence;
  c.logLogSlope = b.logLogSlope;
  c.model = b.model;
  c.shiftsMin = b.shiftsMin, c.shiftsMax = b.shiftsMax;
  return c;
}

}  // namespace proc::fractal
