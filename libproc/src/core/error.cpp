#include "proc/core/error.hpp"

namespace proc {

std::string FileLoc::str() const {
  if (line <= 0) return file;
  if (column <= 0) return cat(file, ":", line);
  return cat(file, ":", line, ":", column);
}

Error::Error(ErrorKind kind, const std::string& message)
    : std::runtime_error(message), kind_(kind), message_(message) {}

Error::Error(ErrorKind kind, FileLoc where, const std::string& message)
    : std::runtime_error(where.str() + ": " + message),
      kind_(kind),
      where_(std::move(where)),
      message_(message) {}

int Error::exitCode() const { return kind_ == ErrorKind::kUsage || kind_ == ErrorKind::kInput ? 2 : 1; }

void checkFailed(const char* expression, const char* file, int line) {
  throw Error(ErrorKind::kInternal,
              cat("internal error: check failed: ", expression, " (", file, ":", line, ")"));
}

}  // namespace proc
