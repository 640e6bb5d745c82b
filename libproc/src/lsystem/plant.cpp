#include "proc/lsystem/plant.hpp"
#include "proc/core/color.hpp"

#include "proc/lsystem/derivation.hpp"

#include <algorithm>
#include <cmath>
#include <map>

#include <glm/geometric.hpp>

#include "proc/core/error.hpp"
#include "proc/core/memory.hpp"
#include "proc/mesh/branch_mesh.hpp"

namespace proc::lsystem {

namespace {

constexpr double kPi = 3.141592653589793;

// A blade: `stations` rows from base to tip along `along`, three vertices
// across (edge, midrib, edge) between single-vertex base and tip. Half-width
// w(t) = width·sin(π t^0.8); the edges rise by `fold`·w along `normal` (a V
// fold at the midrib) and the blade droops by `droop`·t² against `normal`.
void addBlade(mesh::TriMesh& m, const dvec3& origin, const dvec3& along, const dvec3& across,
              const dvec3& normal, double length, double width, double fold, double droop,
              std::uint32_t material) {
  constexpr int kStations = 8;
  const auto base = std::uint32_t(m.positions.size());
  auto push = [&](const dvec3& p, const dvec3& n, vec2 uv) {
    m.positions.emplace_back(p);
    m.normals.emplace_back(glm::normalize(n));
    m.uvs.push_back(uv);
  };
  auto at = [&](double t, double x) {  // x ∈ [−1, 1] across
    const double w = width * std::pow(std::sin(kPi * std::pow(t, 0.8)), 0.9);
    return origin + along * (length * t) + across * (x * w) +
           normal * (fold * w * std::fabs(x) - droop * length * t * t);
  };
  push(at(0, 0), normal, {0.5f, 0.0f});
  for (int i = 1; i < kStations; ++i) {
    const double t = double(i) / kStations;
    for (int k = 1; k >= -1; --k) push(at(t, k), normal, {float(0.5 + 0.5 * k), float(t)});
  }
  push(at(1, 0), normal, {0.5f, 1.0f});
  auto tri = [&](std::uint32_t a, std::uint32_t b, std::uint32_t c) {
    m.indices.insert(m.indices.end(), {base + a, base + b, base + c});
    m.materialIds.push_back(material);
  };
  // Row i (1 … kStations−1) has vertices 1 + 3(i−1) + {0, 1, 2} (+across, midrib, −across).
  auto v = [](int i, int k) { return std::uint32_t(1 + 3 * (i - 1) + k); };
  // Counter-clockwise seen from +normal: across × along = normal.
  tri(0, v(1, 0), v(1, 1));
  tri(0, v(1, 1), v(1, 2));
  for (int i = 1; i + 1 < kStations; ++i)
    for (int k = 0; k < 2; ++k) {
      tri(v(i, k), v(i + 1, k), v(i + 1, k + 1));
      tri(v(i, k), v(i + 1, k + 1), v(i, k + 1));
    }
  const std::uint32_t tip = 1 + 3 * (kStations - 1);
  tri(v(kStations - 1, 0), tip, v(kStations - 1, 1));
  tri(v(kStations - 1, 1), tip, v(kStations - 1, 2));
}

mesh::TriMesh makeLeaf() {
  mesh::TriMesh m;
  // across = +x (right), along = +y, normal = +z: x × y = z, counter-clockwise from +z.
  addBlade(m, dvec3(0), dvec3(0, 1, 0), dvec3(1, 0, 0), dvec3(0, 0, 1), 1.0, 0.28, 0.25, 0.12, 0);
  return m;
}

mesh::TriMesh makeFlower() {
  mesh::TriMesh m;
  const double tilt = 55.0 * kPi / 180.0;
  for (int p = 0; p < 5; ++p) {
    const double a = 2 * kPi * p / 5;
    const dvec3 radial(std::cos(a), 0, std::sin(a));
    const dvec3 along = std::cos(tilt) * dvec3(0, 1, 0) + std::sin(tilt) * radial;
    const dvec3 across = glm::normalize(glm::cross(radial, dvec3(0, 1, 0)));
    // The petal's face looks inwards and up: normal = across × along.
    const dvec3 normal = glm::normalize(glm::cross(across, along));
    addBlade(m, dvec3(0, 0.02, 0) + radial * 0.03, along, across, normal, 0.5, 0.2, 0.1, -0.05, 0);
  }
  // The centre: a low cone of 10 triangles facing +y.
  const auto base = std::uint32_t(m.positions.size());
  m.positions.emplace_back(0.0f, 0.08f, 0.0f);
  m.normals.emplace_back(0.0f, 1.0f, 0.0f);
  m.uvs.emplace_back(0.5f, 0.5f);
  constexpr int kRim = 10;
  for (int k = 0; k < kRim; ++k) {
    const double a = 2 * kPi * k / kRim;
    m.positions.emplace_back(float(0.08 * std::cos(a)), 0.03f, float(0.08 * std::sin(a)));
    m.normals.emplace_back(glm::normalize(vec3(float(std::cos(a)), 1.6f, float(std::sin(a)))));
    m.uvs.emplace_back(float(0.5 + 0.5 * std::cos(a)), float(0.5 + 0.5 * std::sin(a)));
  }
  for (int k = 0; k < kRim; ++k) {
    // Counter-clockwise seen from +y: apex, next, this (the rim runs from +x towards +z, clockwise from
    // above).
    m.indices.insert(m.indices.end(),
                     {base, base + 1 + std::uint32_t((k + 1) % kRim), base + 1 + std::uint32_t(k)});
    m.materialIds.push_back(1);
  }
  return m;
}

vec3 hsv(double h, double s, double v) {
  const double i = std::floor(h * 6), f = h * 6 - i;
  const double p = v * (1 - s), q = v * (1 - f * s), t = v * (1 - (1 - f) * s);
  switch (int(i) % 6) {
    case 0: return vec3(float(v), float(t), float(p));
    case 1: return vec3(float(q), float(v), float(p));
    case 2: return vec3(float(p), float(v), float(t));
    case 3: return vec3(float(p), float(q), float(v));
    case 4: return vec3(float(t), float(p), float(v));
    default: return vec3(float(v), float(p), float(q));
  }
}

}  // namespace

const mesh::TriMesh* builtinSurface(std::string_view name) {
  static const mesh::TriMesh leaf = makeLeaf(), flower = makeFlower();
  if (name == "leaf") return &leaf;
  if (name == "flower") return &flower;
  return nullptr;
}

std::string_view builtinSurfaceNames() { return "leaf, flower"; }

vec3 paletteColor(const TurtleSettings& settings, int index) {
  for (auto it = settings.colors.rbegin(); it != settings.colors.rend(); ++it)
    if (it->first == index) return it->second;
  static const vec3 kPalette[] = {
      {0.40f, 0.26f, 0.13f},  // 0 bark
      {0.25f, 0.55f, 0.15f},  // 1 leaf green
      {0.12f, 0.38f, 0.10f},  // 2 dark green
      {0.58f, 0.72f, 0.20f},  // 3 yellow green
      {0.96f, 0.72f, 0.84f},  // 4 petal pink
      {0.98f, 0.82f, 0.15f},  // 5 yellow
      {0.80f, 0.12f, 0.10f},  // 6 red
      {0.55f, 0.30f, 0.75f},  // 7 purple
      {0.95f, 0.55f, 0.10f},  // 8 orange
      {0.95f, 0.95f, 0.92f},  // 9 white
  };
  if (index >= 0 && index < 10) return kPalette[index];
  return hsv(std::fmod(0.618033988749895 * index, 1.0), 0.65, 0.85);
}

PlantMesh plantMesh(const TurtleResult& turtle, const TurtleSettings& settings,
                    const PlantMeshOptions& options, Stats* stats) {
  StageTimer timer(stats, "plant mesh");
  PlantMesh out;
  mesh::TriMesh& m = out.mesh;
  // Material slots: one per colour index used, plus the flower centre.
  std::map<int, std::uint32_t> slot;
  std::vector<std::pair<vec3, std::string>> materials;
  auto materialOf = [&](int colour) {
    auto [it, inserted] = slot.emplace(colour, std::uint32_t(materials.size()));
    if (inserted) materials.emplace_back(paletteColor(settings, colour), "color" + std::to_string(colour));
    return it->second;
  };
  std::uint32_t centreSlot = ~0u;
  auto centre = [&] {
    if (centreSlot == ~0u) {
      centreSlot = std::uint32_t(materials.size());
      materials.emplace_back(vec3(0.98f, 0.78f, 0.10f), "flower-centre");
    }
    return centreSlot;
  };

  if (options.tubes && turtle.skeleton.segmentCount() > 0) {
    std::vector<std::uint32_t> triangleSegment;
    m = mesh::branchMesh(turtle.skeleton, mesh::BranchMeshOptions{options.sides}, stats, &triangleSegment);
    out.cylinderError = mesh::cylinderError(turtle.skeleton, m, triangleSegment);
    for (std::uint32_t& id : m.materialIds) id = materialOf(int(id));
    m.materials.clear();
    out.tubeTriangles = std::int64_t(m.triangleCount());
  }
  m.origin = dvec3(0);
  auto reserveMore = [&](std::size_t vertices, std::size_t triangles) {
    checkMemory(
        mesh::meshBytes(m.vertexCount() + vertices, m.triangleCount() + triangles, true, true, true, true),
        "the plant mesh");
  };
  if (options.polygons && !turtle.polygons.empty()) {
    std::size_t vertices = 0;
    for (const TurtlePolygon& p : turtle.polygons) vertices += p.vertices.size();
    reserveMore(vertices, vertices);
    for (const TurtlePolygon& poly : turtle.polygons) {
      const std::vector<std::uint32_t> tris = triangulatePolygon(poly.vertices);
      if (tris.empty()) continue;
      dvec3 n(0);
      for (std::size_t t = 0; t < tris.size(); t += 3)
        n += glm::cross(poly.vertices[tris[t + 1]] - poly.vertices[tris[t]],
                        poly.vertices[tris[t + 2]] - poly.vertices[tris[t]]);
      const vec3 normal(glm::normalize(n));
      const auto base = std::uint32_t(m.positions.size());
      for (const dvec3& v : poly.vertices) {
        m.positions.emplace_back(v);
        m.normals.push_back(normal);
        m.uvs.emplace_back(0.0f, 0.0f);
      }
      const std::uint32_t mat = materialOf(poly.color);
      for (std::size_t t = 0; t < tris.size(); t += 3) {
        const dvec3 a = poly.vertices[tris[t]], b = poly.vertices[tris[t + 1]],
                    c = poly.vertices[tris[t + 2]];
        if (!(glm::length(glm::cross(vec3(b) - vec3(a), vec3(c) - vec3(a))) > 0))
          continue;  // degenerate in float
        m.indices.insert(m.indices.end(), {base + tris[t], base + tris[t + 1], base + tris[t + 2]});
        m.materialIds.push_back(mat);
        ++out.polygonTriangles;
      }
    }
  }
  if (options.surfaces && !turtle.instances.empty()) {
    std::size_t vertices = 0, triangles = 0;
    for (const TurtleInstance& inst : turtle.instances)
      if (const mesh::TriMesh* s = builtinSurface(inst.surface))
        vertices += s->vertexCount(), triangles += s->triangleCount();
    reserveMore(vertices, triangles);
    for (const TurtleInstance& inst : turtle.instances) {
      const mesh::TriMesh* s = builtinSurface(inst.surface);
      if (!s) {
        ++out.unknownSurfaces;
        continue;
      }
      const dvec3 right = -inst.frame.left, along = inst.frame.heading, up = inst.frame.up;
      const auto base = std::uint32_t(m.positions.size());
      for (std::size_t i = 0; i < s->vertexCount(); ++i) {
        const dvec3 p(s->positions[i]), n(s->normals[i]);
        m.positions.emplace_back(inst.frame.position + inst.scale * (p.x * right + p.y * along + p.z * up));
        m.normals.emplace_back(n.x * right + n.y * along + n.z * up);
        m.uvs.push_back(s->uvs[i]);
      }
      const std::uint32_t own = materialOf(inst.frame.color);
      for (std::size_t t = 0; t < s->triangleCount(); ++t) {
        for (int k = 0; k < 3; ++k) m.indices.push_back(base + s->indices[3 * t + std::size_t(k)]);
        m.materialIds.push_back(s->materialIds[t] == 0 ? own : centre());
        ++out.surfaceTriangles;
      }
    }
  }
  // Materials and per-vertex colours (each vertex belongs to one material).
  for (const auto& [colour, name] : materials) {
    mesh::Material mat;
    mat.name = name;
    mat.diffuse = vec3(srgbToLinear(colour.r), srgbToLinear(colour.g), srgbToLinear(colour.b));
    mat.specular = vec3(0.04f);
    mat.shininess = 16.0f;
    m.materials.push_back(mat);
  }
  m.colors.assign(m.vertexCount(), u8vec4(255));
  for (std::size_t t = 0; t < m.triangleCount(); ++t) {
    const vec3 c = materials[m.materialIds[t]].first;
    const u8vec4 rgba(std::uint8_t(std::lround(c.r * 255)), std::uint8_t(std::lround(c.g * 255)),
                      std::uint8_t(std::lround(c.b * 255)), 255);
    for (int k = 0; k < 3; ++k) m.colors[m.indices[3 * t + std::size_t(k)]] = rgba;
  }
  if (m.materials.empty()) m.materialIds.clear();
  if (stats) {
    stats->setCount("triangles", std::int64_t(m.triangleCount()));
    stats->setCount("tube_triangles", out.tubeTriangles);
    stats->setCount("polygon_triangles", out.polygonTriangles);
    stats->setCount("surface_triangles", out.surfaceTriangles);
    if (out.unknownSurfaces) stats->setCount("unknown_surfaces", out.unknownSurfaces);
    if (out.tubeTriangles) stats->setMetric("cylinder_error", out.cylinderError, "relative to the radius");
  }
  return out;
}

TurtleResult drawDerivation(const Grammar& g, const ModuleString& derived, const TurtleSettings& settings,
                            std::uint64_t seed, std::uint64_t maxModules, std::vector<std::string>* warnings,
                            Stats* stats) {
  const bool interpretation = std::any_of(
      g.rules.begin(), g.rules.end(), [](const Rule& r) { return r.section == Section::kInterpretation; });
  TurtleResult turtle;
  if (interpretation) {
    StageTimer t(stats, "interpret");
    const ModuleString drawn = interpret(g, derived, seed, warnings, maxModules);
    t.stop();
    turtle = interpretTurtle(g, drawn, settings, stats);
  } else {
    turtle = interpretTurtle(g, derived, settings, stats);
  }
  if (warnings) warnings->insert(warnings->end(), turtle.warnings.begin(), turtle.warnings.end());
  return turtle;
}

std::vector<mesh::Path2D> turtleDrawing(const TurtleResult& t, const TurtleSettings& settings) {
  std::vector<mesh::Path2D> paths;
  const mesh::CurveSet& c = t.skeleton;
  for (std::size_t s = 0; s < c.segmentCount(); ++s) {
    const std::uint32_t a = c.segmentStart[s];
    const double width = 2.0 * double(c.radii[a]);
    const vec3 colour = paletteColor(settings, c.materialIds.empty() ? 0 : int(c.materialIds[s]));
    const bool continues = s > 0 && a == c.segmentStart[s - 1] + 1 && !paths.empty() &&
                           paths.back().width == width && paths.back().color == colour;
    if (!continues) {
      mesh::Path2D p;
      p.width = width;
      p.color = colour;
      p.points.emplace_back(c.points[a].x, c.points[a].y);
      paths.push_back(std::move(p));
    }
    paths.back().points.emplace_back(c.points[a + 1].x, c.points[a + 1].y);
  }
  for (const TurtlePolygon& poly : t.polygons) {
    mesh::Path2D p;
    p.filled = true;
    p.color = paletteColor(settings, poly.color);
    for (const dvec3& v : poly.vertices) p.points.emplace_back(v.x, v.y);
    paths.push_back(std::move(p));
  }
  return paths;
}

}  // namespace proc::lsystem
