// Input files: the one way libproc opens a file it reads — grammars, scenes,
// IFS and flame files, meshes, images and height maps, and every file one of
// them names. Only regular files are inputs: a FIFO, a device (/dev/zero, also
// through a symlink), a directory or a socket is refused at once, without
// blocking and without reading, and a file's size is checked against the
// memory limit (proc::checkMemory) before a byte of it is read.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>

namespace proc {

/// Why `path` cannot be read as an input, or "" when it can: "file not
/// found", "not a regular file (a FIFO)" (also "a directory", "a character
/// device", "a block device", "a socket"), "cannot open: Permission denied".
/// Opens the file (non-blocking) to find out, and closes it again.
std::string inputProblem(const std::string& path);

/// An open regular file: read-only, close-on-exec, opened with O_NONBLOCK so
/// that opening a FIFO returns at once (it is then refused). Symlinks are
/// followed; what they name must be a regular file. Move-only; closes on
/// destruction.
class InputFile {
 public:
  /// Throws Error(kInput) "<path>: <inputProblem>" (exit code 2).
  explicit InputFile(const std::string& path);
  ~InputFile();
  InputFile(InputFile&& other) noexcept;
  InputFile& operator=(InputFile&& other) noexcept;
  InputFile(const InputFile&) = delete;
  InputFile& operator=(const InputFile&) = delete;

  const std::string& path() const { return path_; }
  /// The size in bytes when the file was opened.
  std::uint64_t size() const { return size_; }
  int fd() const { return fd_; }

  /// The whole file (at most size() bytes: a file that grows while it is read
  /// is read as it was when opened). Checks size() against the memory limit
  /// first (Error(kInput) "reading <path> needs …"); a failing read() is
  /// Error(kIo).
  std::string readAll();

 private:
  std::string path_;
  int fd_ = -1;
  std::uint64_t size_ = 0;
};

/// InputFile(path).readAll().
std::string readInputFile(const std::string& path);

/// Checks `path` as InputFile does and returns its size, for a library that
/// opens files by name (OpenImageIO). The file could be replaced between the
/// check and the library's open; use InputFile where the bytes can be handed
/// over instead.
std::uint64_t checkInputFile(const std::string& path);

/// Refuses bytes that have no place in a text input (grammar, IFS, flame):
/// NUL and the other ASCII control characters except tab, line feed,
/// carriage return, vertical tab and form feed, and DEL. Throws Error(kInput)
/// at `file:line:col` ("a NUL byte (0x00): not a text file"). Linear time.
void checkTextInput(std::string_view text, const std::string& file);

}  // namespace proc
