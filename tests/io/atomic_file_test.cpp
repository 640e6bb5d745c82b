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

TEST(AtomicFile, ADescriptorTemporaryHasNoNameUntilPrepared) {
  test::TempDir dir;
  AtomicFile f(dir / "h.png", TempAccess::kDescriptor);
  if (!f.unnamed()) GTEST_SKIP() << "no O_TMPFILE on " << dir.path();
  ASSERT_GE(f.fd(), 0);
  ASSERT_EQ(::write(f.fd(), "png!", 4), 4);
  EXPECT_EQ(dir.listing(), "");  // a SIGKILL now leaves nothing
  EXPECT_EQ(f.size(), 4u);
  f.prepare();
  EXPECT_FALSE(f.unnamed());
  EXPECT_EQ(f.fd(), -1);
  EXPECT_TRUE(isTempName(std::filesystem::path(f.tempPath()).filename()));
  EXPECT_EQ(test::readText(f.tempPath()), "png!");
  f.commit();
  EXPECT_EQ(dir.listing(), "h.png ");
  EXPECT_EQ(test::readText(dir / "h.png"), "png!");
}

TEST(AtomicFile, TempNamesAreRecognisedByTheirPatternOnly) {
  EXPECT_TRUE(isTempName(".h.tmp-123-0.png"));
  EXPECT_TRUE(isTempName(".h.tmp-123-45"));
  EXPECT_TRUE(isTempName(".plant.tmp-9-1.d"));
  EXPECT_TRUE(isTempName(".a.b.tmp-9-1.bak"));
  EXPECT_FALSE(isTempName("h.tmp-123-0.png"));  // not hidden
  EXPECT_FALSE(isTempName(".h.tmp-123.png"));   // no counter
  EXPECT_FALSE(isTempName(".h.tmp-x-0.png"));
  EXPECT_FALSE(isTempName(".h.tmp-1-"));
  EXPECT_FALSE(isTempName(".bashrc"));
  EXPECT_TRUE(isTempName(std::filesystem::path(hiddenName("out/h.exr")).filename()));
}

TEST(AtomicFile, OrphansAreRemovedButLockedAndForeignFilesStay) {
  test::TempDir dir;
  // A live writer (its first write to the folder cleaned it): its temporary stays locked.
  AtomicFile live(dir / "n.exr", TempAccess::kPath);
  std::ofstream(live.tempPath()) << "being written";
  std::ofstream(dir / ".h.tmp-1-0.png") << "left by a killed run";
  std::ofstream(dir / ".keep.txt") << "not ours";
  std::filesystem::create_directory(dir / ".p.tmp-1-2.d");
  std::ofstream(dir / ".p.tmp-1-2.d/p.mat") << "scratch";
  EXPECT_EQ(removeOrphanTemps(dir.path()), 2u);
  EXPECT_EQ(dir.listing(), ".keep.txt " + std::filesystem::path(live.tempPath()).filename().string() + " ");
  live.commit();
  EXPECT_EQ(test::readText(dir / "n.exr"), "being written");
}

TEST(AtomicFile, TheFirstWriteToAFolderRemovesItsOrphans) {
  test::TempDir dir;
  std::ofstream(dir / ".old.tmp-99999-7.exr") << "orphan";
  writeFileAtomic(dir / "new.txt", "fresh");
  EXPECT_EQ(dir.listing(), "new.txt ");
}

TEST(AtomicFile, AReplacedNamedTemporaryIsNotCommitted) {
  test::TempDir dir;
  AtomicFile f(dir / "x.exr", TempAccess::kPath);
  const std::string temp = f.tempPath();
  ::unlink(temp.c_str());
  std::ofstream(temp) << "someone else's";
  EXPECT_EQ(kindOf([&] { f.commit(); }), ErrorKind::kIo);
  EXPECT_FALSE(std::filesystem::exists(dir / "x.exr"));
}

}  // namespace
}  // namespace proc::io
