#include "proc/mesh/tri_mesh.hpp"

#include <cmath>

#include <glm/geometric.hpp>

#include "proc/core/error.hpp"
#include "proc/core/memory.hpp"

namespace proc::mesh {

std::uint64_t meshBytes(std::uint64_t vertices, std::uint64_t triangles, bool normals, bool uvs, bool colors,
                        bool materials) {
  std::uint64_t perVertex =
      sizeof(vec3) + (normals ? sizeof(vec3) : 0) + (uvs ? sizeof(vec2) : 0) + (colors ? sizeof(u8vec4) : 0);
  std::uint64_t perTriangle = 3 * sizeof(std::uint32_t) + (materials ? sizeof(std::uint32_t) : 0);
  return addSat(mulSat(vertices, perVertex), mulSat(triangles, perTriangle));
}

void computeVertexNormals(TriMesh& mesh) {
  std::vector<dvec3> sum(mesh.positions.size(), dvec3(0.0));
  for (std::size_t t = 0; t < mesh.triangleCount(); ++t) {
    const std::uint32_t a = mesh.indices[3 * t], b = mesh.indices[3 * t + 1], c = mesh.indices[3 * t + 2];
    const dvec3 pa(mesh.positions[a]), pb(mesh.positions[b]), pc(mesh.positions[c]);
    const dvec3 n = glm::cross(pb - pa, pc - pa);  // length = 2 · area: area weighting
    sum[a] += n;
    sum[b] += n;
    sum[c] += n;
  }
  mesh.normals.resize(mesh.positions.size());
  for (std::size_t i = 0; i < sum.size(); ++i) {
    const double len = glm::length(sum[i]);
    mesh.normals[i] = len > 0 && std::isfinite(len) ? vec3(sum[i] / len) : vec3(0.0f, 1.0f, 0.0f);
  }
}

std::pair<vec3, vec3> localBounds(const TriMesh& mesh) {
  if (mesh.positions.empty()) return {vec3(0.0f), vec3(0.0f)};
  vec3 lo = mesh.positions[0], hi = mesh.positions[0];
  for (const vec3& p : mesh.positions) {
    lo = glm::min(lo, p);
    hi = glm::max(hi, p);
  }
  return {lo, hi};
}

void validateMesh(const TriMesh& m) {
  const std::size_t v = m.positions.size();
  PROC_CHECK(m.indices.size() % 3 == 0);
  PROC_CHECK(m.normals.empty() || m.normals.size() == v);
  PROC_CHECK(m.uvs.empty() || m.uvs.size() == v);
  PROC_CHECK(m.colors.empty() || m.colors.size() == v);
  PROC_CHECK(m.materialIds.empty() || m.materialIds.size() == m.triangleCount());
  for (std::uint32_t i : m.indices) PROC_CHECK(i < v);
  for (std::uint32_t id : m.materialIds) PROC_CHECK(id < m.materials.size());
}

}  // namespace proc::mesh
