#include "proc/io/image.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <string_view>
#include <vector>

#include "../test_util.hpp"
#include "proc/core/error.hpp"
#include "proc/core/progress.hpp"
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

// Reading reports stage "read image" up to 1 (PNG rows; OpenImageIO's
// callback for EXR and TIFF), fractions never going back; the pixels are
// those read without a sink.
TEST(Image, ReadingReportsProgress) {
  struct Recorder : ProgressSink {
    std::vector<double> fractions;
    int finished = 0;
    void update(std::string_view stage, double f) override {
      EXPECT_EQ(stage, "read image");
      fractions.push_back(f);
    }
    void finish(std::string_view) override { ++finished; }
  };
  test::TempDir dir;
  const Image im = ramp16(512, 400);
  for (const char* name : {"h.png", "h.exr", "h.tif"}) {
    writeImage(dir / name, im);
    Recorder r;
    const Image a = readImage(dir / name, &r);
    EXPECT_EQ(a.pixels, readImage(dir / name).pixels) << name;
    ASSERT_FALSE(r.fractions.empty()) << name;
    for (std::size_t i = 1; i < r.fractions.size(); ++i)
      EXPECT_GE(r.fractions[i], r.fractions[i - 1]) << name;
    EXPECT_NEAR(r.fractions.back(), 1.0, 1e-3) << name;
    EXPECT_EQ(r.finished, 1) << name;
  }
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

// PNG chunks need their CRC (ISO 3309, as in zlib's crc32).
std::uint32_t crc32(const std::string& bytes) {
  std::uint32_t c = 0xFFFFFFFFu;
  for (unsigned char b : bytes) {
    c ^= b;
    for (int k = 0; k < 8; ++k) c = (c >> 1) ^ (0xEDB88320u & (0u - (c & 1u)));
  }
  return ~c;
}
std::string be32(std::uint32_t v) { return {char(v >> 24), char(v >> 16), char(v >> 8), char(v)}; }
std::string chunk(const std::string& kind, const std::string& data) {
  return be32(std::uint32_t(data.size())) + kind + data + be32(crc32(kind + data));
}

TEST(Image, PngHeaderClaimingMoreThanTheFileHoldsIsRefusedBeforeDecoding) {
  test::TempDir dir;
  // 30000 x 30000 RGB 8-bit in a ~70-byte file: 2.5 GiB of pixel data that
  // deflate (at most ~1032:1) cannot have produced from a few bytes.
  const std::string ihdr = be32(30000) + be32(30000) + std::string("\x08\x02\x00\x00\x00", 5);
  const std::string idat = std::string("\x78\x01", 2) + std::string(10, '\0');
  std::ofstream(dir / "liar.png", std::ios::binary)
      << std::string("\x89PNG\r\n\x1a\n", 8) + chunk("IHDR", ihdr) + chunk("IDAT", idat) + chunk("IEND", "");
  try {
    readImage(dir / "liar.png");
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::kInput);
    EXPECT_NE(std::string(e.what()).find("liar.png: the PNG header claims 30000x30000 pixels"),
              std::string::npos)
        << e.what();
  }
  // A real, maximally compressible PNG of the same kind passes the rule.
  Image flat;
  flat.width = 2048, flat.height = 2048, flat.channels = 1;
  flat.pixels.assign(std::size_t(2048 * 2048), 0.0f);
  writeImage(dir / "flat.png", flat, PixelType::kUInt8);
  EXPECT_LT(std::filesystem::file_size(dir / "flat.png"), 40000u);
  EXPECT_EQ(readImage(dir / "flat.png").width, 2048);
  // Truncated: an input error naming the file, not an I/O error.
  std::string bytes = test::readText(dir / "flat.png");
  std::ofstream(dir / "cut.png", std::ios::binary) << bytes.substr(0, bytes.size() / 2);
  try {
    readImage(dir / "cut.png");
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::kInput) << e.what();
    EXPECT_NE(std::string(e.what()).find("cut.png: PNG: "), std::string::npos) << e.what();
  }
}

TEST(Image, InputsThatAreNotRegularFilesAreRefused) {
  test::TempDir dir;
  std::filesystem::create_symlink("/dev/zero", dir / "zero.png");
  std::filesystem::create_symlink("/dev/zero", dir / "zero.exr");
  for (const char* name : {"zero.png", "zero.exr"}) {
    try {
      readImage(dir / name);
      FAIL() << name;
    } catch (const Error& e) {
      EXPECT_EQ(std::string(e.what()), dir / name + ": not a regular file (a character device)");
    }
  }
}

}  // namespace
}  // namespace proc::io
