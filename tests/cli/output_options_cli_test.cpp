// Output options every writing verb shares (issue 17): --compression for EXR
// and TIFF, --bits 16 as half-float EXR, --attrib NAME=VALUE metadata, and
// the provenance every image and GLB carries (version, command line, for
// rendered pictures the scene's hash).
#include <gtest/gtest.h>

#include <sys/stat.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include <tiny_gltf.h>

#include "../test_util.hpp"
#include "proc/io/image.hpp"

namespace proc::test {
namespace {

TEST(OutputOptionsCli, CompressionIsWrittenAndReadBack) {
  TempDir dir;
  for (const std::string c : {"none", "rle", "zips", "zip", "piz", "pxr24", "b44", "dwaa", "dwab"}) {
    const std::string path = dir / ("n-" + c + ".exr");
    const RunResult r = runProc("terrain --size 65 -q --normal " + path + " --compression " + c);
    ASSERT_EQ(r.exitCode, 0) << c << ": " << r.err;
    EXPECT_EQ(io::readImage(path).get("compression"), c);
  }
  for (const std::string c : {"none", "lzw", "zip", "packbits"}) {
    const std::string path = dir / ("h-" + c + ".tif");
    ASSERT_EQ(runProc("terrain --size 65 -q --height " + path + " --compression " + c).exitCode, 0) << c;
    const io::Image img = io::readImage(path);
    EXPECT_EQ(img.get("compression"), c);
    EXPECT_EQ(img.get("proc:kind"), "height");  // metadata kept beside it
  }
  // Lossless choices give back the same values.
  const io::Image none = io::readImage(dir / "n-none.exr"), piz = io::readImage(dir / "n-piz.exr");
  EXPECT_EQ(none.pixels, piz.pixels);
}

TEST(OutputOptionsCli, CompressionTheOutputsCannotTakeIsAUsageError) {
  TempDir dir;
  const std::string h = dir / "h.exr";
  struct Bad {
    std::string args, message;
  };
  for (const Bad& b : std::vector<Bad>{
           {"--height " + (dir / "h.png") + " --compression zip", "no .exr or .tif output to compress"},
           {"--height " + (dir / "h.tif") + " --compression piz", "tiff takes none, lzw, zip, packbits"},
           {"--height " + h + " --compression pi", "(did you mean 'piz'?)"},
           {"--height " + h + " --compression zip:12", "a level is for EXR zip and zips (1 … 9)"},
           {"--height " + h + " --compression dwaa", "DWA compresses colour (RGB) only"}}) {
    const RunResult r = runProc("terrain --size 65 -q " + b.args);
    EXPECT_EQ(r.exitCode, 2) << b.args;
    EXPECT_NE(r.err.find(b.message), std::string::npos) << r.err;
    EXPECT_EQ(r.err.rfind("proc terrain: error: ", 0), 0u) << r.err;
  }
  EXPECT_TRUE(std::filesystem::is_empty(dir.path()));
}

// --bits 16 with EXR: half floats, each value the float rounded to 11
// significant bits; a height past ±65504 is refused, not written as inf.
TEST(OutputOptionsCli, Bits16WritesHalfExr) {
  TempDir dir;
  ASSERT_EQ(runProc("terrain --size 129 --seed 4 -q --height " + (dir / "f.exr")).exitCode, 0);
  const RunResult r = runProc("terrain --size 129 --seed 4 --bits 16 --height " + (dir / "h.exr"));
  ASSERT_EQ(r.exitCode, 0) << r.err;
  EXPECT_NE(r.err.find("half exr"), std::string::npos) << r.err;
  const io::Image f = io::readImage(dir / "f.exr"), h = io::readImage(dir / "h.exr");
  EXPECT_EQ(f.storedType, io::PixelType::kFloat);
  ASSERT_EQ(h.storedType, io::PixelType::kHalf);
  ASSERT_EQ(f.pixels.size(), h.pixels.size());
  for (std::size_t i = 0; i < f.pixels.size(); ++i)
    ASSERT_LE(std::abs(h.pixels[i] - f.pixels[i]), std::ldexp(std::abs(f.pixels[i]), -11) + 1e-7f) << i;
  const RunResult big =
      runProc("terrain --size 65 --amplitude 1e6 --bits 16 -q --height " + (dir / "big.exr"));
  EXPECT_EQ(big.exitCode, 2);
  EXPECT_NE(big.err.find("does not fit a half float"), std::string::npos) << big.err;
  EXPECT_FALSE(std::filesystem::exists(dir / "big.exr"));
  // Noise too.
  ASSERT_EQ(runProc("noise --size 32 --bits 16 -q -o " + (dir / "n.exr")).exitCode, 0);
  EXPECT_EQ(io::readImage(dir / "n.exr").storedType, io::PixelType::kHalf);
}

TEST(OutputOptionsCli, AttribsAndTheCommandLineReachEveryFormat) {
  TempDir dir;
  const std::string attribs = " --attrib Artist=Ada --attrib 'Note=a b, é'";
  for (const char* name : {"h.png", "h.exr", "h.tif", "h.r16"}) {
    const std::string path = dir / name;
    ASSERT_EQ(runProc("terrain --size 33 --seed 9 -q --threads 1 --height " + path + attribs).exitCode, 0);
    const io::Image img = io::readImage(path);
    EXPECT_EQ(img.get("Artist"), "Ada") << name;
    EXPECT_EQ(img.get("Note"), "a b, é") << name;
    EXPECT_EQ(img.get("proc:seed"), "9") << name;
    // Shell-quoted, so it runs again as it is; --threads and -q left out.
    EXPECT_EQ(img.get("proc:command_line"), "proc terrain --size 33 --seed 9 --height " + path +
                                                " --attrib Artist=Ada --attrib 'Note=a b, é'")
        << name;
  }
  ASSERT_EQ(runProc("fractal menger --level 1 -q --mesh " + (dir / "m.glb") + attribs).exitCode, 0);
  tinygltf::Model model;
  tinygltf::TinyGLTF loader;
  std::string err, warn;
  ASSERT_TRUE(loader.LoadBinaryFromFile(&model, &err, &warn, dir / "m.glb")) << err;
  EXPECT_EQ(model.asset.generator.rfind("libproc ", 0), 0u);
  EXPECT_EQ(model.asset.extras.Get("Artist").Get<std::string>(), "Ada");
  EXPECT_EQ(model.asset.extras.Get("proc:command").Get<std::string>(), "fractal");
  EXPECT_NE(model.asset.extras.Get("proc:command_line").Get<std::string>().find("--mesh"), std::string::npos);
  // Names proc sets itself are refused, and a malformed pair.
  for (const char* bad : {"proc:seed=1", "compression=zip", "=x", "noequals", "a b=c"}) {
    const RunResult r =
        runProc("terrain --size 33 -q --height " + (dir / "x.png") + " --attrib '" + bad + "'");
    EXPECT_EQ(r.exitCode, 2) << bad;
    EXPECT_NE(r.err.find("--attrib"), std::string::npos) << r.err;
  }
  EXPECT_FALSE(std::filesystem::exists(dir / "x.png"));
}

// The command line is recorded so that a shell runs it again as it was,
// even with a newline or non-UTF-8 bytes in a file name; metadata stays
// valid UTF-8 (a GLB's JSON, an SVG's XML) whatever the names hold.
TEST(OutputOptionsCli, OddFileNamesStayOneRunnableLine) {
  TempDir dir;
  const std::string odd = dir / "a\nb \xE9'.lsys";  // newline, space, Latin-1 é, quote
  { std::ofstream(odd) << "axiom: F\nF -> F[+F]F\niterations: 2\n"; }
  const std::string glb = dir / "p.glb", svg = dir / "p.svg";
  ASSERT_EQ(std::system(("'" + std::string(PROC_CLI_PATH) + "' lsystem \"$(printf '" + dir.path().string() +
                         "/a\\nb \\351'\\''.lsys')\" -q --mesh " + glb + " --svg " + svg + " --attrib 9x=1")
                            .c_str()),
            0);
  const RunResult info = runProc("info " + glb + " " + svg + " --json");
  ASSERT_EQ(info.exitCode, 0) << info.err;
  const auto files = nlohmann::json::parse(info.out)["results"]["files"];
  const std::string line = files[0]["metadata"]["proc:command_line"];
  EXPECT_EQ(line.find('\n'), std::string::npos) << line;
  EXPECT_NE(line.find("$'"), std::string::npos) << line;
  EXPECT_EQ(files[1]["metadata"]["_9x"], "1");  // an XML name cannot start with a digit
  // bash reads the recorded words back as the original arguments.
  const std::string words = dir / "words.txt";
  { std::ofstream(dir / "line.sh") << "printf '%s\\0' " << line.substr(5) << " > " << words << "\n"; }
  ASSERT_EQ(std::system(("bash " + (dir / "line.sh")).c_str()), 0);
  std::ifstream in(words, std::ios::binary);
  std::vector<std::string> args;
  for (std::string a; std::getline(in, a, '\0');) args.push_back(a);
  ASSERT_GE(args.size(), 2u) << line;
  EXPECT_EQ(args[0], "lsystem");
  EXPECT_EQ(args[1], odd);
  // A non-UTF-8 --attrib value, and reserved names in any case, are refused.
  const RunResult bad =
      runProc("terrain --size 33 -q --height " + (dir / "h.png") + " --attrib \"$(printf 'n=\\351')\"");
  EXPECT_EQ(bad.exitCode, 2);
  EXPECT_NE(bad.err.find("not UTF-8"), std::string::npos) << bad.err;
  EXPECT_EQ(
      runProc("terrain --size 33 -q --height " + (dir / "h.exr") + " --attrib Compression=dwaa").exitCode, 2);
  EXPECT_EQ(runProc("terrain --size 33 -q --height " + (dir / "h.exr") + " --attrib proc_seed=1").exitCode,
            2);
}

// A scene object that is defined but not rendered is not read: a FIFO there
// does not hang the render (nor its hash).
TEST(OutputOptionsCli, UnrenderedObjectsAreNotRead) {
  TempDir dir;
  ASSERT_EQ(mkfifo((dir / "z.obj").c_str(), 0600), 0);
  { std::ofstream(dir / "m.obj") << "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n"; }
  {
    std::ofstream(dir / "s.toml")
        << "objects = [\"a\"]\n[render]\nsize = [16, 12]\n[object.a]\ntype = \"mesh\"\n"
           "file = \"m.obj\"\n[object.b]\ntype = \"mesh\"\nfile = \"z.obj\"\n";
  }
  const RunResult r = runProc("render " + (dir / "s.toml") + " -q -o " + (dir / "r.png"));
  EXPECT_EQ(r.exitCode, 0) << r.err;
  EXPECT_EQ(io::readImage(dir / "r.png").get("proc:scene_hash").size(), 16u);
}

// A rendered picture names its scene by a hash of the resolved scene and the
// files it reads: an edited mesh changes it, a rerun does not.
TEST(OutputOptionsCli, RenderedPicturesCarryTheScenesHash) {
  TempDir dir;
  { std::ofstream(dir / "m.obj") << "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n"; }
  {
    std::ofstream(dir / "s.toml")
        << "[render]\nsize = [24, 16]\n[object.m]\ntype = \"mesh\"\nfile = \"m.obj\"\n"
           "[object.t]\ntype = \"terrain\"\nsize = 17\nseed = 5\n";
  }
  const std::string render = "render " + (dir / "s.toml") + " -q -o ";
  ASSERT_EQ(runProc(render + (dir / "a.png")).exitCode, 0);
  ASSERT_EQ(runProc(render + (dir / "b.exr") + " --aov depth").exitCode, 0);
  { std::ofstream(dir / "m.obj") << "v 0 0 0\nv 2 0 0\nv 0 1 0\nf 1 2 3\n"; }
  ASSERT_EQ(runProc(render + (dir / "c.png")).exitCode, 0);
  const io::Image a = io::readImage(dir / "a.png"), b = io::readImage(dir / "b.exr"),
                  c = io::readImage(dir / "c.png"), d = io::readImage(dir / "b.depth.exr");
  EXPECT_EQ(a.get("proc:version"), b.get("proc:version"));
  EXPECT_FALSE(a.get("proc:version").empty());
  EXPECT_EQ(a.get("proc:command"), "render");
  EXPECT_EQ(a.get("proc:scene_hash"), b.get("proc:scene_hash"));
  EXPECT_EQ(a.get("proc:scene_hash"), d.get("proc:scene_hash"));
  EXPECT_NE(a.get("proc:scene_hash"), c.get("proc:scene_hash"));
  EXPECT_EQ(a.get("proc:seeds"), "t=5");
  EXPECT_EQ(a.get("proc:size"), "24x16");
  EXPECT_EQ(d.get("proc:aov"), "depth");
  // preview too.
  ASSERT_EQ(runProc("preview " + (dir / "m.obj") + " -q --size 16x16 -o " + (dir / "p.png")).exitCode, 0);
  const io::Image p = io::readImage(dir / "p.png");
  EXPECT_EQ(p.get("proc:command"), "preview");
  EXPECT_EQ(p.get("proc:input"), dir / "m.obj");
  EXPECT_EQ(p.get("proc:scene_hash").size(), 16u);
}

}  // namespace
}  // namespace proc::test
