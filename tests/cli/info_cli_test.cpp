// proc info on each kind of file we write or read (issue 17), checked
// against what is known independently: the parameters given, analytic
// areas and dimensions, counts written into the test's own files.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include <nlohmann/json.hpp>

#include "../test_util.hpp"

namespace proc::test {
namespace {

nlohmann::json info(const std::string& args) {
  const RunResult r = runProc("info " + args + " --json");
  EXPECT_EQ(r.exitCode, 0) << r.err;
  return nlohmann::json::parse(r.out)["results"]["files"];
}

TEST(InfoCli, ImagesTellSizeValuesAndWhatMadeThem) {
  TempDir dir;
  for (const char* name : {"h.png", "h.exr", "h.tif", "h.r16"})
    ASSERT_EQ(runProc("terrain --size 65x33 --seed 11 --roughness 0.6 -q --height " + (dir / name)).exitCode,
              0);
  const auto files =
      info((dir / "h.png") + " " + (dir / "h.exr") + " " + (dir / "h.tif") + " " + (dir / "h.r16"));
  ASSERT_EQ(files.size(), 4u);
  const char* types[] = {"uint16", "float", "uint16", "uint16"};
  for (int i = 0; i < 4; ++i) {
    const auto& f = files[i];
    EXPECT_EQ(f["kind"], "image");
    EXPECT_EQ(f["width"], 65);
    EXPECT_EQ(f["height"], 33);
    EXPECT_EQ(f["channels"], 1);
    EXPECT_EQ(f["pixel_type"], types[i]) << f["path"];
    EXPECT_EQ(f["bytes"], std::filesystem::file_size(f["path"].get<std::string>()));
    EXPECT_EQ(f["metadata"]["proc:seed"], "11");
    EXPECT_EQ(f["metadata"]["proc:roughness"], "0.6");
    EXPECT_EQ(f["metadata"]["proc:command"], "terrain");
    EXPECT_NE(f["metadata"]["proc:command_line"].get<std::string>().find("--seed 11"), std::string::npos);
  }
  // Integer maps span the height range exactly: 0 … 1; the float map holds
  // the heights themselves, whose extremes the integer maps record.
  EXPECT_EQ(files[0]["values"][0]["min"], 0.0);
  EXPECT_EQ(files[0]["values"][0]["max"], 1.0);
  EXPECT_NEAR(files[1]["values"][0]["min"].get<double>(),
              std::stod(files[0]["metadata"]["proc:height_min"].get<std::string>()), 1e-4);
  EXPECT_NEAR(files[1]["values"][0]["max"].get<double>(),
              std::stod(files[0]["metadata"]["proc:height_max"].get<std::string>()), 1e-4);
  // The text form names it and shows the command that made it.
  const RunResult text = runProc("info " + (dir / "h.png"));
  EXPECT_EQ(text.out.rfind((dir / "h.png") + ": image, png uint16, 65 x 33, 1 channel, Linear\n", 0), 0u)
      << text.out;
  EXPECT_NE(text.out.find("  made by: proc terrain --size 65x33 --seed 11"), std::string::npos) << text.out;
}

// A level-1 Menger sponge of the unit cube: 20 cubes of side 1/3, surface
// area 2·(20/9) + 4·(8/9) = 8, closed, bounds [0, 1]³ — in every format.
TEST(InfoCli, MeshesTellCountsBoundsAreaAndClosure) {
  TempDir dir;
  std::string all;
  for (const char* name : {"m.obj", "m.ply", "m.stl", "m.off", "m.glb"}) {
    ASSERT_EQ(runProc("fractal menger --level 1 -q --mesh " + (dir / name)).exitCode, 0);
    all += " ";
    all += dir / name;
  }
  const auto files = info(all);
  ASSERT_EQ(files.size(), 5u);
  for (const auto& f : files) {
    EXPECT_EQ(f["kind"], "mesh");
    EXPECT_NEAR(f["surface_area"].get<double>(), 8.0, 1e-5) << f["path"];
    EXPECT_EQ(f["open_edges"], 0) << f["path"];
    EXPECT_EQ(f["closed"], true) << f["path"];
    EXPECT_EQ(f["degenerate_triangles"], 0);
    for (int k = 0; k < 3; ++k) {
      EXPECT_NEAR(f["bounds"]["min"][k].get<double>(), 0.0, 1e-6);
      EXPECT_NEAR(f["bounds"]["max"][k].get<double>(), 1.0, 1e-6);
    }
  }
  // The GLB carries its provenance.
  EXPECT_EQ(files[4]["metadata"]["proc:fractal"], "menger");
  EXPECT_EQ(files[4]["metadata"]["asset.generator"].get<std::string>().rfind("libproc ", 0), 0u);
  // An open mesh: one triangle has three open edges.
  { std::ofstream(dir / "t.obj") << "v 0 0 0\nv 2 0 0\nv 0 3 0\nf 1 2 3\n"; }
  const auto t = info(dir / "t.obj");
  EXPECT_EQ(t[0]["open_edges"], 3);
  EXPECT_EQ(t[0]["closed"], false);
  EXPECT_NEAR(t[0]["surface_area"].get<double>(), 3.0, 1e-9);
}

TEST(InfoCli, GrammarsScenesAndIfsFiles) {
  TempDir dir;
  {
    std::ofstream(dir / "g.lsys") << "axiom: A B\niterations: 5\nangle: 30\nseed: 42\n"
                                     "A ->(0.5) AB\nA ->(0.5) B\nA < B -> A\nB : 1 > 0 -> BB\n";
  }
  {
    std::ofstream(dir / "s.toml") << "[render]\nsize = [40, 30]\nspp = 9\n[object.t]\ntype = \"terrain\"\n"
                                     "size = 17\nseed = 8\n[object.b]\ntype = \"sphere\"\n";
  }
  {
    // Sierpinski: three maps of ratio 1/2, dimension log 3 / log 2.
    std::ofstream(dir / "s.ifs") << "ifs: tri\nmap 0.5 0 0 0.5 0 0 1\nmap 0.5 0 0 0.5 0.5 0 1\n"
                                    "map 0.5 0 0 0.5 0.25 0.5 1\n";
    // A map that stretches: no attractor.
    std::ofstream(dir / "x.ifs") << "ifs: x\nmap 1.5 0 0 0.5 0 0 1\nmap 0.5 0 0 0.5 0.5 0 1\n";
  }
  const auto f =
      info((dir / "g.lsys") + " " + (dir / "s.toml") + " " + (dir / "s.ifs") + " " + (dir / "x.ifs"));
  ASSERT_EQ(f.size(), 4u);
  EXPECT_EQ(f[0]["kind"], "grammar");
  EXPECT_EQ(f[0]["iterations"], 5);
  EXPECT_EQ(f[0]["angle"], 30.0);
  EXPECT_EQ(f[0]["seed"], "42");
  EXPECT_EQ(f[0]["axiom_modules"], 2);
  EXPECT_EQ(f[0]["rules"]["productions"], 4);
  EXPECT_EQ(f[0]["rules"]["stochastic"], 2);
  EXPECT_EQ(f[0]["rules"]["contextual"], 1);
  EXPECT_EQ(f[0]["rules"]["conditional"], 1);
  EXPECT_EQ(f[1]["kind"], "scene");
  EXPECT_EQ(f[1]["size"], nlohmann::json({40, 30}));
  EXPECT_EQ(f[1]["spp"], 9);
  ASSERT_EQ(f[1]["objects"].size(), 2u);
  EXPECT_EQ(f[1]["objects"][1]["name"], "t");
  EXPECT_EQ(f[1]["objects"][1]["seed"], "8");
  EXPECT_EQ(f[2]["kind"], "ifs");
  EXPECT_EQ(f[2]["contractive"], true);
  EXPECT_EQ(f[2]["similarities"], true);
  EXPECT_NEAR(f[2]["moran_dimension"].get<double>(), std::log(3.0) / std::log(2.0), 1e-12);
  EXPECT_EQ(f[3]["contractive"], false);
  EXPECT_FALSE(f[3].contains("moran_dimension"));
  EXPECT_NE(runProc("info " + (dir / "x.ifs")).out.find("NOT contractive"), std::string::npos);
}

// An SVG drawing: size, view box, shapes and the metadata written with it.
TEST(InfoCli, DrawingsTellTheirShapesAndWhatMadeThem) {
  TempDir dir;
  ASSERT_EQ(runProc("fractal koch --level 3 -q --svg " + (dir / "k.svg")).exitCode, 0);
  ASSERT_EQ(runProc("lsystem " + std::string(PROC_GRAMMARS) + "/abop-1.24a.lsys -q -n 2 --svg " +
                    (dir / "p.svg") + " --attrib Artist=Ada")
                .exitCode,
            0);
  const auto f = info((dir / "k.svg") + " " + (dir / "p.svg"));
  EXPECT_EQ(f[0]["kind"], "drawing");
  EXPECT_EQ(f[0]["shapes"]["polyline"], 1);  // the curve, one stroke
  EXPECT_EQ(f[0]["metadata"]["proc:fractal"], "koch");
  EXPECT_EQ(f[0]["metadata"]["proc:level"], "3");
  EXPECT_EQ(f[1]["metadata"]["proc:command"], "lsystem");
  EXPECT_EQ(f[1]["metadata"]["Artist"], "Ada");
  EXPECT_NE(f[1]["metadata"]["proc:command_line"].get<std::string>().find("--svg"), std::string::npos);
  EXPECT_GT(f[1]["shapes"]["polyline"].get<int>(), 1);
}

TEST(InfoCli, BadFilesAreOneLineErrors) {
  TempDir dir;
  { std::ofstream(dir / "bad.lsys") << "axiom: F\nF -> F[\n"; }
  { std::ofstream(dir / "x.dat") << "?"; }
  const RunResult g = runProc("info " + (dir / "bad.lsys"));
  EXPECT_EQ(g.exitCode, 2);
  const std::string place = dir / "bad.lsys";
  EXPECT_EQ(g.err.substr(0, place.size() + 3), place + ":2:") << g.err;
  EXPECT_NE(g.err.find(": error: unbalanced brackets"), std::string::npos) << g.err;
  const RunResult u = runProc("info " + (dir / "x.dat"));
  EXPECT_EQ(u.exitCode, 2);
  EXPECT_EQ(u.err.rfind("proc info: error: " + (dir / "x.dat") + ": unknown kind of file", 0), 0u) << u.err;
  EXPECT_EQ(runProc("info").exitCode, 2);
}

}  // namespace
}  // namespace proc::test
