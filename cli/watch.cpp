#include "watch.hpp"

#include <poll.h>
#include <sys/inotify.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <map>
#include <set>

#include "common.hpp"
#include "proc/core/error.hpp"
#include "proc/core/format.hpp"
#include "proc/core/stats.hpp"

namespace proc::cli {
namespace {

// An inotify descriptor watching the folders of `files` for a file of those
// names being written, replaced (an editor's rename) or created.
class Watcher {
 public:
  explicit Watcher(const std::vector<std::string>& files) {
    fd_ = inotify_init1(IN_CLOEXEC);
    if (fd_ < 0) throwIo("--watch: inotify: ", std::strerror(errno));
    for (const std::string& f : files) {
      if (f.empty()) continue;
      const std::filesystem::path p(f);
      const std::string dir = p.has_parent_path() ? p.parent_path().string() : ".";
      const int wd = inotify_add_watch(
          fd_, dir.c_str(),
          IN_CLOSE_WRITE | IN_MOVED_TO | IN_CREATE | IN_DELETE | IN_ATTRIB | IN_DELETE_SELF | IN_MOVE_SELF);
      // A folder that is not there (yet) holds nothing to watch; the run
      // says what is missing.
      if (wd < 0) continue;
      names_[wd].insert(p.filename().string());
    }
  }
  ~Watcher() {
    if (fd_ >= 0) close(fd_);
  }
  Watcher(const Watcher&) = delete;
  Watcher& operator=(const Watcher&) = delete;

  /// Blocks until a watched file changes, then waits until the folder has
  /// been quiet for 100 ms (an editor's save is several events); returns
  /// the names that changed.
  std::set<std::string> wait() {
    using Clock = std::chrono::steady_clock;
    std::set<std::string> changed;
    Clock::time_point quietUntil{}, giveUpAt{};
    for (;;) {
      int timeout = -1;
      if (!changed.empty()) {
        // 100 ms after the last change to a watched file, and at most 2 s
        // after the first (a folder another program keeps writing to).
        const auto end = std::min(quietUntil, giveUpAt);
        timeout = int(std::max<std::int64_t>(
            0, std::chrono::duration_cast<std::chrono::milliseconds>(end - Clock::now()).count()));
      }
      pollfd p{fd_, POLLIN, 0};
      const int n = poll(&p, 1, timeout);
      if (n < 0 && errno == EINTR) continue;
      if (n < 0) throwIo("--watch: poll: ", std::strerror(errno));
      if (n == 0) return changed;
      alignas(inotify_event) char buffer[16384];
      const ssize_t got = read(fd_, buffer, sizeof buffer);
      if (got < 0 && errno == EINTR) continue;
      if (got <= 0) throwIo("--watch: inotify read: ", std::strerror(errno));
      bool hit = false;
      for (ssize_t at = 0; at < got;) {
        const auto* e = reinterpret_cast<const inotify_event*>(buffer + at);
        at += ssize_t(sizeof(inotify_event) + e->len);
        if (e->mask & (IN_Q_OVERFLOW | IN_IGNORED | IN_DELETE_SELF | IN_MOVE_SELF)) {
          // Events lost, or a watched folder gone: run again (and watch anew).
          changed.insert(e->mask & IN_Q_OVERFLOW ? "(events overflowed)" : "(a watched folder)");
          hit = true;
          continue;
        }
        if (e->len == 0) continue;
        const auto it = names_.find(e->wd);
        if (it != names_.end() && it->second.count(e->name)) changed.insert(e->name), hit = true;
      }
      if (hit) {
        const auto now = Clock::now();
        if (quietUntil == Clock::time_point{}) giveUpAt = now + std::chrono::seconds(2);
        quietUntil = now + std::chrono::milliseconds(100);
      }
    }
  }

 private:
  int fd_ = -1;
  std::map<int, std::set<std::string>> names_;
};

}  // namespace

int watchLoop(const std::string& verb, const std::function<int()>& once,
              const std::function<std::vector<std::string>()>& inputs, int maxRuns) {
  for (int run = 1;; ++run) {
    std::vector<std::string> files = inputs();
    // Watches are in place before the run: a change during it runs again.
    Watcher watcher(files);
    Timer timer;
    try {
      const int code = once();
      std::cerr << "watch: run " << run << " done in " << formatSeconds(timer.seconds()) << "\n";
      if (code != 0) std::cerr << "watch: run " << run << " exited " << code << "\n";
    } catch (const Error& e) {
      if (e.kind() == ErrorKind::kUsage || e.kind() == ErrorKind::kInternal) throw;
      std::cerr << errorLine(verb, e) << "\n"
                << "watch: run " << run << " failed; the last good outputs stay\n";
    }
    if (maxRuns > 0 && run >= maxRuns) return 0;
    std::string list;
    for (const auto& f : files)
      if (!f.empty()) list += (list.empty() ? "" : ", ") + f;
    std::cerr << "watch: waiting for a change to " << list << " (Ctrl-C ends)" << std::endl;
    std::string names;
    for (const auto& n : watcher.wait()) names += (names.empty() ? "" : ", ") + n;
    std::cerr << "watch: " << names << " changed\n";
  }
}

}  // namespace proc::cli
