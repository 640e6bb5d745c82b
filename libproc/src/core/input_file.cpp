#include "proc/core/input_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <utility>

#include "proc/core/error.hpp"
#include "proc/core/format.hpp"
#include "proc/core/memory.hpp"

namespace proc {

namespace {

const char* kindOf(mode_t mode) {
  if (S_ISFIFO(mode)) return "a FIFO";
  if (S_ISDIR(mode)) return "a directory";
  if (S_ISCHR(mode)) return "a character device";
  if (S_ISBLK(mode)) return "a block device";
  if (S_ISSOCK(mode)) return "a socket";
  return "not a plain file";
}

// Opens path; on success fd >= 0 and the size, else the problem.
struct Opened {
  int fd = -1;
  std::uint64_t size = 0;
  std::string problem;
};

Opened openRegular(const std::string& path) {
  Opened r;
  if (path.empty()) {
    r.problem = "file not found (empty name)";
    return r;
  }
  int fd;
  do {
    fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC | O_NOCTTY);
  } while (fd < 0 && errno == EINTR);
  if (fd < 0) {
    const int err = errno;
    struct stat st;
    if (err == ENOENT || err == ENOTDIR)
      r.problem = "file not found";
    else if (::stat(path.c_str(), &st) == 0 && !S_ISREG(st.st_mode))
      r.problem = cat("not a regular file (", kindOf(st.st_mode), ")");
    else
      r.problem = cat("cannot open: ", std::strerror(err));
    return r;
  }
  struct stat st;
  if (::fstat(fd, &st) != 0) {
    r.problem = cat("cannot open: ", std::strerror(errno));
    ::close(fd);
    return r;
  }
  if (!S_ISREG(st.st_mode)) {
    r.problem = cat("not a regular file (", kindOf(st.st_mode), ")");
    ::close(fd);
    return r;
  }
  r.fd = fd;
  r.size = std::uint64_t(st.st_size);
  return r;
}

}  // namespace

std::string inputProblem(const std::string& path) {
  Opened o = openRegular(path);
  if (o.fd >= 0) ::close(o.fd);
  return o.problem;
}

InputFile::InputFile(const std::string& path) : path_(path) {
  Opened o = openRegular(path);
  if (o.fd < 0) throwInput(path, ": ", o.problem);
  fd_ = o.fd;
  size_ = o.size;
}

InputFile::~InputFile() {
  if (fd_ >= 0) ::close(fd_);
}

InputFile::InputFile(InputFile&& other) noexcept
    : path_(std::move(other.path_)), fd_(std::exchange(other.fd_, -1)), size_(other.size_) {}

InputFile& InputFile::operator=(InputFile&& other) noexcept {
  if (this != &other) {
    if (fd_ >= 0) ::close(fd_);
    path_ = std::move(other.path_);
    fd_ = std::exchange(other.fd_, -1);
    size_ = other.size_;
  }
  return *this;
}

std::string InputFile::readAll() {
  checkMemory(size_, cat("reading ", path_));
  std::string data(std::size_t(size_), '\0');
  std::size_t got = 0;
  while (got < data.size()) {
    const ssize_t n = ::pread(fd_, data.data() + got, data.size() - got, off_t(got));
    if (n < 0) {
      if (errno == EINTR) continue;
      throwIo(path_, ": cannot read: ", std::strerror(errno));
    }
    if (n == 0) break;  // the file shrank since it was opened
    got += std::size_t(n);
  }
  data.resize(got);
  return data;
}

std::string readInputFile(const std::string& path) { return InputFile(path).readAll(); }

std::uint64_t checkInputFile(const std::string& path) { return InputFile(path).size(); }

void checkTextInput(std::string_view text, const std::string& file) {
  int line = 1;
  std::size_t lineStart = 0;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const auto c = static_cast<unsigned char>(text[i]);
    if (c == '\n') {
      ++line;
      lineStart = i + 1;
      continue;
    }
    if (c >= 0x20 && c != 0x7F) continue;
    if (c == '\t' || c == '\r' || c == '\v' || c == '\f') continue;
    char code[8];
    std::snprintf(code, sizeof code, "0x%02X", unsigned(c));
    throw Error(ErrorKind::kInput, FileLoc{file, line, int(i - lineStart) + 1},
                c == 0 ? cat("a NUL byte (", code, "): not a text file")
                       : cat("control character ", code, " (not text)"));
  }
}

}  // namespace proc
