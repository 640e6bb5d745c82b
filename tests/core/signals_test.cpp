#include "proc/core/signals.hpp"

#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <csignal>
#include <filesystem>
#include <fstream>
#include <vector>

#include "../test_util.hpp"
#include "proc/core/error.hpp"

namespace proc {
namespace {

TEST(Signals, ASignalRemovesRegisteredFilesAndExitsWith128PlusN) {
  test::TempDir dir;
  const std::string file = dir / "half-written.tmp", folder = dir / "scratch", kept = dir / "kept";
  std::ofstream(file) << "partial";
  std::ofstream(kept) << "not registered";
  std::filesystem::create_directory(folder);
  for (int sig : {SIGTERM, SIGINT, SIGHUP}) {
    std::ofstream(file) << "partial";
    std::filesystem::create_directory(folder);
    const pid_t child = ::fork();
    ASSERT_GE(child, 0);
    if (child == 0) {
      installSignalHandlers();
      installSignalHandlers();  // idempotent
      registerTempFile(file);
      registerTempFile(folder);
      ::raise(sig);
      ::_exit(0);  // not reached
    }
    int status = 0;
    ASSERT_EQ(::waitpid(child, &status, 0), child);
    ASSERT_TRUE(WIFEXITED(status)) << sig;
    EXPECT_EQ(WEXITSTATUS(status), 128 + sig);
    EXPECT_FALSE(std::filesystem::exists(file)) << sig;
    EXPECT_FALSE(std::filesystem::exists(folder)) << sig;
    EXPECT_TRUE(std::filesystem::exists(kept)) << sig;
  }
}

TEST(Signals, AtMostSixtyFourSlotsAndUnregisteringFreesOne) {
  std::vector<int> slots;
  try {
    for (int i = 0; i < 100; ++i)
      slots.push_back(registerTempFile("/nonexistent/proc-slot-" + std::to_string(i)));
    ADD_FAILURE() << "no limit";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::kInternal);
  }
  EXPECT_LE(slots.size(), 64u);
  EXPECT_GE(slots.size(), 60u);  // nothing else in this process holds many
  ASSERT_FALSE(slots.empty());
  unregisterTempFile(slots.back());
  slots.back() = registerTempFile("/nonexistent/proc-slot-again");
  for (int s : slots) unregisterTempFile(s);
  EXPECT_THROW(registerTempFile(std::string(5000, 'x')), Error);
}

}  // namespace
}  // namespace proc
