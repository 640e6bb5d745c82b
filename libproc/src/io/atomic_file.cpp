#include "proc/io/atomic_file.hpp"

#include <fstream>

#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>

#include "proc/core/error.hpp"
#include "proc/core/signals.hpp"

namespace proc::io {

namespace fs = std::filesystem;

namespace {
std::atomic<unsigned> g_counter{0};

std::string parentOf(const std::string& path) {
  const fs::path parent = fs::path(path).parent_path();
  return parent.empty() ? std::string(".") : parent.string();
}
}  // namespace

void checkWritable(const std::string& path) {
  if (path.empty()) throw Error(ErrorKind::kUsage, "empty output path");
  struct stat st;
  if (::stat(path.c_str(), &st) == 0 && S_ISDIR(st.st_mode))
    throw Error(ErrorKind::kUsage, cat(path, ": is a directory, expected a file name"));
  const std::string dir = parentOf(path);
  if (::stat(dir.c_str(), &st) != 0 || !S_ISDIR(st.st_mode))
    throwIo(path, ": cannot write: folder '", dir, "' does not exist");
  if (::access(dir.c_str(), W_OK | X_OK) != 0)
    throwIo(path, ": cannot write: folder '", dir, "' is not writable (", std::strerror(errno), ")");
}

AtomicFile::AtomicFile(std::string finalPath) : final_(std::move(finalPath)) {
  checkWritable(final_);
  const fs::path p(final_);
  const std::string name =
      cat(".", p.stem().string(), ".tmp-", ::getpid(), "-", g_counter++, p.extension().string());
  temp_ = (p.parent_path() / name).string();
  slot_ = registerTempFile(temp_);
}

AtomicFile::~AtomicFile() {
  if (!committed_) ::unlink(temp_.c_str());
  unregisterTempFile(slot_);
}

void AtomicFile::commit() {
  if (const char* stall = std::getenv("PROC_TEST_STALL_WRITE")) {
    // Test hook: hold the finished temporary file before the rename, so a
    // test can deliver a signal mid-write deterministically.
    ::usleep(static_cast<useconds_t>(std::atof(stall) * 1e6));
  }
  if (::rename(temp_.c_str(), final_.c_str()) != 0) throwIo(final_, ": cannot write: ", std::strerror(errno));
  committed_ = true;
}

std::uint64_t fileSize(const std::string& path) {
  struct stat st;
  return ::stat(path.c_str(), &st) == 0 ? std::uint64_t(st.st_size) : 0;
}

void writeFileAtomic(const std::string& path, const std::string& bytes) {
  AtomicFile file(path);
  {
    std::ofstream out(file.tempPath(), std::ios::binary);
    out.write(bytes.data(), std::streamsize(bytes.size()));
    out.flush();
    if (!out) throwIo(path, ": cannot write (disk full?)");
  }
  file.commit();
}

}  // namespace proc::io
