// proc::Error: the one exception type of libproc. It carries a kind (which
// maps to the CLI's exit code) and, for errors in user files, a location
// printed as `file:line:col: message`. The whole message is built before the
// throw so that threads never interleave their output.
#pragma once

#include <optional>
#include <stdexcept>
#include <string>

#include "proc/core/format.hpp"

namespace proc {

/// A position in a user file. line and column count from 1; 0 = unknown.
struct FileLoc {
  std::string file;
  int line = 0;
  int column = 0;
  /// "file:line:col", "file:line" or "file", depending on what is known.
  std::string str() const;
};

enum class ErrorKind {
  kUsage,     ///< bad command-line usage (exit 2)
  kInput,     ///< bad input data: a file, a parameter, an impossible size (exit 2)
  kLimit,     ///< a limit reached while running (exit 1)
  kIo,        ///< the file system failed us: unwritable, missing, short read (exit 1)
  kInternal,  ///< a broken invariant: a bug in libproc (exit 1)
};

class Error : public std::runtime_error {
 public:
  Error(ErrorKind kind, const std::string& message);
  Error(ErrorKind kind, FileLoc where, const std::string& message);

  ErrorKind kind() const { return kind_; }
  const std::optional<FileLoc>& location() const { return where_; }
  /// The message without the location prefix.
  const std::string& message() const { return message_; }
  /// 2 for usage and input errors, 1 for everything else.
  int exitCode() const;

 private:
  ErrorKind kind_;
  std::optional<FileLoc> where_;
  std::string message_;
};

/// Shorthands: throw an Error of the given kind with the concatenated message.
template <class... Args>
[[noreturn]] void throwInput(const Args&... args) {
  throw Error(ErrorKind::kInput, cat(args...));
}
template <class... Args>
[[noreturn]] void throwIo(const Args&... args) {
  throw Error(ErrorKind::kIo, cat(args...));
}
template <class... Args>
[[noreturn]] void throwInternal(const Args&... args) {
  throw Error(ErrorKind::kInternal, cat(args...));
}
template <class... Args>
[[noreturn]] void throwLimit(const Args&... args) {
  throw Error(ErrorKind::kLimit, cat(args...));
}

[[noreturn]] void checkFailed(const char* expression, const char* file, int line);

}  // namespace proc

/// Invariant checks (pbrt's CHECK / DCHECK): a failure is a libproc bug and
/// throws Error(kInternal) naming the expression and the source line.
#define PROC_CHECK(x) ((x) ? (void)0 : ::proc::checkFailed(#x, __FILE__, __LINE__))
#ifdef NDEBUG
#define PROC_DCHECK(x) ((void)0)
#else
#define PROC_DCHECK(x) PROC_CHECK(x)
#endif
