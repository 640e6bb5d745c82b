// Scenes that compose: instances render as copies, scatters are
// deterministic by seed and by position (a window is the crop of a larger
// run) and keep their rules, includes override in order, refuse cycles and
// point into the included file, fractal objects, a thin lens blurs by its
// circle of confusion.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <string>
#include <tuple>
#include <vector>

#include <glm/geometric.hpp>

#include "../test_util.hpp"
#include "fixtures.hpp"
#include "proc/core/error.hpp"
#include "proc/core/format.hpp"
#include "proc/core/stats.hpp"
#include "proc/io/image.hpp"
#include "proc/render/renderer.hpp"
#include "proc/scene/scatter.hpp"
#include "proc/scene/scene.hpp"
#include "proc/terrain/diamond_square.hpp"

namespace proc::scene {
namespace {

using glm::dmat4;
using test::errorOf;

render::Frame renderText(const std::string& text, Stats* stats = nullptr) {
  const SceneDesc s = parseScene(text, "s.toml");
  render::Scene r;
  buildScene(s, r, stats);
  r.commit(render::BuildQuality::kMedium, stats);
  return r.render(resolveCamera(s, r.bounds()), resolveLights(s), resolveSettings(s), stats);
}

double differing(const render::Frame& a, const render::Frame& b, float tol) {
  std::size_t bad = 0;
  for (std::size_t i = 0; i < a.color.size(); ++i) bad += std::abs(a.color[i] - b.color[i]) > tol;
  return double(bad) / double(a.color.size());
}

constexpr const char* kHeader = R"(
[render]
size = [120, 80]
spp = 4
[camera]
position = [6, 5, 9]
look_at = [0, 0.5, 0]
[material.red]
diffuse = [0.8, 0.2, 0.1]
specular = 0.4
shininess = 30
[object.floor]
type = "plane"
size = [20, 20]
)";

TEST(Compose, InstancesRenderAsCopies) {
  const std::string copies = std::string(kHeader) + R"(
[object.a]
type = "fractal"
kind = "menger"
level = 2
material = "red"
translate = [-2, 0, 0]
rotate = [0, 30, 0]
[object.b]
type = "fractal"
kind = "menger"
level = 2
material = "red"
translate = [1.5, 0.2, -1]
rotate = [10, -20, 5]
scale = [1.5, 1, 0.8]
)";
  const std::string instanced = std::string(kHeader) + R"(
[object.sponge]
type = "fractal"
kind = "menger"
level = 2
material = "red"
[object.a]
type = "instance"
source = "sponge"
translate = [-2, 0, 0]
rotate = [0, 30, 0]
[object.b]
type = "instance"
source = "sponge"
translate = [1.5, 0.2, -1]
rotate = [10, -20, 5]
scale = [1.5, 1, 0.8]
)";
  Stats sc, si;
  const render::Frame fc = renderText(copies, &sc), fi = renderText(instanced, &si);
  EXPECT_EQ(si.count("instances"), 2);
  EXPECT_EQ(si.count("triangles"), (sc.count("triangles") - 2) / 2 + 2);  // one sponge + the floor's two
  EXPECT_LE(differing(fc, fi, 2e-3f), 0.01);
  // The source alone is not rendered: without the instances, only the floor.
  const SceneDesc s = parseScene(instanced, "s.toml");
  EXPECT_EQ(std::count(s.rendered.begin(), s.rendered.end(), "sponge"), 0);
}

TEST(Compose, ListedSourceIsRenderedToo) {
  const std::string text = std::string("objects = [\"floor\", \"ball\", \"copy\"]\n") + kHeader + R"(
[object.ball]
type = "sphere"
radius = 0.5
[object.copy]
type = "instance"
source = "ball"
translate = [2, 0, 0]
)";
  Stats st;
  renderText(text, &st);
  EXPECT_EQ(st.count("instances"), 2);  // where it stands, and the copy
}

// A terrain grid and the scatter surface on it.
Grid<float> hills(std::int64_t size, std::uint64_t seed) {
  terrain::TerrainParams p;
  p.seed = seed;
  p.amplitude = 20;
  p.cellSpacing = 1.0;
  p.latticeLog2 = terrain::coveringLatticeLog2(size, false);
  return terrain::generate(p, terrain::Window{0, 0, size, size});
}

std::vector<dvec3> positions(const std::vector<Placement>& ps) {
  std::vector<dvec3> out;
  for (const Placement& p : ps) out.push_back(dvec3(p.transform[3]));
  std::sort(out.begin(), out.end(), [](const dvec3& a, const dvec3& b) {
    return a.x < b.x || (a.x == b.x && (a.z < b.z || (a.z == b.z && a.y < b.y)));
  });
  return out;
}

TEST(Compose, ScatterIsDeterministicBySeed) {
  const Grid<float> g = hills(129, 3);
  const ScatterSurface surf = ScatterSurface::fromGrid(g, 1.0, dmat4(1.0));
  ScatterRules r;
  r.seed = 11;
  r.density = 0.02;
  r.minDistance = 3;
  const std::vector<dvec3> a = positions(scatter(surf, r)), b = positions(scatter(surf, r));
  ASSERT_GT(a.size(), 100u);
  EXPECT_EQ(a, b);
  r.seed = 12;
  EXPECT_NE(positions(scatter(surf, r)), a);
}

