// TriMesh: the flat-array triangle mesh that flows between modules.
//
// Positions are float, relative to a double-precision origin (world position
// of vertex i = origin + positions[i]), so a tile of a huge world keeps its
// precision. Optional per-vertex arrays are either empty or one entry per
// vertex; indices are uint32, three per triangle, counter-clockwise seen from
// the side the normal points to. Coordinates are Y-up, metres (as glTF).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "proc/core/types.hpp"

namespace proc::mesh {

struct Material {
  std::string name = "default";
  vec3 diffuse{0.8f, 0.8f, 0.8f};  ///< linear RGB
  vec3 specular{0.0f, 0.0f, 0.0f};
  float shininess = 32.0f;
  float opacity = 1.0f;
};

struct TriMesh {
  dvec3 origin{0.0, 0.0, 0.0};
  std::vector<vec3> positions;
  std::vector<vec3> normals;               ///< empty or unit, one per vertex
  std::vector<vec2> uvs;                   ///< empty or one per vertex
  std::vector<u8vec4> colors;              ///< empty or one per vertex, sRGB 8-bit + alpha
  std::vector<std::uint32_t> indices;      ///< 3 per triangle
  std::vector<std::uint32_t> materialIds;  ///< empty or one per triangle, into materials
  std::vector<Material> materials;

  std::size_t vertexCount() const { return positions.size(); }
  std::size_t triangleCount() const { return indices.size() / 3; }
  dvec3 worldPosition(std::size_t i) const { return origin + dvec3(positions[i]); }
};

/// Bytes a mesh with these counts and attributes occupies in memory.
std::uint64_t meshBytes(std::uint64_t vertices, std::uint64_t triangles, bool normals, bool uvs, bool colors,
                        bool materials);

/// Area-weighted vertex normals from the triangles; vertices with no
/// (non-degenerate) triangle get (0, 1, 0).
void computeVertexNormals(TriMesh& mesh);

/// Axis-aligned bounds of the local positions (min, max); empty mesh → zeros.
std::pair<vec3, vec3> localBounds(const TriMesh& mesh);

/// Throws Error(kInternal) if arrays disagree in length or an index is out of range.
void validateMesh(const TriMesh& mesh);

}  // namespace proc::mesh
