#include "proc/io/raw.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "../test_util.hpp"
#include "proc/core/error.hpp"

namespace proc::io {
namespace {

// Moved from image_test.cpp.
TEST(Image, RawWithoutSidecarMustBeSquare) {
  test::TempDir dir;
  std::ofstream(dir / "sq.r16", std::ios::binary).write("\x01\x00\x02\x00\x03\x00\x04\x00", 8);
  const Image sq = readRaw16(dir / "sq.r16");
  EXPECT_EQ(sq.width, 2);
  EXPECT_EQ(sq.pixels[3], 4.0f / 65535.0f);
  std::ofstream(dir / "odd.r16", std::ios::binary).write("\x01\x00\x02\x00\x03\x00", 6);
  EXPECT_THROW(readRaw16(dir / "odd.r16"), Error);
}

TEST(Image, BadRawSidecarsAreInputErrors) {
  const std::string data(8, '\0');
  for (const char* side :
       {"{", "[]", R"({"width": 2})", R"({"width": 2, "height": 3})", R"({"width": -2, "height": -1})",
        R"({"width": 2, "height": 2, "byte_order": "middle"})", R"({"width": "2", "height": 2})",
        "11111111E11111", "{\"w\": 1e99999}"}) {
    try {
      parseRaw16(data, side, "x.r16");
      FAIL() << side;
    } catch (const Error& e) {
      EXPECT_EQ(e.kind(), ErrorKind::kInput) << side;
      EXPECT_EQ(std::string(e.what()).rfind("x.r16: ", 0), 0u) << e.what();
    }
  }
  const Image big = parseRaw16(std::string("\x12\x34\x00\x01", 4),
                               R"({"width": 2, "height": 1, "byte_order": "big"})", "b");
  EXPECT_EQ(std::lround(big.pixels[0] * 65535), 0x1234);
  EXPECT_EQ(std::lround(big.pixels[1] * 65535), 1);
}

TEST(Raw, SamplesAreLittleEndianSixteenBitAndFlipReversesRows) {
  test::TempDir dir;
  Image im;
  im.width = 3, im.height = 2, im.channels = 1;
  for (int code : {0, 1, 256, 0x1234, 65534, 65535}) im.pixels.push_back(float(code) / 65535.0f);
  writeRaw16(dir / "a.r16", im);
  const std::string bytes = test::readText(dir / "a.r16");
  ASSERT_EQ(bytes.size(), 12u);
  auto code = [&](std::size_t i) {
    return unsigned(std::uint8_t(bytes[2 * i])) | unsigned(std::uint8_t(bytes[2 * i + 1])) << 8;
  };
  const unsigned want[] = {0, 1, 256, 0x1234, 65534, 65535};
  for (std::size_t i = 0; i < 6; ++i) EXPECT_EQ(code(i), want[i]) << i;
  // Flipped: the bottom row first on disk, the same image read back.
  RawOptions o;
  o.flipVertical = true;
  writeRaw16(dir / "b.r16", im, o);
  const std::string flipped = test::readText(dir / "b.r16");
  EXPECT_EQ(flipped.substr(0, 6), bytes.substr(6, 6));
  EXPECT_EQ(flipped.substr(6, 6), bytes.substr(0, 6));
  const Image back = readRaw16(dir / "b.r16");
  ASSERT_EQ(back.pixels.size(), 6u);
  for (std::size_t i = 0; i < 6; ++i) EXPECT_EQ(std::lround(back.pixels[i] * 65535), long(want[i])) << i;
  // The sidecar names the size.
  EXPECT_NE(test::readText(dir / "b.r16.json").find("\"width\""), std::string::npos);
}

}  // namespace
}  // namespace proc::io
