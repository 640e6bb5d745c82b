#include "proc/fractal/stochastic.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <utility>

#include <glm/common.hpp>

#include "proc/core/enum_names.hpp"
#include "proc/core/error.hpp"
#include "proc/core/format.hpp"
#include "proc/core/input_file.hpp"
#include "proc/core/memory.hpp"
#include "proc/core/rng.hpp"
#include "proc/terrain/diamond_square.hpp"

namespace proc::fractal {

constexpr double kPi = 3.14159265358979323846;

std::vector<dvec2> coastline(int level, double hurst, double sigma, std::uint64_t seed) {
  if (level < 0 || level > 24) throwInput("coastline level ", level, " must be in 0 … 24");
  if (!(hurst >= 0 && hurst <= 1)) throwInput("coastline H ", hurst, " must be in [0, 1]");
  if (!(sigma >= 0 && std::isfinite(sigma))) throwInput("coastline sigma must be finite and >= 0");
  const std::int64_t n = std::int64_t(1) << level;
  std::vector<dvec2> p(std::size_t(n) + 1);
  for (std::int64_t i = 0; i <= n; ++i) p[std::size_t(i)] = {double(i) / double(n), 0.0};
  // Variance of the midpoint's offset at depth k: σ²·(1 − 2^(2H−2))·2^(−2kH)
  // (Saupe's correction keeps the increments' variance ∝ |Δx|^{2H}).
  const double keep = std::sqrt(std::max(0.0, 1.0 - std::pow(2.0, 2 * hurst - 2)));
  for (int k = 0; k < level; ++k) {
    const std::int64_t step = n >> k, half = step / 2;
    const double s = sigma * keep * std::pow(2.0, -double(k) * hurst);
    for (std::int64_t i = 0; i + step <= n; i += step) {
      const std::size_t m = std::size_t(i + half);
      p[m].y =
          0.5 * (p[std::size_t(i)].y + p[std::size_t(i + step)].y) + s * rng::gaussian(seed, i, k, 0xC0A5ull);
    }
  }
  return p;
}

namespace {
constexpr auto kVariationNames = enumNames<Variation>({{Variation::kLinear, "linear"},
                                                       {Variation::kSinusoidal, "sinusoidal"},
                                                       {Variation::kSpherical, "spherical"},
                                                       {Variation::kSwirl, "swirl"},
                                                       {Variation::kHorseshoe, "horseshoe"},
                                                       {Variation::kPolar, "polar"},
                                                       {Variation::kHandkerchief, "handkerchief"},
                                                       {Variation::kHeart, "heart"},
                                                       {Variation::kDisc, "disc"},
                                                       {Variation::kSpiral, "spiral"}});
}  // namespace

std::optional<Variation> parseVariation(std::string_view name) { return kVariationNames.parse(name); }

std::string_view variationNames() {
  static const std::string names = kVariationNames.list();
  return names;
}

Flame parseFlame(std::string_view text, const std::string& file) {
  checkTextInput(text, file);
  // The affine part is an IFS file; `var` and `color` lines are ours. Strip
  // them (keeping line numbers) for parseIfs, then read them.
  std::string ifsText;
  struct Extra {
    int line, col;
    std::string word;
    std::vector<std::string> args;
  };
  std::vector<std::pair<int, Extra>> extras;  // (index of the map it follows, extra)
  int line = 0, maps = 0;
  std::size_t pos = 0;
  while (pos <= text.size()) {
    const std::size_t end = std::min(text.find('\n', pos), text.size());
    std::string raw(text.substr(pos, end - pos));
    ++line;
    pos = end + 1;
    std::string body = raw.substr(0, raw.find('#'));
    std::istringstream words(body);
    std::string w;
    words >> w;
    if (w == "var" || w == "color") {
      Extra e{line, int(body.find(w)) + 1, w, {}};
      std::string a;
      while (words >> a) e.args.push_back(a);
      if (maps == 0) throwInput(file, ":", line, ":", e.col, ": '", w, "' must follow a 'map' line");
      extras.push_back({maps - 1, e});
      ifsText += "\n";
    } else {
      if (w == "map") ++maps;
      ifsText += raw + "\n";
    }
    if (end == text.size()) break;
  }
  const Ifs ifs = parseIfs(ifsText, file);
  Flame f;
  for (const AffineMap& m : ifs.maps) f.maps.push_back({m, {}, 0.0});
  for (std::size_t i = 0; i < f.maps.size(); ++i)
    f.maps[i].color = f.maps.size() > 1 ? double(i) / double(f.maps.size() - 1) : 0.0;
  for (const auto& [idx, e] : extras) {
    auto number = [&, &e = e](const std::string& s) {
      char* stop = nullptr;
      const double v = std::strtod(s.c_str(), &stop);
      if (s.empty() || *stop != '\0' || !std::isfinite(v))
        throwInput(file, ":", e.line, ":", e.col, ": '", s, "' is not a finite number");
      return v;
    };
    if (e.word == "color") {
      if (e.args.size() != 1) throwInput(file, ":", e.line, ":", e.col, ": 'color' takes one value in 0 … 1");
      const double c = number(e.args[0]);
      if (c < 0 || c > 1)
        throwInput(file, ":", e.line, ":", e.col, ": color ", e.args[0], " must be in 0 … 1");
      f.maps[std::size_t(idx)].color = c;
    } else {
      if (e.args.size() != 2) throwInput(file, ":", e.line, ":", e.col, ": 'var' takes a name and a weight");
      const auto v = parseVariation(e.args[0]);
      if (!v)
        throwInput(file, ":", e.line, ":", e.col, ": unknown variation '", e.args[0], "' (", variationNames(),
                   ")");
      // Repeated variations of one map add up (the sum is linear in the
      // weights), so a map costs at most one evaluation per kind, however
      // many `var` lines name it.
      auto& vars = f.maps[std::size_t(idx)].variations;
      const double weight = number(e.args[1]);
      const auto same = std::find_if(vars.begin(), vars.end(), [&](const auto& x) { return x.first == *v; });
      if (same == vars.end()) {
        vars.push_back({*v, weight});
      } else {
        same->second += weight;
        if (!std::isfinite(same->second))
          throwInput(file, ":", e.line, ":", e.col, ": the weights of variation '", e.args[0],
                     "' add up past the largest double");
      }
    }
  }
  return f;
}

Flame loadFlame(const std::string& path) { return parseFlame(readInputFile(path), path); }

namespace {

dvec2 vary(Variation v, dvec2 p) {
  const double x = p.x, y = p.y, r2 = std::max(x * x + y * y, 1e-300), r = std::sqrt(r2);
  const double theta = std::atan2(x, y);
  switch (v) {
    case Variation::kLinear: return p;
    case Variation::kSinusoidal: return {std::sin(x), std::sin(y)};
    case Variation::kSpherical: return p / r2;
    case Variation::kSwirl: return {x * std::sin(r2) - y * std::cos(r2), x * std::cos(r2) + y * std::sin(r2)};
    case Variation::kHorseshoe: return dvec2((x - y) * (x + y), 2 * x * y) / r;
    case Variation::kPolar: return {theta / kPi, r - 1};
    case Variation::kHandkerchief: return r * dvec2(std::sin(theta + r), std::cos(theta - r));
    case Variation::kHeart: return r * dvec2(std::sin(theta * r), -std::cos(theta * r));
    case Variation::kDisc: return theta / kPi * dvec2(std::sin(kPi * r), std::cos(kPi * r));
    case Variation::kSpiral: return dvec2(std::cos(theta) + std::sin(r), std::sin(theta) - std::cos(r)) / r;
  }
  return p;
}

dvec2 applyFlame(const FlameMap& m, dvec2 p) {
  const dvec2 a = m.affine.apply(p);
  if (m.variations.empty()) return a;
  dvec2 out(0.0);
  for (const auto& [v, w] : m.variations) out += w * vary(v, a);
  return out;
}

}  // namespace

FlameImage renderFlame(const Flame& flame, std::int64_t points, std::int64_t width, std::int64_t height,
                       std::uint64_t seed, const std::vector<vec3>& palette, double gamma, Stats* stats) {
  if (flame.maps.empty() || palette.empty()) throwInput("a flame needs maps and a palette");
  if (points < 1 || width < 1 || height < 1 || width > 16384 || height > 16384)
    throwInput("flame size out of range");
  checkMemory(std::uint64_t(width) * std::uint64_t(height) * 32, "the flame image");
  StageTimer timer(stats, "flame");
  std::vector<std::uint64_t> thresholds;
  double acc = 0;
  for (const FlameMap& m : flame.maps)
    thresholds.push_back(std::uint64_t(std::min(acc += m.affine.p, 1.0) * 18446744073709551615.0));
  thresholds.back() = ~0ull;
  auto pick = [&](std::uint64_t h) {
    return std::size_t(std::lower_bound(thresholds.begin(), thresholds.end(), h) - thresholds.begin());
  };
  // Bounds from a probe of the orbit: the 0.5% … 99.5% quantiles per axis.
  std::vector<double> xs, ys;
  dvec2 p(0.1, 0.1);
  for (std::int64_t k = 0; k < 20000; ++k) {
    p = applyFlame(flame.maps[pick(rng::hash(seed, k, 1, 0xF1Aull))], p);
    if (!std::isfinite(p.x) || !std::isfinite(p.y))
      p = dvec2(rng::uniform(seed, k, 2, 1) - 0.5, rng::uniform(seed, k, 3, 1) - 0.5);
    if (k >= 20) xs.push_back(p.x), ys.push_back(p.y);
  }
  std::sort(xs.begin(), xs.end());
  std::sort(ys.begin(), ys.end());
  const std::size_t a = xs.size() / 200, b = xs.size() - 1 - xs.size() / 200;
  dvec2 lo(xs[a], ys[a]), hi(xs[b], ys[b]);
  dvec2 size = glm::max(hi - lo, dvec2(1e-9));
  const double scale = std::min(double(width) / size.x, double(height) / size.y) / 1.1;
  const dvec2 mid = (lo + hi) / 2.0;
  std::vector<float> hist(std::size_t(width * height), 0.0f), half;
  std::vector<vec3> colour(std::size_t(width * height), vec3(0.0f));
  p = dvec2(0.1, 0.1);
  double c = 0.5;
  FlameImage out;
  for (std::int64_t k = 0; k < points + 20; ++k) {
    if (k == 20 + points / 2) half = hist;  // the first ⌊n/2⌋ steps
    const FlameMap& m = flame.maps[pick(rng::hash(seed, k, 0, 0xF1Aull))];
    p = applyFlame(m, p);
    c = 0.5 * (c + m.color);
    if (!std::isfinite(p.x) || !std::isfinite(p.y)) {
      p = dvec2(rng::uniform(seed, k, 2, 2) - 0.5, rng::uniform(seed, k, 3, 2) - 0.5);
      continue;
    }
    if (k < 20) continue;
    const double x = double(width) / 2 + (p.x - mid.x) * scale,
                 y = double(height) / 2 - (p.y - mid.y) * scale;
    if (x < 0 || y < 0 || x >= double(width) || y >= double(height)) continue;
    const std::size_t i = std::size_t(std::int64_t(y) * width + std::int64_t(x));
    hist[i] += 1;
    colour[i] += palette[std::min(palette.size() - 1, std::size_t(c * double(palette.size() - 1) + 0.5))];
    ++out.plotted;
  }
  if (half.empty()) half.assign(hist.size(), 0.0f);
  out.convergence = densityConvergence(half.data(), hist.data(), hist.size());
  float maxCount = 0;
  for (float v : hist) maxCount = std::max(maxCount, v);
  out.width = width, out.height = height;
  out.rgb = Grid<float>(width * 3, height, 0.0f, 1.0);
  const double norm = std::log1p(double(std::max(maxCount, 1.0f)));
  for (std::size_t i = 0; i < hist.size(); ++i) {
    if (hist[i] == 0) continue;
    const double alpha = std::log1p(double(hist[i])) / norm;
    const vec3 col = colour[i] / hist[i] * float(std::pow(alpha, 1.0 / gamma));
    for (int k = 0; k < 3; ++k) out.rgb.data()[i * 3 + std::size_t(k)] = col[k];
  }
  if (stats) stats->setCount("plotted", out.plotted);
  return out;
}

Grid<std::uint8_t> diffusionLimitedAggregation(std::int64_t particles, std::int64_t size, std::uint64_t seed,
                                               Stats* stats, ProgressSink* progress) {
  if (size < 16 || size > 16384) throwInput("DLA size ", size, " must be in 16 … 16384");
  if (particles < 1 || particles > size * size / 4)
    throwInput("DLA particles ", particles, " must be in 1 … size²/4");
  StageTimer timer(stats, "dla");
  Grid<std::uint8_t> g(size, size, std::uint8_t(0), 1.0);
  const std::int64_t c = size / 2;
  g(c, c) = 1;
  double rmax = 1;
  std::int64_t steps = 0, stuck = 1;
  Progress prog(progress, "dla", particles);
  auto occupied = [&](std::int64_t x, std::int64_t y) {
    return x > 0 && y > 0 && x < size - 1 && y < size - 1 &&
           (g(x - 1, y) || g(x + 1, y) || g(x, y - 1) || g(x, y + 1));
  };
  std::uint64_t draw = 0;
  auto uniform = [&]() { return rng::uniform(seed, std::int64_t(draw++), 0, 0xD1Aull); };
  while (stuck < particles) {
    const double launch = rmax + 5, kill = 2 * launch + 10;
    if (launch + 2 >= double(size) / 2) break;  // the cluster fills the grid
    double a = 2 * kPi * uniform();
    double x = double(c) + launch * std::cos(a), y = double(c) + launch * std::sin(a);
    while (true) {
      const double dx = x - double(c), dy = y - double(c), d = std::sqrt(dx * dx + dy * dy);
      ++steps;
      if (d > kill) {
        a = 2 * kPi * uniform();
        x = double(c) + launch * std::cos(a), y = double(c) + launch * std::sin(a);
        continue;
      }
      if (d > rmax + 3) {
        // Far from the cluster: jump along a circle that cannot touch it.
        const double jump = d - rmax - 2;
        a = 2 * kPi * uniform();
        x += jump * std::cos(a), y += jump * std::sin(a);
        continue;
      }
      const auto ix = std::int64_t(std::lround(x)), iy = std::int64_t(std::lround(y));
      if (occupied(ix, iy) && !g(ix, iy)) {
        g(ix, iy) = 1;
        rmax = std::max(rmax, std::hypot(double(ix - c), double(iy - c)));
        ++stuck;
        prog.advance();
        break;
      }
      const int dir = int(uniform() * 4);
      x = double(ix + (dir == 0) - (dir == 1)), y = double(iy + (dir == 2) - (dir == 3));
    }
  }
  if (stats) {
    stats->setCount("particles", stuck);
    stats->setCount("steps", steps);
  }
  return g;
}

std::optional<BoxCount> dlaDimension(const Grid<std::uint8_t>& cluster, const DlaFitOptions& options) {
  if (!(options.rMin > 0) || !(options.fraction > 0) || options.radiiPerOctave < 1)
    throwInput("DLA dimension needs rMin > 0, fraction > 0 and radii per octave ≥ 1");
  const double rMax = options.fraction * radiusOfGyration(cluster);
  if (!(rMax >= 4 * options.rMin)) return std::nullopt;
  const int radii =
      std::max(3, int(std::lround(std::log2(rMax / options.rMin) * options.radiiPerOctave)) + 1);
  const dvec2 seed(double(cluster.width() / 2), double(cluster.height() / 2));
  return massRadiusFit(cluster, seed, options.rMin, rMax, radii);
}

namespace {

// The ramp's colours of g mapped from [lo, hi] onto [0, 1], in float.
std::vector<float> colourScalar(const Grid<float>& g, float lo, float hi, const noise::Ramp& ramp) {
  std::vector<float> rgb(std::size_t(g.size()) * 3);
  for (std::int64_t i = 0; i < g.size(); ++i) {
    const vec3 c = ramp.at(double((g.data()[i] - lo) / std::max(hi - lo, 1e-30f)));
    for (int k = 0; k < 3; ++k) rgb[std::size_t(i * 3 + k)] = c[k];
  }
  return rgb;
}

}  // namespace

std::vector<float> plasma(std::int64_t width, std::int64_t height, double hurst, std::uint64_t seed,
                          const noise::Ramp& ramp, Stats* stats, Grid<float>* field) {
  terrain::TerrainParams tp;
  tp.hurst = hurst;
  tp.amplitude = 1;
  tp.seed = seed;
  tp.latticeLog2 = terrain::coveringLatticeLog2(std::max(width, height), false);
  Grid<float> g = terrain::generate(tp, {0, 0, width, height}, stats);
  const auto [lo, hi] = std::minmax_element(g.data(), g.data() + g.size());
  std::vector<float> rgb = colourScalar(g, *lo, *hi, ramp);
  if (field) *field = std::move(g);
  return rgb;
}

std::vector<float> clouds(std::int64_t width, std::int64_t height, std::uint64_t seed,
                          const noise::Ramp& ramp) {
  const noise::Texture tex(noise::Preset::kClouds, noise::presetFractal(noise::Preset::kClouds, seed));
  Grid<float> g(width, height, 1.0);
  for (std::int64_t y = 0; y < height; ++y)
    for (std::int64_t x = 0; x < width; ++x)
      g(x, y) = float(tex.pattern(double(x) / double(width) * 4, double(y) / double(width) * 4).value);
  return colourScalar(g, 0, 1, ramp);
}

std::vector<vec3> rampPalette(const noise::Ramp& ramp, int size) {
  if (size < 2) throwInput("a ramp palette needs at least 2 colours, got ", size);
  std::vector<vec3> palette;
  for (int i = 0; i < size; ++i) palette.push_back(ramp.at(double(i) / double(size - 1)));
  return palette;
}

std::vector<float> clusterImage(const Grid<std::uint8_t>& cluster, std::int64_t width, std::int64_t height) {
  std::vector<float> rgb(std::size_t(width * height * 3), 1.0f);
  const std::int64_t w = std::min(width, cluster.width()), h = std::min(height, cluster.height());
  for (std::int64_t y = 0; y < h; ++y)
    for (std::int64_t x = 0; x < w; ++x)
      if (cluster(x, y))
        for (int k = 0; k < 3; ++k) rgb[std::size_t((y * width + x) * 3 + k)] = 0.0f;
  return rgb;
}

}  // namespace proc::fractal