TEST(Compose, ScatterWindowIsTheCropOfALargerRun) {
  // The same terrain, whole (257²) and a window of it (cells 64 … 160 in x,
  // 32 … 128 in z, with its origin there).
  const Grid<float> whole = hills(257, 5);
  const std::int64_t x0 = 64, z0 = 32, n = 97;
  Grid<float> window(n, n, 1.0);
  for (std::int64_t z = 0; z < n; ++z)
    for (std::int64_t x = 0; x < n; ++x) window.data()[z * n + x] = whole.data()[(z + z0) * 257 + x + x0];
  window.setOrigin(dvec2(double(x0), double(z0)));
  for (const bool normal : {false, true}) {
    ScatterRules r;
    r.seed = 7;
    r.density = 0.04;
    r.minDistance = 2.5;
    r.slopeMax = 40;
    r.heightRange = dvec2(-8, 15);
    r.scaleRange = dvec2(0.5, 2);
    r.alignNormal = normal;
    const std::vector<Placement> big = scatter(ScatterSurface::fromGrid(whole, 1.0, dmat4(1.0)), r);
    const std::vector<Placement> small = scatter(ScatterSurface::fromGrid(window, 1.0, dmat4(1.0)), r);
    std::vector<Placement> crop;
    for (const Placement& p : big) {
      const dvec3 t(p.transform[3]);
      if (t.x >= double(x0) && t.x <= double(x0 + n - 1) && t.z >= double(z0) && t.z <= double(z0 + n - 1))
        crop.push_back(p);
    }
    ASSERT_GT(small.size(), 50u);
    ASSERT_EQ(small.size(), crop.size());
    for (std::size_t i = 0; i < small.size(); ++i) {
      EXPECT_EQ(small[i].priority, crop[i].priority);
      for (int c = 0; c < 4; ++c)
        for (int k = 0; k < 4; ++k) EXPECT_NEAR(small[i].transform[c][k], crop[i].transform[c][k], 1e-9);
    }
  }
}

TEST(Compose, ScatterKeepsItsRules) {
  const Grid<float> g = hills(257, 9);
  const ScatterSurface surf = ScatterSurface::fromGrid(g, 1.0, dmat4(1.0));
  ScatterRules r;
  r.seed = 1;
  r.count = 500;
  r.minDistance = 2;
  r.slopeMax = 60;
  r.heightRange = dvec2(-5, 10);
  r.scaleRange = dvec2(0.7, 1.3);
  Stats stats;
  const std::vector<Placement> ps = scatter(surf, r, &stats);
  EXPECT_EQ(ps.size(), 500u);  // a count is met exactly
  EXPECT_GT(stats.count("scatter.slope"), 0);
  EXPECT_GT(stats.count("scatter.height"), 0);
  EXPECT_GT(stats.count("scatter.spacing"), 0);
  for (std::size_t i = 0; i < ps.size(); ++i) {
    const dvec3 p(ps[i].transform[3]);
    dvec3 q, n;
    ASSERT_TRUE(surf.sample(dvec2(p.x, p.z), q, n));
    EXPECT_NEAR(p.y, q.y, 1e-9);  // on the surface
    EXPECT_GE(p.y, -5.0);
    EXPECT_LE(p.y, 10.0);
    EXPECT_GE(n.y, std::cos(60.0 * 3.14159265358979 / 180) - 1e-9);
    // Scale: the length of the transformed up axis (align up).
    const double s = glm::length(dvec3(ps[i].transform[1]));
    EXPECT_GE(s, 0.7 - 1e-12);
    EXPECT_LE(s, 1.3 + 1e-12);
    EXPECT_NEAR(ps[i].transform[1][1], s, 1e-9);  // up stays up
    for (std::size_t j = i + 1; j < ps.size(); ++j) {
      const dvec3 d = dvec3(ps[j].transform[3]) - p;
      EXPECT_GE(std::hypot(d.x, d.z), 2.0);  // min_distance in the plane
    }
  }
}

TEST(Compose, ScatterAlignsToTheNormal) {
  const Grid<float> g = hills(129, 2);
  const ScatterSurface surf = ScatterSurface::fromGrid(g, 1.0, dmat4(1.0));
  ScatterRules r;
  r.density = 0.01;
  r.alignNormal = true;
  for (const Placement& p : scatter(surf, r)) {
    const dvec3 at(p.transform[3]);
    dvec3 q, n;
    ASSERT_TRUE(surf.sample(dvec2(at.x, at.z), q, n));
    EXPECT_NEAR(glm::dot(glm::normalize(dvec3(p.transform[1])), n), 1.0, 1e-9);
  }
}

