// The `proc noise` command line.
#include <gtest/gtest.h>

#include <cmath>
#include <sstream>

#include <nlohmann/json.hpp>

#include "../test_util.hpp"
#include "proc/io/image.hpp"

namespace proc::test {
namespace {

TEST(NoiseCli, WritesTextureNormalAndHeight) {
  TempDir dir;
  const RunResult r = runProc(
      "noise --type fbm --octaves 8 --frequency 4 --size 128 --seed 1 --tileable -o " + (dir / "tex.png") +
      " --normal " + (dir / "n.png") + " --height " + (dir / "h.exr") + " --json -q");
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["command"], "noise");
  EXPECT_EQ(j["outputs"].size(), 3u);
  const double bound = j["parameters"]["bound"][1];
  const io::Image h = io::readImage(dir / "h.exr");
  ASSERT_EQ(h.width, 128);
  for (float v : h.pixels) ASSERT_LE(std::fabs(v), bound);
  EXPECT_EQ(io::readImage(dir / "n.png").channels, 3);
  EXPECT_EQ(h.get("proc:seed"), "1");
}

// --tileable rounds each octave to whole cells per tile: the frequency used
// is reported, and a warning says when it is not the one asked for (0.4 cells
// across a 1-unit tile can only be 1 cell; 4 with lacunarity 2 stays exact).
TEST(NoiseCli, TileableReportsTheFrequencyItUses) {
  TempDir dir;
  const RunResult rounded =
      runProc("noise --tileable --frequency 0.4 --size 32 -o " + (dir / "a.png") + " --json -q");
  ASSERT_EQ(rounded.exitCode, 0) << rounded.err;
  const auto a = nlohmann::json::parse(rounded.out);
  EXPECT_EQ(a["parameters"]["frequency_used"][0], 1.0);
  EXPECT_EQ(a["parameters"]["frequency_used"][1], 1.0);
  ASSERT_EQ(a["warnings"].size(), 1u);
  EXPECT_NE(rounded.err.find("warning: --tileable rounds"), std::string::npos) << rounded.err;
  const RunResult exact =
      runProc("noise --tileable --frequency 4 --octaves 6 --size 32 -o " + (dir / "b.png") + " --json -q");
  ASSERT_EQ(exact.exitCode, 0) << exact.err;
  const auto b = nlohmann::json::parse(exact.out);
  EXPECT_EQ(b["parameters"]["frequency_used"][0], 4.0);
  EXPECT_EQ(b["parameters"]["tile_rounding_max_relative"], 0.0);
  EXPECT_FALSE(b.contains("warnings"));
  EXPECT_EQ(exact.err, "");
}

// A tileable texture shifted by one whole tile is the same image.
TEST(NoiseCli, TileableShiftedByATileIsIdentical) {
  TempDir dir;
  const std::string common =
      "noise --type ridged --octaves 5 --frequency 3 --lacunarity 1.9 --size 64x48 --tileable -q --simd "
      "scalar";
  ASSERT_EQ(runProc(common + " --height " + (dir / "a.exr")).exitCode, 0);
  ASSERT_EQ(runProc(common + " --origin 1,0.75 --height " + (dir / "b.exr")).exitCode, 0);
  const io::Image a = io::readImage(dir / "a.exr"), b = io::readImage(dir / "b.exr");
  ASSERT_EQ(a.pixels.size(), b.pixels.size());
  for (std::size_t i = 0; i < a.pixels.size(); ++i) ASSERT_NEAR(a.pixels[i], b.pixels[i], 1e-6);
}

TEST(NoiseCli, PresetIsAnSrgbColourImage) {
  TempDir dir;
  ASSERT_EQ(runProc("noise --preset marble --size 64 -q -o " + (dir / "m.png")).exitCode, 0);
  const io::Image m = io::readImage(dir / "m.png");
  EXPECT_EQ(m.channels, 3);
  EXPECT_EQ(m.storedType, io::PixelType::kUInt8);
  EXPECT_EQ(m.get("proc:preset"), "marble");
}

// `sample` with no options is Perlin's reference implementation: the table
// of tests/data/perlin2002.md.
TEST(NoiseCli, SampleReproducesTheReferenceTable) {
  TempDir dir;
  std::ofstream(dir / "points") << "3.14 42 7\n0.5 0.5 0.5\n0.25 0.75 0.125\n1000000.5 0.5 0.5\n\n0.5 0.5\n";
  const RunResult r = runProc("noise sample < " + (dir / "points"));
  ASSERT_EQ(r.exitCode, 0) << r.err;
  std::istringstream lines(r.out);
  std::vector<std::vector<double>> rows;
  std::string line;
  while (std::getline(lines, line)) {
    std::istringstream in(line);
    std::vector<double> v;
    for (double x; in >> x;) v.push_back(x);
    rows.push_back(v);
  }
  ASSERT_EQ(rows.size(), 5u);
  EXPECT_NEAR(rows[0][0], 0.13691995878400012, 1e-12);
  EXPECT_NEAR(rows[1][0], -0.25, 1e-12);
  EXPECT_NEAR(rows[2][0], -0.070603896980173886, 1e-12);
  EXPECT_NEAR(rows[3][0], 0.125, 1e-12);
  EXPECT_EQ(rows[0].size(), 4u);  // value + 3 gradient components
  EXPECT_EQ(rows[4].size(), 3u);  // 2D: value + 2
  // Shortest round-trip output: re-reading the text gives the same double.
  EXPECT_EQ(r.out.substr(0, r.out.find(' ')), "0.13691995878400012");
}

TEST(NoiseCli, HelpExplainsGainAsHurst) {
  const RunResult r = runProc("noise --help");
  EXPECT_EQ(r.exitCode, 0);
  EXPECT_NE(r.out.find("gain 0.5 at lacunarity 2 is H = 1, very smooth"), std::string::npos);
  EXPECT_NE(r.out.find("Examples:"), std::string::npos);
}

TEST(NoiseCli, BadInputIsOneLineAndExitTwo) {
  TempDir dir;
  const std::string out = " -o " + (dir / "x.png");
  const std::pair<std::string, std::string> cases[] = {
      {"noise --octaves -1" + out, "octaves"},
      {"noise --octaves 65" + out, "octaves"},
      {"noise --frequency abc" + out, "frequency"},
      {"noise --frequency -2" + out, "frequency"},
      {"noise --lacunarity 0.5" + out, "lacunarity"},
      {"noise --gain -0.5" + out, "gain"},
      {"noise --hurst -1" + out, "--hurst"},
      {"noise --gain 0.5 --hurst 1" + out, "excludes"},
      {"noise --period 0,4" + out, "period"},
      {"noise --period 4" + out, "--period"},
      {"noise --preset velvet" + out, "unknown preset"},
      {"noise --ramp nope" + out, "unknown ramp"},
      {"noise --ramp 0:#00000,1:#ffffff" + out, "--ramp"},
      {"noise --type cellular --dimensions 4" + out, "dimensions"},
      {"noise --size 0" + out, "too small"},
      {"noise -o " + (dir / "x.gif"), "unknown image format"},
  };
  for (const auto& [args, expected] : cases) {
    const RunResult r = runProc(args);
    EXPECT_EQ(r.exitCode, 2) << args << "\n" << r.err;
    EXPECT_NE(r.err.find(expected), std::string::npos) << args << "\n" << r.err;
    EXPECT_LE(std::count(r.err.begin(), r.err.end(), '\n'), 2) << args << "\n" << r.err;
  }
  EXPECT_EQ(dir.listing(), "");
}

TEST(NoiseCli, MalformedSampleLinesNameTheLine) {
  TempDir dir;
  std::ofstream(dir / "bad") << "1 2 3\n\n1 2 oops\n";
  const RunResult r = runProc("noise sample < " + (dir / "bad"));
  EXPECT_EQ(r.exitCode, 2);
  EXPECT_NE(r.err.find("<stdin>:3:"), std::string::npos) << r.err;
  std::ofstream(dir / "five") << "1 2 3 4 5\n";
  const RunResult five = runProc("noise sample < " + (dir / "five"));
  EXPECT_EQ(five.exitCode, 2);
  EXPECT_NE(five.err.find("<stdin>:1:"), std::string::npos) << five.err;
}

}  // namespace
}  // namespace proc::test
