// The Embree side of render::Scene (internal to the render module): the
// geometry each add*() keeps until commit(), the re-centred float copies
// handed to Embree as shared buffers, and the device and scene handles.
#pragma once
#include <cstdint>
#include <vector>

#include <embree3/rtcore.h>

#include "proc/render/renderer.hpp"

namespace proc::render {
namespace detail {

enum class Kind { kMesh, kGrid, kCurves, kSpheres };

struct SubGrid {
  std::uint32_t x0, y0, w, h;
};

struct Geom {
  Kind kind = Kind::kMesh;
  dmat4 transform{1.0};
  Bounds bounds;
  // Sources, consumed by commit().
  mesh::TriMesh mesh;
  Grid<float> grid;
  double heightScale = 1.0;
  mesh::CurveSet curves;
  std::vector<glm::dvec4> spheres;
  std::vector<Material> materials;
  // Built, re-centred float data.
  std::vector<vec3> pos;           // mesh and grid vertices (+ padding)
  std::vector<vec3> nrm;           // vertex normals; (0,0,0) = invalid
  std::vector<vec3> col;           // linear vertex colours (mesh), empty if none
  std::vector<vec2> uv;            // mesh UVs, empty if none
  dmat4 toObject{1.0};             // re-centred world → object space
  std::vector<std::uint32_t> idx;  // mesh indices (+ padding)
  std::vector<std::uint32_t> mat;  // per primitive material, empty: 0
  std::vector<vec4> pts;           // curve points / sphere centres with radius (+ padding)
  std::vector<std::uint32_t> seg;  // curve segment starts
  std::vector<SubGrid> subgrids;
  std::uint32_t gridWidth = 0, gridHeight = 0;
  std::int64_t primitives = 0;
};

}  // namespace detail

struct Scene::Impl {
  RTCDevice device = nullptr;
  RTCScene scene = nullptr;
  std::vector<detail::Geom> geoms;
  Bounds bounds;
  dvec3 centre{0.0};
  bool committed = false;
  std::int64_t invalidNormals = 0;

  Impl();
  ~Impl();
  int add(detail::Geom&& g);
  void build(detail::Geom& g, BuildQuality quality);
};

}  // namespace proc::render