TEST(Compose, ScatterOnAMeshFindsTheTopSurface) {
  // Two stacked squares: placements land on the upper one.
  mesh::TriMesh m;
  m.positions = {{0, 0, 0}, {10, 0, 0}, {10, 0, 10}, {0, 0, 10},
                 {0, 3, 0}, {10, 3, 0}, {10, 3, 10}, {0, 3, 10}};
  m.indices = {0, 2, 1, 0, 3, 2, 4, 6, 5, 4, 7, 6};
  ScatterRules r;
  r.density = 0.5;
  const std::vector<Placement> ps = scatter(ScatterSurface::fromMesh(m, dmat4(1.0)), r);
  ASSERT_GT(ps.size(), 20u);
  for (const Placement& p : ps) EXPECT_NEAR(p.transform[3][1], 3.0, 1e-9);
}

TEST(Compose, ScatterRefusesWhatMinDistanceCannotHold) {
  const Grid<float> g = hills(33, 2);
  ScatterRules r;
  r.minDistance = 1;
  r.density = 0.5;  // > 0.9 / π
  EXPECT_THROW(scatter(ScatterSurface::fromGrid(g, 1.0, dmat4(1.0)), r), Error);
  EXPECT_NE(errorOf("[object.t]\ntype = \"plane\"\n[object.b]\ntype = \"sphere\"\n[object.s]\ntype = "
                    "\"scatter\"\nsource = \"b\"\non = \"t\"\ndensity = 5\nmin_distance = 1\n")
                .find("s.toml:9:11: 'density' = 5 is more than min_distance 1 allows"),
            std::string::npos);
}

TEST(Compose, ScatterSceneErrorsNameThePlace) {
  const std::string base = "[object.t]\ntype = \"plane\"\n[object.b]\ntype = \"sphere\"\n";
  EXPECT_EQ(errorOf(base + "[object.s]\ntype = \"scatter\"\nsource = \"bb\"\non = \"t\"\ncount = 3\n"),
            "s.toml:7:10: object 's' places 'bb', which no [object.bb] defines (did you mean 'b'?)");
  EXPECT_EQ(errorOf(base + "[object.s]\ntype = \"scatter\"\nsource = \"b\"\non = \"b\"\ncount = 3\n"),
            "s.toml:8:6: object 's' scatters on 'b', a sphere: scatter surfaces are height fields and "
            "meshes, seen from above");
  EXPECT_EQ(errorOf(base + "[object.s]\ntype = \"scatter\"\nsource = \"b\"\non = \"tt\"\ncount = 3\n"),
            "s.toml:8:6: object 's' scatters on 'tt', which no [object.tt] defines (did you mean 't'?)");
  EXPECT_EQ(errorOf(base + "[object.s]\ntype = \"scatter\"\nsource = \"b\"\non = \"t\"\n"),
            "s.toml:5:1: [object.s] needs a 'count' or a 'density' (per square unit)");
  EXPECT_EQ(
      errorOf(base + "[object.s]\ntype = \"scatter\"\nsource = \"b\"\non = \"t\"\ncount = 3\nvariants = 2\n"),
      "s.toml:7:10: 'variants' = 2 needs L-system sources ('b' is a sphere, the same every time)");
  EXPECT_EQ(errorOf(base + "[object.s]\ntype = \"scatter\"\nsource = \"b\"\non = \"t\"\ncount = 3\n"
                           "translate = [1, 2, 3]\n")
                .substr(0, 44),
            "s.toml:10:1: unknown key 'translate' in [obj");
  EXPECT_EQ(errorOf(base + "[object.i]\ntype = \"instance\"\nsource = \"i\"\n"),
            "s.toml:7:10: object 'i' places itself");
  EXPECT_EQ(errorOf(base + "[object.i]\ntype = \"instance\"\nsource = \"b\"\n[object.j]\ntype = "
                           "\"instance\"\nsource = \"i\"\n"),
            "s.toml:10:10: object 'j' places 'i', a instance: place the object it places instead");
}

TEST(Compose, SceneScatterPlacesTheCountWithVariants) {
  const std::string text = std::string(kHeader) + R"(
[object.land]
type = "terrain"
size = 65
amplitude = 2
cell = 0.3
[object.ball]
type = "sphere"
radius = 0.1
[object.cone]
type = "fractal"
kind = "sierpinski-tetrahedron"
level = 2
scale = 0.3
[object.s]
type = "scatter"
source = ["ball", "cone"]
on = "land"
count = 40
min_distance = 0.5
)";
  Stats st;
  renderText(text, &st);
  EXPECT_EQ(st.count("instances"), 40);
  EXPECT_EQ(st.count("scatter.placed"), 40);
  EXPECT_EQ(st.count("objects.sphere"), 1);  // one prototype each
  EXPECT_EQ(st.count("objects.fractal"), 1);
}

