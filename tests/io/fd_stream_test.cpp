#include "proc/io/fd_stream.hpp"

#include <gtest/gtest.h>

#include <fcntl.h>
#include <unistd.h>

#include <string>

#include "../test_util.hpp"
#include "proc/core/error.hpp"

namespace proc::io {
namespace {

// The message of the Error(kIo) fn throws ("" and a test failure if none).
template <class Fn>
std::string ioError(Fn fn) {
  try {
    fn();
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::kIo);
    return e.what();
  }
  ADD_FAILURE() << "no error";
  return "";
}

struct Fd {
  int fd;
  explicit Fd(int f) : fd(f) {}
  ~Fd() {
    if (fd >= 0) ::close(fd);
  }
};

TEST(WriteAll, WritesEveryByte) {
  test::TempDir dir;
  const std::string path = dir / "x.bin";
  Fd f(::open(path.c_str(), O_WRONLY | O_CREAT, 0644));
  ASSERT_GE(f.fd, 0);
  const std::string bytes(3 << 20, 'q');  // larger than one write(2) may take on a pipe
  writeAll(f.fd, bytes.data(), bytes.size(), path);
  EXPECT_EQ(test::readText(path), bytes);
}

TEST(WriteAll, AFullDiskIsAnErrorNamingTheFileAndTheCause) {
  Fd full(::open("/dev/full", O_WRONLY));
  if (full.fd < 0) GTEST_SKIP() << "no /dev/full";
  const std::string message = ioError([&] { writeAll(full.fd, "abc", 3, "out/h.png"); });
  EXPECT_NE(message.find("out/h.png: cannot write"), std::string::npos) << message;
  EXPECT_NE(message.find("No space left on device"), std::string::npos) << message;
}

TEST(FdOStream, SmallAndLargePiecesArriveInOrder) {
  test::TempDir dir;
  const std::string path = dir / "s.txt";
  Fd f(::open(path.c_str(), O_WRONLY | O_CREAT, 0644));
  std::string expected;
  {
    FdOStream out(f.fd, path);
    for (int i = 0; i < 1000; ++i) {
      out << i << ' ';
      expected += std::to_string(i) + ' ';
    }
    const std::string big(2 << 20, 'b');  // past the 1 MiB buffer: written straight through
    out << big;
    expected += big;
    out << 'e';
    expected += 'e';
    EXPECT_NO_THROW(out.check());
  }
  EXPECT_EQ(test::readText(path), expected);
}

TEST(FdOStream, AFailedWriteMakesTheStreamBadAndCheckThrows) {
  Fd full(::open("/dev/full", O_WRONLY));
  if (full.fd < 0) GTEST_SKIP() << "no /dev/full";
  FdOStream out(full.fd, "m.ply");
  out << std::string(3 << 20, 'x');  // fails inside the writes, not only at the end
  EXPECT_FALSE(out.good());
  const std::string message = ioError([&] { out.check(); });
  EXPECT_NE(message.find("m.ply: cannot write: No space left on device"), std::string::npos) << message;
}

TEST(FdOStream, ABufferedTailThatCannotBeWrittenIsReportedByCheck) {
  Fd full(::open("/dev/full", O_WRONLY));
  if (full.fd < 0) GTEST_SKIP() << "no /dev/full";
  FdOStream out(full.fd, "tail.obj");
  out << "v 0 0 0\n";  // still in the buffer: good until flushed
  EXPECT_TRUE(out.good());
  EXPECT_NE(ioError([&] { out.check(); }).find("No space left"), std::string::npos);
}

}  // namespace
}  // namespace proc::io
