// From a scene description to a render scene: camera, lights and settings
// resolved, and for each rendered object its generator run (terrain,
// L-system) or its file read (mesh, height map), bound with its material
// and textures — only what the rendered objects use.
#include "proc/scene/scene.hpp"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <memory>
#include <string_view>
#include <unordered_map>
#include <unordered_set>

#include <glm/geometric.hpp>

#include "proc/core/color.hpp"
#include "proc/core/error.hpp"
#include "proc/core/format.hpp"
#include "proc/core/memory.hpp"
#include "proc/core/rng.hpp"
#include "proc/fractal/geometric.hpp"
#include "proc/fractal/ifs.hpp"
#include "proc/io/height_map.hpp"
#include "proc/io/mesh_io.hpp"
#include "proc/lsystem/derivation.hpp"
#include "proc/lsystem/grammar.hpp"
#include "proc/lsystem/plant.hpp"
#include "proc/mesh/heightfield_mesh.hpp"
#include "proc/mesh/polygon.hpp"
#include "proc/noise/texture.hpp"
#include "proc/scene/scatter.hpp"
#include "proc/terrain/diamond_square.hpp"
#include "texture_cache.hpp"

namespace proc::scene {

using detail::TextureCache;

render::Camera resolveCamera(const SceneDesc& s, const render::Bounds& bounds) {
  if (!s.cameraAuto) return s.camera;
  render::Camera c =
      render::frameBounds(bounds, double(s.settings.width) / double(s.settings.height), s.camera.fov);
  c.up = s.camera.up;
  c.orthographic = s.camera.orthographic;
  c.aperture = s.camera.aperture;
  c.focusDistance = s.camera.focusDistance;
  c.far = s.camera.far;
  if (c.orthographic) c.height = bounds.empty ? 2.0 : glm::length(bounds.hi - bounds.lo) * 1.05;
  return c;
}

std::vector<render::Light> resolveLights(const SceneDesc& s) {
  if (s.defaultLight) return {render::defaultSun()};
  return s.lights;
}

namespace {

render::Material fromMesh(const mesh::Material& m) {
  render::Material r;
  r.diffuse = m.diffuse;
  r.ambient = m.diffuse;
  r.specular = m.specular;
  r.shininess = std::clamp(m.shininess, 0.0f, 10000.0f);
  return r;
}

mesh::TriMesh planeMesh(dvec2 size) {
  mesh::TriMesh m;
  const float hx = float(size.x / 2), hz = float(size.y / 2);
  m.positions = {{-hx, 0, -hz}, {hx, 0, -hz}, {hx, 0, hz}, {-hx, 0, hz}};
  m.normals.assign(4, vec3(0, 1, 0));
  m.uvs = {{0, 1}, {1, 1}, {1, 0}, {0, 0}};
  m.indices = {0, 2, 1, 0, 3, 2};
  return m;
}

// The noise preset a displaced plane or sphere uses, for its seed.
noise::Texture displacement(const ObjectDesc& o) {
  const noise::Preset p = *noise::parsePreset(o.displace);
  return noise::Texture(p, noise::presetFractal(p, o.seed));
}

// A plane displaced along +Y by the pattern at its object-space position:
// a height field of `resolution` samples along X (square cells).
Grid<float> displacedPlane(const ObjectDesc& o) {
  const noise::Texture tex = displacement(o);
  const double cell = o.extent.x / double(o.resolution - 1);
  const double rowsD = std::max(2.0, std::round(o.extent.y / cell) + 1);
  if (!(rowsD <= 1e9))
    throwInput("a displaced plane ", shortest(rowsD), " rows deep (its size is too long for its resolution)");
  const auto rows = std::int64_t(rowsD);
  checkMemory(std::uint64_t(o.resolution) * std::uint64_t(rows) * 4 * 8, "the displaced plane");
  Grid<float> g(o.resolution, rows, cell);
  g.setOrigin({-o.extent.x / 2, -double(rows - 1) * cell / 2});
  tbb::parallel_for(std::int64_t(0), rows, [&](std::int64_t y) {
    for (std::int64_t x = 0; x < o.resolution; ++x) {
      const double px = g.origin().x + double(x) * cell, pz = g.origin().y + double(y) * cell;
      g(x, y) =
          float(o.displaceScale * tex.pattern(px * o.displaceFrequency, 0.0, pz * o.displaceFrequency).value);
    }
  });
  return g;
}

// A UV sphere whose vertices move along the normal by the pattern at the
// unit sphere's point (solid noise: no seam).
mesh::TriMesh displacedSphere(const ObjectDesc& o) {
  const noise::Texture tex = displacement(o);
  const std::int64_t slices = o.resolution, stacks = std::max<std::int64_t>(2, o.resolution / 2);
  checkMemory(std::uint64_t(slices + 1) * std::uint64_t(stacks + 1) * 64, "the displaced sphere");
  mesh::TriMesh m;
  constexpr double kPi = 3.14159265358979323846;
  for (std::int64_t j = 0; j <= stacks; ++j)
    for (std::int64_t i = 0; i <= slices; ++i) {
      const double th = kPi * double(j) / double(stacks), ph = 2 * kPi * double(i) / double(slices);
      const dvec3 n(std::sin(th) * std::cos(ph), std::cos(th), std::sin(th) * std::sin(ph));
      const double f = o.displaceFrequency * o.radius;
      const double r = o.radius + o.displaceScale * tex.pattern(n.x * f, n.y * f, n.z * f).value;
      m.positions.push_back(vec3(o.center + r * n));
      m.uvs.push_back(vec2(float(double(i) / double(slices)), float(1.0 - double(j) / double(stacks))));
    }
  const auto at = [&](std::int64_t i, std::int64_t j) { return std::uint32_t(j * (slices + 1) + i); };
  for (std::int64_t j = 0; j < stacks; ++j)
    for (std::int64_t i = 0; i < slices; ++i) {
      if (j > 0) m.indices.insert(m.indices.end(), {at(i, j), at(i + 1, j), at(i, j + 1)});
      if (j + 1 < stacks) m.indices.insert(m.indices.end(), {at(i + 1, j), at(i + 1, j + 1), at(i, j + 1)});
    }
  mesh::computeVertexNormals(m);
  return m;
}

// The chaos game's points (maps drawn by a hash of seed and step, the first
// 100 dropped) in the XY plane, as spheres.
std::vector<glm::dvec4> ifsSpheres(const ObjectDesc& o) {
  const fractal::Ifs ifs = fractal::loadIfs(o.path);
  if (ifs.maps.empty()) throwInput("the IFS has no maps");
  checkMemory(std::uint64_t(o.points) * (sizeof(glm::dvec4) + 64), "the IFS points");
  std::vector<double> cdf;
  double acc = 0;
  for (const fractal::AffineMap& m : ifs.maps) cdf.push_back(acc += m.p);
  std::vector<glm::dvec4> out;
  out.reserve(std::size_t(o.points));
  dvec2 z = fractal::fixedPoint(ifs.maps[0]);
  for (std::int64_t n = -100; n < o.points; ++n) {
    const double u = rng::uniform(o.seed, n, 0, 0x1F5ull) * acc;
    const std::size_t k = std::min<std::size_t>(
        std::size_t(std::upper_bound(cdf.begin(), cdf.end(), u) - cdf.begin()), cdf.size() - 1);
    z = ifs.maps[k].apply(z);
    if (!std::isfinite(z.x) || !std::isfinite(z.y)) throwInput("the IFS orbit left the finite numbers");
    if (n >= 0) out.push_back(glm::dvec4(z.x, z.y, 0.0, o.pointRadius));
  }
  return out;
}

mesh::TriMesh fractalMesh(const ObjectDesc& o, Stats* stats) {
  if (o.kind == "menger") return fractal::mengerSponge(o.level, stats);
  if (o.kind == "sierpinski-tetrahedron") return fractal::sierpinskiTetrahedron(o.level, stats);
  // The snowflake (unit side) extruded into a prism; its outline repeats
  // its first point.
  std::vector<dvec2> outline = fractal::kochSnowflake(o.level);
  if (outline.size() > 1 && outline.front() == outline.back()) outline.pop_back();
  return mesh::extrudePolygon(outline, o.height);
}

}  // namespace

std::vector<render::Material> meshMaterials(const mesh::TriMesh& m) {
  std::vector<render::Material> out;
  for (const mesh::Material& mm : m.materials) out.push_back(fromMesh(mm));
  return out;
}

render::Settings resolveSettings(const SceneDesc& s) {
  render::Settings st = s.settings;
  if (st.environment.type == render::Environment::Type::kImage) {
    TextureCache cache;
    st.environment.image = cache.get(s.environmentImage, 0, false);
  }
  return st;
}

void buildScene(const SceneDesc& s, render::Scene& out, Stats* stats, ProgressSink* progress) {
  StageTimer timer(stats, "generate");
  TextureCache textures;
  // Textures are made only for the materials of built objects, and only
  // when the render uses textures at all.
  // Names looked up by hash: a scene of 10^5 objects builds in linear time.
  std::unordered_map<std::string_view, const MaterialDesc*> materials;
  for (const MaterialDesc& m : s.materials) materials.emplace(m.name, &m);
  std::unordered_map<std::string_view, const ObjectDesc*> objects;
  for (const ObjectDesc& o : s.objects) objects.emplace(o.name, &o);
  auto materialOf = [&](const ObjectDesc& o) -> std::optional<render::Material> {
    if (o.material.empty()) return std::nullopt;
    const auto it = materials.find(o.material);
    if (it == materials.end()) return std::nullopt;
    const MaterialDesc& m = *it->second;
    render::Material r = m.material;
    if (s.settings.textures) {
      r.texture = textures.get(m.texture, m.textureSeed, false);
      r.bump = textures.get(m.bump, m.textureSeed, true);
      for (const LayerDesc& l : m.layers)
        r.layers.push_back({textures.get(l.texture, m.textureSeed, false, true), l.mode, l.color, l.scale});
    }
    return r;
  };
  // What each built object is for: rendered where it stands, placed by
  // instances (with how many L-system variants), a scatter surface.
  const std::vector<std::string> used = usedObjects(s);
  const std::unordered_set<std::string_view> rendered(s.rendered.begin(), s.rendered.end());
  std::unordered_map<std::string_view, int> variantsOf;  // sources → variants
  std::unordered_set<std::string_view> surfaces;
  for (const std::string& name : s.rendered) {
    const ObjectDesc& o = *objects.at(name);
    for (const std::string& src : o.sources) variantsOf[src] = std::max(variantsOf[src], o.variants);
    if (!o.on.empty()) surfaces.insert(o.on);
  }
  std::unordered_map<std::string, ScatterSurface> surfaceOf;
  std::map<std::pair<std::string, int>, std::vector<int>> prototypes;  // (source, variant) → object ids
  std::vector<std::string> warnings;

  auto wrap = [&](const ObjectDesc& o, auto&& fn) {
    try {
      fn();
    } catch (const Error& e) {
      // An error at a place in the object's own file keeps that place, the
      // one to fix; the object is named after it.
      if (e.location() && e.location()->line > 0)
        throw Error(e.kind(), *e.location(),
                    o.where.find(':') == std::string::npos
                        ? e.message()
                        : cat(e.message(), " (object '", o.name, "' at ", o.where, ")"));
      throw Error(e.kind(), cat(o.where, ": object '", o.name, "': ", e.what()));
    }
  };

  // Generates `o` (an L-system with `seed` if given) into `out`; builds its
  // scatter surface first when `surface` is set. Returns the ids it added.
  auto generate = [&](const ObjectDesc& o, std::optional<std::uint64_t> seed, bool add,
                      ScatterSurface* surface) {
    const int firstId = out.objectCount();
    const render::dmat4 T = render::makeTransform(o.translate, o.rotate, o.scale);
    const std::optional<render::Material> mat = materialOf(o);
    auto addMesh = [&](mesh::TriMesh m) {
      if (surface) *surface = ScatterSurface::fromMesh(m, T);
      if (!add) return;
      std::vector<render::Material> mats;
      if (mat) {
        mats = {*mat};
        m.materialIds.clear();
      } else {
        mats = meshMaterials(m);
      }
      out.addMesh(std::move(m), T, std::move(mats));
    };
    auto addGrid = [&](Grid<float> g, double heightScale) {
      if (surface) *surface = ScatterSurface::fromGrid(g, heightScale, T);
      if (!add) return;
      if (o.as == "mesh") {
        mesh::HeightfieldMeshOptions mo;
        mo.heightScale = heightScale;
        mo.uvs = false;
        addMesh(mesh::heightfieldToMesh(g, mo, stats));
      } else {
        out.addHeightfield(std::move(g), heightScale, T, mat.value_or(render::Material{}));
      }
    };
    switch (o.type) {
      case ObjectType::kMesh: addMesh(io::readMesh(o.path, nullptr, progress)); break;
      case ObjectType::kHeightmap: {
        // Integer height maps written by `proc terrain` carry their world
        // range: io maps the stored 0 … 1 back onto it.
        Grid<float> g = io::readHeightMap(o.path, o.cell, progress).heights;
        addGrid(std::move(g), o.heightScale);
        break;
      }
      case ObjectType::kTerrain: {
        terrain::TerrainParams p;
        p.method = *terrain::parseMethod(o.method);
        p.hurst = o.hurst;
        p.amplitude = o.amplitude;
        p.seed = o.seed;
        p.cellSpacing = o.cell;
        p.latticeLog2 = terrain::coveringLatticeLog2(o.size, false);
        terrain::Window w{0, 0, o.size, o.size};
        addGrid(terrain::generate(p, w, stats, progress), 1.0);
        break;
      }
      case ObjectType::kLsystem: {
        const lsystem::Grammar g = lsystem::loadGrammar(o.path);
        lsystem::DeriveOptions d;
        d.iterations = o.iterations;
        if (o.seedSet) d.seed = o.seed;
        if (seed) d.seed = *seed;
        const lsystem::Derivation der = lsystem::derive(g, d, stats, progress);
        const lsystem::TurtleSettings settings = lsystem::TurtleSettings::from(g);
        std::vector<std::string> turtleWarnings;
        lsystem::TurtleResult turtle = lsystem::drawDerivation(
            g, der.string, settings, d.seed.value_or(g.seed), d.maxModules, &turtleWarnings, stats);
        if (o.as == "curves") {
          if (!add) break;
          std::vector<render::Material> mats;
          if (mat) {
            mats = {*mat};
            turtle.skeleton.materialIds.clear();
          } else {
            std::uint32_t top = 0;
            for (std::uint32_t id : turtle.skeleton.materialIds) top = std::max(top, id);
            for (std::uint32_t i = 0; i <= top; ++i) {
              render::Material m;
              const vec3 c = lsystem::paletteColor(settings, int(i));
              m.diffuse = m.ambient = vec3(srgbToLinear(c.x), srgbToLinear(c.y), srgbToLinear(c.z));
              mats.push_back(m);
            }
          }
          out.addCurves(std::move(turtle.skeleton), T, std::move(mats));
        } else {
          lsystem::PlantMeshOptions po;
          po.sides = o.sides;
          lsystem::PlantMesh plant = lsystem::plantMesh(turtle, settings, po, stats);
          addMesh(std::move(plant.mesh));
        }
        break;
      }
      case ObjectType::kSphere:
        if (!o.displace.empty())
          addMesh(displacedSphere(o));
        else if (add)
          out.addSpheres({glm::dvec4(o.center, o.radius)}, T, mat.value_or(render::Material{}));
        break;
      case ObjectType::kPlane:
        if (!o.displace.empty())
          addGrid(displacedPlane(o), 1.0);
        else
          addMesh(planeMesh(o.extent));
        break;
      case ObjectType::kFractal:
        if (o.kind == "ifs") {
          if (add) out.addSpheres(ifsSpheres(o), T, mat.value_or(render::Material{}));
        } else {
          addMesh(fractalMesh(o, stats));
        }
        break;
      case ObjectType::kInstance:
      case ObjectType::kScatter: break;
    }
    std::vector<int> ids;
    for (int id = firstId; id < out.objectCount(); ++id) {
      out.setObjectName(id, cat("'", o.name, "'"));
      ids.push_back(id);
    }
    return ids;
  };

  // Surfaces and objects rendered where they stand, each once (a source
  // that is also a surface: its first variant, as a prototype).
  std::unordered_set<std::string_view> instanced;  // sources of `instance` objects
  for (const std::string& name : s.rendered)
    if (const ObjectDesc& o = *objects.at(name); o.type == ObjectType::kInstance)
      instanced.insert(o.sources[0]);
  auto makePrototype = [&](const ObjectDesc& o, int k, ScatterSurface* surface) {
    if (prototypes.count({o.name, k})) return;
    std::optional<std::uint64_t> seed;
    if (k > 0) seed = rng::hash(o.seedSet ? o.seed : 0x7EEDull, k, 0, 0x5CA7ull);
    const std::vector<int> ids = generate(o, seed, true, surface);
    for (int id : ids) out.setPrototype(id);
    // Rendered where it stands too: an instance of variant 0 there.
    if (k == 0 && rendered.count(o.name))
      for (int id : ids) out.addInstance(id, render::dmat4(1.0));
    prototypes[{o.name, k}] = ids;
  };
  for (const std::string& name : used) {
    const ObjectDesc& o = *objects.at(name);
    if (o.type == ObjectType::kInstance || o.type == ObjectType::kScatter) continue;
    const bool source = variantsOf.count(name) > 0;
    ScatterSurface* surface = surfaces.count(name) ? &surfaceOf[name] : nullptr;
    wrap(o, [&] {
      if (!source)
        generate(o, std::nullopt, rendered.count(name) > 0, surface);
      else if (surface || rendered.count(name) || instanced.count(name))
        makePrototype(o, 0, surface);
    });
    if (stats) stats->addCount(cat("objects.", objectTypeName(o.type)), 1);
  }

  // Where the scatters place, before any of their sources is built: a
  // variant no placement chose is never made.
  std::map<std::string_view, std::vector<Placement>> placements;
  for (const std::string& name : s.rendered) {
    const ObjectDesc& o = *objects.at(name);
    if (o.type != ObjectType::kScatter) continue;
    wrap(o, [&] {
      ScatterRules r;
      // Without a seed each scatter draws its own (two scatters on one
      // surface would otherwise place at the same points).
      r.seed = o.seedSet ? o.seed : rng::mix64(std::hash<std::string>{}(o.name));
      r.density = o.density;
      r.count = o.count;
      r.minDistance = o.minDistance;
      r.slopeMax = o.slopeMax;
      r.heightRange = o.heightRange;
      r.scaleRange = o.scaleRange;
      r.alignNormal = o.align == "normal";
      r.choices = int(o.sources.size()) * o.variants;
      const ScatterSurface& surface = surfaceOf.at(o.on);
      if (surface.empty()) throwInput("'", o.on, "' has no surface to scatter on");
      std::shared_ptr<const render::Texture> map;
      if (!o.densityMap.empty()) {
        map = textures.get(o.densityMap, o.seed, true);
        const dvec2 lo = surface.lo(), ext = glm::max(surface.hi() - surface.lo(), dvec2(1e-300));
        const bool image = !o.densityMap.path.empty();
        const double scale = o.densityScale;
        r.densityMap = [map, lo, ext, image, scale](dvec2 xz) {
          render::TexCoord t;
          if (image) {
            t.uv = dvec2((xz.x - lo.x) / ext.x, 1.0 - (xz.y - lo.y) / ext.y);
          } else {
            t.uv = xz * scale;
            t.p = dvec3(xz.x, 0.0, xz.y) * scale;
          }
          return double(map->eval(t, render::Filter::kBilinear).x);
        };
      }
      std::vector<std::string> w;
      placements[o.name] = scatter(surface, r, stats, &w);
      for (const std::string& line : w) warnings.push_back(cat(o.where, ": object '", o.name, "': ", line));
    });
  }
  std::int64_t skippedVariants = 0;
  for (const auto& entry : variantsOf) {
    const std::string_view name = entry.first;  // not a structured binding: the lambda below captures these
    const int variants = entry.second;
    const ObjectDesc& o = *objects.at(std::string(name));
    std::vector<bool> chosen(std::size_t(variants), false);
    if (instanced.count(name)) chosen[0] = true;
    for (const std::string& sname : s.rendered) {
      const ObjectDesc& sc = *objects.at(sname);
      if (sc.type != ObjectType::kScatter) continue;
      for (const Placement& p : placements[sc.name]) {
        const std::size_t src = p.choice / std::uint32_t(sc.variants);
        if (sc.sources[src] == name) chosen[p.choice % std::uint32_t(sc.variants)] = true;
      }
    }
    wrap(o, [&] {
      for (int k = 0; k < variants; ++k) {
        if (chosen[std::size_t(k)])
          makePrototype(o, k, nullptr);
        else if (!prototypes.count({o.name, k}))
          ++skippedVariants;
      }
    });
  }

  // Instances and scatters.
  std::int64_t placed = 0;
  for (const std::string& name : s.rendered) {
    const ObjectDesc& o = *objects.at(name);
    if (o.type == ObjectType::kInstance) {
      const render::dmat4 T = render::makeTransform(o.translate, o.rotate, o.scale);
      wrap(o, [&] {
        for (int id : prototypes.at({o.sources[0], 0})) out.addInstance(id, T, o.tint);
      });
      ++placed;
    } else if (o.type == ObjectType::kScatter) {
      wrap(o, [&] {
        for (const Placement& p : placements[o.name]) {
          const int source = int(p.choice) / o.variants, variant = int(p.choice) % o.variants;
          for (int id : prototypes.at({o.sources[std::size_t(source)], variant}))
            out.addInstance(id, p.transform);
        }
      });
      placed += std::int64_t(placements[o.name].size());
    } else {
      continue;
    }
    if (stats) stats->addCount(cat("objects.", objectTypeName(o.type)), 1);
  }
  if (stats) stats->setCount("skipped.variants", skippedVariants);
  if (stats) {
    stats->addCount("placed_instances", placed);
    stats->setCount("skipped.objects", std::int64_t(s.objects.size() - used.size()));
    std::unordered_set<std::string_view> usedMaterials;
    for (const std::string& name : used) usedMaterials.insert(objects.at(name)->material);
    std::int64_t skipped = 0;
    for (const MaterialDesc& m : s.materials) skipped += usedMaterials.count(m.name) ? 0 : 1;
    stats->setCount("skipped.materials", skipped);
  }
  for (const std::string& w : warnings) out.addWarning(w);
  // The far plane of an explicit camera: what lies wholly past it is never
  // built (an automatic camera frames everything: nothing is past it).
  if (!s.cameraAuto && s.camera.far > 0) out.cullBeyond(s.camera, s.camera.far);
}

}  // namespace proc::scene
