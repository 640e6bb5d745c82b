// noise::Ramp::fromText and colourValues.
#include "proc/noise/texture.hpp"

#include <gtest/gtest.h>

#include "proc/core/error.hpp"

namespace proc::noise {
namespace {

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
