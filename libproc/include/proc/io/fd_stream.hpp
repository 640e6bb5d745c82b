// Checked writes to a file descriptor: every write(2) is looped over short
// counts and EINTR, and its first failure is kept with its errno so that a
// full disk or an I/O error reaches the caller instead of a truncated file.
#pragma once

#include <cstddef>
#include <ostream>
#include <streambuf>
#include <string>
#include <vector>

namespace proc::io {

/// Writes all `size` bytes to `fd`. Throws Error(kIo) "`name`: cannot write:
/// <strerror>" on the first failure (ENOSPC, EIO, EFBIG, …).
void writeAll(int fd, const void* data, std::size_t size, const std::string& name);

/// An std::ostream over a file descriptor it does not own, for writers that
/// take a stream (OpenMesh, tinygltf). Buffered (1 MiB); after a failed
/// write(2) the stream is bad and every later byte is dropped. check() flushes
/// and throws Error(kIo) naming `name` and the first errno if anything failed.
class FdOStream : public std::ostream {
 public:
  FdOStream(int fd, std::string name);
  ~FdOStream() override;
  /// Flushes; throws Error(kIo) if any write failed (or the stream is bad).
  void check();

 private:
  class Buffer : public std::streambuf {
   public:
    explicit Buffer(int fd);
    int error() const { return error_; }

   protected:
    int_type overflow(int_type c) override;
    std::streamsize xsputn(const char* s, std::streamsize n) override;
    int sync() override;

   private:
    bool drain(const char* data, std::size_t size);
    int fd_;
    int error_ = 0;
    std::vector<char> buffer_;
  };
  Buffer buffer_;
  std::string name_;
};

}  // namespace proc::io
