// The `proc terrain` command line: outputs, exit codes, error messages,
// atomic writes and signals.
#include <gtest/gtest.h>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <sstream>
#include <thread>

#include <nlohmann/json.hpp>

#include "../test_util.hpp"
#include "proc/io/image.hpp"
#include "proc/io/mesh_io.hpp"

namespace proc::test {
namespace {

int lineCount(const std::string& s) { return int(std::count(s.begin(), s.end(), '\n')); }

TEST(TerrainCli, WritesEveryOutputAndJson) {
  TempDir dir;
  const RunResult r =
      runProc("terrain --size 129 --roughness 0.7 --seed 7 --height " + (dir / "h.png") + " --normal " +
              (dir / "n.png") + " --bump " + (dir / "b.tif") + " --slope " + (dir / "s.exr") +
              " --curvature " + (dir / "c.exr") + " --mesh " + (dir / "t.ply") + " --json -q");
  ASSERT_EQ(r.exitCode, 0) << r.err;
  EXPECT_EQ(r.err, "");  // --quiet
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["schema"], 1);
  EXPECT_EQ(j["command"], "terrain");
  EXPECT_EQ(j["parameters"]["seed"], "7");
  EXPECT_EQ(j["outputs"].size(), 6u);
  EXPECT_EQ(j["stats"]["counts"]["samples"], 129 * 129);
  const io::Image h = io::readImage(dir / "h.png");
  EXPECT_EQ(h.width, 129);
  EXPECT_EQ(h.storedType, io::PixelType::kUInt16);
  EXPECT_EQ(h.get("proc:seed"), "7");
  EXPECT_EQ(h.get("proc:roughness"), "0.7");
  const io::Image n = io::readImage(dir / "n.png");
  EXPECT_EQ(n.channels, 3);
  EXPECT_EQ(n.get("proc:normal_convention"), "opengl");
  const auto mesh = io::readMesh(dir / "t.ply");
  EXPECT_EQ(mesh.vertexCount(), 129u * 129u);
  EXPECT_EQ(mesh.triangleCount(), 2u * 128u * 128u);
}

// The same command in two folders: the same bytes, whatever --threads says
// (the recorded command line leaves it out, as it cannot change the output).
TEST(TerrainCli, SameArgumentsSameBytesForAnyThreadCount) {
  TempDir a, b;
  ASSERT_EQ(runProc("terrain --size 513 --seed 3 -q --threads 1 -o h.exr", "cd " + a.path().string() + " &&")
                .exitCode,
            0);
  ASSERT_EQ(runProc("terrain --size 513 --seed 3 -q --threads 2 -o h.exr", "cd " + b.path().string() + " &&")
                .exitCode,
            0);
  EXPECT_EQ(readText(a / "h.exr"), readText(b / "h.exr"));
  ASSERT_EQ(runProc("terrain --size 513 --seed 3 -q -o h.png", "cd " + a.path().string() + " &&").exitCode,
            0);
  ASSERT_EQ(
      runProc("terrain --size 513 --seed 3 -o h.png --threads=1", "cd " + b.path().string() + " &&").exitCode,
      0);
  EXPECT_EQ(readText(a / "h.png"), readText(b / "h.png"));
}

TEST(TerrainCli, WindowMatchesCropOfTheFullRun) {
  TempDir dir;
  ASSERT_EQ(runProc("terrain --size 257 --seed 5 -q -o " + (dir / "full.exr")).exitCode, 0);
  ASSERT_EQ(runProc("terrain --size 257 --seed 5 -q --window 40,60,100,50 -o " + (dir / "win.exr")).exitCode,
            0);
  const io::Image full = io::readImage(dir / "full.exr"), win = io::readImage(dir / "win.exr");
  ASSERT_EQ(win.width, 100);
  ASSERT_EQ(win.height, 50);
  for (int y = 0; y < 50; ++y)
    for (int x = 0; x < 100; ++x) ASSERT_EQ(win.pixels[y * 100 + x], full.pixels[(60 + y) * 257 + 40 + x]);
}

TEST(TerrainCli, NonLatticeSizeIsCroppedAndSaysSo) {
  TempDir dir;
  const RunResult r = runProc("terrain --size 300x200 -o " + (dir / "h.exr"));
  ASSERT_EQ(r.exitCode, 0) << r.err;
  EXPECT_NE(r.err.find("not 2^n+1"), std::string::npos) << r.err;
  EXPECT_EQ(io::readImage(dir / "h.exr").width, 300);
}

TEST(TerrainCli, HelpShowsSmoothnessWarningDefaultsAndExamples) {
  const RunResult r = runProc("terrain --help");
  EXPECT_EQ(r.exitCode, 0);
  EXPECT_NE(r.out.find("HIGHER H IS SMOOTHER"), std::string::npos);
  EXPECT_NE(r.out.find("--hurst"), std::string::npos);
  EXPECT_NE(r.out.find("Examples:"), std::string::npos);
  EXPECT_NE(r.out.find("1025"), std::string::npos);  // default size shown
}

// Bad input: one clear line on stderr, exit code 2, nothing written.
TEST(TerrainCli, BadInputIsOneLineAndExitTwo) {
  TempDir dir;
  TempDir existing;
  const std::string out = " -o " + (dir / "h.png");
  const std::pair<std::string, std::string> cases[] = {
      {"terrain --size abc" + out, "not a size"},
      {"terrain --size -5" + out, "too small"},
      {"terrain --size 10x" + out, "not a size"},
      {"terrain --size 0" + out, "too small"},
      {"terrain --size 99999999999" + out, "too large"},
      {"terrain --roughness 1.5" + out, "[0, 1]"},
      {"terrain --roughness abc" + out, "roughness"},
      {"terrain --seed -1" + out, "unsigned 64-bit"},
      {"terrain --seed 18446744073709551616" + out, "unsigned 64-bit"},
      {"terrain -o " + (dir / "h.bmpx"), "unknown image format"},
      {"terrain --mesh " + (dir / "m.fbx"), "unknown mesh format"},
      {"terrain -o " + existing.path().string(), "is a directory"},
      {"terrain --wrap --size 1000" + out, "--wrap"},
      {"terrain --window 1,2,3" + out, "--window"},
      {"terrain --decimate 0.5" + out, "--decimate needs --mesh"},
      {"terrain --triangles 500" + out, "--triangles needs --mesh"},
      {"terrain --triangles 1 --mesh " + (dir / "t.obj"), "at least 2"},
      {"terrain --triangles 500 --decimate 1 --mesh " + (dir / "t.obj"), "give one"},
      {"terrain --size 100001 -o " + (dir / "h.exr"), "memory limit"},
      {"terrain --frobnicate" + out, "frobnicate"},
  };
  for (const auto& [args, expected] : cases) {
    const RunResult r = runProc(args);
    EXPECT_EQ(r.exitCode, 2) << args << "\n" << r.err;
    EXPECT_NE(r.err.find(expected), std::string::npos) << args << "\n" << r.err;
    EXPECT_LE(lineCount(r.err), 2) << args << "\n" << r.err;  // the error (+ CLI11's hint line)
    EXPECT_EQ(r.out, "") << args;
  }
  EXPECT_EQ(dir.listing(), "");
}

TEST(TerrainCli, HugeGlbIsRefusedBeforeWork) {
  TempDir dir;
  const RunResult r = runProc("terrain --size 20001 --mesh " + (dir / "big.glb"));
  EXPECT_EQ(r.exitCode, 2) << r.err;
  EXPECT_NE(r.err.find("4 GiB"), std::string::npos) << r.err;
  EXPECT_EQ(dir.listing(), "");
}

TEST(TerrainCli, UnwritableOutputExitsOneAndLeavesNothing) {
  TempDir dir;
  const RunResult missing = runProc("terrain --size 65 -o " + (dir / "no/such/h.png"));
  EXPECT_EQ(missing.exitCode, 1) << missing.err;
  EXPECT_NE(missing.err.find("does not exist"), std::string::npos) << missing.err;
  std::filesystem::create_directory(dir / "ro");
  std::filesystem::permissions(dir / "ro",
                               std::filesystem::perms::owner_read | std::filesystem::perms::owner_exec);
  if (::geteuid() != 0) {  // root writes anywhere
    const RunResult ro = runProc("terrain --size 65 -o " + (dir / "ro/h.png"));
    EXPECT_EQ(ro.exitCode, 1) << ro.err;
  }
  // /proc/self is not writable even for root.
  const RunResult sys = runProc("terrain --size 65 -o /proc/h.png");
  EXPECT_EQ(sys.exitCode, 1) << sys.err;
  EXPECT_TRUE(std::filesystem::is_empty(dir / "ro"));
}

// SIGTERM while the output is being written: exit 128 + 15, and neither the
// output nor its temporary file is left. PROC_TEST_STALL_WRITE holds the
// finished temporary file for a while so the signal lands mid-write.
TEST(TerrainCli, SigtermMidWriteLeavesNoPartialFile) {
  TempDir dir;
  const pid_t pid = ::fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    ::setenv("PROC_TEST_STALL_WRITE", "30", 1);
    const std::string out = dir / "h.png";
    ::execl(PROC_CLI_PATH, "proc", "terrain", "--size", "257", "-q", "-o", out.c_str(), nullptr);
    ::_exit(127);
  }
  // Wait for the temporary file to appear, then interrupt.
  bool sawTemp = false;
  for (int i = 0; i < 200 && !sawTemp; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    sawTemp = dir.listing().find(".tmp-") != std::string::npos;
  }
  EXPECT_TRUE(sawTemp) << dir.listing();
  ::kill(pid, SIGTERM);
  int status = 0;
  ::waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 128 + SIGTERM);
  EXPECT_EQ(dir.listing(), "");
}

