// The grammar-authoring loop (issue 17): --watch re-derives and re-renders
// when the grammar (or anything a scene reads) changes, prints the error of
// a bad edit and keeps the last good picture; --trace-images writes one
// picture per derivation step.
#include <gtest/gtest.h>

#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "../test_util.hpp"
#include "proc/io/image.hpp"

namespace proc::test {
namespace {

// proc with `args`, stderr to `err`, in the background.
pid_t spawnProc(const std::vector<std::string>& args, const std::string& err) {
  std::vector<char*> argv;
  std::string program = PROC_CLI_PATH;
  argv.push_back(program.data());
  std::vector<std::string> copy = args;
  for (std::string& a : copy) argv.push_back(a.data());
  argv.push_back(nullptr);
  const pid_t pid = fork();
  if (pid == 0) {
    const int fd = open(err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const int null = open("/dev/null", O_RDWR);
    dup2(null, 0), dup2(null, 1), dup2(fd, 2);
    execv(argv[0], argv.data());
    _exit(127);
  }
  return pid;
}

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::size_t count(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (std::size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

// Waits up to 60 s for `done(stderr so far)`.
bool waitFor(const std::string& err, const std::function<bool(const std::string&)>& done) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (std::chrono::steady_clock::now() < end) {
    if (done(slurp(err))) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return false;
}

int interrupt(pid_t pid) {
  kill(pid, SIGINT);
  int status = 0;
  waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

void writeFile(const std::string& path, const std::string& text) {
  // As an editor saves: a new file renamed over the old one.
  { std::ofstream(path + ".swp") << text; }
  std::filesystem::rename(path + ".swp", path);
}

TEST(WatchCli, AGrammarEditedTwiceOnceBadly) {
  TempDir dir;
  const std::string g = dir / "g.lsys", pic = dir / "p.png", err = dir / "err.txt";
  writeFile(g, "axiom: F\niterations: 2\nF -> F[+F]F\n");
  const pid_t pid = spawnProc(
      {"lsystem", g, "--watch", "--preview", pic, "--preview-size", "48x32", "--mesh", dir / "p.obj"}, err);
  const auto waiting = [](std::size_t n) {
    return [n](const std::string& e) { return count(e, "watch: waiting for a change to") >= n; };
  };
  ASSERT_TRUE(waitFor(err, waiting(1))) << slurp(err);
  const std::string first = slurp(pic);
  ASSERT_FALSE(first.empty());
  EXPECT_EQ(io::readImage(pic).get("proc:iterations"), "2");
  // The summary shows the time of each stage.
  EXPECT_NE(slurp(err).find("time   derive:"), std::string::npos) << slurp(err);
  EXPECT_NE(slurp(err).find("time   render:"), std::string::npos) << slurp(err);

  // A bad edit: its error, in the file:line:col form, and the picture kept.
  writeFile(g, "axiom: F\niterations: 2\nF -> F[+F\n");
  ASSERT_TRUE(waitFor(err, waiting(2))) << slurp(err);
  EXPECT_NE(slurp(err).find(g + ":3:7: error: unbalanced brackets"), std::string::npos) << slurp(err);
  EXPECT_NE(slurp(err).find("watch: run 2 failed; the last good outputs stay"), std::string::npos);
  EXPECT_EQ(slurp(pic), first);

  // A good edit: a new picture of the new grammar.
  writeFile(g, "axiom: F\niterations: 3\nF -> F[+F]F\n");
  ASSERT_TRUE(waitFor(err, waiting(3))) << slurp(err);
  EXPECT_NE(slurp(pic), first);
  EXPECT_EQ(io::readImage(pic).get("proc:iterations"), "3");
  EXPECT_EQ(count(slurp(err), " done in "), 2u + 2u);  // the verb's summary and watch's line, twice

  EXPECT_EQ(interrupt(pid), 130);
  // Nothing half-written is left.
  for (const auto& e : std::filesystem::directory_iterator(dir.path()))
    EXPECT_EQ(e.path().filename().string().find(".tmp-"), std::string::npos) << e.path();
}

// A scene is watched with what it reads: editing its mesh renders again.
TEST(WatchCli, ASceneIsRenderedAgainWhenItsMeshChanges) {
  TempDir dir;
  const std::string pic = dir / "r.png", err = dir / "err.txt";
  writeFile(dir / "m.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
  writeFile(dir / "s.toml", "[render]\nsize = [32, 24]\n[object.m]\ntype = \"mesh\"\nfile = \"m.obj\"\n");
  const pid_t pid = spawnProc({"render", dir / "s.toml", "-o", pic, "--watch", "-q"}, err);
  const auto waiting = [](std::size_t n) {
    return [n](const std::string& e) { return count(e, "watch: waiting for a change to") >= n; };
  };
  ASSERT_TRUE(waitFor(err, waiting(1))) << slurp(err);
  EXPECT_NE(slurp(err).find("m.obj"), std::string::npos) << slurp(err);
  const std::string hash = io::readImage(pic).get("proc:scene_hash");
  writeFile(dir / "m.obj", "v 0 0 0\nv 3 0 0\nv 0 1 0\nf 1 2 3\n");
  ASSERT_TRUE(waitFor(err, waiting(2))) << slurp(err);
  EXPECT_NE(io::readImage(pic).get("proc:scene_hash"), hash);
  EXPECT_NE(slurp(err).find("watch: m.obj changed"), std::string::npos) << slurp(err);
  EXPECT_EQ(interrupt(pid), 130);
}

TEST(WatchCli, TraceImagesShowEveryStep) {
  TempDir dir;
  const std::string g = std::string(PROC_GRAMMARS) + "/abop-1.24a.lsys";
  const RunResult r = runProc("lsystem " + g + " -n 3 -q --preview-size 40x30 --trace-images " +
                              (dir / "steps") + " --preview " + (dir / "final.png"));
  ASSERT_EQ(r.exitCode, 0) << r.err;
  std::vector<std::string> names;
  for (const auto& e : std::filesystem::directory_iterator(dir / "steps"))
    names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  EXPECT_EQ(names,
            (std::vector<std::string>{"step-000.png", "step-001.png", "step-002.png", "step-003.png"}));
  for (int k = 0; k <= 3; ++k) {
    const io::Image step = io::readImage(dir / ("steps/" + names[std::size_t(k)]));
    EXPECT_EQ(step.width, 40);
    EXPECT_EQ(step.get("proc:step"), std::to_string(k));
  }
  // The last step is the derivation --preview draws: the same picture.
  EXPECT_EQ(io::readImage(dir / "steps/step-003.png").bytes, io::readImage(dir / "final.png").bytes);
  EXPECT_EQ(io::readImage(dir / "steps/step-003.png").pixels, io::readImage(dir / "final.png").pixels);
  EXPECT_NE(io::readImage(dir / "steps/step-002.png").pixels, io::readImage(dir / "final.png").pixels);
}

}  // namespace
}  // namespace proc::test