TEST(Compose, LsystemVariantsAreDistinctPrototypes) {
  auto text = [](int variants) {
    return std::string(kHeader) +
           "[object.tree]\ntype = \"lsystem\"\nfile = \"" PROC_GRAMMARS "/tree.lsys\"\niterations = 4\n" +
           cat("[object.s]\ntype = \"scatter\"\nsource = \"tree\"\non = \"floor\"\ncount = 30\n"
               "min_distance = 1\nvariants = ",
               variants, "\n");
  };
  render::Scene r;
  Stats st;
  buildScene(parseScene(text(3), "s.toml"), r, &st);
  EXPECT_EQ(r.objectCount(), 4);  // the floor and three prototypes
  EXPECT_EQ(r.instanceCount(), 30);
  EXPECT_EQ(st.count("objects.lsystem"), 1);
  // The same placements with one variant: tree.lsys is stochastic (nrand
  // angles), so the reseeded two thirds of the forest look different.
  const render::Frame one = renderText(text(1)), three = renderText(text(3));
  EXPECT_GT(differing(one, three, 0.02f), 0.005);
  // A variant no placement chose is never built.
  std::string few = text(200);
  few.replace(few.find("count = 30"), 10, "count = 2");
  render::Scene r2;
  Stats s2;
  buildScene(parseScene(few, "s.toml"), r2, &s2);
  EXPECT_EQ(r2.instanceCount(), 2);
  EXPECT_LE(r2.objectCount(), 3);
  EXPECT_EQ(s2.count("skipped.variants"), 200 - (r2.objectCount() - 1));
}

// --- include ------------------------------------------------------------------

TEST(Compose, IncludesMergeInOrderAndTheIncluderWins) {
  proc::test::TempDir dir;
  std::filesystem::create_directories(dir / "lib");
  std::ofstream(dir / "lib/a.toml") << "[render]\nsize = [10, 10]\nspp = 4\n[material.m]\ndiffuse = 0.1\n"
                                       "[object.x]\ntype = \"mesh\"\nfile = \"x.obj\"\n";
  std::ofstream(dir / "lib/b.toml") << "[render]\nspp = 9\n[material.m]\ndiffuse = 0.2\n";
  std::ofstream(dir / "s.toml") << "include = [\"lib/a.toml\", \"lib/b.toml\"]\n[render]\nsize = [20, 30]\n"
                                   "[object.y]\ntype = \"sphere\"\nmaterial = \"m\"\n";
  const SceneDesc s = parseScene(proc::test::readText(dir / "s.toml"), dir / "s.toml");
  EXPECT_EQ(s.settings.width, 20);  // the including file's own
  EXPECT_EQ(s.settings.spp, 9);     // b after a
  ASSERT_EQ(s.materials.size(), 1u);
  EXPECT_FLOAT_EQ(s.materials[0].material.diffuse.x, 0.2f);  // replaced whole by b's
  ASSERT_EQ(s.objects.size(), 2u);
  // x.obj is relative to lib/, where a.toml names it.
  EXPECT_EQ(s.objects[0].path, (std::filesystem::path(dir.path()) / "lib/x.obj").lexically_normal().string());
  EXPECT_EQ(s.included.size(), 2u);
}

TEST(Compose, IncludeCyclesAreRefusedWithTheChain) {
  proc::test::TempDir dir;
  std::ofstream(dir / "a.toml") << "include = [\"b.toml\"]\n";
  std::ofstream(dir / "b.toml") << "\n\ninclude = [\"a.toml\"]\n";
  try {
    parseScene(proc::test::readText(dir / "a.toml"), dir / "a.toml");
    FAIL() << "no error";
  } catch (const Error& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find(dir / "b.toml:3:12: include cycle: "), std::string::npos) << m;
    EXPECT_NE(m.find("a.toml → " + dir / "b.toml → " + dir / "a.toml"), std::string::npos) << m;
  }
  std::ofstream(dir / "self.toml") << "include = [\"self.toml\"]\n";
  EXPECT_THROW(parseScene(proc::test::readText(dir / "self.toml"), dir / "self.toml"), Error);
}

TEST(Compose, ErrorsPointIntoTheIncludedFile) {
  proc::test::TempDir dir;
  std::ofstream(dir / "lib.toml") << "[material.m]\n\ndiffuse = \"red\"\n";
  std::ofstream(dir / "s.toml") << "include = [\"lib.toml\"]\n";
  try {
    parseScene(proc::test::readText(dir / "s.toml"), dir / "s.toml");
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()), dir / "lib.toml:3:11: 'diffuse' must be an array of 3 numbers");
  }
  std::ofstream(dir / "t.toml") << "\ninclude = [\"missing.toml\"]\n";
  try {
    parseScene(proc::test::readText(dir / "t.toml"), dir / "t.toml");
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(dir / "t.toml:2:12: included file 'missing.toml': file not found"),
              std::string::npos)
        << e.what();
  }
  EXPECT_EQ(errorOf("include = \"x.toml\"\n"),
            "s.toml:1:11: 'include' must be an array of file names: include = [\"other.toml\"]");
}

TEST(Compose, UnusedDefinitionsCostNothing) {
  const std::string text = std::string("objects = [\"floor\"]\n") + kHeader + R"(
[material.unused]
texture = "marble"
[object.big]
type = "terrain"
size = 4097
material = "unused"
)";
  Stats st;
  renderText(text, &st);
  EXPECT_EQ(st.count("skipped.objects"), 1);
  EXPECT_EQ(st.count("skipped.materials"), 2);  // red and unused
  EXPECT_EQ(st.count("objects.terrain"), 0);
}

// --- fractal objects -------------------------------------------------------------

