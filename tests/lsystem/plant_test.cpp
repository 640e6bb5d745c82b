#include <gtest/gtest.h>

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

}  // namespace
}  // namespace proc::lsystem
