// Atomic writes: data goes to a temporary file in the destination's folder,
// registered for removal on SIGINT/SIGTERM, and is renamed over the final
// name only by commit(). An exception or a signal leaves nothing under the
// final name (and no temporary behind).
#pragma once

#include <string>

namespace proc::io {

/// Throws Error(kUsage) if `path` names an existing directory and
/// Error(kIo) if its folder does not exist or is not writable. Called before
/// expensive work so a bad output path fails fast.
void checkWritable(const std::string& path);

class AtomicFile {
 public:
  /// Reserves a temporary name beside `finalPath` (after checkWritable).
  explicit AtomicFile(std::string finalPath);
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;
  /// Removes the temporary file unless committed.
  ~AtomicFile();

  /// Where the writer should write. Keeps the final extension, so libraries
  /// that pick a format from the file name see the right one.
  const std::string& tempPath() const { return temp_; }
  const std::string& finalPath() const { return final_; }
  /// Renames the temporary over the final path (throws Error(kIo) on failure).
  void commit();

 private:
  std::string final_;
  std::string temp_;
  int slot_ = -1;
  bool committed_ = false;
};

/// Writes `bytes` to `path` through an AtomicFile.
void writeFileAtomic(const std::string& path, const std::string& bytes);

/// Size of a file in bytes (0 if it does not exist).
std::uint64_t fileSize(const std::string& path);

}  // namespace proc::io