TEST(Compose, FractalObjectsAreTheirMeshes) {
  for (const auto& [kind, level, triangles] :
       {std::tuple{"menger", 1, 2 * (2 * 20 + 4 * 8)}, std::tuple{"sierpinski-tetrahedron", 2, 4 * 16},
        std::tuple{"snowflake", 1, 0}}) {
    const std::string text =
        cat("[object.f]\ntype = \"fractal\"\nkind = \"", kind, "\"\nlevel = ", level, "\n");
    const SceneDesc s = parseScene(text, "s.toml");
    render::Scene r;
    Stats st;
    buildScene(s, r, &st);
    r.commit(render::BuildQuality::kMedium, &st);
    if (triangles > 0) {
      EXPECT_EQ(st.count("triangles"), triangles) << kind;
    } else {
      // 12 outline points: 10 cap triangles each side, 12 wall quads.
      EXPECT_EQ(st.count("triangles"), 2 * 10 + 2 * 12) << kind;
    }
  }
  EXPECT_EQ(
      errorOf("[object.f]\ntype = \"fractal\"\nkind = \"menga\"\n"),
      "s.toml:3:8: unknown fractal kind 'menga' (did you mean 'menger'?) (menger, sierpinski-tetrahedron, "
      "snowflake, ifs)");
  EXPECT_EQ(errorOf("[object.f]\ntype = \"fractal\"\nkind = \"menger\"\nlevel = 7\n"),
            "s.toml:4:9: 'level' = 7 is out of range (0 … 6)");
}

// --- depth of field -------------------------------------------------------------

TEST(Compose, ThinLensBlursByTheCircleOfConfusion) {
  // A small bright sphere at distance d, the lens focused at f: its image
  // is a disk of diameter A·|d − f|/d at the plane in focus, which the
  // frustum maps to pixels. The disk's second moment gives its radius
  // (E[r²] = R²/2 for a uniform disk).
  const double d = 10, f = 5, A = 0.4, fov = 20;
  const int W = 161, H = 161;
  const std::string text = cat(R"([render]
size = [)",
                               W, ", ", H, R"(]
spp = 256
ambient = 0
[camera]
position = [0, 0, 0]
look_at = [0, 0, -1]
fov = )",
                               fov, "\naperture = ", A, "\nfocus_distance = ", f, R"(
[material.glow]
ambient = 0
diffuse = 0
emission = 1
[object.dot]
type = "sphere"
center = [0, 0, -)",
                               d, R"(]
radius = 0.02
material = "glow"
)");
  const render::Frame fr = renderText(text);
  double sum = 0, sx = 0, sy = 0, srr = 0;
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W; ++x) {
      const double v = fr.color[3 * (std::size_t(y) * W + std::size_t(x))];
      sum += v, sx += v * (x + 0.5), sy += v * (y + 0.5);
    }
  const double cx = sx / sum, cy = sy / sum;
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W; ++x) {
      const double v = fr.color[3 * (std::size_t(y) * W + std::size_t(x))];
      srr += v * ((x + 0.5 - cx) * (x + 0.5 - cx) + (y + 0.5 - cy) * (y + 0.5 - cy));
    }
  const double pixelsPerUnit = H / (2 * f * std::tan(fov / 2 * 3.14159265358979 / 180));
  const double coc = A * std::abs(d - f) / d * pixelsPerUnit;  // diameter, pixels
  const double dot = 2 * 0.02 * (f / d) * pixelsPerUnit;       // the sphere's own size there
  const double expected = std::sqrt((coc / 2) * (coc / 2) / 2 + (dot / 2) * (dot / 2) / 4);
  EXPECT_NEAR(cx, W / 2.0, 0.5);
  EXPECT_NEAR(cy, H / 2.0, 0.5);
  EXPECT_NEAR(std::sqrt(srr / sum), expected, 0.05 * expected);
  // In focus (f = d) the dot stays a few pixels wide.
  std::string focused = text;
  focused.replace(focused.find(cat("focus_distance = ", f)), cat("focus_distance = ", f).size(),
                  cat("focus_distance = ", d));
  const render::Frame sharp = renderText(focused);
  int lit = 0;
  for (std::size_t i = 0; i < sharp.color.size(); i += 3) lit += sharp.color[i] > 0.01f;
  EXPECT_LT(lit, 20);
  EXPECT_EQ(errorOf("[camera]\nfocus_distance = 3\n"),
            "s.toml:2:18: 'focus_distance' needs an 'aperture' (0 = pinhole)");
}

}  // namespace
}  // namespace proc::scene

