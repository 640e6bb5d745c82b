#include "proc/fractal/ifs.hpp"

#include <algorithm>
#include <cmath>

#include "proc/core/error.hpp"
#include "proc/core/format.hpp"
#include "proc/core/input_file.hpp"
#include "proc/core/memory.hpp"
#include "proc/core/rng.hpp"

#include <glm/common.hpp>

namespace proc::fractal {

Ifs parseIfs(std::string_view text, const std::string& file) {
  checkTextInput(text, file);  // a NUL byte would end a number early
  Ifs ifs;
  bool anyMissing = false, anyGiven = false;
  int line = 0;
  std::size_t pos = 0;
  std::vector<std::pair<int, int>> mapLines;  // line, column of each map
  while (pos <= text.size()) {
    const std::size_t end = std::min(text.find('\n', pos), text.size());
    std::string_view raw = text.substr(pos, end - pos);
    ++line;
    pos = end + 1;
    const std::size_t hash = raw.find('#');
    if (hash != std::string_view::npos) raw = raw.substr(0, hash);
    std::size_t start = raw.find_first_not_of(" \t\r");
    if (start == std::string_view::npos) {
      if (end == text.size()) break;
      continue;
    }
    const std::string_view body = raw.substr(start);
    auto fail = [&](std::size_t col, const auto&... m) {
      throwInput(file, ":", line, ":", col + 1, ": ", m...);
    };
    if (body.substr(0, 4) == "ifs:") {
      std::string name(body.substr(4));
      name.erase(0, name.find_first_not_of(" \t"));
      name.erase(name.find_last_not_of(" \t\r") + 1);
      ifs.name = name;
    } else if (body.substr(0, 3) == "map" && (body.size() == 3 || body[3] == ' ' || body[3] == '\t')) {
      std::vector<double> v;
      std::size_t i = start + 3;
      while (i < raw.size()) {
        while (i < raw.size() && (raw[i] == ' ' || raw[i] == '\t' || raw[i] == '\r')) ++i;
        if (i >= raw.size()) break;
        std::size_t j = i;
        while (j < raw.size() && raw[j] != ' ' && raw[j] != '\t' && raw[j] != '\r') ++j;
        const std::string token(raw.substr(i, j - i));
        char* stop = nullptr;
        const double x = std::strtod(token.c_str(), &stop);
        if (token.empty() || *stop != '\0' || !std::isfinite(x))
          fail(i, "'", token, "' is not a finite number");
        if (v.size() == 7)
          fail(i, "a map has 6 coefficients (a b c d e f) and an optional probability; '", token,
               "' is an 8th");
        if (v.size() == 6 && x < 0) fail(i, "probability ", token, " is negative");
        v.push_back(x);
        i = j;
      }
      if (v.size() < 6)
        fail(raw.size(), "a map needs 6 coefficients a b c d e f (and a probability), got ", v.size());
      AffineMap m{v[0], v[1], v[2], v[3], v[4], v[5], v.size() == 7 ? v[6] : -1.0};
      (v.size() == 7 ? anyGiven : anyMissing) = true;
      ifs.maps.push_back(m);
      mapLines.push_back({line, int(start + 1)});
      if (ifs.maps.size() > 256) fail(start, "more than 256 maps");
    } else {
      const std::vector<std::string_view> keys = {"map", "ifs:"};
      const std::string word(body.substr(0, body.find_first_of(" \t:")));
      fail(start, "expected 'map a b c d e f [p]' or 'ifs: name', got '", word, "'", didYouMean(word, keys));
    }
    if (end == text.size()) break;
  }
  if (ifs.maps.empty()) throwInput(file, ":", line, ":1: no maps (expected lines 'map a b c d e f [p]')");
  if (anyGiven && anyMissing)
    throwInput(file, ":", mapLines[0].first, ":", mapLines[0].second,
               ": give a probability on every map or on none (none: proportional to |det|)");
  if (anyMissing) {
    // Barnsley's rule: proportional to the area each map keeps (|det|, at least 1%).
    double total = 0;
    for (std::size_t i = 0; i < ifs.maps.size(); ++i) {
      total += std::abs(ifs.maps[i].det());
      if (!std::isfinite(total))
        throwInput(file, ":", mapLines[i].first, ":", mapLines[i].second,
                   ": the determinants of the maps (their weights when no probability is given) overflow");
    }
    for (AffineMap& m : ifs.maps) m.p = std::max(std::abs(m.det()) / std::max(total, 1e-300), 0.01);
  }
  double sum = 0;
  for (std::size_t i = 0; i < ifs.maps.size(); ++i) {
    sum += ifs.maps[i].p;
    if (!std::isfinite(sum))
      throwInput(file, ":", mapLines[i].first, ":", mapLines[i].second, ": the probabilities sum to ",
                 shortest(sum), " (too large to normalise)");
  }
  if (!(sum > 0))
    throwInput(file, ":", mapLines[0].first, ":", mapLines[0].second, ": the probabilities sum to 0");
  if (std::abs(sum - 1) > 1e-9) {
    if (anyGiven)
      ifs.warnings.push_back(cat(file, ": the probabilities sum to ", shortest(sum), ", not 1: normalised"));
    for (AffineMap& m : ifs.maps) m.p /= sum;
  }
  return ifs;
}

Ifs loadIfs(const std::string& path) { return parseIfs(readInputFile(path), path); }

dvec2 fixedPoint(const AffineMap& m) {
  // (I − A) p = (e, f)
  const double a = 1 - m.a, b = -m.b, c = -m.c, d = 1 - m.d, det = a * d - b * c;
  if (det == 0) throwInput("this map has no unique fixed point (det(I − A) = 0)");
  return {(d * m.e - b * m.f) / det, (a * m.f - c * m.e) / det};
}

namespace {
// Cumulative probabilities as 64-bit thresholds.
std::vector<std::uint64_t> thresholds(const Ifs& ifs) {
  std::vector<std::uint64_t> t;
  double acc = 0;
  for (const AffineMap& m : ifs.maps) {
    acc += m.p;
    t.push_back(acc >= 1 ? ~0ull : std::uint64_t(acc * 18446744073709551616.0));
  }
  t.back() = ~0ull;
  return t;
}
std::size_t pick(const std::vector<std::uint64_t>& t, std::uint64_t h) {
  return std::size_t(std::lower_bound(t.begin(), t.end(), h) - t.begin());
}
template <class T>
DensityConvergence convergenceOf(const T* half, const T* all, std::size_t cells) {
  DensityConvergence out;
  double na = 0, nb = 0;
  for (std::size_t i = 0; i < cells; ++i) na += double(half[i]), nb += double(all[i]);
  out.halfPoints = std::int64_t(na), out.allPoints = std::int64_t(nb);
  if (!(na > 0) || !(nb > 0)) return out;
  double l1 = 0, l2 = 0;
  for (std::size_t i = 0; i < cells; ++i) {
    const double d = double(half[i]) / na - double(all[i]) / nb;
    l1 += std::abs(d), l2 += d * d;
  }
  out.l1 = l1;
  out.rms = std::sqrt(l2 / double(cells)) * double(cells);
  return out;
}
}  // namespace

DensityConvergence densityConvergence(const std::uint32_t* half, const std::uint32_t* all,
                                      std::size_t cells) {
  return convergenceOf(half, all, cells);
}
DensityConvergence densityConvergence(const float* half, const float* all, std::size_t cells) {
  return convergenceOf(half, all, cells);
}

Density chaosGame(const Ifs& ifs, const ChaosOptions& o, Stats* stats, ProgressSink* progress) {
  if (o.points < 1 || o.points > 100000000000LL) throwInput("points ", o.points, " must be in 1 … 1e11");
  if (o.burnIn < 0 || o.burnIn > 1000000) throwInput("burn-in ", o.burnIn, " must be in 0 … 1e6");
  if (o.width < 1 || o.height < 1 || o.width > 65536 || o.height > 65536)
    throwInput("image size out of range");
  checkMemory(std::uint64_t(o.width) * std::uint64_t(o.height) * 16, "the density image");
  StageTimer timer(stats, "chaos game");
  const auto t = thresholds(ifs);
  // First pass: the orbit's bounds (on a tenth of the points, at least 10^4).
  dvec2 q(0.0), lo(1e300), hi(-1e300);
  const std::int64_t probe = std::min<std::int64_t>(o.points, std::max<std::int64_t>(10000, o.points / 10));
  for (std::int64_t k = 0; k < probe + o.burnIn; ++k) {
    q = ifs.maps[pick(t, rng::hash(o.seed, k, 0, 0x1F5ull))].apply(q);
    if (!std::isfinite(q.x) || !std::isfinite(q.y))
      throwInput("the chaos game diverges: a map is not contractive enough");
    if (k >= o.burnIn) lo = glm::min(lo, q), hi = glm::max(hi, q);
  }
  dvec2 size = hi - lo;
  if (!(size.x > 0)) size.x = 1;
  if (!(size.y > 0)) size.y = 1;
  // Keep the aspect ratio: fit the box into the image with a 2% margin.
  const double scale = std::min(double(o.width) / size.x, double(o.height) / size.y) / 1.04;
  const dvec2 mid = (lo + hi) / 2.0;
  Density out;
  out.lo = mid - dvec2(double(o.width), double(o.height)) / (2 * scale);
  out.hi = mid + dvec2(double(o.width), double(o.height)) / (2 * scale);
  std::vector<std::uint32_t> counts(std::size_t(o.width * o.height), 0), half;
  Progress prog(progress, "chaos game", o.points);
  q = dvec2(0.0);
  out.orbitLo = dvec2(1e300), out.orbitHi = dvec2(-1e300);
  for (std::int64_t k = 0; k < o.points + o.burnIn; ++k) {
    q = ifs.maps[pick(t, rng::hash(o.seed, k, 0, 0x1F5ull))].apply(q);
    if (k < o.burnIn) continue;
    if (k - o.burnIn == o.points / 2) half = counts;  // the first ⌊n/2⌋ points
    out.orbitLo = glm::min(out.orbitLo, q), out.orbitHi = glm::max(out.orbitHi, q);
    const double x = (q.x - out.lo.x) * scale, y = (out.hi.y - q.y) * scale;
    if (x >= 0 && y >= 0 && x < double(o.width) && y < double(o.height)) {
      std::uint32_t& c = counts[std::size_t(std::int64_t(y) * o.width + std::int64_t(x))];
      if (c < 0xFFFFFFFFu) ++c;
      ++out.plotted;
    }
    if ((k & 0xFFFF) == 0) prog.advance(0x10000);
  }
  std::uint32_t maxCount = 0;
  for (std::uint32_t c : counts) maxCount = std::max(maxCount, c);
  out.maxCount = maxCount;
  if (half.empty()) half.assign(counts.size(), 0);  // one point: no first half
  out.convergence = densityConvergence(half.data(), counts.data(), counts.size());
  out.density = Grid<float>(o.width, o.height, 1.0);
  const double norm = std::log1p(double(std::max<std::uint32_t>(maxCount, 1)));
  for (std::size_t i = 0; i < counts.size(); ++i)
    out.density.data()[i] = float(std::log1p(double(counts[i])) / norm);
  if (stats) {
    stats->setCount("points", o.points);
    stats->setCount("plotted", out.plotted);
    stats->setCount("max_density", maxCount);
  }
  return out;
}

std::vector<dvec2> iterateSeedSet(const Ifs& ifs, int depth) {
  const double n = std::pow(double(ifs.maps.size()), depth);
  if (depth < 0 || n > 1e8)
    throwInput("deterministic iteration of depth ", depth, " would make ", shortest(n),
               " points (limit 1e8)");
  checkMemory(std::uint64_t(n) * sizeof(dvec2) * 2, "the IFS point set");
  dvec2 seed(0.0);
  try {
    seed = fixedPoint(ifs.maps[0]);
  } catch (const Error&) {
  }
  std::vector<dvec2> pts{seed};
  for (int l = 0; l < depth; ++l) {
    std::vector<dvec2> next;
    next.reserve(pts.size() * ifs.maps.size());
    for (const AffineMap& m : ifs.maps)
      for (const dvec2& q : pts) next.push_back(m.apply(q));
    pts = std::move(next);
  }
  return pts;
}

Grid<float> rasteriseSeedSet(const std::vector<dvec2>& pts, std::int64_t w, std::int64_t h) {
  dvec2 lo = pts[0], hi = pts[0];
  for (const dvec2& q : pts) lo = glm::min(lo, q), hi = glm::max(hi, q);
  const double scale =
      std::min(double(w) / std::max(hi.x - lo.x, 1e-300), double(h) / std::max(hi.y - lo.y, 1e-300)) / 1.04;
  const dvec2 mid = (lo + hi) / 2.0;
  Grid<float> density(w, h, 0.0f, 1.0);
  for (const dvec2& q : pts) {
    const auto x = std::int64_t(double(w) / 2 + (q.x - mid.x) * scale),
               y = std::int64_t(double(h) / 2 - (q.y - mid.y) * scale);
    if (x >= 0 && y >= 0 && x < w && y < h) density(x, y) = 1.0f;
  }
  return density;
}

}  // namespace proc::fractal
