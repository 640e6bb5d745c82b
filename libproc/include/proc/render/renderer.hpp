// The preview renderer: an Embree 3 ray caster with OpenGL's fixed-function
// lighting model (global ambient; per-light ambient, diffuse and specular;
// directional, point and spot lights with attenuation; Phong or Blinn
// highlights), flat / Gouraud / Phong shading, and one shadow ray per
// shadow-casting light per shaded point.
//
// Geometry is handed over as arrays (TriMesh, a height Grid, CurveSet,
// spheres) with a double-precision world transform. commit() re-centres the
// whole scene on its bounding-box centre in double before anything becomes
// float, so a terrain tile at 1e6 m keeps the precision it has near the
// origin. render() casts rays tile by tile in parallel on the caller's TBB
// arena; the image depends only on the scene and the settings, never on the
// thread count.
#pragma once
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <glm/mat4x4.hpp>

#include "proc/core/grid.hpp"
#include "proc/core/progress.hpp"
#include "proc/core/stats.hpp"
#include "proc/core/types.hpp"
#include "proc/mesh/curve_set.hpp"
#include "proc/mesh/tri_mesh.hpp"
#include "proc/render/texture.hpp"

namespace proc::render {

using glm::dmat4;

enum class Shading { kFlat, kGouraud, kPhong };
enum class Highlight { kPhong, kBlinn };
enum class LightType { kDirectional, kPoint, kSpot, kSphere, kRect };
/// How a material's textures find their coordinates: the mesh's UVs, or a
/// projection of the object-space position.
enum class Mapping { kUv, kPlanar, kSpherical, kCylindrical };
enum class BuildQuality { kLow, kMedium, kHigh };
/// glTexEnv's modes (OpenGL 1.1 §3.8.9), applied to the lit fragment colour
/// Cf and alpha Af with a layer's Ct, At (Cc: the layer's colour):
///   replace   C = Ct,               A = At (Af for a texture without alpha)
///   modulate  C = Cf·Ct,            A = Af·At
///   decal     C = Cf(1 − At) + Ct·At, A = Af
///   blend     C = Cf(1 − Ct) + Cc·Ct, A = Af·At
///   add       C = Cf + Ct,          A = Af·At
enum class Combine { kReplace, kModulate, kDecal, kBlend, kAdd };
/// glBlendFunc's factors. The source is the surface's colour and alpha
/// after its layers; the destination is what the ray sees behind it
/// (alpha 1: the picture is opaque).
enum class BlendFactor {
  kZero,
  kOne,
  kSrcColor,
  kOneMinusSrcColor,
  kDstColor,
  kOneMinusDstColor,
  kSrcAlpha,
  kOneMinusSrcAlpha,
  kDstAlpha,
  kOneMinusDstAlpha
};

std::optional<Shading> parseShading(std::string_view name);
std::string_view shadingName(Shading s);
std::optional<Highlight> parseHighlight(std::string_view name);
std::string_view highlightName(Highlight h);
std::optional<LightType> parseLightType(std::string_view name);
std::string_view lightTypeName(LightType t);
std::optional<Mapping> parseMapping(std::string_view name);
std::string_view mappingName(Mapping m);
std::optional<BuildQuality> parseBuildQuality(std::string_view name);
std::string_view buildQualityName(BuildQuality q);
std::optional<Combine> parseCombine(std::string_view name);
std::string_view combineName(Combine c);
std::optional<BlendFactor> parseBlendFactor(std::string_view name);
std::string_view blendFactorName(BlendFactor f);
/// The colour of `c` combined by `mode` over fragment `f` (RGB, alpha).
vec4 combine(Combine mode, const vec4& f, const vec4& t, bool textureHasAlpha, const vec3& layerColor);
/// src·S + dst·D with glBlendFunc's factors (alpha: the source's; the
/// destination's is 1).
vec3 blend(BlendFactor s, BlendFactor d, const vec4& src, const vec3& dst);

/// One texture unit of multi-texturing: its texture and how it combines
/// with the fragment (glTexEnv).
struct TextureLayer {
  std::shared_ptr<const Texture> texture;
  Combine mode = Combine::kModulate;
  vec3 color{0.0f};        ///< GL_TEXTURE_ENV_COLOR, for kBlend
  vec2 scale{1.0f, 1.0f};  ///< repeats, times the material's uvScale
};

/// OpenGL's material (glMaterial): colours are linear RGB.
struct Material {
  vec3 ambient{0.2f, 0.2f, 0.2f};
  vec3 diffuse{0.8f, 0.8f, 0.8f};
  vec3 specular{0.0f, 0.0f, 0.0f};
  vec3 emission{0.0f, 0.0f, 0.0f};
  float shininess = 0.0f;  ///< 0 … 10000 (OpenGL caps it at 128; we do not)
  /// Back faces are lit with the normal flipped towards the viewer
  /// (GL_LIGHT_MODEL_TWO_SIDE). Off: a back face keeps its normal and sees
  /// only ambient light, as in OpenGL's default.
  bool twoSided = true;
  /// Per-material shading mode; unset: the render's Settings::shading.
  std::optional<Shading> shading;
  /// Multiply ambient and diffuse by the mesh's per-vertex colours, if any.
  bool vertexColors = true;
  // --- Whitted ray tracing ---
  vec3 reflective{0.0f, 0.0f, 0.0f};    ///< kr: mirror reflection
  vec3 transmissive{0.0f, 0.0f, 0.0f};  ///< kt: refraction; the surface's opacity is 1 − kt (over operator)
  float ior = 1.5f;                     ///< index of refraction inside, 1 … 10 (outside is 1)
  // --- textures ---
  std::shared_ptr<const Texture> texture;  ///< multiplies ambient and diffuse
  Filter filter = Filter::kTrilinear;
  std::shared_ptr<const Texture> bump;  ///< height texture (first channel), Blinn 1978
  float bumpScale = 1.0f;               ///< height units per texture unit (world units)
  Mapping mapping = Mapping::kUv;
  vec2 uvScale{1.0f, 1.0f};  ///< repeats per unit of uv (or per world unit of a projection)
  /// Texture units applied in order to the lit colour (OpenGL's fixed
  /// pipeline: texturing after lighting), each by its Combine mode, after
  /// `texture` (which multiplies ambient and diffuse before lighting).
  std::vector<TextureLayer> layers;
  /// The fragment's alpha Af (OpenGL: the diffuse colour's alpha); used only
  /// by the layers' alpha and by blending.
  float alpha = 1.0f;
  /// glBlendFunc(blendSrc, blendDst) with what is behind the surface (the
  /// ray continued straight through). Not with `transmissive`.
  bool blend = false;
  BlendFactor blendSrc = BlendFactor::kSrcAlpha;
  BlendFactor blendDst = BlendFactor::kOneMinusSrcAlpha;
};

/// Premultiplied RGBA and Porter–Duff's over: a over b = a + (1 − αa)·b.
struct Rgba {
  vec3 c{0.0f};
  float a = 0.0f;
};
inline Rgba over(const Rgba& a, const Rgba& b) {
  return {a.c + (1.0f - a.a) * b.c, a.a + (1.0f - a.a) * b.a};
}

/// What rays that leave the scene see: the background colour, a procedural
/// sky (horizon-to-zenith gradient, a ground colour, a sun disk) or an
/// equirectangular image (u = 0.5 + atan2(x, −z)/2π, v = 1 − acos(y)/π: the
/// image centre looks down −Z, its top is +Y).
struct Environment {
  enum class Type { kBackground, kSky, kImage } type = Type::kBackground;
  vec3 zenith{0.18f, 0.32f, 0.62f}, horizon{0.62f, 0.72f, 0.85f}, ground{0.25f, 0.22f, 0.2f};
  dvec3 sunDirection{0.4, 0.8, 0.45};  ///< towards the sun
  vec3 sunColor{20.0f, 18.0f, 15.0f};
  float sunAngle = 0.53f;  ///< diameter in degrees
  std::shared_ptr<const Texture> image;
  float intensity = 1.0f;
  double rotate = 0.0;  ///< degrees about +Y
};

/// OpenGL's light (glLight). Positions and directions are world coordinates.
struct Light {
  LightType type = LightType::kDirectional;
  /// kDirectional: the direction the light travels (OpenGL's position with
  /// w = 0 is its negation). kSpot: the spot axis.
  dvec3 direction{0.0, -1.0, 0.0};
  dvec3 position{0.0, 0.0, 0.0};  ///< kPoint, kSpot
  vec3 ambient{0.0f, 0.0f, 0.0f};
  vec3 diffuse{1.0f, 1.0f, 1.0f};
  vec3 specular{1.0f, 1.0f, 1.0f};
  /// Attenuation 1 / (constant + linear·d + quadratic·d²) (point and spot).
  double constant = 1.0, linear = 0.0, quadratic = 0.0;
  double cutoff = 180.0;  ///< spot half-angle in degrees, 0 … 90, or 180 (= point light)
  double exponent = 0.0;  ///< spot exponent, 0 … 128
  bool shadows = true;    ///< casts shadows
  // --- area lights: soft shadows from N stratified samples ---
  double radius = 0.5;                               ///< kSphere
  dvec3 edgeU{1.0, 0.0, 0.0}, edgeV{0.0, 0.0, 1.0};  ///< kRect: centre ± edges/2 (emits on both sides)
  int samples = 16;                                  ///< a square, 1 … 1024
};

struct Camera {
  bool orthographic = false;
  dvec3 position{0.0, 0.0, 5.0};
  dvec3 lookAt{0.0, 0.0, 0.0};
  dvec3 up{0.0, 1.0, 0.0};
  double fov = 40.0;    ///< vertical field of view in degrees (perspective)
  double height = 2.0;  ///< height of the view in world units (orthographic)
  /// Thin lens: the lens diameter (world units; 0 = pinhole) and the
  /// distance along the view direction that is in focus (0: look_at's).
  double aperture = 0.0;
  double focusDistance = 0.0;
  /// OpenGL's far plane: primary rays stop this far along the view
  /// direction (0: none). Scene::cullBeyond drops what lies wholly past it.
  double far = 0.0;
};

struct Settings {
  int width = 640;
  int height = 480;
  int spp = 1;                        ///< samples per pixel: a square n², stratified n × n
  Shading shading = Shading::kPhong;  ///< for materials that set none
  bool forceShading = false;          ///< use `shading` even where a material sets one
  Highlight highlight = Highlight::kPhong;
  bool shadows = true;
  vec3 globalAmbient{0.2f, 0.2f, 0.2f};  ///< GL_LIGHT_MODEL_AMBIENT
  vec3 background{0.0f, 0.0f, 0.0f};
  bool aovDepth = false, aovNormal = false, aovId = false;
  /// 4×4 ray packets for primary rays (false: one ray at a time; same image).
  bool packets = true;
  /// Fix the shadow terminator of smooth normals on coarse meshes
  /// (Hanika 2021: shadow rays start from the interpolated tangent planes).
  bool terminatorFix = true;
  // --- ray tracing ---
  int maxDepth = 8;         ///< reflection/refraction bounces, 0 … 64
  float minWeight = 1e-3f;  ///< stop a path whose weight falls below this
  bool textures = true;     ///< false: every texture and bump map off
  Environment environment;
};

/// Throws Error(kInput) naming the first bad value. An image environment's
/// image may still be missing (it is loaded after the settings are parsed);
/// Scene::render refuses it if it still is.
void validate(const Settings& settings);
void validate(const Light& light);
void validate(const Material& material);
void validate(const Camera& camera);

/// A rendered image and the AOVs asked for; all linear float, row-major,
/// row 0 at the top.
struct Frame {
  int width = 0, height = 0;
  std::vector<float> color;   ///< RGB
  std::vector<float> depth;   ///< distance along the ray; +inf where nothing is hit
  std::vector<float> normal;  ///< XYZ shading normal (world), 0 where nothing is hit
  std::vector<float> id;      ///< object id, −1 where nothing is hit
};

/// Axis-aligned world bounds.
struct Bounds {
  dvec3 lo{0.0}, hi{0.0};
  bool empty = true;
};

class Scene {
 public:
  Scene();
  ~Scene();
  Scene(const Scene&) = delete;
  Scene& operator=(const Scene&) = delete;

