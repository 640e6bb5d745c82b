#include <gtest/gtest.h>

#include <glm/geometric.hpp>

#include "../test_util.hpp"
#include "proc/lsystem/plant.hpp"

namespace proc::lsystem {
namespace {

using test::draw;
using test::grammarPath;

TEST(Plants, OurThreeGrammarsHaveWhatTheirHeadersPromise) {
  struct Expect {
    const char* name;
    bool leaves, polygons, flowers;
  };
  for (const Expect& e : {Expect{"tree", true, false, false}, Expect{"shrub", false, true, false},
                          Expect{"flower", true, false, true}}) {
    const Grammar g = loadGrammar(grammarPath(e.name));
    const TurtleResult t = draw(g);
    EXPECT_TRUE(t.warnings.empty()) << e.name;
    const PlantMesh p = plantMesh(t, TurtleSettings::from(g), {});
    EXPECT_EQ(p.unknownSurfaces, 0) << e.name;
    EXPECT_GT(p.tubeTriangles, 0) << e.name;
    EXPECT_EQ(p.surfaceTriangles > 0, e.leaves) << e.name;
    EXPECT_EQ(p.polygonTriangles > 0, e.polygons) << e.name;
    bool centre = false;
    for (const mesh::Material& m : p.mesh.materials) centre = centre || m.name == "flower-centre";
    EXPECT_EQ(centre, e.flowers) << e.name;
    // Upright: taller than wide, standing on the origin.
    EXPECT_NEAR(t.boundsMin.y, 0.0, 1e-9) << e.name;
    EXPECT_GT(t.boundsMax.y, 0.5 * (t.boundsMax.x - t.boundsMin.x)) << e.name;
    EXPECT_NO_THROW(mesh::validateMesh(p.mesh));
  }
}

// The XY drawing: consecutive segments of one width and colour make one
// polyline through the turtle's positions; a colour change starts a new
// path at the shared point; polygons come last, filled.
TEST(Plants, TurtleDrawingJoinsRunsAndFillsPolygons) {
  const Grammar g = parseGrammar("axiom: F+F'F{.+f.+f.+f.}\nangle: 90\n", "test.lsys");
  const TurtleSettings settings = TurtleSettings::from(g);
  const TurtleResult t = test::drawText("axiom: F+F'F{.+f.+f.+f.}\nangle: 90\n");
  const std::vector<mesh::Path2D> paths = turtleDrawing(t, settings);
  ASSERT_EQ(t.skeleton.segmentCount(), 3u);
  ASSERT_EQ(paths.size(), 3u);
  EXPECT_FALSE(paths[0].filled);
  ASSERT_EQ(paths[0].points.size(), 3u);  // F + F: one polyline, three points
  EXPECT_NEAR(paths[0].points[0].x, 0.0, 1e-12);
  EXPECT_NEAR(paths[0].points[0].y, 0.0, 1e-12);
  EXPECT_NEAR(glm::length(paths[0].points[1] - paths[0].points[0]), 1.0, 1e-12);  // unit step
  EXPECT_NEAR(glm::dot(paths[0].points[1] - paths[0].points[0], paths[0].points[2] - paths[0].points[1]), 0.0,
              1e-12);  // the 90° turn
  EXPECT_EQ(paths[0].color, paletteColor(settings, 0));
  EXPECT_EQ(paths[1].points.size(), 2u);  // after ', colour 1
  EXPECT_EQ(paths[1].points[0], paths[0].points[2]);
  EXPECT_EQ(paths[1].color, paletteColor(settings, 1));
  EXPECT_NEAR(paths[0].width, 2.0 * double(t.skeleton.radii[0]), 1e-12);
  EXPECT_TRUE(paths[2].filled);
  EXPECT_EQ(paths[2].points.size(), t.polygons.at(0).vertices.size());
  EXPECT_EQ(paths[2].color, paletteColor(settings, t.polygons[0].color));
}

}  // namespace
}  // namespace proc::lsystem
