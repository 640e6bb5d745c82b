#include "proc/core/input_file.hpp"

#include <gtest/gtest.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/un.h>
#include <unistd.h>

#include <chrono>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "../test_util.hpp"
#include "proc/core/error.hpp"
#include "proc/core/memory.hpp"

namespace proc {
namespace {

// The message of the Error `f` throws (and its kind must be kInput).
template <class F>
std::string inputError(F&& f) {
  try {
    f();
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::kInput) << e.what();
    EXPECT_EQ(e.exitCode(), 2);
    return e.what();
  }
  ADD_FAILURE() << "no error";
  return {};
}

TEST(InputFile, ReadsARegularFileAndItsSize) {
  test::TempDir dir;
  const std::string bytes("line 1\nline\0two\n", 16);
  std::ofstream(dir / "a.txt", std::ios::binary) << bytes;
  InputFile f(dir / "a.txt");
  EXPECT_EQ(f.size(), 16u);
  EXPECT_GE(f.fd(), 0);
  EXPECT_EQ(f.readAll(), bytes);
  EXPECT_EQ(readInputFile(dir / "a.txt"), bytes);
  EXPECT_EQ(checkInputFile(dir / "a.txt"), 16u);
  EXPECT_EQ(inputProblem(dir / "a.txt"), "");
  // Through a symlink to a regular file: fine.
  std::filesystem::create_symlink(dir / "a.txt", dir / "link.txt");
  EXPECT_EQ(readInputFile(dir / "link.txt"), bytes);
  std::ofstream(dir / "empty.txt");
  EXPECT_EQ(readInputFile(dir / "empty.txt"), "");
}

TEST(InputFile, MissingFileIsAnInputError) {
  test::TempDir dir;
  EXPECT_EQ(inputError([&] { InputFile f(dir / "none.lsys"); }), dir / "none.lsys" + ": file not found");
  EXPECT_EQ(inputError([&] { readInputFile(dir / "no/such/dir.toml"); }),
            dir / "no/such/dir.toml" + ": file not found");
  EXPECT_EQ(inputProblem(dir / "none"), "file not found");
}

TEST(InputFile, AFifoIsRefusedWithoutBlocking) {
  test::TempDir dir;
  ASSERT_EQ(::mkfifo((dir / "pipe.obj").c_str(), 0600), 0);
  const auto start = std::chrono::steady_clock::now();
  EXPECT_EQ(inputError([&] { readInputFile(dir / "pipe.obj"); }),
            dir / "pipe.obj" + ": not a regular file (a FIFO)");
  EXPECT_EQ(inputProblem(dir / "pipe.obj"), "not a regular file (a FIFO)");
  // No writer ever opens the FIFO: a blocking open would never return.
  EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(5));
}

TEST(InputFile, DevicesDirectoriesAndSocketsAreRefused) {
  test::TempDir dir;
  std::filesystem::create_symlink("/dev/zero", dir / "zero.png");
  EXPECT_EQ(inputError([&] { readInputFile(dir / "zero.png"); }),
            dir / "zero.png" + ": not a regular file (a character device)");
  EXPECT_EQ(inputError([&] { checkInputFile("/dev/null"); }),
            "/dev/null: not a regular file (a character device)");
  std::filesystem::create_directory(dir / "d.lsys");
  EXPECT_EQ(inputError([&] { readInputFile(dir / "d.lsys"); }),
            dir / "d.lsys" + ": not a regular file (a directory)");
  const std::string socketPath = dir / "s.toml";
  sockaddr_un address{};
  address.sun_family = AF_UNIX;
  ASSERT_LT(socketPath.size(), sizeof(address.sun_path));
  std::strcpy(address.sun_path, socketPath.c_str());
  const int s = ::socket(AF_UNIX, SOCK_STREAM, 0);
  ASSERT_GE(s, 0);
  ASSERT_EQ(::bind(s, reinterpret_cast<sockaddr*>(&address), sizeof address), 0);
  EXPECT_EQ(inputError([&] { readInputFile(socketPath); }), socketPath + ": not a regular file (a socket)");
  ::close(s);
}

TEST(InputFile, UnreadableFileIsAnInputError) {
  if (::geteuid() == 0) GTEST_SKIP() << "root reads any file";
  test::TempDir dir;
  std::ofstream(dir / "secret.lsys") << "axiom: F\n";
  std::filesystem::permissions(dir / "secret.lsys", std::filesystem::perms::none);
  EXPECT_EQ(inputError([&] { readInputFile(dir / "secret.lsys"); }),
            dir / "secret.lsys" + ": cannot open: Permission denied");
}

TEST(InputFile, SizeIsCheckedAgainstTheMemoryLimitBeforeReading) {
  test::TempDir dir;
  std::ofstream(dir / "big.obj") << std::string(4096, 'v');
  const auto saved = memoryLimit();
  setMemoryLimit(1000);
  InputFile f(dir / "big.obj");  // opening is fine: nothing is read
  const std::string message = inputError([&] { f.readAll(); });
  setMemoryLimit(saved);
  EXPECT_NE(message.find("reading " + dir / "big.obj" + " needs 4.00 KiB"), std::string::npos) << message;
}

TEST(InputFile, MovesTheDescriptor) {
  test::TempDir dir;
  std::ofstream(dir / "a") << "abc";
  InputFile a(dir / "a");
  const int fd = a.fd();
  InputFile b(std::move(a));
  EXPECT_EQ(b.fd(), fd);
  EXPECT_EQ(a.fd(), -1);  // NOLINT(bugprone-use-after-move): moved-from state is specified
  EXPECT_EQ(b.readAll(), "abc");
}

TEST(CheckTextInput, RefusesNulAndControlBytesAtTheirPosition) {
  EXPECT_NO_THROW(checkTextInput("axiom: F\r\n\tF -> FF\f\v\n\xE2\x86\x92 ok\n", "g.lsys"));
  const std::string nul("axiom: F\nF -> F\0G\n", 18);
  try {
    checkTextInput(nul, "g.lsys");
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::kInput);
    EXPECT_EQ(std::string(e.what()), "g.lsys:2:7: a NUL byte (0x00): not a text file");
  }
  try {
    checkTextInput("map 1 2\x01 3\n", "f.ifs");
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()), "f.ifs:1:8: control character 0x01 (not text)");
  }
  EXPECT_THROW(checkTextInput("a\x7F", "x"), Error);
}

}  // namespace
}  // namespace proc
