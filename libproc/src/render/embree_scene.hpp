// The Embree side of render::Scene (internal to the render module): the
// geometry each add*() keeps until commit(), the float copies handed to
// Embree as shared buffers, each in its frame's own coordinates, and the
// device and scene handles.
//
// Frames: objects are grouped into frames, each with its own centre, so that
// float coordinates around that centre resolve every object in it to 2^-13 of
// its size; each frame is an Embree scene, instanced (by a translation) in the
// top-level scene (a scene of one frame is the top level itself, uninstanced).
// render() places the instances relative to its camera,
// computed in double, so rays start at the origin and an object 1e8 away
// does not cost a small one near the camera its precision (one frame for the
// whole scene, re-centred on its middle, made a 10-unit plane vanish beside a
// sphere 1e8 away).
#pragma once
#include <cstdint>
#include <mutex>
#include <string>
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
  std::string name;        // for warnings; empty: "object N"
  int frame = 0;           // index into Scene::Impl::frames
  bool prototype = false;  // rendered only where instances place it (its own frame)
  bool culled = false;     // entirely beyond the camera's far plane: never built
  // Built float data, relative to the frame's centre.
  std::vector<vec3> pos;           // mesh and grid vertices (+ padding)
  std::vector<vec3> nrm;           // vertex normals; (0,0,0) = invalid
  std::vector<vec3> col;           // linear vertex colours (mesh), empty if none
  std::vector<vec2> uv;            // mesh UVs, empty if none
  dmat4 toObject{1.0};             // frame coordinates → object space
  std::vector<std::uint32_t> idx;  // mesh indices (+ padding)
  std::vector<std::uint32_t> mat;  // per primitive material, empty: 0
  std::vector<vec4> pts;           // curve points / sphere centres with radius (+ padding)
  std::vector<std::uint32_t> seg;  // curve segment starts
  std::vector<SubGrid> subgrids;
  std::uint32_t gridWidth = 0, gridHeight = 0;
  std::int64_t primitives = 0;
};

// A prototype placed again: world = transform × (the prototype's frame
// coordinates + its frame's centre).
struct Instance {
  std::uint32_t geom = 0;  // the prototype, an index into geoms
  dmat4 transform{1.0};
  vec3 tint{1.0f};
};

// A group of objects sharing float coordinates around `centre`.
struct CoordFrame {
  dvec3 centre{0.0};
  double size = 0;                   // the smallest object's half-extent in it
  RTCScene scene = nullptr;          // the frame's objects, Embree IDs 0, 1, …
  std::vector<std::uint32_t> geoms;  // Embree ID in this frame → index into geoms
};

}  // namespace detail

struct Scene::Impl {
  RTCDevice device = nullptr;
  RTCScene scene = nullptr;  // top level: one instance per frame
  std::vector<detail::Geom> geoms;
  std::vector<detail::CoordFrame> frames;  // the world's frames, then one per prototype
  std::size_t worldFrames = 0;             // top-level IDs 0 … worldFrames − 1; instances follow
  std::vector<detail::Instance> instances;
  bool committed = false;
  std::int64_t culledGeoms = 0, culledInstances = 0;
  std::int64_t invalidNormals = 0;
  std::vector<std::string> warnings;
  // Where the instances are placed: rays are traced relative to this point.
  // render() and followPath() move it to their own origin under the lock.
  dvec3 origin{0.0};
  bool instanced = false;  // false: one frame, its scene is the top level
  std::mutex originLock;

  Impl();
  ~Impl();
  int add(detail::Geom&& g);
  void build(detail::Geom& g, BuildQuality quality);
  void assignFrames();
  Bounds worldBounds() const;
  /// Places the instances relative to `o` (in double) and commits the top
  /// level; the caller holds originLock.
  void rebase(const dvec3& o);
  /// The index into geoms of an Embree hit (instance ID, geometry ID).
  std::uint32_t geomOf(unsigned instID, unsigned geomID) const {
    if (!instanced) return frames[0].geoms[geomID];
    if (instID < worldFrames) return frames[instID].geoms[geomID];
    return instances[instID - worldFrames].geom;
  }
  /// The instance of a hit, or nullptr for an object where it was added.
  const detail::Instance* instanceOf(unsigned instID) const {
    return instanced && instID >= worldFrames && instID != RTC_INVALID_GEOMETRY_ID
               ? &instances[instID - worldFrames]
               : nullptr;
  }
};

}  // namespace proc::render
