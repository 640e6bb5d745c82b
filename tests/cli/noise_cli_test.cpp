// The `proc noise` command line.
#include <gtest/gtest.h>

#include <cmath>
#include <sstream>

#include <nlohmann/json.hpp>

#include "../test_util.hpp"
#include "proc/io/image.hpp"
#include "proc/noise/fractal_sum.hpp"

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

// Huge origins: the default fBm at 1e14 and 1e15 goes to the double path and
// says so, and every pixel of the EXR equals Fractal::value (computed here,
// at the pixel centres the help documents) within the reported bound; with
// --exact-deviation the stats carry the measured maximum instead, below the
// bound. (Before: the SIMD path ran there, 0.20 and 0.60 off, exit 0.)
TEST(NoiseCli, HugeOriginsEqualTheDoublePathWithinTheReportedBound) {
  TempDir dir;
  noise::FractalParams p;  // the CLI's defaults: fbm, 8 octaves, frequency 4
  p.octaves = 8;
  p.frequency = 4;
  const noise::Fractal f(p);
  for (const char* origin : {"1e14", "1e15"}) {
    const RunResult r = runProc(std::string("noise --size 96x4 --origin ") + origin + ",0 --height " +
                                (dir / "h.exr") + " --json -q");
    ASSERT_EQ(r.exitCode, 0) << r.err;
    const auto j = nlohmann::json::parse(r.out);
    const auto& counts = j["stats"]["counts"];
    EXPECT_EQ(counts["simd_samples"], 0) << origin;
    EXPECT_EQ(counts["double_samples"], 96 * 4) << origin;
    EXPECT_EQ(counts["double_segments"], 4) << origin;
    EXPECT_EQ(counts["simd_deviation_measured"], 0);
    const auto& dev = j["stats"]["metrics"]["simd_max_deviation"];
    EXPECT_NE(dev["unit"].get<std::string>().find("bound"), std::string::npos);
    const double bound = dev["value"];
    EXPECT_LT(bound, 1e-6);
    const io::Image h = io::readImage(dir / "h.exr");
    const double o = std::stod(origin), step = 1.0 / 96;
    for (std::int64_t y = 0; y < 4; ++y)
      for (std::int64_t x = 0; x < 96; ++x)
        ASSERT_LE(std::fabs(double(h.pixels[std::size_t(y * 96 + x)]) -
                            f.value(o + 0.5 * step + double(x) * step, 0.5 * step + double(y) * step, 0.0)),
                  bound)
            << origin << " " << x << "," << y;
    const RunResult e =
        runProc(std::string("noise --size 96x4 --origin ") + origin + ",0 --exact-deviation --json -q");
    ASSERT_EQ(e.exitCode, 0) << e.err;
    const auto m = nlohmann::json::parse(e.out)["stats"];
    EXPECT_EQ(m["counts"]["simd_deviation_measured"], 1);
    EXPECT_NE(m["metrics"]["simd_max_deviation"]["unit"].get<std::string>().find("measured"),
              std::string::npos);
    EXPECT_LE(m["metrics"]["simd_max_deviation"]["value"].get<double>(),
              m["metrics"]["simd_deviation_bound"]["value"].get<double>());
  }
}

// An overview from 0 to 1.2e8 lattice cells straddles the SIMD path's limit
// (2^26 cells; 2048 columns keep the step below the kernel's 1e5 cells per
// sample): one image, both paths, counted per row piece; the measured
// maximum deviation stays below the reported bound.
TEST(NoiseCli, AnOverviewStraddlingTheLimitUsesBothPaths) {
  const RunResult r =
      runProc("noise --type perlin --frequency 1 --extent 1.2e8 --size 2048x3 --exact-deviation --json -q");
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const auto s = nlohmann::json::parse(r.out)["stats"];
  EXPECT_GT(s["counts"]["simd_samples"].get<std::int64_t>(), 0);
  EXPECT_GT(s["counts"]["double_samples"].get<std::int64_t>(), 0);
  EXPECT_EQ(s["counts"]["simd_segments"], 3);
  EXPECT_EQ(s["counts"]["double_segments"], 3);
  EXPECT_LE(s["metrics"]["simd_max_deviation"]["value"].get<double>(),
            s["metrics"]["simd_deviation_bound"]["value"].get<double>());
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
