#include "proc/io/output_set.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <stdexcept>

#include "../test_util.hpp"
#include "proc/core/error.hpp"
#include "proc/io/fd_stream.hpp"
#include "proc/io/image.hpp"
#include "proc/io/raw.hpp"

namespace proc::io {
namespace {

void put(AtomicFile& f, const std::string& text) {
  writeAll(f.fd(), text.data(), text.size(), f.finalPath());
}

TEST(OutputSet, NothingChangesUntilCommitThenEverythingDoes) {
  test::TempDir dir;
  std::ofstream(dir / "a.txt") << "old a";
  {
    OutputSet set;
    put(set.add(dir / "a.txt"), "new a");
    put(set.add(dir / "b.txt"), "new b!");
    EXPECT_EQ(set.count(), 2u);
    EXPECT_EQ(set.size(dir / "b.txt"), 6u);  // the pending temporary's size
    EXPECT_EQ(set.size(dir / "unknown"), 0u);
    EXPECT_EQ(test::readText(dir / "a.txt"), "old a");
    EXPECT_FALSE(std::filesystem::exists(dir / "b.txt"));
    set.commit();
    EXPECT_TRUE(set.committed());
    set.commit();  // idempotent
  }
  EXPECT_EQ(test::readText(dir / "a.txt"), "new a");
  EXPECT_EQ(test::readText(dir / "b.txt"), "new b!");
  EXPECT_EQ(dir.listing(), "a.txt b.txt ");
}

TEST(OutputSet, AFailureBeforeCommitLeavesThePreviousOutputsAndNoTemporary) {
  test::TempDir dir;
  std::ofstream(dir / "h.png") << "old height";
  try {
    OutputSet set;
    put(set.add(dir / "h.png"), "new height");
    put(set.add(dir / "t.glb"), "new mesh, half");
    throw std::runtime_error("the mesh writer failed");
  } catch (const std::runtime_error&) {
  }
  EXPECT_EQ(test::readText(dir / "h.png"), "old height");
  EXPECT_EQ(dir.listing(), "h.png ");
}

TEST(OutputSet, AFailedRenamePutsTheEarlierOutputsBack) {
  test::TempDir dir;
  std::ofstream(dir / "a.txt") << "old a";
  OutputSet set;
  put(set.add(dir / "a.txt"), "new a");
  put(set.add(dir / "b.txt"), "new b");
  put(set.add(dir / "c.txt"), "new c");
  // b.txt becomes a non-empty folder after planning: its rename must fail.
  std::filesystem::create_directory(dir / "b.txt");
  std::ofstream(dir / "b.txt/keep") << "x";
  try {
    set.commit();
    ADD_FAILURE() << "commit succeeded";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::kIo);
    EXPECT_NE(std::string(e.what()).find("b.txt: cannot write"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(set.committed());
  EXPECT_EQ(test::readText(dir / "a.txt"), "old a");  // restored from its backup
  EXPECT_FALSE(std::filesystem::exists(dir / "c.txt"));
  EXPECT_TRUE(std::filesystem::is_directory(dir / "b.txt"));
}

TEST(OutputSet, TheSamePathTwiceIsABug) {
  test::TempDir dir;
  OutputSet set;
  set.add(dir / "x.txt");
  try {
    set.add(dir / "x.txt");
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::kInternal);
  }
}

TEST(OutputSet, WritersWriteIntoTheSetAndARawKeepsItsSidecar) {
  test::TempDir dir;
  Image image;
  image.width = 4, image.height = 2, image.channels = 1;
  image.pixels.assign(8, 0.25f);
  {
    OutputSet set;
    writeImage(dir / "h.r16", image, PixelType::kUInt16, nullptr, &set);
    writeImage(dir / "h.png", image, PixelType::kUInt16, nullptr, &set);
    writeImage(dir / "h.exr", image, PixelType::kFloat, nullptr, &set);  // a named temporary (OpenImageIO)
    EXPECT_EQ(set.count(), 4u);  // the RAW, its sidecar, the PNG and the EXR
    EXPECT_EQ(set.size(dir / "h.r16"), 16u);
    EXPECT_FALSE(std::filesystem::exists(dir / "h.r16.json"));
    set.commit();
  }
  EXPECT_EQ(dir.listing(), "h.exr h.png h.r16 h.r16.json ");
  EXPECT_EQ(readImage(dir / "h.r16").width, 4);
  EXPECT_NEAR(readImage(dir / "h.exr").pixels[3], 0.25f, 1e-6);
}

}  // namespace
}  // namespace proc::io