namespace proc::scene {
namespace {

TEST(Compose, LayersAndBlendParseSaveAndReload) {
  const std::string text = R"([material.glass]
ambient = [0.5, 0.5, 0.5]
alpha = 0.4
blend = ["src_alpha", "one_minus_src_alpha"]
layers = [{ texture = "checker", mode = "decal", scale = 4 }, { texture = "marble", mode = "blend", color = [1, 0, 0] }]
[object.s]
type = "sphere"
material = "glass"
)";
  const SceneDesc s = parseScene(text, "s.toml");
  ASSERT_EQ(s.materials.size(), 1u);
  const MaterialDesc& m = s.materials[0];
  ASSERT_EQ(m.layers.size(), 2u);
  EXPECT_EQ(m.layers[0].mode, render::Combine::kDecal);
  EXPECT_EQ(m.layers[0].scale, vec2(4.0f));
  EXPECT_EQ(m.layers[1].mode, render::Combine::kBlend);
  EXPECT_EQ(m.layers[1].color, vec3(1, 0, 0));
  EXPECT_FLOAT_EQ(m.material.alpha, 0.4f);
  EXPECT_TRUE(m.material.blend);
  EXPECT_EQ(m.material.blendDst, render::BlendFactor::kOneMinusSrcAlpha);
  const std::string saved = saveScene(s);
  const SceneDesc again = parseScene(saved, "s.toml");
  EXPECT_EQ(saveScene(again), saved);
  ASSERT_EQ(again.materials[0].layers.size(), 2u);
  EXPECT_EQ(again.materials[0].layers[1].color, vec3(1, 0, 0));
  // Built: the layers' textures are bound.
  render::Scene r;
  buildScene(s, r);
  EXPECT_EQ(r.objectCount(), 1);
  EXPECT_EQ(errorOf("[material.m]\nlayers = [{ texture = \"checker\", mode = \"decall\" }]\n"),
            "s.toml:2:41: 'mode' must be replace, modulate, decal, blend or add (did you mean 'decal'?)");
  EXPECT_EQ(
      errorOf("[material.m]\nblend = [\"src_alpha\", \"one_minus_src_alfa\"]\n"),
      "s.toml:2:23: unknown blend factor 'one_minus_src_alfa' (did you mean 'one_minus_src_alpha'?) (zero, "
      "one, src_color, one_minus_src_color, dst_color, one_minus_dst_color, src_alpha, one_minus_src_alpha, "
      "dst_alpha, one_minus_dst_alpha)");
  EXPECT_EQ(errorOf("[material.m]\ntransmissive = 0.5\nblend = [\"one\", \"one\"]\n"),
            "s.toml:3:9: a material blends (glBlendFunc) or refracts (transmissive), not both");
}

}  // namespace
}  // namespace proc::scene

namespace proc::scene {
namespace {

vec3 pixelAt(const render::Frame& f, int x, int y) {
  const std::size_t k = 3 * (std::size_t(y) * std::size_t(f.width) + std::size_t(x));
  return {f.color[k], f.color[k + 1], f.color[k + 2]};
}

render::Bounds boundsOf(const std::string& text, Stats* st = nullptr) {
  render::Scene r;
  buildScene(parseScene(text, "s.toml"), r, st);
  r.commit(render::BuildQuality::kMedium, st);
  return r.bounds();
}

TEST(Compose, DisplacedPlanesAndSpheresStayWithinTheirScale) {
  // The pattern is in [0, 1]: heights in [0, scale], radii in [r, r + scale].
  const render::Bounds p = boundsOf(
      "[object.p]\ntype = \"plane\"\nsize = [8, 4]\ndisplace = \"clouds\"\ndisplace_scale = 0.5\nresolution "
      "= 65\n");
  EXPECT_NEAR(p.lo.x, -4, 1e-6);
  EXPECT_NEAR(p.hi.x, 4, 1e-6);
  EXPECT_NEAR(p.hi.z - p.lo.z, 4, 0.13);  // whole cells of 8/64
  EXPECT_GE(p.lo.y, 0.0);
  EXPECT_LE(p.hi.y, 0.5 + 1e-6);
  EXPECT_GT(p.hi.y - p.lo.y, 0.1);  // actually displaced
  const render::Bounds s = boundsOf(
      "[object.s]\ntype = \"sphere\"\nradius = 2\ndisplace = \"granite\"\ndisplace_scale = 0.3\nresolution = "
      "64\n");
  for (int k = 0; k < 3; ++k) {
    EXPECT_LE(s.hi[k], 2.3 + 1e-5);
    EXPECT_GE(s.hi[k], 2.0 - 1e-5);
    EXPECT_GE(s.lo[k], -2.3 - 1e-5);
  }
  EXPECT_EQ(errorOf("[object.p]\ntype = \"plane\"\ndisplace_scale = 2\n"),
            "s.toml:3:18: 'displace_scale' needs 'displace'");
  EXPECT_EQ(errorOf("[object.p]\ntype = \"plane\"\ndisplace = \"cloud\"\n"),
            "s.toml:3:12: 'displace' must be a noise preset (marble, wood, clouds, granite) (did you mean "
            "'clouds'?)");
}

TEST(Compose, IfsPointsAreSpheresOnTheAttractor) {
  Stats st;
  const render::Bounds b = boundsOf("[object.f]\ntype = \"fractal\"\nkind = \"ifs\"\nfile = \"" PROC_GRAMMARS
                                    "/ifs/fern.ifs\"\npoints = 5000\n"
                                    "radius = 0.01\n",
                                    &st);
  EXPECT_EQ(st.count("spheres"), 5000);
  // Barnsley's fern lies in x ∈ [−2.2, 2.7], y ∈ [0, 10] (Barnsley 1988).
  EXPECT_GE(b.lo.x, -2.2 - 0.011);
  EXPECT_LE(b.hi.x, 2.7 + 0.011);
  EXPECT_GE(b.lo.y, -0.011);
  EXPECT_LE(b.hi.y, 10.0 + 0.011);
  EXPECT_GT(b.hi.y, 9.0);  // the orbit reaches the tip
  EXPECT_EQ(errorOf("[object.f]\ntype = \"fractal\"\nkind = \"menger\"\npoints = 4\n"),
            "s.toml:4:10: 'points' is for kind = \"ifs\"");
}

TEST(Compose, EscapeTimeTexturesShowTheirSets) {
  // A flat-lit unit square whose uv spans the texture: c = −0.5 (uv ½, ½) is
  // in the Mandelbrot set's main cardioid (black); c = −0.5 + 1.125i (uv ½,
  // 0.95) escapes.
  auto render = [](const std::string& tex) {
    const std::string text = cat(R"([render]
size = [40, 40]
ambient = 1
[camera]
type = "orthographic"
position = [0, 5, 0]
look_at = [0, 0, 0]
up = [0, 0, -1]
height = 1
[material.m]
ambient = 1
diffuse = 0
texture = ")",
                                 tex, R"("
[object.q]
type = "plane"
size = [1, 1]
material = "m"
[[light]]
type = "directional"
direction = [0, -1, 0]
diffuse = 0
specular = 0
)");
    return renderText(text);
  };
  const render::Frame m = render("mandelbrot");
  const vec3 inside = pixelAt(m, 20, 20), outside = pixelAt(m, 20, 1);
  EXPECT_EQ(inside, vec3(0.0f));
  EXPECT_GT(outside.x + outside.y + outside.z, 0.01f);
  // A Julia set of c in the cardioid is a disk-like set around 0: its centre is inside.
  const render::Frame j = render("julia:-0.1,0.1");
  EXPECT_EQ(pixelAt(j, 20, 20), vec3(0.0f));
  EXPECT_EQ(errorOf("[material.m]\ntexture = \"julia:1,x\"\n"),
            "s.toml:2:11: 'texture' = \"julia:1,x\": a Julia texture is \"julia:RE,IM\" with |RE|, |IM| ≤ 4");
}

}  // namespace
}  // namespace proc::scene

