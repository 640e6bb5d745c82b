// Height field → TriMesh: one vertex per sample, two triangles per cell.
// Sample (x, y) becomes the vertex at local (x·s, h·heightScale, y·s) with s
// the cell spacing (Y up, rows along +Z, so the mesh seen from above looks
// like the image); the origin is the grid's world origin. Normals come from
// central differences of the height field (as the normal map), UVs are
// u = x / (W − 1), v = 1 − y / (H − 1) (image top at v = 1).
#pragma once

#include <cstdint>

#include "proc/core/grid.hpp"
#include "proc/core/stats.hpp"
#include "proc/mesh/tri_mesh.hpp"

namespace proc::mesh {

struct HeightfieldMeshOptions {
  double heightScale = 1.0;
  bool normals = true;
  bool uvs = true;
};

/// Bytes heightfieldToMesh allocates; throws Error(kInput) if the vertex count
/// exceeds 32-bit indices.
std::uint64_t heightfieldMeshBytes(std::int64_t width, std::int64_t height,
                                   const HeightfieldMeshOptions& options);

/// Builds the mesh (parallel). Checks the memory limit first. Stats: time
/// "mesh", counts "vertices", "triangles".
TriMesh heightfieldToMesh(const Grid<float>& height, const HeightfieldMeshOptions& options = {},
                          Stats* stats = nullptr);

}  // namespace proc::mesh
