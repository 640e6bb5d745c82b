// io height maps: the metadata convention and write → read round trips.
#include "proc/io/height_map.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "../test_util.hpp"
#include "proc/io/raw.hpp"

namespace proc::io {
namespace {

Grid<float> slope(std::int64_t w, std::int64_t h, float lo, float hi) {
  Grid<float> g(w, h, 1.0);
  for (std::int64_t y = 0; y < h; ++y)
    for (std::int64_t x = 0; x < w; ++x) g(x, y) = lo + (hi - lo) * float(x + y * w) / float(w * h - 1);
  return g;
}

TEST(HeightMap, IntegerRoundTripWithinOneCodeOfRange) {
  test::TempDir dir;
  const Grid<float> g = slope(97, 61, -12.5f, 340.25f);
  for (const char* name : {"h.png", "h.tif", "h.r16"}) {
    HeightMapWriteOptions o;
    o.range = std::pair(-12.5, 340.25);
    const std::string described = writeHeightMap(dir / name, g, {{"proc:cell_size", "2.5"}}, o);
    EXPECT_NE(described.find("16-bit"), std::string::npos) << described;
    const HeightMap back = readHeightMap(dir / name);
    ASSERT_EQ(back.heights.width(), 97);
    ASSERT_EQ(back.heights.height(), 61);
    ASSERT_TRUE(back.cellSize.has_value());
    EXPECT_EQ(*back.cellSize, 2.5);
    EXPECT_EQ(back.heights.cellSpacing(), 2.5);
    const double tolerance = (340.25 + 12.5) / 65535.0;
    for (std::int64_t i = 0; i < g.size(); ++i)
      ASSERT_NEAR(back.heights.data()[i], g.data()[i], tolerance) << name << " " << i;
  }
}

TEST(HeightMap, RecordsRangeOnlyWhenNormalising) {
  test::TempDir dir;
  const Grid<float> g = slope(8, 8, 0.0f, 1.0f);
  HeightMapWriteOptions o;
  o.range = std::pair(-1.0, 3.0);
  writeHeightMap(dir / "h.png", g, {}, o);
  const Image png = readImage(dir / "h.png");
  EXPECT_EQ(png.get("proc:height_min"), "-1");
  EXPECT_EQ(png.get("proc:height_max"), "3");
  EXPECT_NEAR(png.pixels[0], 0.25, 1.0 / 65535);  // (0 − (−1)) / 4
  EXPECT_EQ(writeHeightMap(dir / "h.exr", g, {}, o), "float exr");
  const Image exr = readImage(dir / "h.exr");
  EXPECT_EQ(exr.get("proc:height_min"), "");
  EXPECT_EQ(exr.pixels[63], 1.0f);
  o.normaliseFloat = true;
  writeHeightMap(dir / "b.exr", g, {}, o);
  const Image bump = readImage(dir / "b.exr");
  EXPECT_EQ(bump.get("proc:height_max"), "3");
  EXPECT_EQ(bump.pixels[63], 0.5f);  // (1 − (−1)) / 4
}

TEST(HeightMap, FloatFormatsKeepHeightsExactly) {
  test::TempDir dir;
  const Grid<float> g = slope(33, 17, -1e4f, 8848.86f);
  HeightMapWriteOptions o;
  o.range = std::pair(-1e4, 8848.86);
  o.bits = 32;
  EXPECT_EQ(writeHeightMap(dir / "h.tif", g, {}, o), "float tiff");
  o.bits = 16;
  writeHeightMap(dir / "h.exr", g, {}, o);
  for (const char* name : {"h.tif", "h.exr"}) {
    const HeightMap back = readHeightMap(dir / name, 3.0);
    EXPECT_EQ(back.heights.cellSpacing(), 3.0);
    for (std::int64_t i = 0; i < g.size(); ++i) ASSERT_EQ(back.heights.data()[i], g.data()[i]) << name;
  }
}

TEST(HeightMap, DegenerateRangeIsMidGreyAndRawFlipReadsBackUpright) {
  test::TempDir dir;
  Grid<float> g(4, 3, 5.0f, 1.0);
  HeightMapWriteOptions o;
  o.range = std::pair(5.0, 5.0);
  writeHeightMap(dir / "flat.png", g, {}, o);
  const Image flat = readImage(dir / "flat.png");
  for (float v : flat.pixels) EXPECT_NEAR(v, 0.5f, 1.0 / 65535);

  const Grid<float> s = slope(5, 4, 0.0f, 19.0f);
  o.range = std::pair(0.0, 19.0);
  o.rawFlip = true;
  EXPECT_EQ(writeHeightMap(dir / "h.r16", s, {}, o), "16-bit RAW");
  const HeightMap back = readHeightMap(dir / "h.r16");
  for (std::int64_t i = 0; i < s.size(); ++i) ASSERT_NEAR(back.heights.data()[i], s.data()[i], 19.0 / 65535);
  EXPECT_EQ(back.heights.cellSpacing(), 1.0);
  EXPECT_FALSE(back.cellSize.has_value());
}

TEST(HeightMap, UnnormalisedIntegerMapReadsStoredValues) {
  test::TempDir dir;
  const Grid<float> g = slope(16, 16, 0.0f, 1.0f);
  writeHeightMap(dir / "b.png", g, {}, {});  // no range: values as given, none recorded
  const HeightMap back = readHeightMap(dir / "b.png");
  for (std::int64_t i = 0; i < g.size(); ++i)
    ASSERT_NEAR(back.heights.data()[i], g.data()[i], 0.5 / 65535 + 1e-7);
}

TEST(HeightMap, MetadataThatIsNoNumberIsAnInputError) {
  test::TempDir dir;
  const Grid<float> g = slope(4, 3, 0.0f, 1.0f);
  for (const auto& [key, value] :
       std::initializer_list<std::pair<const char*, const char*>>{{"proc:cell_size", "abc"},
                                                                  {"proc:cell_size", "2.5m"},
                                                                  {"proc:cell_size", "inf"},
                                                                  {"proc:cell_size", ""}}) {
    writeHeightMap(dir / "h.png", g, {{key, value}}, {});
    if (std::string(value).empty()) {
      EXPECT_FALSE(readHeightMap(dir / "h.png").cellSize.has_value());  // absent, not an error
      continue;
    }
    try {
      readHeightMap(dir / "h.png");
      ADD_FAILURE() << value;
    } catch (const Error& e) {
      EXPECT_EQ(e.kind(), ErrorKind::kInput) << value;
      EXPECT_NE(std::string(e.what()).find(key), std::string::npos) << e.what();
    }
  }
  // A range key that is no number, on an integer map that would use it.
  HeightMapWriteOptions o;
  o.range = std::pair(0.0, 1.0);
  writeHeightMap(dir / "h.png", g, {}, o);
  Image img = readImage(dir / "h.png");
  for (auto& [k, v] : img.metadata)
    if (k == "proc:height_min") v = "low";
  writeImage(dir / "bad.png", img, PixelType::kUInt16);
  EXPECT_THROW(readHeightMap(dir / "bad.png"), Error);
}

}  // namespace
}  // namespace proc::io
