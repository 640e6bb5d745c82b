// `proc render` and `proc preview` on the command line.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iterator>

#include <nlohmann/json.hpp>

#include "../test_util.hpp"
#include "proc/io/image.hpp"

namespace proc::test {
namespace {

const char* kScene = R"([render]
size = [80, 60]
[[light]]
type = "directional"
direction = [-1, -2, -1]
[object.ball]
type = "sphere"
center = [0, 1, 0]
[object.floor]
type = "plane"
size = [8, 8]
)";

TEST(RenderCli, RendersPngAndExrWithAovsAndStats) {
  TempDir dir;
  std::ofstream(dir / "s.toml") << kScene;
  const RunResult r =
      runProc("render " + (dir / "s.toml") + " -o " + (dir / "s.png") +
              " --spp 4 --size 64x48 --aov depth,normal,id --json=" + (dir / "s.json") + " -q");
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const io::Image png = io::readImage(dir / "s.png");
  EXPECT_EQ(png.width, 64);
  EXPECT_EQ(png.height, 48);
  EXPECT_EQ(png.storedType, io::PixelType::kUInt8);
  const io::Image depth = io::readImage(dir / "s.depth.exr");
  EXPECT_EQ(depth.channels, 1);
  EXPECT_EQ(io::readImage(dir / "s.normal.exr").channels, 3);
  EXPECT_EQ(io::readImage(dir / "s.id.exr").channels, 1);
  const auto j = nlohmann::json::parse(readText(dir / "s.json"));
  EXPECT_EQ(j["stats"]["counts"]["rays.primary"], 64 * 48 * 4);
  EXPECT_GT(j["stats"]["counts"]["rays.shadow"].get<long>(), 0);
  EXPECT_GT(j["stats"]["times"]["bvh"].get<double>(), 0.0);
  EXPECT_GT(j["stats"]["metrics"]["mrays_per_s"]["value"].get<double>(), 0.0);
  // --no-shadows casts none.
  const RunResult n =
      runProc("render " + (dir / "s.toml") + " -o " + (dir / "n.exr") + " --no-shadows --json -q");
  ASSERT_EQ(n.exitCode, 0) << n.err;
  EXPECT_EQ(nlohmann::json::parse(n.out)["stats"]["counts"]["rays.shadow"], 0);
  EXPECT_EQ(io::readImage(dir / "n.exr").storedType, io::PixelType::kFloat);
}

// The saved (resolved) scene renders the same picture, and its provenance
// names the same scene: proc:scene_hash covers the resolved scene, not the
// file's text (the two files differ: auto camera against explicit).
TEST(RenderCli, SavedSceneRendersTheSamePicture) {
  TempDir dir;
  std::ofstream(dir / "s.toml") << kScene;
  ASSERT_EQ(runProc("render " + (dir / "s.toml") + " -o " + (dir / "a.png") + " --save-scene " +
                    (dir / "r.toml") + " -q")
                .exitCode,
            0);
  ASSERT_EQ(runProc("render " + (dir / "r.toml") + " -o " + (dir / "b.png") + " -q").exitCode, 0);
  const io::Image a = io::readImage(dir / "a.png"), b = io::readImage(dir / "b.png");
  EXPECT_EQ(a.pixels, b.pixels);
  EXPECT_NE(readText(dir / "r.toml").find("auto = false"), std::string::npos);
  EXPECT_NE(readText(dir / "s.toml"), readText(dir / "r.toml"));
  EXPECT_EQ(a.get("proc:scene_hash").size(), 16u);
  EXPECT_EQ(a.get("proc:scene_hash"), b.get("proc:scene_hash"));
  EXPECT_EQ(a.get("proc:input"), dir / "s.toml");
  EXPECT_EQ(a.get("proc:command_line"), "proc render " + (dir / "s.toml") + " -o " + (dir / "a.png") +
                                            " --save-scene " + (dir / "r.toml"));
}

TEST(RenderCli, BadInputFailsOnceWithNoOutput) {
  TempDir dir;
  std::ofstream(dir / "bad.toml") << "[render]\nshadow = false\n";
  const RunResult r = runProc("render " + (dir / "bad.toml") + " -o " + (dir / "x.png"));
  EXPECT_EQ(r.exitCode, 2);
  EXPECT_EQ(r.err,
            (dir / "bad.toml") + ":2:1: error: unknown key 'shadow' in [render] (did you mean 'shadows'?)\n");
  EXPECT_FALSE(std::filesystem::exists(dir / "x.png"));
  std::ofstream(dir / "s.toml") << kScene;
  EXPECT_EQ(runProc("render " + (dir / "s.toml") + " -o " + (dir / "x.png") + " --spp 5").exitCode, 2);
  EXPECT_EQ(runProc("render " + (dir / "s.toml") + " -o " + (dir / "x.r16")).exitCode, 2);
  EXPECT_EQ(runProc("render " + (dir / "s.toml") + " -o " + (dir / "x.png") + " --aov albedo").exitCode, 2);
  EXPECT_EQ(runProc("render " + (dir / "s.toml") + " -o " + (dir / "x.png") + " --shading toon").exitCode, 2);
  EXPECT_FALSE(std::filesystem::exists(dir / "x.png"));
}

TEST(RenderCli, PreviewFramesAGrammarAndAHeightMap) {
  TempDir dir;
  const RunResult g = runProc("preview " + std::string(PROC_GRAMMARS) + "/abop-2.6a.lsys -o " +
                              (dir / "t.png") + " --size 160x120 --spp 1 --json -q");
  ASSERT_EQ(g.exitCode, 0) << g.err;
  const auto j = nlohmann::json::parse(g.out);
  EXPECT_GT(j["stats"]["counts"]["triangles"].get<long>(), 1000);
  // The plant is framed: its pixels span most of the image height, inside it.
  const io::Image img = io::readImage(dir / "t.png");
  int top = 120, bottom = -1;
  for (int y = 0; y < 120; ++y)
    for (int x = 0; x < 160; ++x)
      if (std::abs(img.pixels[3 * std::size_t(y * 160 + x)] - img.pixels[0]) > 0.02f)
        top = std::min(top, y), bottom = std::max(bottom, y);
  EXPECT_GT(bottom - top, 120 / 2);
  EXPECT_GT(top, 0);
  EXPECT_LT(bottom, 119);
  ASSERT_EQ(runProc("terrain --size 65 --height " + (dir / "h.png") + " -q").exitCode, 0);
  const RunResult h =
      runProc("preview " + (dir / "h.png") + " -o " + (dir / "h_preview.png") + " --size 64x48 --json -q");
  ASSERT_EQ(h.exitCode, 0) << h.err;
  EXPECT_EQ(nlohmann::json::parse(h.out)["stats"]["counts"]["grid_quads"], 64 * 64);
  EXPECT_EQ(runProc("preview " + (dir / "nothing.xyz") + " -o " + (dir / "p.png")).exitCode, 2);
}

// The hostile GLB seeds of fuzz_mesh: one line naming the accessor, exit 2
// (counts and offsets past the buffer read out of bounds before). A seed is
// the format byte (4, GLB) followed by the file.
TEST(PreviewCli, HostileGlbIsOneLineAndExitTwo) {
  TempDir dir;
  const std::string corpus = std::string(PROC_GRAMMARS) + "/../tests/fuzz/corpus/mesh/";
  auto unseed = [&](const std::string& name) {
    std::ifstream in(corpus + name, std::ios::binary);
    const std::string seed((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    EXPECT_EQ(seed.substr(0, 5), std::string("\x04glTF")) << name;
    std::ofstream(dir / name, std::ios::binary) << seed.substr(1);
    return dir / name;
  };
  for (const char* name : {"count-4e9.glb", "offset-2-62.glb", "stride-4.glb", "index-7.glb"}) {
    const RunResult r = runProc("preview " + unseed(name) + " -o " + (dir / "p.png") + " -q");
    EXPECT_EQ(r.exitCode, 2) << name << ": " << r.err;
    EXPECT_NE(r.err.find(std::string(name) + ": accessor "), std::string::npos) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  }
  const RunResult ok =
      runProc("preview " + unseed("triangle.glb") + " -o " + (dir / "p.png") + " --size 32x24 -q");
  EXPECT_EQ(ok.exitCode, 0) << ok.err;
}

}  // namespace
}  // namespace proc::test
