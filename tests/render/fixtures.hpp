// Shared pieces of the renderer tests: a square in XZ and an orthographic
// camera looking at a point.
#pragma once
#include <glm/geometric.hpp>

#include "proc/mesh/tri_mesh.hpp"
#include "proc/render/renderer.hpp"

namespace proc::render::test {

/// A 2·half square in the XZ plane (normal +Y, UVs 0…1), relative to origin.
inline mesh::TriMesh quad(double half, dvec3 origin = dvec3(0)) {
  mesh::TriMesh m;
  m.origin = origin;
  const float h = float(half);
  m.positions = {{-h, 0, -h}, {h, 0, -h}, {h, 0, h}, {-h, 0, h}};
  m.normals.assign(4, vec3(0, 1, 0));
  m.uvs = {{0, 1}, {1, 1}, {1, 0}, {0, 0}};
  m.indices = {0, 2, 1, 0, 3, 2};
  return m;
}

/// An orthographic camera `distance` from `at` along `dir`, `height` tall.
inline Camera orthoCamera(dvec3 dir, double height, dvec3 up = dvec3(0, 1, 0), dvec3 at = dvec3(0),
                          double distance = 10.0) {
  Camera c;
  c.orthographic = true;
  c.position = at + distance * glm::normalize(dir);
  c.lookAt = at;
  c.up = up;
  c.height = height;
  return c;
}

}  // namespace proc::render::test
