// The outputs of one run, committed together: each writer gets its own
// temporary file (io::AtomicFile) and the set holds them all until commit(),
// which renames them over their final names only after every one was written,
// fsync'ed and closed without error. A run that fails anywhere before —
// a full disk on the third file, a bad value, a signal — destroys the set,
// which removes every temporary and leaves all previous outputs as they were:
// never a new height map beside an old mesh, or a RAW file without its sidecar.
//
//   io::OutputSet outputs;
//   io::writeImage("h.png", heights, io::PixelType::kUInt16, nullptr, &outputs);
//   io::writeMesh("t.glb", mesh, meta, nullptr, &outputs);
//   outputs.commit();  // both appear, or (on error) neither changes
//
// The writers of io (writeImage, writeMesh, writeSvg, writeRaw16,
// writeHeightMap) take an optional OutputSet*; without one each write is
// committed on its own (still atomic).
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "proc/io/atomic_file.hpp"

namespace proc::io {

class OutputSet {
 public:
  OutputSet() = default;
  OutputSet(const OutputSet&) = delete;
  OutputSet& operator=(const OutputSet&) = delete;
  /// Removes every temporary that was not committed.
  ~OutputSet();

  /// A new temporary for `finalPath`, held until commit(). Throws Error(kIo)
  /// (see AtomicFile) and Error(kInternal) if the path is already in the set.
  AtomicFile& add(const std::string& finalPath, TempAccess access = TempAccess::kDescriptor);
  /// Bytes written so far to the pending output `finalPath` (0 if not in the set).
  std::uint64_t size(const std::string& finalPath) const;
  std::size_t count() const { return files_.size(); }

  /// Prepares every file (fsync, close: nothing final is touched if one
  /// fails), then renames each over its final name. If a rename fails, the
  /// outputs already renamed get their previous versions back (kept as hard
  /// links until the end) and Error(kIo) is thrown. Idempotent.
  void commit();
  bool committed() const { return committed_; }

 private:
  std::vector<std::unique_ptr<AtomicFile>> files_;
  bool committed_ = false;
};

/// The set to write into: `outputs` if given, else `local` (which the
/// caller commits at the end of its write).
inline OutputSet& outputSetOr(OutputSet* outputs, OutputSet& local) { return outputs ? *outputs : local; }

}  // namespace proc::io