  /// A triangle mesh; `materials` indexed by mesh.materialIds (a mesh without
  /// them uses materials[0]; empty: one default material). Missing normals
  /// are computed; NaN or zero ones fall back to the face normal (counted).
  /// Returns the object id.
  int addMesh(mesh::TriMesh mesh, const dmat4& transform, std::vector<Material> materials = {});
  /// A height field as an Embree GRID: sample (x, y) at local
  /// (x·s, h·heightScale, y·s) + the grid's origin (X, Z), s its cell spacing.
  int addHeightfield(Grid<float> heights, double heightScale, const dmat4& transform, Material material);
  /// Round linear curves; materials by curves.materialIds as for meshes.
  int addCurves(mesh::CurveSet curves, const dmat4& transform, std::vector<Material> materials = {});
  /// Spheres (centre xyz, radius w), exact (Embree sphere points).
  int addSpheres(std::vector<glm::dvec4> spheres, const dmat4& transform, Material material);

  int objectCount() const;
  /// Makes object `id` a prototype: not rendered where it was added, only
  /// where addInstance places it. Before commit().
  void setPrototype(int id);
  /// Places prototype `id` once more: world = transform × the object as it
  /// was added (its own transform first), its materials' ambient and diffuse
  /// multiplied by `tint`. Every instance shares the prototype's geometry and
  /// BVH (Embree instances in the top level: a two-level BVH), so 10^5
  /// instances of a plant cost one plant plus a transform each. Returns the
  /// instance's number k; its AOV id is objectCount() + k.
  std::int64_t addInstance(int prototype, const dmat4& transform, vec3 tint = vec3(1.0f));
  std::int64_t instanceCount() const;
  /// OpenGL's far plane before commit(): objects and instances entirely
  /// deeper than `far` along the camera's view are dropped (not built, not
  /// in reflections or shadows either: clipped, as OpenGL clips them), and
  /// prototypes left without instances with them. Stats "culled.objects",
  /// "culled.instances". render() stops primary rays at the far plane.
  void cullBeyond(const Camera& camera, double far);
  /// Instance k's transform as given to addInstance.
  dmat4 instanceTransform(std::int64_t k) const;
  /// A name for object `id` in warnings (default "object ID").
  void setObjectName(int id, std::string name);
  /// What commit() found it could not represent exactly (objects too many
  /// and too scattered for single-precision frames), one line each.
  const std::vector<std::string>& warnings() const;
  /// Adds a line to warnings() (the scene builder's own findings).
  void addWarning(std::string line);
  /// How many coordinate frames commit() made for the objects rendered where
  /// they were added (objects far apart relative to their size get their
  /// own; see embree_scene.hpp). Prototypes have their own besides.
  int frameCount() const;
  /// World bounds of everything added.
  Bounds bounds() const;
  /// Builds the BVH. Stats: time "bvh", counts "triangles", "grid_quads",
  /// "curve_segments", "spheres" (prototypes once), "invalid_normals",
  /// "frames", "instances", "instanced_primitives" (what the instances show).
  void commit(BuildQuality quality = BuildQuality::kMedium, Stats* stats = nullptr,
              ProgressSink* progress = nullptr);