namespace proc::scene {
namespace {

void writeFlat(const std::string& path, float v) {
  io::Image img;
  img.width = img.height = 4, img.channels = 3;
  img.pixels.assign(4 * 4 * 3, v);
  io::writeImage(path, img, io::PixelType::kUInt8);
}

TEST(Compose, SameImageNameInTwoIncludedFoldersIsTwoTextures) {
  proc::test::TempDir dir;
  std::filesystem::create_directories(dir / "a");
  std::filesystem::create_directories(dir / "b");
  writeFlat(dir / "a/t.png", 1.0f);
  writeFlat(dir / "b/t.png", 0.0f);
  std::ofstream(dir / "a/a.toml") << "[material.ma]\nambient = 1\ndiffuse = 0\ntexture = \"t.png\"\n";
  std::ofstream(dir / "b/b.toml") << "[material.mb]\nambient = 1\ndiffuse = 0\ntexture = \"t.png\"\n";
  // Two squares side by side, one material each; no light, ambient 1.
  std::ofstream(dir / "s.toml") << R"(include = ["a/a.toml", "b/b.toml"]
[render]
size = [20, 10]
ambient = 1
[camera]
type = "orthographic"
position = [0, 5, 0]
look_at = [0, 0, 0]
up = [0, 0, -1]
height = 1
[[light]]
type = "directional"
diffuse = 0
specular = 0
[object.l]
type = "plane"
size = [1, 1]
translate = [-0.5, 0, 0]
material = "ma"
[object.r]
type = "plane"
size = [1, 1]
translate = [0.5, 0, 0]
material = "mb"
)";
  const SceneDesc s = loadScene(dir / "s.toml");
  render::Scene r;
  buildScene(s, r);
  r.commit();
  const render::Frame f = r.render(resolveCamera(s, r.bounds()), resolveLights(s), resolveSettings(s));
  EXPECT_GT(pixelAt(f, 5, 5).x, 0.9f);   // a/t.png: white
  EXPECT_LT(pixelAt(f, 15, 5).x, 0.1f);  // b/t.png: black
}

TEST(Compose, AnImageNamedJuliaIsAnImage) {
  proc::test::TempDir dir;
  writeFlat(dir / "julia.png", 0.5f);
  std::ofstream(dir / "s.toml") << "[material.m]\ntexture = \"julia.png\"\n[object.p]\ntype = \"plane\"\n"
                                   "material = \"m\"\n";
  render::Scene r;
  EXPECT_NO_THROW(buildScene(loadScene(dir / "s.toml"), r));
}

TEST(Compose, AnAutomaticCameraKeepsItsLens) {
  const SceneDesc s =
      parseScene("[camera]\naperture = 0.5\nfocus_distance = 8\n[object.b]\ntype = \"sphere\"\n", "s.toml");
  render::Bounds b;
  b.lo = dvec3(-1), b.hi = dvec3(1), b.empty = false;
  const render::Camera c = resolveCamera(s, b);
  EXPECT_EQ(c.aperture, 0.5);
  EXPECT_EQ(c.focusDistance, 8);
}

TEST(Compose, ScattersWithoutSeedsDoNotCoincide) {
  const std::string text = R"([object.p]
type = "plane"
size = [40, 40]
[object.b]
type = "sphere"
radius = 0.1
[object.s1]
type = "scatter"
source = "b"
on = "p"
density = 0.05
min_distance = 1
[object.s2]
type = "scatter"
source = "b"
on = "p"
density = 0.05
min_distance = 1
)";
  const SceneDesc s = parseScene(text, "s.toml");
  render::Scene r;
  Stats st;
  buildScene(s, r, &st);
  r.commit(render::BuildQuality::kMedium, &st);
  // Same rules, own seeds: no placement of one is a placement of the other.
  EXPECT_GT(r.instanceCount(), 80);
  std::set<std::pair<double, double>> seen;
  for (std::int64_t k = 0; k < r.instanceCount(); ++k) {
    const dmat4 m = r.instanceTransform(k);
    EXPECT_TRUE(seen.insert({m[3][0], m[3][2]}).second) << "instance " << k << " repeats a position";
  }
  // Saved and reloaded: still seedless, so the same placements.
  const SceneDesc again = parseScene(saveScene(s), "s.toml");
  EXPECT_FALSE(again.objects[2].seedSet);
  render::Scene r2;
  buildScene(again, r2);
  EXPECT_EQ(r2.instanceCount(), r.instanceCount());
}

}  // namespace
}  // namespace proc::scene

