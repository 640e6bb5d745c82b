// Texture filtering where there is no image pyramid: band-limited fractal
// sums against a supersampled (box-filtered) reference, and footprints
// carried through a mirror (ray differentials, Igehy 1999) so a texture seen
// in it is filtered as when seen directly.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "fixtures.hpp"
#include "proc/core/rng.hpp"
#include "proc/noise/fractal_sum.hpp"
#include "proc/noise/texture.hpp"
#include "proc/render/renderer.hpp"
#include "proc/render/texture.hpp"

namespace proc::render {
namespace {

// Mean squared error against the 24×24 box average over each footprint.
struct Errors {
  double point = 0, filtered = 0;
};
template <class Point, class Filtered>
Errors aliasing(Point point, Filtered filtered, double footprint, int samples) {
  Errors e;
  constexpr int kSuper = 24;
  for (int i = 0; i < samples; ++i) {
    const double x = 100 * rng::uniform(5, i, 0, 0), y = 100 * rng::uniform(5, i, 1, 0);
    double ref = 0;
    for (int a = 0; a < kSuper; ++a)
      for (int b = 0; b < kSuper; ++b)
        ref += point(x + footprint * ((a + 0.5) / kSuper - 0.5), y + footprint * ((b + 0.5) / kSuper - 0.5));
    ref /= kSuper * kSuper;
    e.point += (point(x, y) - ref) * (point(x, y) - ref);
    e.filtered += (filtered(x, y) - ref) * (filtered(x, y) - ref);
  }
  e.point /= samples, e.filtered /= samples;
  return e;
}

TEST(Filtering, BandLimitedFractalIsCloserToTheFilteredReference) {
  for (noise::FractalType type : {noise::FractalType::kFbm, noise::FractalType::kTurbulence}) {
    noise::FractalParams p;
    p.type = type;
    p.octaves = 10;
    p.frequency = 1;
    const noise::Fractal f(p);
    // Footprint 0: the same value; a footprint drops the octaves past it.
    EXPECT_EQ(f.filteredValue(1.3, 2.7, 0.4, 0, 0.0), f.value(1.3, 2.7, 0.4));
    EXPECT_EQ(f.octavesFor(0.0), 10);
    EXPECT_LT(f.octavesFor(0.05), f.octavesFor(0.005));
    for (double footprint : {0.03, 0.1, 0.4}) {
      const Errors e = aliasing([&](double x, double y) { return f.value(x, y, 0.5); },
                                [&](double x, double y) { return f.filteredValue(x, y, 0.5, 0, footprint); },
                                footprint, 300);
      EXPECT_LT(e.filtered, 0.5 * e.point) << noise::fractalTypeName(type) << " footprint " << footprint;
    }
  }
}

TEST(Filtering, MarbleStripesFadeToTheirMean) {
  const noise::Texture marble(noise::Preset::kMarble, noise::presetFractal(noise::Preset::kMarble, 3));
  // Far past the stripes' Nyquist limit the pattern is its mean, 1/2.
  for (int i = 0; i < 20; ++i) EXPECT_NEAR(marble.filteredPattern(0.37 * i, 0.11 * i, 0, 5.0), 0.5, 1e-12);
  const Errors e =
      aliasing([&](double x, double y) { return marble.pattern(x, y, 0).value; },
               [&](double x, double y) { return marble.filteredPattern(x, y, 0, 0.15); }, 0.15, 300);
  EXPECT_LT(e.filtered, 0.6 * e.point);
}

// The standard deviation of each of the first `rows` rows.
std::vector<double> rowSpread(const Frame& f, int rows) {
  std::vector<double> out;
  for (int y = 0; y < rows; ++y) {
    double s = 0, s2 = 0;
    for (int x = 0; x < f.width; ++x) {
      const double v = test::pixel(f, x, y).x;
      s += v, s2 += v * v;
    }
    const double m = s / f.width;
    out.push_back(std::sqrt(std::max(s2 / f.width - m * m, 0.0)));
  }
  return out;
}

TEST(Filtering, TexturesInAMirrorAreFilteredAsWhenSeenDirectly) {
  // A fine checker on a ceiling at y = 2. Seen in a mirror at y = 0 by a
  // camera at y = 1 looking down, it is the view of a camera at y = −1
  // looking up with nothing between (mirrored, so compared row by row).
  auto ceiling = [](Filter filter) {
    Material m;
    m.ambient = vec3(1.0f);
    m.diffuse = vec3(0.0f);
    m.texture = checkerTexture(256, 8, 0.0f, 1.0f);
    m.uvScale = vec2(200.0f);
    m.filter = filter;
    return m;
  };
  const dmat4 up = makeTransform(dvec3(0, 2, 0), dvec3(0), dvec3(1));
  Camera seeing;
  seeing.position = dvec3(0, 1, 0);
  seeing.lookAt = dvec3(0, 1 - std::tan(0.5), 1);  // 28.6° down, 20° half field: only the mirror
  seeing.fov = 40;
  Camera direct = seeing;
  direct.position = dvec3(0, -1, 0);
  direct.lookAt = dvec3(0, -1 + std::tan(0.5), 1);
  direct.up = dvec3(0, -1, 0);
  Settings st = test::flat(160, 120);
  auto render = [&](bool mirror, const Camera& cam, Filter filter) {
    Scene s;
    s.addMesh(test::quad(200.0), up, {ceiling(filter)});
    if (mirror) {
      Material glass;
      glass.ambient = glass.diffuse = vec3(0.0f);
      glass.reflective = vec3(1.0f);
      s.addMesh(test::quad(200.0), dmat4(1.0), {glass});
    }
    s.commit();
    return s.render(cam, {}, st);
  };
  const std::vector<double> inMirror = rowSpread(render(true, seeing, Filter::kTrilinear), 40);
  const std::vector<double> seen = rowSpread(render(false, direct, Filter::kTrilinear), 40);
  const std::vector<double> aliased = rowSpread(render(false, direct, Filter::kNearest), 40);
  double sumMirror = 0, sumSeen = 0, sumAliased = 0;
  for (int y = 0; y < 40; ++y) {
    EXPECT_NEAR(inMirror[std::size_t(y)], seen[std::size_t(y)], 0.02 + 0.25 * seen[std::size_t(y)])
        << "row " << y;
    sumMirror += inMirror[std::size_t(y)], sumSeen += seen[std::size_t(y)],
        sumAliased += aliased[std::size_t(y)];
  }
  // The far rows alias without filtering: the comparison can fail.
  EXPECT_GT(sumAliased, 3 * sumSeen);
  EXPECT_LT(sumMirror, 1.5 * sumSeen + 0.2);
}

}  // namespace
}  // namespace proc::render
