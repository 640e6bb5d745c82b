// Polygons: ear-clipping triangulation and extrusion of an outline into a
// closed prism (a solid from a fractal curve).
#pragma once
#include <cstdint>
#include <vector>

#include "proc/core/types.hpp"
#include "proc/mesh/tri_mesh.hpp"

namespace proc::mesh {

/// Triangulates a simple polygon (ear clipping in the plane of its Newell
/// normal): index triples into `vertices`, counter-clockwise about that
/// normal. Collinear runs and repeated vertices give no triangles; a
/// degenerate polygon (zero area) gives none at all.
std::vector<std::uint32_t> triangulatePolygon(const std::vector<dvec3>& vertices);

/// A closed outline (x, y) extruded by `height` into a watertight prism: the
/// outline in the XZ plane (z = −y), caps at Y = 0 and Y = height. Empty for
/// fewer than 3 points or height <= 0.
TriMesh extrudePolygon(const std::vector<dvec2>& outline, double height);

}  // namespace proc::mesh
