// `proc completion bash|zsh|fish` (issue 17): each script parses in its
// shell, and completing real command lines gives the verbs, options and
// enumerated values the CLI itself accepts.
#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <regex>
#include <set>
#include <sstream>
#include <string>

#include "../test_util.hpp"

namespace proc::test {
namespace {

// Runs a shell command; its stdout, or "exit N" on failure.
std::string shell(const TempDir& dir, const std::string& command) {
  const std::string out = dir / "shell.out";
  const int status = std::system((command + " >" + out + " 2>&1").c_str());
  std::ifstream in(out);
  std::stringstream s;
  s << in.rdbuf();
  return status == 0 ? s.str() : "exit " + std::to_string(status) + ": " + s.str();
}

bool have(const char* program) {
  return std::system((std::string("command -v ") + program + " >/dev/null 2>&1").c_str()) == 0;
}

TEST(CompletionCli, ScriptsParseInTheirShells) {
  TempDir dir;
  for (const char* sh : {"bash", "zsh", "fish"}) {
    const RunResult r = runProc(std::string("completion ") + sh);
    ASSERT_EQ(r.exitCode, 0) << r.err;
    { std::ofstream(dir / (std::string("c.") + sh)) << r.out; }
    if (!have(sh)) {
      ADD_FAILURE() << sh << " is not installed (scripts/bootstrap installs it)";
      continue;
    }
    EXPECT_EQ(shell(dir, std::string(sh) + " -n " + (dir / (std::string("c.") + sh))), "") << sh;
  }
  const RunResult bad = runProc("completion tcsh");
  EXPECT_EQ(bad.exitCode, 2);
  EXPECT_NE(bad.err.find("(did you mean 'bash'?)"), std::string::npos) << bad.err;
}

// Completes `words` (the last one being typed) with the bash script.
std::string completeBash(const TempDir& dir, const std::string& words) {
  { std::ofstream(dir / "c.bash") << runProc("completion bash").out; }
  {
    std::ofstream(dir / "t.sh")
        << "source " << (dir / "c.bash") << "\nCOMP_WORDS=(" << words
        << ")\nCOMP_CWORD=$(( ${#COMP_WORDS[@]} - 1 ))\n_proc\necho \"${COMPREPLY[*]}\"\n";
  }
  std::string out = shell(dir, "cd " + dir.path().string() + " && bash " + (dir / "t.sh"));
  if (!out.empty() && out.back() == '\n') out.pop_back();
  return out;
}

TEST(CompletionCli, BashCompletesVerbsOptionsAndValues) {
  TempDir dir;
  EXPECT_EQ(completeBash(dir, "proc ter"), "terrain");
  EXPECT_EQ(completeBash(dir, "proc terrain --roug"), "--roughness");
  EXPECT_EQ(completeBash(dir, "proc noise --type p"), "perlin");
  EXPECT_EQ(completeBash(dir, "proc noise sam"), "sample");
  EXPECT_EQ(completeBash(dir, "proc noise sample --ty"), "--type");
  EXPECT_EQ(completeBash(dir, "proc lsystem ch"), "check");
  EXPECT_EQ(completeBash(dir, "proc fractal mandel"), "mandelbrot");
  EXPECT_EQ(completeBash(dir, "proc fractal julia --colouring h"), "histogram");
  EXPECT_EQ(completeBash(dir, "proc completion f"), "fish");
  // A value that is a file: the files of the folder.
  { std::ofstream(dir / "grass.lsys") << "axiom: F\n"; }
  EXPECT_EQ(completeBash(dir, "proc lsystem gra"), "grass.lsys");
  EXPECT_EQ(completeBash(dir, "proc terrain --mesh gra"), "grass.lsys");
  // A name with a space is one completion.
  { std::ofstream(dir / "my scene.toml") << "\n"; }
  {
    std::ofstream(dir / "t.sh")
        << "source " << (dir / "c.bash")
        << "\nCOMP_WORDS=(proc render my)\nCOMP_CWORD=2\n_proc\nprintf '[%s]' \"${COMPREPLY[@]}\"\n";
  }
  EXPECT_EQ(shell(dir, "cd " + dir.path().string() + " && bash " + (dir / "t.sh")), "[my scene.toml]");
}

// Every option `--help` lists, for every verb, is offered: the script is
// generated from the definition, not written beside it.
TEST(CompletionCli, EveryOptionOfEveryVerbIsOffered) {
  TempDir dir;
  const std::string script = runProc("completion bash").out;
  const std::regex option(R"((^|[ ,])(--[a-z][a-z0-9-]*))");
  for (const char* verb : {"terrain", "noise", "noise sample", "lsystem", "lsystem check", "render",
                           "preview", "fractal", "info", "completion"}) {
    const std::string help = runProc(std::string(verb) + " --help").out;
    std::set<std::string> listed;
    for (std::sregex_iterator it(help.begin(), help.end(), option), end; it != end; ++it) {
      const std::string name = (*it)[2];
      // Options only named in prose (other verbs', examples) are not this verb's.
      if (help.find("  " + name) == std::string::npos && help.find("," + name) == std::string::npos) continue;
      listed.insert(name);
    }
    EXPECT_GE(listed.size(), 1u) << verb;  // --help at least
    const std::string offered = completeBash(dir, std::string("proc ") + verb + " --");
    for (const std::string& name : listed)
      EXPECT_NE((" " + offered + " ").find(" " + name + " "), std::string::npos) << verb << " " << name;
  }
}

TEST(CompletionCli, FishCompletesWithDescriptions) {
  if (!have("fish")) GTEST_FAIL() << "fish is not installed (scripts/bootstrap installs it)";
  TempDir dir;
  { std::ofstream(dir / "c.fish") << runProc("completion fish").out; }
  auto complete = [&](const std::string& line) {
    return shell(dir, "fish -c 'source " + (dir / "c.fish") + "; complete -C \"" + line + "\"'");
  };
  EXPECT_EQ(complete("proc ter"), "terrain\tFractal terrain: height, normal, bump maps and meshes\n");
  EXPECT_EQ(complete("proc noise --type tur").rfind("turbulence", 0), 0u);
  EXPECT_EQ(complete("proc noise sample --octa").rfind("--octaves\t", 0), 0u);
}

}  // namespace
}  // namespace proc::test
