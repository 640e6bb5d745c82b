#include "proc/noise/texture.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <sstream>

#include "proc/core/error.hpp"

namespace proc::noise {
namespace {

// IEC 61966-2-1 decoding, written out here (a second implementation).
double srgbDecode(int code) {
  const double c = code / 255.0;
  return c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4);
}

// Uniform points for property checks (any generator will do).
struct Rng {
  explicit Rng(unsigned seed) : engine(seed) {}
  double uniform(double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(engine); }
  std::mt19937_64 engine;
};

void expectColour(vec3 got, dvec3 want, double tol = 1e-5) {
  EXPECT_NEAR(got.x, want.x, tol);
  EXPECT_NEAR(got.y, want.y, tol);
  EXPECT_NEAR(got.z, want.z, tol);
}

// Moved from grid_fill_test.cpp.
TEST(Texture, PresetsStayInUnitRangeAndRampsParse) {
  for (Preset preset : {Preset::kMarble, Preset::kWood, Preset::kClouds, Preset::kGranite}) {
    const Texture t(preset, presetFractal(preset, 1));
    for (int k = 0; k < 5000; ++k) {
      const Sample s = t.pattern(k * 0.0137, k * 0.0071, 0.5);
      ASSERT_GE(s.value, 0.0);
      ASSERT_LE(s.value, 1.0);
    }
  }
  const Ramp r = Ramp::parse("0:#000000,1:#ffffff");
  EXPECT_NEAR(r.at(0.5).x, 0.5f, 1e-6);  // interpolated in linear light
  EXPECT_NEAR(linearToSrgb(srgbToLinear(0.3f)), 0.3f, 1e-6);
  EXPECT_TRUE(Ramp::named("terrain").has_value());
  EXPECT_FALSE(Ramp::named("nope").has_value());
  for (const char* bad : {"", "0:#000000", "0:#00000,1:#ffffff", "0.5:#000000,0.2:#ffffff",
                          "x:#000000,1:#ffffff", "0 #000000,1:#ffffff", "0:#000000,2:#ffffff"})
    EXPECT_THROW(Ramp::parse(bad), Error) << bad;
}

TEST(Ramp, InterpolatesLinearlyBetweenStopsAndClampsAtTheEnds) {
  const Ramp grey = Ramp::parse("0:#000000,1:#ffffff");
  for (double t : {0.0, 0.1, 0.25, 0.5, 0.9, 1.0}) expectColour(grey.at(t), dvec3(t));
  expectColour(grey.at(-3.0), dvec3(0.0));
  expectColour(grey.at(7.0), dvec3(1.0));
  // #ff8000 in the middle: 128 decodes to 0.2158605 (sRGB tables).
  const Ramp r = Ramp::parse("0:#000000,0.5:#FF8000,1:#ffffff");
  ASSERT_EQ(r.stops().size(), 3u);
  EXPECT_NEAR(srgbDecode(128), 0.2158605, 1e-6);
  const dvec3 orange(1.0, srgbDecode(128), 0.0);
  expectColour(r.at(0.5), orange);
  expectColour(r.at(0.25), 0.5 * orange);                    // halfway to the middle stop
  expectColour(r.at(0.75), 0.5 * (orange + dvec3(1.0)));     // halfway to white
  expectColour(r.at(0.6), 0.8 * orange + 0.2 * dvec3(1.0));  // a fifth of the way
  // Colours interpolate in linear light, not in sRGB codes.
  const Ramp c = Ramp::parse("0:#102030,1:#c0d0e0");
  expectColour(c.at(0.0), dvec3(srgbDecode(0x10), srgbDecode(0x20), srgbDecode(0x30)));
  expectColour(c.at(1.0), dvec3(srgbDecode(0xc0), srgbDecode(0xd0), srgbDecode(0xe0)));
  expectColour(c.at(0.3), 0.7 * dvec3(srgbDecode(0x10), srgbDecode(0x20), srgbDecode(0x30)) +
                              0.3 * dvec3(srgbDecode(0xc0), srgbDecode(0xd0), srgbDecode(0xe0)));
  // Two stops at one position make a step.
  const Ramp step = Ramp::parse("0:#000000,0.5:#000000,0.5:#ffffff,1:#ffffff");
  expectColour(step.at(0.49), dvec3(0.0));
  expectColour(step.at(0.51), dvec3(1.0));
}

TEST(Ramp, ParseErrorsAreUsageErrorsNamingTheStop) {
  struct Bad {
    const char* text;
    const char* names;  // expected in the message
  };
  for (const Bad& b :
       {Bad{"0#000000,1:#ffffff", "stop 1"}, Bad{"0:#000000,1.5:#ffffff", "stop 2"},
        Bad{"0:#000000,-0.1:#ffffff", "stop 2"}, Bad{"0.5:#000000,0.2:#ffffff", "stop 2"},
        Bad{"0:#00000,1:#ffffff", "stop 1"}, Bad{"0:#000000,1:#gg0000", "stop 2"},
        Bad{"x:#000000,1:#ffffff", "stop 1"}, Bad{"0:#000000,,1:#ffffff", "stop 2"},
        Bad{"0:#000000,1:#ffffff,0.5:#000000", "stop 3"}, Bad{"0:#000000", "two stops"}, Bad{"", ""}}) {
    try {
      Ramp::parse(b.text);
      ADD_FAILURE() << "no error for '" << b.text << "'";
    } catch (const Error& e) {
      EXPECT_EQ(e.kind(), ErrorKind::kUsage) << b.text;
      EXPECT_NE(std::string(e.what()).find(b.names), std::string::npos) << b.text << ": " << e.what();
    }
  }
}

TEST(Ramp, EveryNamedRampSpansZeroToOne) {
  std::stringstream list{std::string(Ramp::names())};
  int count = 0;
  for (std::string name; std::getline(list, name, ',');) {
    name.erase(0, name.find_first_not_of(' '));
    const auto r = Ramp::named(name);
    ASSERT_TRUE(r) << name;
    ASSERT_GE(r->stops().size(), 2u) << name;
    EXPECT_EQ(r->stops().front().position, 0.0) << name;
    EXPECT_EQ(r->stops().back().position, 1.0) << name;
    for (std::size_t i = 1; i < r->stops().size(); ++i)
      EXPECT_LE(r->stops()[i - 1].position, r->stops()[i].position) << name;
    for (double t = 0; t <= 1; t += 0.05) {
      const vec3 c = r->at(t);
      for (int k = 0; k < 3; ++k) EXPECT_TRUE(c[k] >= 0.0f && c[k] <= 1.0f) << name << " " << t;
    }
    ++count;
  }
  EXPECT_EQ(count, 7);
  expectColour(Ramp::named("gray")->at(0.5), dvec3(0.5));
  EXPECT_FALSE(Ramp::named("plaid"));
}

constexpr Preset kPresets[] = {Preset::kMarble, Preset::kWood, Preset::kClouds, Preset::kGranite};

TEST(NoiseTexture, PresetNamesRoundTrip) {
  for (Preset p : kPresets) {
    EXPECT_EQ(parsePreset(presetName(p)), p);
    EXPECT_NE(presetNames().find(presetName(p)), std::string_view::npos);
    // Each preset's default ramp is the ramp of the same name.
    const Ramp a = presetRamp(p), b = *Ramp::named(presetName(p));
    ASSERT_EQ(a.stops().size(), b.stops().size());
    for (double t = 0; t <= 1; t += 0.1) EXPECT_EQ(a.at(t), b.at(t));
  }
  EXPECT_FALSE(parsePreset("plaid"));
}

TEST(NoiseTexture, PatternsStayInZeroToOneAndVary) {
  for (Preset p : kPresets) {
    const Texture tex(p, presetFractal(p, 7));
    Rng rng(11);
    double lo = 1e9, hi = -1e9;
    for (int i = 0; i < 4000; ++i) {
      const double x = rng.uniform(-3, 3), y = rng.uniform(-3, 3), z = rng.uniform(-3, 3);
      const Sample s = tex.pattern(x, y, z);
      ASSERT_TRUE(s.value >= 0.0 && s.value <= 1.0) << presetName(p) << " " << s.value;
      for (int k = 0; k < 3; ++k) ASSERT_TRUE(std::isfinite(s.gradient[k])) << presetName(p);
      lo = std::min(lo, s.value), hi = std::max(hi, s.value);
    }
    EXPECT_GT(hi - lo, 0.2) << presetName(p);
  }
}

TEST(NoiseTexture, GradientMatchesFiniteDifferences) {
  // Turbulence has creases where the noise crosses zero, and clouds and
  // granite clamp: most points, not all, are smooth enough for differences.
  for (Preset p : kPresets) {
    const Texture tex(p, presetFractal(p, 3));
    Rng rng(5);
    int agree = 0;
    const int n = 400;
    const double h = 1e-6;
    for (int i = 0; i < n; ++i) {
      const double x = rng.uniform(-2, 2), y = rng.uniform(-2, 2), z = rng.uniform(-2, 2);
      const Sample s = tex.pattern(x, y, z);
      const double fd[3] = {(tex.pattern(x + h, y, z).value - tex.pattern(x - h, y, z).value) / (2 * h),
                            (tex.pattern(x, y + h, z).value - tex.pattern(x, y - h, z).value) / (2 * h),
                            (tex.pattern(x, y, z + h).value - tex.pattern(x, y, z - h).value) / (2 * h)};
      bool ok = true;
      for (int k = 0; k < 3; ++k)
        ok = ok && std::fabs(fd[k] - s.gradient[k]) <= 1e-3 * (1 + std::fabs(fd[k]));
      agree += ok;
    }
    EXPECT_GE(agree, n * 9 / 10) << presetName(p);
  }
}

TEST(NoiseTexture, WithoutNoiseThePatternsAreTheirBareShapes) {
  // Frequency 0: every octave samples the same point, so the noise term is a
  // constant. Marble is then bands across x only, wood rings around an axis
  // along z, clouds and granite constant.
  for (Preset p : kPresets) {
    FractalParams f = presetFractal(p, 9);
    f.frequency = 0;
    const Texture tex(p, f);
    Rng rng(2);
    for (int i = 0; i < 200; ++i) {
      const double x = rng.uniform(-2, 2), y = rng.uniform(-2, 2), z = rng.uniform(-2, 2);
      const double v = tex.pattern(x, y, z).value;
      switch (p) {
        case Preset::kMarble: EXPECT_NEAR(v, tex.pattern(x, 0, 0).value, 1e-12); break;
        case Preset::kWood: EXPECT_NEAR(v, tex.pattern(x, y, 0).value, 1e-12); break;
        default: EXPECT_NEAR(v, tex.pattern(0, 0, 0).value, 1e-12) << presetName(p); break;
      }
    }
  }
}

TEST(NoiseTexture, SameSeedSameValuesOtherSeedOtherValues) {
  const Texture a(Preset::kMarble, presetFractal(Preset::kMarble, 1));
  const Texture b(Preset::kMarble, presetFractal(Preset::kMarble, 1));
  const Texture c(Preset::kMarble, presetFractal(Preset::kMarble, 2));
  int differ = 0;
  for (int i = 0; i < 50; ++i) {
    const double x = 0.137 * i, y = 0.071 * i, z = -0.05 * i;
    EXPECT_EQ(a.pattern(x, y, z).value, b.pattern(x, y, z).value);
    differ += a.pattern(x, y, z).value != c.pattern(x, y, z).value;
  }
  EXPECT_GT(differ, 40);
}

void expectSameRamp(const Ramp& a, const Ramp& b) {
  ASSERT_EQ(a.stops().size(), b.stops().size());
  for (std::size_t i = 0; i < a.stops().size(); ++i) {
    EXPECT_EQ(a.stops()[i].position, b.stops()[i].position);
    EXPECT_EQ(a.stops()[i].linear, b.stops()[i].linear);
  }
}

TEST(Ramp, FromTextTakesEveryNameAndStops) {
  for (const char* name : {"grey", "gray", "marble", "wood", "clouds", "granite", "terrain", "fire"})
    expectSameRamp(Ramp::fromText(name), *Ramp::named(name));
  const char* stops = "0:#000000,0.5:#ff8000,1:#ffffff";
  expectSameRamp(Ramp::fromText(stops), Ramp::parse(stops));
  // A two-stop black → white ramp is the identity in linear light at its ends.
  const Ramp bw = Ramp::fromText("0:#000000,1:#ffffff");
  EXPECT_EQ(bw.at(0.0), vec3(0.0f));
  EXPECT_EQ(bw.at(1.0), vec3(1.0f));
}

TEST(Ramp, FromTextRejectsUnknownNamesAndBadStops) {
  try {
    Ramp::fromText("nope");
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::kUsage);
    EXPECT_NE(std::string(e.what()).find("unknown ramp 'nope'"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("terrain"), std::string::npos) << e.what();
  }
  EXPECT_THROW(Ramp::fromText("0:#00000,1:#ffffff"), Error);
  EXPECT_THROW(Ramp::fromText(""), Error);
}

TEST(ColourValues, MapsRangeClampsAndColours) {
  Grid<float> g(5, 1, 1.0);
  const float v[] = {-3.0f, 2.0f, 4.0f, 6.0f, 9.0f};
  for (int i = 0; i < 5; ++i) g.data()[i] = v[i];
  const std::vector<float> grey = colourValues(g, 2.0, 6.0, nullptr);
  ASSERT_EQ(grey.size(), 5u);
  EXPECT_EQ(grey, (std::vector<float>{0.0f, 0.0f, 0.5f, 1.0f, 1.0f}));
  const std::vector<float> flat = colourValues(g, 1.0, 1.0, nullptr);
  for (float t : flat) EXPECT_EQ(t, 0.5f);
  const Ramp fire = *Ramp::named("fire");
  const std::vector<float> rgb = colourValues(g, 2.0, 6.0, &fire);
  ASSERT_EQ(rgb.size(), 15u);
  for (int i = 0; i < 5; ++i) {
    const vec3 c = fire.at(double(grey[std::size_t(i)]));
    for (int k = 0; k < 3; ++k) EXPECT_EQ(rgb[std::size_t(i * 3 + k)], c[k]);
  }
}

}  // namespace
}  // namespace proc::noise