TEST(TerrainCli, DecimationReportsMeasuredError) {
  TempDir dir;
  const RunResult r = runProc("terrain --size 129 --seed 2 --amplitude 10 --mesh " + (dir / "t.obj") +
                              " --decimate 0.25 --json -q");
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  const double maxErr = j["stats"]["metrics"]["decimate.max_vertical_error"]["value"];
  EXPECT_LE(maxErr, 0.25 * (1 + 1e-6));
  EXPECT_EQ(j["stats"]["counts"]["decimate.uncovered_points"], 0);
  EXPECT_LT(j["stats"]["counts"]["triangles"].get<int>(), 2 * 128 * 128);
}

// --triangles N: the count reached (one insertion adds one or two), the
// error measured over every grid point and reported, and it agrees with the
// mesher's own worst point.
TEST(TerrainCli, TriangleCountModeReportsItsError) {
  TempDir dir;
  const RunResult r =
      runProc("terrain --size 129 --seed 2 --mesh " + (dir / "t.ply") + " --triangles 500 --json -q");
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  const int tris = j["stats"]["counts"]["triangles"];
  EXPECT_GE(tris, 500);
  EXPECT_LE(tris, 501);
  const double measured = j["stats"]["metrics"]["decimate.max_vertical_error"]["value"];
  const double own = j["stats"]["metrics"]["mesh.max_vertical_error"]["value"];
  EXPECT_GT(measured, 0.0);
  EXPECT_NEAR(own, measured, 1e-6 * measured);
  EXPECT_EQ(io::readMesh(dir / "t.ply").triangleCount(), std::size_t(tris));
}

