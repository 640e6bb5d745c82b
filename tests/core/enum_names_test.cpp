#include "proc/core/enum_names.hpp"

#include <gtest/gtest.h>

#include <set>
#include <string>

#include "proc/fractal/escape_time.hpp"
#include "proc/fractal/stochastic.hpp"
#include "proc/io/image.hpp"
#include "proc/maps/height_maps.hpp"
#include "proc/noise/cellular.hpp"
#include "proc/noise/fractal_sum.hpp"
#include "proc/noise/texture.hpp"
#include "proc/render/renderer.hpp"
#include "proc/render/texture.hpp"
#include "proc/scene/scene.hpp"
#include "proc/terrain/diamond_square.hpp"

namespace proc {
namespace {

enum class Colour { kRed, kGreen, kBlue, kNotListed };
constexpr auto kColours = enumNames<Colour>(
    {{Colour::kRed, "red"}, {Colour::kGreen, "green"}, {Colour::kBlue, "blue"}, {Colour::kRed, "r"}});

TEST(EnumNames, ParseAndNameAreInverse) {
  static_assert(kColours.parse("green") == Colour::kGreen);
  static_assert(kColours.name(Colour::kBlue) == "blue");
  for (const auto& e : kColours.entries()) EXPECT_EQ(kColours.parse(e.name), e.value);
  EXPECT_FALSE(kColours.parse("Red"));  // case-sensitive
  EXPECT_FALSE(kColours.parse(""));
  EXPECT_EQ(kColours.name(Colour::kNotListed), "?");
}

TEST(EnumNames, AliasesParseButAreNotNamesOrListed) {
  EXPECT_EQ(kColours.parse("r"), Colour::kRed);
  EXPECT_EQ(kColours.name(Colour::kRed), "red");
  EXPECT_EQ(kColours.list(), "red, green, blue");
  EXPECT_EQ(kColours.list("|"), "red|green|blue");
  EXPECT_EQ(kColours.names().size(), 3u);
}

TEST(EnumNames, SuggestsTheClosestNameWithinTwoEdits) {
  EXPECT_EQ(kColours.suggest("gren"), " (did you mean 'green'?)");
  EXPECT_EQ(kColours.suggest("bleu"), " (did you mean 'blue'?)");
  EXPECT_EQ(kColours.suggest("purple"), "");
}

// Every enum of the library with a name table: names are unique, and
// parsing a value's name gives the value back.
template <class E, class Parse, class Name>
void roundTrip(std::initializer_list<E> values, Parse parse, Name name) {
  std::set<std::string> seen;
  for (E v : values) {
    const std::string n(name(v));
    EXPECT_NE(n, "?");
    EXPECT_TRUE(seen.insert(n).second) << "duplicate name " << n;
    const auto back = parse(n);
    ASSERT_TRUE(back.has_value()) << n;
    EXPECT_EQ(*back, v) << n;
  }
}

TEST(EnumNames, EveryModuleTableRoundTrips) {
  using namespace render;
  roundTrip({Shading::kFlat, Shading::kGouraud, Shading::kPhong}, parseShading, shadingName);
  roundTrip({Highlight::kPhong, Highlight::kBlinn}, parseHighlight, highlightName);
  roundTrip(
      {LightType::kDirectional, LightType::kPoint, LightType::kSpot, LightType::kSphere, LightType::kRect},
      parseLightType, lightTypeName);
  roundTrip({Mapping::kUv, Mapping::kPlanar, Mapping::kSpherical, Mapping::kCylindrical}, parseMapping,
            mappingName);
  roundTrip({BuildQuality::kLow, BuildQuality::kMedium, BuildQuality::kHigh}, parseBuildQuality,
            buildQualityName);
  roundTrip({Filter::kNearest, Filter::kBilinear, Filter::kBicubic, Filter::kTrilinear, Filter::kAnisotropic},
            parseFilter, filterName);
  roundTrip({noise::FractalType::kPerlin, noise::FractalType::kFbm, noise::FractalType::kTurbulence,
             noise::FractalType::kBillow, noise::FractalType::kRidged, noise::FractalType::kCellular},
            noise::parseFractalType, noise::fractalTypeName);
  roundTrip({noise::Preset::kMarble, noise::Preset::kWood, noise::Preset::kClouds, noise::Preset::kGranite},
            noise::parsePreset, noise::presetName);
  roundTrip({terrain::Method::kDiamondSquare, terrain::Method::kSquareSquare}, terrain::parseMethod,
            terrain::methodName);
  roundTrip({fractal::Formula::kMandelbrot, fractal::Formula::kJulia, fractal::Formula::kMultibrot,
             fractal::Formula::kBurningShip, fractal::Formula::kNewton},
            fractal::parseFormula, fractal::formulaName);
  EXPECT_EQ(maps::conventionName(maps::NormalConvention::kOpenGL), "opengl");
  EXPECT_EQ(maps::conventionName(maps::NormalConvention::kDirectX), "directx");
  EXPECT_EQ(io::imageFormatName(io::ImageFormat::kRaw16), "raw16");
  EXPECT_EQ(scene::objectTypeName(scene::ObjectType::kHeightmap), "heightmap");
}

TEST(EnumNames, AliasesAndListsOfTheModules) {
  // Documented aliases (README: --method diamond-square | square-square; ds, ss).
  EXPECT_EQ(terrain::parseMethod("ds"), terrain::Method::kDiamondSquare);
  EXPECT_EQ(terrain::parseMethod("ss"), terrain::Method::kSquareSquare);
  EXPECT_EQ(terrain::methodName(terrain::Method::kSquareSquare), "square-square");
  // The lists help texts print, as they were written by hand before.
  EXPECT_EQ(noise::presetNames(), "marble, wood, clouds, granite");
  EXPECT_EQ(fractal::variationNames(),
            "linear, sinusoidal, spherical, swirl, horseshoe, polar, handkerchief, heart, disc, spiral");
  for (std::string_view n : {"linear", "swirl", "spiral"}) EXPECT_TRUE(fractal::parseVariation(n)) << n;
  EXPECT_FALSE(fractal::parseVariation("spirals"));
  EXPECT_EQ(noise::parseDistance("chebyshev"), noise::Distance::kChebyshev);
  EXPECT_EQ(noise::parseCellularReturn("f2-f1"), noise::CellularReturn::kF2MinusF1);
  EXPECT_FALSE(noise::parseCellularReturn("f3"));
}

}  // namespace
}  // namespace proc
