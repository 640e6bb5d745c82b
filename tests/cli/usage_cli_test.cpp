// Usage errors as a new user meets them (issue 17): a mistyped verb, option
// or fractal kind is one line naming it, with the closest real name, in
// the form "proc VERB: error: …", exit 2, and nothing written.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "../test_util.hpp"
#include "proc/core/color.hpp"
#include "proc/io/image.hpp"

namespace proc::test {
namespace {

std::string grammar(const std::string& name) { return std::string(PROC_GRAMMARS) + "/" + name + ".lsys"; }

// One line of stderr (a trailing newline), exit 2, no output file.
void expectOneLine(const RunResult& r, const std::string& line, const std::filesystem::path& out) {
  EXPECT_EQ(r.exitCode, 2) << r.err;
  EXPECT_EQ(r.err, line + "\n");
  EXPECT_FALSE(std::filesystem::exists(out)) << out;
}

TEST(UsageCli, AMistypedVerbIsNamedWithTheClosestVerb) {
  TempDir dir;
  expectOneLine(
      runProc("terain --size 33 -o " + (dir / "x.png")),
      "proc: error: unknown verb 'terain' (did you mean 'terrain'?) (verbs: terrain, noise, lsystem, "
      "render, preview, fractal, info, completion) (see 'proc --help')",
      dir / "x.png");
  // Nothing close: the list alone.
  const RunResult r = runProc("xyzzy");
  EXPECT_EQ(r.exitCode, 2);
  EXPECT_NE(r.err.find("unknown verb 'xyzzy' (verbs: terrain,"), std::string::npos) << r.err;
}

TEST(UsageCli, AMistypedOptionIsNamedWithTheClosestOption) {
  TempDir dir;
  expectOneLine(runProc("terrain --rougness 0.8 --size 33 -o " + (dir / "x.png")),
                "proc terrain: error: unknown option '--rougness' (did you mean '--roughness'?) (see 'proc "
                "terrain --help')",
                dir / "x.png");
  expectOneLine(runProc("fractal mandelbrot --iteratons=50 -o " + (dir / "m.png")),
                "proc fractal: error: unknown option '--iteratons' (did you mean '--iterations'?) (see 'proc "
                "fractal --help')",
                dir / "m.png");
  // An enumerated value: CLI11's message and the closest member.
  expectOneLine(
      runProc("noise --simd scalr -o " + (dir / "n.png")),
      "proc noise: error: --simd: scalr not in {auto,scalar} (did you mean 'scalar'?) (see 'proc noise "
      "--help')",
      dir / "n.png");
  // A value that merely looks odd is not an unknown option: CLI11's own message stays.
  const RunResult r = runProc("noise --octaves eight -o " + (dir / "n.png"));
  EXPECT_EQ(r.exitCode, 2);
  EXPECT_NE(r.err.find("Could not convert: --octaves = eight"), std::string::npos) << r.err;
}

TEST(UsageCli, AMistypedFractalKindListsEveryKind) {
  TempDir dir;
  const RunResult r = runProc("fractal mandelbrott -o " + (dir / "m.png"));
  EXPECT_EQ(r.exitCode, 2);
  EXPECT_NE(r.err.find("proc fractal: error: unknown fractal 'mandelbrott' (did you mean 'mandelbrot'?)"),
            std::string::npos)
      << r.err;
  for (const char* kind : {"ifs", "flame", "plasma", "clouds", "coastline", "dla", "sierpinski-tetrahedron"})
    EXPECT_NE(r.err.find(kind), std::string::npos) << kind;
  EXPECT_FALSE(std::filesystem::exists(dir / "m.png"));
}

// --json takes a file only as --json=FILE: before a positional it is a flag
// (it used to take the grammar for the JSON file's name and fail).
TEST(UsageCli, JsonBeforeAPositionalLeavesItAlone) {
  TempDir dir;
  const std::string grammar = dir / "g.lsys";
  { std::ofstream(grammar) << "axiom: F\niterations: 2\nF -> F+F\n"; }
  const RunResult r = runProc("lsystem --json " + grammar + " -q");
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["command"], "lsystem");
  const RunResult f = runProc("lsystem --json=" + (dir / "s.json") + " " + grammar + " -q");
  ASSERT_EQ(f.exitCode, 0) << f.err;
  EXPECT_TRUE(f.out.empty()) << f.out;
  std::ifstream in(dir / "s.json");
  EXPECT_EQ(nlohmann::json::parse(in)["command"], "lsystem");
}

// The colour image of an escape-time fractal as EXR (linear float) and TIFF
// (16-bit sRGB): the same colours as the PNG, decoded (was exit 1, "8-bit
// byte images are written as 8-bit PNG only"); RAW is a usage error.
TEST(UsageCli, EscapeTimeColourImagesAsExrAndTiff) {
  TempDir dir;
  const std::string view = "fractal julia --size 24x16 -q -o ";
  ASSERT_EQ(runProc(view + (dir / "j.png")).exitCode, 0);
  ASSERT_EQ(runProc(view + (dir / "j.exr")).exitCode, 0);
  ASSERT_EQ(runProc(view + (dir / "j.tif")).exitCode, 0);
  const io::Image png = io::readImage(dir / "j.png"), exr = io::readImage(dir / "j.exr"),
                  tif = io::readImage(dir / "j.tif");
  ASSERT_EQ(png.pixels.size(), exr.pixels.size());
  ASSERT_EQ(png.pixels.size(), tif.pixels.size());
  for (std::size_t k = 0; k < png.pixels.size(); ++k) {
    // readImage gives PNG and TIFF codes in [0, 1] as stored (sRGB); EXR linear.
    EXPECT_NEAR(exr.pixels[k], srgbToLinear(png.pixels[k]), 1e-6) << k;
    EXPECT_NEAR(tif.pixels[k], png.pixels[k], 1e-4) << k;
  }
  EXPECT_EQ(exr.colorSpace, "Linear");
  const RunResult r = runProc(view + (dir / "j.r16"));
  EXPECT_EQ(r.exitCode, 2) << r.err;
  EXPECT_NE(r.err.find("the colour image is written as .png"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir / "j.r16"));
}

// Every verb: a bad flag is a usage error (exit 2) in the form "proc VERB:
// error: …"; a missing input is bad input (exit 2), an output in a missing
// folder a runtime failure (exit 1); an error at a place in a file is
// "file:line:col: error: …". One line each, nothing written.
TEST(UsageCli, EveryVerbReportsErrorsInOneForm) {
  TempDir dir;
  const std::string out = dir / "o.png";
  const std::vector<std::pair<std::string, std::string>> verbs = {
      {"terrain", "terrain --size 33 --height " + out},
      {"noise", "noise --size 16 -o " + out},
      {"noise sample", "noise sample"},
      {"lsystem", "lsystem " + grammar("abop-1.24a")},
      {"lsystem check", "lsystem check " + grammar("abop-1.24a")},
      {"render", "render " + (dir / "none.toml") + " -o " + out},
      {"preview", "preview " + (dir / "none.obj") + " -o " + out},
      {"fractal", "fractal mandelbrot --size 8x8 -o " + out},
      {"info", "info " + grammar("abop-1.24a")},
  };
  for (const auto& [verb, command] : verbs) {
    const RunResult r = runProc(command + " --bogus-flag </dev/null");
    EXPECT_EQ(r.exitCode, 2) << verb;
    EXPECT_EQ(r.err,
              "proc " + verb + ": error: unknown option '--bogus-flag' (see 'proc " + verb + " --help')\n");
    EXPECT_FALSE(std::filesystem::exists(out)) << verb;
  }
  // Missing inputs.
  for (const auto& [verb, args] : std::vector<std::pair<std::string, std::string>>{
           {"lsystem", dir / "none.lsys"},
           {"lsystem check", dir / "none.lsys"},
           {"render", (dir / "none.toml") + " -o " + out},
           {"preview", (dir / "none.obj") + " -o " + out},
           {"fractal", "ifs --file " + (dir / "none.ifs") + " -o " + out},
           {"info", dir / "none.png"}}) {
    const RunResult r = runProc(verb + " " + args);
    EXPECT_EQ(r.exitCode, 2) << verb;
    EXPECT_EQ(r.err.rfind("proc " + verb + ": error: " + dir.path().string() + "/none.", 0), 0u) << r.err;
    EXPECT_NE(r.err.find(": file not found\n"), std::string::npos) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_FALSE(std::filesystem::exists(out)) << verb;
  }
  // Outputs in a folder that does not exist.
  const std::string lost = dir / "no/such/o.png";
  for (const auto& [verb, args] : std::vector<std::pair<std::string, std::string>>{
           {"terrain", "--size 33 --height " + lost},
           {"noise", "--size 16 -o " + lost},
           {"fractal", "mandelbrot --size 8x8 -o " + lost},
           {"lsystem", grammar("abop-1.24a") + " --svg " + (dir / "no/such/p.svg")}}) {
    const RunResult r = runProc(verb + " " + args);
    EXPECT_EQ(r.exitCode, 1) << verb;
    EXPECT_EQ(r.err.rfind("proc " + verb + ": error: ", 0), 0u) << r.err;
    EXPECT_NE(r.err.find("does not exist"), std::string::npos) << r.err;
  }
  // A place in a file: the compilers' form, for a grammar, a scene and stdin.
  { std::ofstream(dir / "bad.lsys") << "axiom: F\nF -> F[+F\n"; }
  { std::ofstream(dir / "bad.toml") << "[camera]\nfovy = 40\n"; }
  const RunResult g = runProc("lsystem " + (dir / "bad.lsys") + " -q");
  EXPECT_EQ(g.exitCode, 2);
  EXPECT_EQ(g.err.rfind((dir / "bad.lsys") + ":2:7: error: unbalanced brackets", 0), 0u) << g.err;
  const RunResult s = runProc("render " + (dir / "bad.toml") + " -o " + out);
  EXPECT_EQ(s.exitCode, 2);
  EXPECT_EQ(s.err,
            (dir / "bad.toml") + ":2:1: error: unknown key 'fovy' in [camera] (did you mean 'fov'?)\n");
  const RunResult n = runProc("noise sample <" + (dir / "bad.lsys"));
  EXPECT_EQ(n.exitCode, 2);
  EXPECT_EQ(n.err, "<stdin>:1: error: 'axiom:' is not a number (expected x y, x y z or x y z w)\n");
}

// A short option no verb has is named as it is (one letter is too little to
// guess from); a negative number is still a value.
TEST(UsageCli, AnUnknownShortOptionIsNamed) {
  TempDir dir;
  expectOneLine(runProc("lsystem " + grammar("abop-1.24a") + " -o " + (dir / "p.obj")),
                "proc lsystem: error: unknown option '-o' (see 'proc lsystem --help')", dir / "p.obj");
}

}  // namespace
}  // namespace proc::test
