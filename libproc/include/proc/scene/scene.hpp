// Scene files (TOML): the recipe of a picture — camera, lights, materials,
// render settings and objects that are either files (meshes, height maps) or
// generator calls (terrain, an L-system grammar, spheres, planes) with a
// transform. parseScene validates everything it can without touching the
// file system (every error is "file:line:col: message"); buildScene calls
// the generators for the objects that are rendered, and only those, and
// hands their output to a render::Scene. saveScene writes the scene back
// with every default explicit. docs/FORMATS.md describes the format.
#pragma once
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "proc/core/progress.hpp"
#include "proc/core/stats.hpp"
#include "proc/core/types.hpp"
#include "proc/render/renderer.hpp"

namespace proc::scene {

/// A texture as the scene names it: a procedural preset ("marble", "wood",
/// "clouds", "granite", "checker") or an image file.
struct TextureDesc {
  std::string spec;   ///< as written; "" = none
  std::string path;   ///< image file resolved against the scene's folder ("" for presets)
  std::string where;  ///< "file:line:col" of the key
  bool empty() const { return spec.empty(); }
};

/// One texture unit of a material (`layers = [{ texture = …, mode = … }]`).
struct LayerDesc {
  TextureDesc texture;
  render::Combine mode = render::Combine::kModulate;
  vec3 color{0.0f};
  vec2 scale{1.0f, 1.0f};
};

struct MaterialDesc {
  std::string name;
  render::Material material;  ///< textures are bound by buildScene
  TextureDesc texture, bump;
  std::vector<LayerDesc> layers;
  std::uint64_t textureSeed = 0;
};

enum class ObjectType {
  kMesh,
  kHeightmap,
  kTerrain,
  kLsystem,
  kSphere,
  kPlane,
  kFractal,
  kInstance,
  kScatter
};
std::string_view objectTypeName(ObjectType t);

struct ObjectDesc {
  std::string name;
  ObjectType type = ObjectType::kSphere;
  std::string where;  ///< "file:line:col" of the object's table, for messages
  std::string file;   ///< mesh, heightmap, lsystem: as written in the scene
  std::string path;   ///< `file` resolved against the scene's folder
  std::string fileWhere;
  std::string material;  ///< a [material.NAME], or "" (the object's own or the default)
  dvec3 translate{0.0}, rotate{0.0}, scale{1.0};
  // terrain
  std::int64_t size = 257;
  std::string method = "diamond-square";
  double hurst = 0.8;
  double amplitude = 100.0;
  double cell = 1.0;
  std::uint64_t seed = 0;
  bool seedSet = false;  ///< lsystem: seed given (else the grammar's)
  std::string as;        ///< terrain/heightmap "grid" | "mesh"; lsystem "mesh" | "curves"
  // heightmap
  double heightScale = 1.0;
  // lsystem
  std::optional<int> iterations;
  int sides = 8;
  // sphere
  dvec3 center{0.0};
  double radius = 1.0;
  // plane
  dvec2 extent{10.0, 10.0};
  // fractal: "menger" | "sierpinski-tetrahedron" | "snowflake" (extruded by
  // `height`) | "ifs" (`file`: the chaos game's points as spheres)
  std::string kind;
  int level = 3;
  double height = 0.1;
  std::int64_t points = 20000;
  double pointRadius = 0.004;
  // plane, sphere: displaced by a noise preset ("" = flat)
  std::string displace;
  double displaceScale = 0.1;      ///< world units of height per unit of the pattern
  double displaceFrequency = 1.0;  ///< pattern repeats per object-space unit
  std::int64_t resolution = 257;   ///< samples per side of the displaced surface
  // instance, scatter: the objects placed (a scatter picks one per placement)
  std::vector<std::string> sources;
  vec3 tint{1.0f};  ///< instance: multiplies the source's ambient and diffuse
  // scatter
  std::string on;  ///< the surface object
  std::string onWhere;
  std::int64_t count = 0;
  double density = 0.0;
  double minDistance = 0.0;
  double slopeMax = 90.0;
  dvec2 heightRange{-1e300, 1e300};
  dvec2 scaleRange{1.0, 1.0};
  std::string align = "up";
  int variants = 1;  ///< distinct seeds per L-system source
  TextureDesc densityMap;
  double densityScale = 1.0;  ///< procedural density maps: frequency per world unit
};

struct SceneDesc {
  std::string path;  ///< the scene file ("" for text)
  std::string dir;   ///< its folder, for relative paths
  render::Settings settings;
  render::BuildQuality quality = render::BuildQuality::kMedium;
  render::Camera camera;
  bool cameraAuto = true;  ///< frame the objects' bounds (position/look_at ignored)
  std::vector<render::Light> lights;
  bool defaultLight = true;      ///< no [[light]] given: the default sun
  TextureDesc environmentImage;  ///< [environment] type = "image"
  std::vector<MaterialDesc> materials;
  std::vector<ObjectDesc> objects;    ///< every [object.NAME], in name order
  std::vector<std::string> rendered;  ///< names to render (`objects = [...]`; default: all but sources)
  std::vector<std::string> included;  ///< every file `include` read, in order
};

/// Parses and validates. `path` names the text in messages and anchors
/// relative file names. Throws Error(kInput) "path:line:col: message".
/// Files named by a top-level `include` are read (relative to the file
/// that names them) and merged first, in order; the including file's own
/// definitions override theirs (see docs/FORMATS.md).
SceneDesc parseScene(std::string_view text, const std::string& path);
/// The objects a render builds: the rendered ones, then the sources and
/// surfaces of instances and scatters among them (each once).
std::vector<std::string> usedObjects(const SceneDesc& scene);
/// Reads the file and parses it; also checks that every referenced file exists.
SceneDesc loadScene(const std::string& path);

/// The one-object scene `proc preview FILE` renders: a mesh, a height map
/// (cell size from its metadata) or a grammar, framed automatically.
SceneDesc sceneForFile(const std::string& path);

/// The scene as TOML with every value explicit (a resolved automatic camera
/// is written as an explicit one when `bounds` is given).
std::string saveScene(const SceneDesc& scene, const render::Bounds* bounds = nullptr);

/// Overrides from the command line, applied before building.
struct Overrides {
  std::optional<int> spp;
  std::optional<std::pair<int, int>> size;
  std::optional<render::Shading> shading;  ///< forces the mode on every material
  bool noShadows = false;
  bool noTextures = false;
  bool fast = false;  ///< LOW build quality
};
void applyOverrides(SceneDesc& scene, const Overrides& o);

/// Generates the rendered objects into `out` (sources of instances and
/// scatters once each, as prototypes). Stats: time "generate" (with the
/// generators' own stages), counts per object type "objects.TYPE",
/// "instances", the scatter's, and what was defined but not needed:
/// "skipped.objects", "skipped.materials".
void buildScene(const SceneDesc& scene, render::Scene& out, Stats* stats = nullptr,
                ProgressSink* progress = nullptr);

/// The camera the scene asks for: its explicit one, or frameBounds of `bounds`.
render::Camera resolveCamera(const SceneDesc& scene, const render::Bounds& bounds);
/// The lights (the default sun when the scene has none).
std::vector<render::Light> resolveLights(const SceneDesc& scene);
/// The render settings with the environment image loaded (if any).
render::Settings resolveSettings(const SceneDesc& scene);

/// A mesh's own materials (OBJ/GLB colours, a plant's palette) as the
/// renderer's, one per mesh::Material.
std::vector<render::Material> meshMaterials(const mesh::TriMesh& mesh);

}  // namespace proc::scene
