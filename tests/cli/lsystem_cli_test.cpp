// The `proc lsystem` command line.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "../test_util.hpp"

namespace proc::test {
namespace {

std::string grammar(const std::string& name) { return std::string(PROC_GRAMMARS) + "/" + name + ".lsys"; }

TEST(LsystemCli, EmitsTheDerivedString) {
  const RunResult r = runProc("lsystem " + grammar("abop-1.24a") + " -n 1 --emit string -q");
  ASSERT_EQ(r.exitCode, 0) << r.err;
  EXPECT_EQ(r.out, "F[+F]F[-F]F\n");
  const RunResult p = runProc("lsystem " + grammar("abop-2.6a") + " -n 1 --emit string -q");
  ASSERT_EQ(p.exitCode, 0) << p.err;
  EXPECT_EQ(p.out, "!(10)F(1)[&(45)B(0.6,7.069999999999999)]/(137.5)A(0.9,7.069999999999999)\n");
}

TEST(LsystemCli, JsonReportsModulesPerStep) {
  TempDir dir;
  const RunResult r = runProc("lsystem " + grammar("abop-1.24a") + " --json -q");
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["command"], "lsystem");
  EXPECT_EQ(j["results"]["modules_per_step"], nlohmann::json::array({1, 11, 61, 311, 1561, 7811}));
  EXPECT_EQ(j["stats"]["counts"]["modules"], 7811);
  EXPECT_GT(j["stats"]["counts"]["peak_bytes"].get<long>(), 0);
  // --emit needs --json=FILE (stdout carries the string).
  EXPECT_EQ(runProc("lsystem " + grammar("abop-1.24a") + " --emit string --json").exitCode, 2);
  const RunResult both = runProc("lsystem " + grammar("abop-1.24a") + " -n 1 --emit string -q --json=" + (dir / "s.json"));
  EXPECT_EQ(both.out, "F[+F]F[-F]F\n");
  EXPECT_EQ(nlohmann::json::parse(readText(dir / "s.json"))["stats"]["counts"]["modules"], 11);
}

TEST(LsystemCli, TracePrintsTheFirstSteps) {
  const RunResult r = runProc("lsystem " + grammar("abop-1.24d") + " --trace 2");
  ASSERT_EQ(r.exitCode, 0) << r.err;
  EXPECT_NE(r.err.find("step 0 (1 modules): X"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("step 1 (12 modules): F[+X]F[-X]+X"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("step 2 ("), std::string::npos);
  EXPECT_EQ(r.err.find("step 3 ("), std::string::npos);
}

TEST(LsystemCli, SeedOverridesTheGrammar) {
  const std::string base = "lsystem " + grammar("abop-1.27") + " --emit string -q";
  EXPECT_EQ(runProc(base + " --seed 9").out, runProc(base + " --seed 9").out);
  EXPECT_NE(runProc(base + " --seed 9").out, runProc(base + " --seed 10").out);
}

TEST(LsystemCli, ErrorsAndLimits) {
  TempDir dir;
  std::ofstream(dir / "bad.lsys") << "axiom: F\nF -> F[+F\n";
  const RunResult bad = runProc("lsystem " + (dir / "bad.lsys"));
  EXPECT_EQ(bad.exitCode, 2);
  EXPECT_NE(bad.err.find(dir / "bad.lsys" + ":2:7: unbalanced brackets"), std::string::npos) << bad.err;
  const RunResult missing = runProc("lsystem " + (dir / "none.lsys"));
  EXPECT_EQ(missing.exitCode, 1);
  const RunResult limit = runProc("lsystem " + grammar("abop-1.24a") + " -n 12 --max-modules 100000000");
  EXPECT_EQ(limit.exitCode, 1) << limit.err;
  EXPECT_NE(limit.err.find("step 11 would produce 122070311 modules"), std::string::npos) << limit.err;
}

TEST(LsystemCli, CheckLintsAndStrictFails) {
  TempDir dir;
  std::ofstream(dir / "lint.lsys") << "axiom: A\nA -> B\nQ -> A\n";
  const RunResult r = runProc("lsystem check " + (dir / "lint.lsys"));
  EXPECT_EQ(r.exitCode, 0);
  EXPECT_NE(r.out.find(":3:1: warning: rule 'Q -> A' can never apply"), std::string::npos) << r.out;
  EXPECT_EQ(runProc("lsystem check --strict " + (dir / "lint.lsys")).exitCode, 1);
  EXPECT_EQ(runProc("lsystem check --strict " + grammar("abop-1.24a")).exitCode, 0);
}

}  // namespace
}  // namespace proc::test
