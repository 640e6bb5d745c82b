#include "proc/io/atomic_file.hpp"

#include <gtest/gtest.h>

#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <stdexcept>

#include "../test_util.hpp"
#include "proc/core/error.hpp"

namespace proc::io {
namespace {

ErrorKind kindOf(const std::function<void()>& fn) {
  try {
    fn();
  } catch (const Error& e) {
    return e.kind();
  }
  ADD_FAILURE() << "no error";
  return ErrorKind::kInternal;
}

TEST(AtomicFile, NothingUnderTheFinalNameUntilCommit) {
  test::TempDir dir;
  const std::string target = dir / "height.exr";
  {
    AtomicFile f(target);
    EXPECT_EQ(f.finalPath(), target);
    // Beside the final file, with its extension.
    EXPECT_EQ(std::filesystem::path(f.tempPath()).parent_path(), dir.path());
    EXPECT_EQ(std::filesystem::path(f.tempPath()).extension(), ".exr");
    EXPECT_NE(f.tempPath(), target);
    std::ofstream(f.tempPath()) << "data";
    EXPECT_FALSE(std::filesystem::exists(target));
    f.commit();
  }
  EXPECT_EQ(test::readText(target), "data");
  EXPECT_EQ(dir.listing(), "height.exr ");
}

TEST(AtomicFile, WithoutCommitTheTemporaryIsRemovedAndTheOldFileKept) {
  test::TempDir dir;
  const std::string target = dir / "out.png";
  std::ofstream(target) << "old";
  try {
    AtomicFile f(target);
    std::ofstream(f.tempPath()) << "new, half written";
    throw std::runtime_error("writer failed");
  } catch (const std::runtime_error&) {
  }
  EXPECT_EQ(test::readText(target), "old");
  EXPECT_EQ(dir.listing(), "out.png ");
}

TEST(AtomicFile, WriteFileAtomicAndFileSize) {
  test::TempDir dir;
  const std::string bytes("a\0b\nc", 5);
  writeFileAtomic(dir / "x.bin", bytes);
  EXPECT_EQ(test::readText(dir / "x.bin"), bytes);
  EXPECT_EQ(fileSize(dir / "x.bin"), 5u);
  EXPECT_EQ(fileSize(dir / "missing"), 0u);
  writeFileAtomic(dir / "x.bin", "replaced");
  EXPECT_EQ(test::readText(dir / "x.bin"), "replaced");
  EXPECT_EQ(dir.listing(), "x.bin ");
}

TEST(AtomicFile, BadPathsFailFastWithTheirKinds) {
  test::TempDir dir;
  std::filesystem::create_directory(dir / "sub");
  EXPECT_EQ(kindOf([&] { checkWritable(dir / "sub"); }), ErrorKind::kUsage);
  EXPECT_EQ(kindOf([&] { checkWritable(""); }), ErrorKind::kUsage);
  EXPECT_EQ(kindOf([&] { checkWritable(dir / "no/such/folder/f.png"); }), ErrorKind::kIo);
  EXPECT_EQ(kindOf([&] { AtomicFile f(dir / "missing/f.png"); }), ErrorKind::kIo);
  EXPECT_NO_THROW(checkWritable(dir / "fine.png"));
  if (::geteuid() != 0) {  // root writes anywhere
    ::chmod((dir / "sub").c_str(), 0500);
    EXPECT_EQ(kindOf([&] { checkWritable(dir / "sub/f.png"); }), ErrorKind::kIo);
    ::chmod((dir / "sub").c_str(), 0700);
  }
}

}  // namespace
}  // namespace proc::io
