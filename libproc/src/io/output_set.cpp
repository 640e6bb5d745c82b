#include "proc/io/output_set.hpp"

#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <set>

#include "proc/core/error.hpp"
#include "proc/core/signals.hpp"
#include "sync.hpp"

namespace proc::io {

OutputSet::~OutputSet() = default;

AtomicFile& OutputSet::add(const std::string& finalPath, TempAccess access) {
  for (const auto& f : files_)
    if (f->finalPath() == finalPath) throwInternal(finalPath, ": written twice in one run");
  files_.push_back(std::make_unique<AtomicFile>(finalPath, access));
  return *files_.back();
}

std::uint64_t OutputSet::size(const std::string& finalPath) const {
  for (const auto& f : files_)
    if (f->finalPath() == finalPath) return f->size();
  return 0;
}

namespace {

// The previous version of an output, kept as a hard link while the set is
// renamed so that a failed rename can put it back.
struct Backup {
  std::string path;  // empty: no previous file, or it could not be linked
  bool existed = false;
  int slot = -1;
  ~Backup() {
    if (!path.empty()) ::unlink(path.c_str());
    unregisterTempFile(slot);
  }
};

}  // namespace

void OutputSet::commit() {
  if (committed_) return;
  stallForTest("PROC_TEST_STALL_COMMIT");
  for (const auto& f : files_) f->prepare();
  std::vector<Backup> backups(files_.size());
  for (std::size_t i = 0; i < files_.size(); ++i) {
    struct stat st;
    if (::lstat(files_[i]->finalPath().c_str(), &st) != 0) continue;
    backups[i].existed = true;
    const std::string name = hiddenName(files_[i]->finalPath(), ".bak");
    // Best effort: where hard links are not allowed, that output has no way back.
    if (::link(files_[i]->finalPath().c_str(), name.c_str()) == 0) {
      backups[i].path = name;
      backups[i].slot = registerTempFile(name);
    }
  }
  stallForTest("PROC_TEST_STALL_WRITE");
  for (std::size_t i = 0; i < files_.size(); ++i) {
    AtomicFile& f = *files_[i];
    if (::rename(f.tempPath().c_str(), f.finalPath().c_str()) == 0) {
      f.renamed();
      continue;
    }
    const int e = errno;
    for (std::size_t j = 0; j < i; ++j) {
      if (!backups[j].path.empty() && ::rename(backups[j].path.c_str(), files_[j]->finalPath().c_str()) == 0)
        backups[j].path.clear();
      else if (!backups[j].existed)
        ::unlink(files_[j]->finalPath().c_str());
    }
    throwIo(f.finalPath(), ": cannot write: ", std::strerror(e));
  }
  committed_ = true;
  std::set<std::string> folders;
  for (const auto& f : files_) {
    const std::filesystem::path parent = std::filesystem::path(f->finalPath()).parent_path();
    folders.insert(parent.empty() ? std::string(".") : parent.string());
  }
  for (const std::string& folder : folders) fsyncFolder(folder, folder);
}

}  // namespace proc::io
