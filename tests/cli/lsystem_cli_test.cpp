// The `proc lsystem` command line.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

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
  const RunResult both =
      runProc("lsystem " + grammar("abop-1.24a") + " -n 1 --emit string -q --json=" + (dir / "s.json"));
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
  EXPECT_NE(bad.err.find(dir / "bad.lsys" + ":2:7: error: unbalanced brackets"), std::string::npos)
      << bad.err;
  const RunResult missing = runProc("lsystem " + (dir / "none.lsys"));
  EXPECT_EQ(missing.exitCode, 2);  // a missing input is bad input (README, "Exit codes")
  EXPECT_NE(missing.err.find(dir / "none.lsys" + ": file not found"), std::string::npos) << missing.err;
  const RunResult limit = runProc("lsystem " + grammar("abop-1.24a") + " -n 12 --max-modules 100000000");
  EXPECT_EQ(limit.exitCode, 1) << limit.err;
  EXPECT_NE(limit.err.find("step 11 would produce 122070311 modules"), std::string::npos) << limit.err;
}

// 10^5 nested parentheses, unary minus, '^' operands and calls: one line
// naming file:line:col, exit 2, no stack overflow (signal 11 before).
TEST(LsystemCli, DeepExpressionNestingIsOneLineAndExitTwo) {
  TempDir dir;
  const int n = 100000;
  const std::pair<std::string, std::string> cases[] = {
      {std::string(n, '(') + "1" + std::string(n, ')'), ":1:266:"},
      {std::string(n, '-') + "1", ":1:266:"},
      {[&] {
         std::string s;
         for (int i = 0; i < n; ++i) s += "2^";
         return s + "2";
       }(),
       ":1:523:"},
  };
  for (const auto& [expr, where] : cases) {
    std::ofstream(dir / "deep.lsys") << "axiom: F(" << expr << ")\n";
    const RunResult r = runProc("lsystem " + (dir / "deep.lsys") + " -q");
    EXPECT_EQ(r.exitCode, 2) << r.err.substr(0, 200);
    EXPECT_EQ(r.err, (dir / "deep.lsys") + where + " error: expression nested deeper than 256 levels\n");
  }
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

TEST(LsystemCli, MeshAndSvgOfTheHondaTree) {
  TempDir dir;
  const RunResult r = runProc("lsystem " + grammar("abop-2.6a") + " -n 6 --mesh " + (dir / "plant.glb") +
                              " --svg " + (dir / "plant.svg") + " --sides 8 --json -q");
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  const auto& t = j["results"]["turtle"];
  EXPECT_EQ(t["segments"], 63);  // 2^6 − 1
  EXPECT_EQ(t["triangles"], 63 * 16);
  EXPECT_EQ(t["sides"], 8);
  EXPECT_GT(j["stats"]["times"]["turtle"].get<double>(), 0.0);
  EXPECT_GT(j["stats"]["times"]["branch mesh"].get<double>(), 0.0);
  EXPECT_NEAR(t["cylinder_error"].get<double>(), 1 - std::cos(3.141592653589793 / 8), 1e-3);
  EXPECT_EQ(j["outputs"].size(), 2u);
  const std::string svg = readText(dir / "plant.svg");
  EXPECT_NE(svg.find("<polyline"), std::string::npos);
  EXPECT_NE(svg.find("proc_grammar="), std::string::npos);
  EXPECT_GT(readText(dir / "plant.glb").size(), std::size_t(63 * 16 * 12));
  // OBJ gets its MTL; PLY its vertex colours.
  ASSERT_EQ(
      runProc("lsystem " + grammar("abop-1.25") + " -n 3 --mesh " + (dir / "bush.obj") + " -q").exitCode, 0);
  EXPECT_NE(readText(dir / "bush.mtl").find("newmtl"), std::string::npos);
  ASSERT_EQ(
      runProc("lsystem " + grammar("abop-1.25") + " -n 3 --mesh " + (dir / "bush.ply") + " -q").exitCode, 0);
  EXPECT_NE(readText(dir / "bush.ply").find("property uchar red"), std::string::npos);
}

TEST(LsystemCli, BadMeshOptionsFailBeforeWork) {
  TempDir dir;
  const std::string base = "lsystem " + grammar("abop-2.6a") + " -q ";
  const RunResult sides = runProc(base + "--sides 2 --mesh " + (dir / "a.glb"));
  EXPECT_EQ(sides.exitCode, 2);
  EXPECT_NE(sides.err.find("--sides"), std::string::npos) << sides.err;
  EXPECT_EQ(runProc(base + "--mesh " + (dir / "a.xyz")).exitCode, 2);
  EXPECT_EQ(runProc(base + "--svg " + (dir / "a.png")).exitCode, 2);
  EXPECT_EQ(runProc(base + "--parts tubes,bark --mesh " + (dir / "a.glb")).exitCode, 2);
  EXPECT_EQ(runProc(base + "--mesh " + (dir / "no/such/a.glb")).exitCode, 1);
  // A grammar whose turtle leaves the range of double: a clear error, no file.
  std::ofstream(dir / "huge.lsys") << "axiom: A\nA -> F(1e300)A\nF(x) -> F(x*1e10)\n";
  const RunResult huge = runProc("lsystem " + (dir / "huge.lsys") + " -n 3 -q --mesh " + (dir / "h.glb"));
  EXPECT_NE(huge.exitCode, 0);
  EXPECT_EQ(dir.listing(), "huge.lsys ");
}

}  // namespace
}  // namespace proc::test
