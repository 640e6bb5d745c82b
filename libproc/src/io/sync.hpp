// Pieces shared by AtomicFile and OutputSet (private to io).
#pragma once

#include <string>

namespace proc::io {

/// fsync()s a folder after renames into it; `name` is the output named in
/// the error. Filesystems that cannot sync a folder (EINVAL) are accepted.
void fsyncFolder(const std::string& folder, const std::string& name);

/// Sleeps for the seconds in the environment variable, if set (test hook).
void stallForTest(const char* variable);

}  // namespace proc::io
