// Plant geometry from a turtle interpretation: branch tubes around the
// skeleton, triangulated `{ . }` polygons, built-in surfaces placed by `~`,
// and materials from the colour index `'`.
//
// Built-in surfaces, in the turtle frame at the `~` (scaled by ~'s
// parameter): "leaf" — a unit-length blade along H, its face towards U,
// folded along the midrib and drooping at the tip; "flower" — five petals
// opening around H (0.5 long, tilted 55° out) and a centre disc. Leaves and
// petals take the turtle's colour; the flower centre has its own material.
//
// Palette: colour index → sRGB colour, overridden by `color: I R G B` in the
// grammar: 0 bark, 1 leaf green, 2 dark green, 3 yellow green, 4 petal pink,
// 5 yellow, 6 red, 7 purple, 8 orange, 9 white, and further indices cycle
// through hues. Material names are "color<I>" (and "flower-centre").
#pragma once

#include <cstdint>
#include <string_view>
#include <vector>

#include "proc/core/stats.hpp"
#include "proc/lsystem/turtle.hpp"
#include "proc/mesh/path2d.hpp"
#include "proc/mesh/polygon.hpp"
#include "proc/mesh/tri_mesh.hpp"

namespace proc::lsystem {

/// The built-in surface `name` in local coordinates (x right = −L, y along
/// H, z along U), or nullptr. Material ids: 0 the turtle's colour, 1 the
/// surface's own second material (the flower centre).
const mesh::TriMesh* builtinSurface(std::string_view name);
/// "leaf, flower".
std::string_view builtinSurfaceNames();

/// sRGB colour (0 … 1) of palette index i with the grammar's overrides.
vec3 paletteColor(const TurtleSettings& settings, int index);

/// Ear clipping (now in mesh/polygon.hpp).
using mesh::triangulatePolygon;

struct PlantMeshOptions {
  int sides = 8;         ///< branch tube sides, 3 … 256
  bool tubes = true;     ///< mesh the skeleton
  bool polygons = true;  ///< `{ . }` polygons
  bool surfaces = true;  ///< `~` instances
};

struct PlantMesh {
  mesh::TriMesh mesh;  ///< normals, UVs (tubes), per-vertex colours, materials
  std::int64_t tubeTriangles = 0, polygonTriangles = 0, surfaceTriangles = 0;
  std::int64_t unknownSurfaces = 0;  ///< `~name` with no built-in surface (skipped)
  double cylinderError = 0;          ///< branchMesh's cylinderError over the tubes
};

/// Stats: time "plant mesh" (and "branch mesh"), counts "triangles",
/// "tube_triangles", "polygon_triangles", "surface_triangles", results
/// "cylinder_error". Throws Error(kLimit) past the memory limit.
PlantMesh plantMesh(const TurtleResult& turtle, const TurtleSettings& settings,
                    const PlantMeshOptions& options, Stats* stats = nullptr);

/// Draws a derived string: applies the grammar's interpretation rules (if it
/// has any; stage "interpret") and runs the turtle over the result. Warnings
/// of both go to `warnings`.
TurtleResult drawDerivation(const Grammar& g, const ModuleString& derived, const TurtleSettings& settings,
                            std::uint64_t seed, std::uint64_t maxModules, std::vector<std::string>* warnings,
                            Stats* stats = nullptr);

/// The turtle's drawing projected on the XY plane (what `--svg` writes):
/// each run of consecutive skeleton segments with one width and colour as
/// one polyline (width 2 × the segment's start radius, palette colour), then
/// every `{ . }` polygon filled in its colour. Linear in segments + vertices.
std::vector<mesh::Path2D> turtleDrawing(const TurtleResult& turtle, const TurtleSettings& settings);

}  // namespace proc::lsystem
