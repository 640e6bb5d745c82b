#include "proc/io/fd_stream.hpp"

#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "proc/core/error.hpp"

namespace proc::io {

namespace {

// 0 on success, else the errno of the failed write(2).
int writeLoop(int fd, const char* data, std::size_t size) {
  while (size > 0) {
    const ssize_t n = ::write(fd, data, size);
    if (n < 0) {
      if (errno == EINTR) continue;
      return errno;
    }
    if (n == 0) return EIO;  // no progress on a regular file: treat as an I/O error
    data += n;
    size -= std::size_t(n);
  }
  return 0;
}

}  // namespace

void writeAll(int fd, const void* data, std::size_t size, const std::string& name) {
  if (const int e = writeLoop(fd, static_cast<const char*>(data), size))
    throwIo(name, ": cannot write: ", std::strerror(e));
}

FdOStream::Buffer::Buffer(int fd) : fd_(fd), buffer_(std::size_t{1} << 20) {
  setp(buffer_.data(), buffer_.data() + buffer_.size());
}

bool FdOStream::Buffer::drain(const char* data, std::size_t size) {
  if (error_ != 0) return false;
  error_ = writeLoop(fd_, data, size);
  return error_ == 0;
}

FdOStream::Buffer::int_type FdOStream::Buffer::overflow(int_type c) {
  if (!drain(pbase(), std::size_t(pptr() - pbase()))) return traits_type::eof();
  setp(buffer_.data(), buffer_.data() + buffer_.size());
  if (!traits_type::eq_int_type(c, traits_type::eof())) {
    *pptr() = traits_type::to_char_type(c);
    pbump(1);
  }
  return traits_type::not_eof(c);
}

std::streamsize FdOStream::Buffer::xsputn(const char* s, std::streamsize n) {
  if (error_ != 0) return 0;
  const std::size_t room = std::size_t(epptr() - pptr());
  if (std::size_t(n) <= room) {
    std::memcpy(pptr(), s, std::size_t(n));
    pbump(int(n));
    return n;
  }
  // Large pieces go straight through after what is buffered.
  if (sync() != 0 || !drain(s, std::size_t(n))) return 0;
  return n;
}

int FdOStream::Buffer::sync() {
  if (!drain(pbase(), std::size_t(pptr() - pbase()))) return -1;
  setp(buffer_.data(), buffer_.data() + buffer_.size());
  return 0;
}

FdOStream::FdOStream(int fd, std::string name) : std::ostream(nullptr), buffer_(fd), name_(std::move(name)) {
  rdbuf(&buffer_);
}

FdOStream::~FdOStream() = default;

void FdOStream::check() {
  flush();
  if (buffer_.error() != 0) throwIo(name_, ": cannot write: ", std::strerror(buffer_.error()));
  if (!good()) throwIo(name_, ": cannot write");
}

}  // namespace proc::io