// Two neighbouring --window runs, meshed on their own to one tolerance: the
// vertex lines of their files on the common edge (x = 128) are the same, text
// for text, so the tiles meet without a crack. (Read back through readMesh
// they would differ in the last bits: it re-centres each file on its bounds.)
TEST(TerrainCli, NeighbouringWindowsMeetExactly) {
  TempDir dir;
  std::vector<std::vector<std::string>> edges;
  for (const char* w : {"0,0,129,129", "128,0,129,129"}) {
    const std::string path = dir / (std::string(w).substr(0, 3) + ".obj");
    const RunResult r = runProc(std::string("terrain --size 1025 --seed 5 --window ") + w +
                                " --decimate 0.4 --mesh " + path + " -q");
    ASSERT_EQ(r.exitCode, 0) << r.err;
    std::ifstream in(path);
    std::vector<std::string> edge;
    for (std::string line; std::getline(in, line);) {
      std::istringstream fields(line);
      std::string tag, x, y, z;
      fields >> tag >> x >> y >> z;
      if (tag == "v" && std::stod(x) == 128.0) edge.push_back(x + " " + y + " " + z);
    }
    std::sort(edge.begin(), edge.end());
    edges.push_back(edge);
  }
  EXPECT_GT(edges[0].size(), 5u);
  EXPECT_LT(edges[0].size(), 129u);
  EXPECT_EQ(edges[0], edges[1]);
}

TEST(TerrainCli, AnalyzeReportsHurstAndCreases) {
  const RunResult r = runProc("terrain --size 513 --method square-square --analyze --json -q");
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_NEAR(j["stats"]["metrics"]["hurst.structure_function"]["value"].get<double>(), 0.8, 0.15);
  EXPECT_NEAR(j["stats"]["metrics"]["crease_score"]["value"].get<double>(), 1.0, 0.1);
}

// Issue 14: a plain run reports its accuracy figure — the requested H and the
// one the subsampled structure function measures — in --json and in the
// summary. Expected from S(r) ∝ r^(2H): measured ≈ requested, ±0.15 for one
// 513² diamond-square terrain over lags 2 … 64 (over 24 seeds: bias −0.003 at
// H = 0.3 and −0.077 at H = 0.8, scatter 0.011 and 0.031 per terrain; see
// Terrain.SubsampledStructureFunctionTracksRequestedHurst), and higher H
// measures higher.
TEST(TerrainCli, PlainRunReportsTheStructureFunctionSlope) {
  double previous = -1;
  for (const double hurst : {0.3, 0.8}) {
    const RunResult r =
        runProc("terrain --size 513 --seed 3 --roughness " + std::to_string(hurst) + " --json");
    ASSERT_EQ(r.exitCode, 0) << r.err;
    const auto j = nlohmann::json::parse(r.out);
    const auto& sf = j["results"]["structure_function"];
    EXPECT_DOUBLE_EQ(sf["requested_hurst"].get<double>(), hurst);
    const double measured = sf["measured_hurst"].get<double>(), ci = sf["confidence_95"].get<double>();
    EXPECT_NEAR(measured, hurst, 0.15);
    EXPECT_GT(measured, previous);
    previous = measured;
    EXPECT_GT(ci, 0.0);
    EXPECT_NEAR(sf["interval_95"][0].get<double>(), measured - ci, 1e-12);
    EXPECT_EQ(sf["lag_min"], 2);
    EXPECT_EQ(sf["lag_max"], 64);
    EXPECT_EQ(sf["lags"].size(), 6u);
    EXPECT_EQ(sf["pairs"].get<std::int64_t>(), 6 * sf["pairs_per_lag"].get<std::int64_t>());
    EXPECT_GT(j["stats"]["times"]["structure function"].get<double>(), 0.0);
    EXPECT_NE(r.err.find("metric structure_function.hurst: "), std::string::npos) << r.err;
  }
}

}  // namespace
}  // namespace proc::test
