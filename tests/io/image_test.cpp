#include "proc/io/image.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "../test_util.hpp"
#include "proc/core/error.hpp"
#include "proc/core/rng.hpp"
#include "proc/io/raw.hpp"

namespace proc::io {
namespace {

Image ramp16(std::int64_t w, std::int64_t h) {
  Image im;
  im.width = w;
  im.height = h;
  im.channels = 1;
  for (std::int64_t i = 0; i < w * h; ++i) im.pixels.push_back(float(i % 65536) / 65535.0f);
  im.metadata = {{"proc:seed", "18446744073709551615"}, {"proc:kind", "height"}};
  return im;
}

// Every 16-bit code value must come back exactly and linearly (no sRGB curve).
TEST(Image, Png16RoundTripIsExactAndLinear) {
  test::TempDir dir;
  const Image im = ramp16(256, 256);  // all 65536 codes
  writeImage(dir / "h.png", im, PixelType::kUInt16);
  const Image back = readImage(dir / "h.png");
  ASSERT_EQ(back.width, 256);
  ASSERT_EQ(back.channels, 1);
  EXPECT_EQ(back.storedType, PixelType::kUInt16);
  for (std::size_t i = 0; i < im.pixels.size(); ++i)
    ASSERT_EQ(std::lround(back.pixels[i] * 65535.0f), long(i % 65536)) << i;
  EXPECT_EQ(back.get("proc:seed"), "18446744073709551615");
  EXPECT_EQ(back.get("proc:kind"), "height");
}

TEST(Image, ExrFloatRoundTripIsExact) {
  test::TempDir dir;
  Image im;
  im.width = 64;
  im.height = 32;
  im.channels = 3;
  for (int i = 0; i < 64 * 32 * 3; ++i) im.pixels.push_back(float((rng::uniform(1, i, 0, 0) - 0.5) * 1e7));
  im.pixels[0] = 1e-30f;
  im.pixels[1] = -3.4e38f;
  im.metadata = {{"proc:seed", "7"}};
  writeImage(dir / "f.exr", im);
  const Image back = readImage(dir / "f.exr");
  EXPECT_EQ(back.storedType, PixelType::kFloat);
  ASSERT_EQ(back.pixels.size(), im.pixels.size());
  for (std::size_t i = 0; i < im.pixels.size(); ++i) ASSERT_EQ(back.pixels[i], im.pixels[i]);
  EXPECT_EQ(back.get("proc:seed"), "7");
}

TEST(Image, ExrHalfKeepsRepresentableValues) {
  test::TempDir dir;
  Image im;
  im.width = 4;
  im.height = 1;
  im.channels = 1;
  im.pixels = {0.5f, -2.0f, 1024.0f, 0.099975586f};  // all exact in half
  writeImage(dir / "h.exr", im, PixelType::kHalf);
  const Image back = readImage(dir / "h.exr");
  EXPECT_EQ(back.storedType, PixelType::kHalf);
  EXPECT_EQ(back.pixels, im.pixels);
}

TEST(Image, Tiff16KeepsValuesAndMetadata) {
  test::TempDir dir;
  const Image im = ramp16(128, 64);
  writeImage(dir / "h.tif", im);
  const Image back = readImage(dir / "h.tif");
  for (std::size_t i = 0; i < im.pixels.size(); ++i)
    ASSERT_EQ(std::lround(back.pixels[i] * 65535.0f), std::lround(im.pixels[i] * 65535.0f));
  EXPECT_EQ(back.get("proc:seed"), "18446744073709551615");
}

TEST(Image, Raw16RoundTripWithSidecarAndFlip) {
  test::TempDir dir;
  const Image im = ramp16(300, 200);
  for (bool flip : {false, true}) {
    RawOptions o;
    o.flipVertical = flip;
    writeRaw16(dir / "h.r16", im, o);
    EXPECT_EQ(test::readText(dir / "h.r16").size(), 300u * 200u * 2u);
    const Image back = readImage(dir / "h.r16");
    ASSERT_EQ(back.width, 300);
    ASSERT_EQ(back.height, 200);
    for (std::size_t i = 0; i < im.pixels.size(); ++i) ASSERT_EQ(back.pixels[i], im.pixels[i]);
    EXPECT_EQ(back.get("proc:kind"), "height");
  }
  // Little-endian on disk: sample 1 = 1/65535 → bytes 01 00.
  const std::string bytes = test::readText(dir / "h.r16");
  (void)bytes;
  RawOptions o;
  writeRaw16(dir / "le.r16", im, o);
  const std::string le = test::readText(dir / "le.r16");
  EXPECT_EQ(le[2], 1);
  EXPECT_EQ(le[3], 0);
}

TEST(Image, UnknownExtensionAndWrongTypeAreUsageErrors) {
  test::TempDir dir;
  const Image im = ramp16(4, 4);
  EXPECT_THROW(writeImage(dir / "h.bmpx", im), Error);
  EXPECT_THROW(writeImage(dir / "h.png", im, PixelType::kFloat), Error);
  EXPECT_EQ(dir.listing(), "");
}

TEST(Image, FailedWriteLeavesNothing) {
  test::TempDir dir;
  const Image im = ramp16(4, 4);
  EXPECT_THROW(writeImage(dir / "missing/h.png", im), Error);
  EXPECT_THROW(writeImage(dir.path().string(), im), Error);  // a directory
  EXPECT_EQ(dir.listing(), "");
}

}  // namespace
}  // namespace proc::io