namespace proc::scene {
namespace {

TEST(Compose, WhatLiesPastTheFarPlaneCostsNothing) {
  const std::string text = R"([render]
size = [40, 30]
ambient = 1
background = [0, 0, 1]
[camera]
position = [0, 0, 0]
look_at = [0, 0, -1]
fov = 30
far = 10
[[light]]
type = "directional"
diffuse = 0
specular = 0
[material.w]
ambient = 1
diffuse = 0
[object.near]
type = "sphere"
center = [0, 0, -5]
radius = 0.5
material = "w"
[object.far]
type = "sphere"
center = [1.5, 0, -20]
radius = 1
material = "w"
[object.ground]
type = "plane"
size = [400, 400]
translate = [0, -1, 0]
[object.stones]
type = "scatter"
source = "far"
on = "ground"
count = 200
)";
  Stats st;
  const render::Frame f = renderText(text, &st);
  EXPECT_EQ(st.count("culled.objects"), 0);     // far is a source: its placements are culled instead
  EXPECT_GT(st.count("culled.instances"), 80);  // about the half in front of the camera; behind it stays
  EXPECT_EQ(st.count("instances"), 200 - st.count("culled.instances"));
  // The near sphere is drawn; the view past the far plane is background.
  const vec3 centre = pixelAt(f, 20, 15);
  EXPECT_GT(centre.x, 0.5f);
  // A pixel just below the horizon looks at the ground beyond 10 units: background.
  const vec3 horizon = pixelAt(f, 2, 16);
  EXPECT_EQ(horizon, vec3(0, 0, 1));
  // Without a far plane the ground is there.
  std::string open = text;
  open.replace(open.find("far = 10\n"), 9, "");
  Stats st2;
  const render::Frame g = renderText(open, &st2);
  EXPECT_NE(pixelAt(g, 2, 16), vec3(0, 0, 1));
  EXPECT_EQ(st2.count("instances"), 200);
}

}  // namespace
}  // namespace proc::scene

namespace proc::scene {
namespace {

TEST(Compose, NegativeZeroSavesToAFixedPoint) {
  // TOML reads "-0" as the integer 0: a −0.0 written as "-0" saved again
  // as "0" (found by fuzz_scene on a hostile case).
  const SceneDesc s = parseScene("[object.q]\ntype = \"plane\"\ntranslate = [0, 0, -0.0]\n", "s.toml");
  const std::string saved = saveScene(s);
  EXPECT_EQ(saveScene(parseScene(saved, "s.toml")), saved);
}

}  // namespace
}  // namespace proc::scene

namespace proc::scene {
namespace {

TEST(Compose, ATextureErrorNamesItsKeyOnce) {
  proc::test::TempDir dir;
  std::ofstream(dir / "t.png") << "not a png at all";
  std::ofstream(dir / "s.toml")
      << "[material.m]\ntexture = \"t.png\"\n[object.p]\ntype = \"plane\"\nmaterial = \"m\"\n";
  render::Scene r;
  try {
    buildScene(loadScene(dir / "s.toml"), r);
    FAIL() << "no error";
  } catch (const Error& e) {
    const std::string m = e.what(), key = dir / "s.toml:2:11: ";
    EXPECT_EQ(m.rfind(key, 0), 0u) << m;
    EXPECT_EQ(m.find(key, 1), std::string::npos) << m;  // not prefixed twice
    EXPECT_NE(m.find("(object 'p' at "), std::string::npos) << m;
  }
}

}  // namespace
}  // namespace proc::scene
