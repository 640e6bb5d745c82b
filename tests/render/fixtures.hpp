// Shared pieces of the renderer tests: a square in XZ, a UV sphere,
// orthographic cameras looking at a point, render settings without ambient
// or with ambient only, and pixel access.
#pragma once
#include <cmath>
#include <cstddef>
#include <cstdint>

#include <gtest/gtest.h>

#include <glm/geometric.hpp>

#include "proc/mesh/tri_mesh.hpp"
#include "proc/render/renderer.hpp"

namespace proc::render::test {

constexpr double kPi = 3.14159265358979323846;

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

/// orthoCamera 20 units away.
inline Camera ortho(dvec3 dir, double height, dvec3 up = dvec3(0, 1, 0), dvec3 at = dvec3(0)) {
  return orthoCamera(dir, height, up, at, 20.0);
}

/// w × h, no global ambient, black background.
inline Settings settings(int w, int h) {
  Settings s;
  s.width = w, s.height = h;
  s.globalAmbient = vec3(0.0f);
  s.background = vec3(0.0f);
  return s;
}

/// w × h, global ambient 1, black background.
inline Settings flat(int w, int h) {
  Settings s;
  s.width = w, s.height = h;
  s.globalAmbient = vec3(1.0f);
  s.background = vec3(0.0f);
  return s;
}

// World position of pixel (i, j)'s centre on the view plane of an orthographic
// camera looking down −w with the given u, v axes.
inline dvec2 viewPlane(int i, int j, int W, int H, double height) {
  const double halfH = height / 2, halfW = halfH * double(W) / double(H);
  return {(2.0 * (i + 0.5) / W - 1.0) * halfW, (1.0 - 2.0 * (j + 0.5) / H) * halfH};
}

inline vec3 pixel(const Frame& f, int i, int j) {
  const std::size_t k = 3 * (std::size_t(j) * std::size_t(f.width) + std::size_t(i));
  return {f.color[k], f.color[k + 1], f.color[k + 2]};
}

inline mesh::TriMesh uvSphere(int slices, int stacks, double r) {
  mesh::TriMesh m;
  for (int s = 0; s <= stacks; ++s) {
    const double th = kPi * s / stacks;
    for (int k = 0; k <= slices; ++k) {
      const double ph = 2 * kPi * k / slices;
      const dvec3 n(std::sin(th) * std::cos(ph), std::cos(th), std::sin(th) * std::sin(ph));
      m.positions.push_back(vec3(n * r));
      m.normals.push_back(vec3(n));
    }
  }
  for (int s = 0; s < stacks; ++s)
    for (int k = 0; k < slices; ++k) {
      const std::uint32_t a = std::uint32_t(s * (slices + 1) + k), b = a + 1,
                          c = a + std::uint32_t(slices + 1), d = c + 1;
      if (s > 0) m.indices.insert(m.indices.end(), {a, b, c});
      if (s < stacks - 1) m.indices.insert(m.indices.end(), {b, d, c});
    }
  return m;
}

inline void expectFinite(const Frame& f) {
  std::int64_t bad = 0;
  for (float v : f.color) bad += std::isfinite(v) ? 0 : 1;
  EXPECT_EQ(bad, 0);
}

}  // namespace proc::render::test