  /// One specular path for tests: from org along dir, refracting through
  /// transmissive surfaces (reflecting at total internal reflection) and
  /// reflecting off mirrors, up to maxDepth hits. Returns each hit point
  /// (world) and the direction leaving it.
  struct PathVertex {
    dvec3 point, direction;
    bool totalInternalReflection = false;
  };
  std::vector<PathVertex> followPath(const dvec3& org, const dvec3& dir, int maxDepth) const;

  /// Renders. Stats: time "render", counts "rays.primary", "rays.shadow",
  /// "rays.reflection", "rays.refraction", "depth_limited",
  /// "pixels", "nan_samples" (replaced by 0), metric "mrays_per_s" and, for
  /// spp > 1, "aa_standard_error" (RMS over pixels of the standard error of
  /// each pixel's mean luminance: the convergence of the estimate).
  Frame render(const Camera& camera, const std::vector<Light>& lights, const Settings& settings,
               Stats* stats = nullptr, ProgressSink* progress = nullptr) const;

  struct Impl;

 private:
  std::unique_ptr<Impl> impl_;
};

/// A camera that frames a bounding box: looks at its centre from a
/// three-quarter view (azimuth 35° from +Z towards +X, elevation 25°) from
/// the nearest distance at which all eight corners fit the frame (+5%).
Camera frameBounds(const Bounds& bounds, double aspect, double fov = 35.0);
/// The sun for frameBounds: from behind the viewer's left shoulder, high.
Light defaultSun();

/// World transform from translation, rotation (XYZ Euler degrees, applied X
/// first) and per-axis scale.
dmat4 makeTransform(const dvec3& translate, const dvec3& rotateDegrees, const dvec3& scale);

}  // namespace proc::render
