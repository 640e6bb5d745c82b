#include "proc/io/mesh_io.hpp"

#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>

// GCC 12 reports a false -Wmaybe-uninitialized inside OpenMesh's property
// vectors (instantiated here); the warning is in the library's template.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif
#include <tiny_gltf.h>
#include <OpenMesh/Core/IO/IOManager.hh>
#include <OpenMesh/Core/IO/MeshIO.hh>
#include <OpenMesh/Core/IO/exporter/BaseExporter.hh>
#include <OpenMesh/Core/Mesh/PolyMesh_ArrayKernelT.hh>
#include <OpenMesh/Core/System/omstream.hh>

#include <glm/geometric.hpp>

#include "proc/core/error.hpp"
#include "proc/core/memory.hpp"
#include "proc/core/signals.hpp"
#include "proc/io/atomic_file.hpp"

namespace proc::io {

namespace fs = std::filesystem;
using mesh::TriMesh;

namespace {

std::string lowerExtension(const std::string& path) {
  std::string ext = fs::path(path).extension().string();
  for (auto& c : ext) c = char(std::tolower(static_cast<unsigned char>(c)));
  return ext;
}

// OpenMesh logs "[OBJWriter] : write file" to stdout, which is for data:
// silence its log and info streams (errors still reach stderr).
void quietOpenMesh() {
  static const bool once = [] {
    omlog().disable();
    omout().disable();
    return true;
  }();
  (void)once;
}

// ---- OpenMesh exporter over flat arrays -------------------------------------

// OpenMesh's writers ask for each vertex and face in turn; counting the
// calls gives the progress of a write.
class ArrayExporter : public OpenMesh::IO::BaseExporter {
 public:
  ArrayExporter(const TriMesh& m, Progress* progress) : m_(m), progress_(progress) {}

  using VH = OpenMesh::VertexHandle;
  using FH = OpenMesh::FaceHandle;
  using EH = OpenMesh::EdgeHandle;
  using HH = OpenMesh::HalfedgeHandle;

  OpenMesh::Vec3f point(VH v) const override { return OpenMesh::Vec3f(pointd(v)); }
  OpenMesh::Vec3d pointd(VH v) const override {
    tick();
    const dvec3 p = m_.worldPosition(std::size_t(v.idx()));
    return {p.x, p.y, p.z};
  }
  bool is_point_double() const override { return true; }
  OpenMesh::Vec3f normal(VH v) const override {
    if (m_.normals.empty()) return {0.f, 1.f, 0.f};
    const vec3 n = m_.normals[std::size_t(v.idx())];
    return {n.x, n.y, n.z};
  }
  OpenMesh::Vec3d normald(VH v) const override { return OpenMesh::Vec3d(normal(v)); }
  bool is_normal_double() const override { return false; }
  OpenMesh::Vec4uc colorA(VH v) const override {
    if (m_.colors.empty()) return {255, 255, 255, 255};
    const u8vec4 c = m_.colors[std::size_t(v.idx())];
    return {c.r, c.g, c.b, c.a};
  }
  OpenMesh::Vec3uc color(VH v) const override {
    const auto c = colorA(v);
    return {c[0], c[1], c[2]};
  }
  OpenMesh::Vec3ui colori(VH v) const override {
    const auto c = colorA(v);
    return {c[0], c[1], c[2]};
  }
  OpenMesh::Vec4ui colorAi(VH v) const override {
    const auto c = colorA(v);
    return {c[0], c[1], c[2], c[3]};
  }
  OpenMesh::Vec3f colorf(VH v) const override {
    const auto c = colorA(v);
    return {c[0] / 255.f, c[1] / 255.f, c[2] / 255.f};
  }
  OpenMesh::Vec4f colorAf(VH v) const override {
    const auto c = colorA(v);
    return {c[0] / 255.f, c[1] / 255.f, c[2] / 255.f, c[3] / 255.f};
  }
  OpenMesh::Vec2f texcoord(VH v) const override {
    if (m_.uvs.empty()) return {0.f, 0.f};
    const vec2 t = m_.uvs[std::size_t(v.idx())];
    return {t.x, t.y};
  }
  OpenMesh::Vec2f texcoord(HH) const override { return {0.f, 0.f}; }
  OpenMesh::Attributes::StatusInfo status(VH) const override { return {}; }

  unsigned int get_vhandles(FH f, std::vector<VH>& handles) const override {
    tick();
    handles.clear();
    for (int k = 0; k < 3; ++k)
      handles.emplace_back(int(m_.indices[std::size_t(f.idx()) * 3 + std::size_t(k)]));
    return 3;
  }
  HH getHeh(FH, VH) const override { return HH(); }
  unsigned int get_face_texcoords(std::vector<OpenMesh::Vec2f>& coords) const override {
    coords.clear();
    return 0;
  }
  OpenMesh::Vec3f normal(FH f) const override { return OpenMesh::Vec3f(normald(f)); }
  OpenMesh::Vec3d normald(FH f) const override {
    const std::size_t t = std::size_t(f.idx()) * 3;
    const dvec3 a(m_.positions[m_.indices[t]]), b(m_.positions[m_.indices[t + 1]]),
        c(m_.positions[m_.indices[t + 2]]);
    dvec3 n = glm::cross(b - a, c - a);
    const double len = glm::length(n);
    n = len > 0 ? n / len : dvec3(0.0, 1.0, 0.0);
    return {n.x, n.y, n.z};
  }
  OpenMesh::Vec4uc colorA(FH f) const override {
    if (m_.materialIds.empty()) return {204, 204, 204, 255};
    const auto& mat = m_.materials[m_.materialIds[std::size_t(f.idx())]];
    auto q = [](float v) { return static_cast<unsigned char>(std::lround(std::clamp(v, 0.f, 1.f) * 255.f)); };
    return {q(mat.diffuse.r), q(mat.diffuse.g), q(mat.diffuse.b), q(mat.opacity)};
  }
  OpenMesh::Vec3uc color(FH f) const override {
    const auto c = colorA(f);
    return {c[0], c[1], c[2]};
  }
  OpenMesh::Vec3ui colori(FH f) const override {
    const auto c = colorA(f);
    return {c[0], c[1], c[2]};
  }
  OpenMesh::Vec4ui colorAi(FH f) const override {
    const auto c = colorA(f);
    return {c[0], c[1], c[2], c[3]};
  }
  OpenMesh::Vec3f colorf(FH f) const override {
    if (m_.materialIds.empty()) return {0.8f, 0.8f, 0.8f};
    const vec3 d = m_.materials[m_.materialIds[std::size_t(f.idx())]].diffuse;
    return {d.r, d.g, d.b};
  }
  OpenMesh::Vec4f colorAf(FH f) const override {
    const auto c = colorf(f);
    const float a = m_.materialIds.empty() ? 1.f : m_.materials[m_.materialIds[std::size_t(f.idx())]].opacity;
    return {c[0], c[1], c[2], a};
  }
  OpenMesh::Attributes::StatusInfo status(FH) const override { return {}; }
  OpenMesh::Vec3uc color(EH) const override { return {0, 0, 0}; }
  OpenMesh::Vec4uc colorA(EH) const override { return {0, 0, 0, 255}; }
  OpenMesh::Vec3ui colori(EH) const override { return {0, 0, 0}; }
  OpenMesh::Vec4ui colorAi(EH) const override { return {0, 0, 0, 255}; }
  OpenMesh::Vec3f colorf(EH) const override { return {0, 0, 0}; }
  OpenMesh::Vec4f colorAf(EH) const override { return {0, 0, 0, 1}; }
  OpenMesh::Attributes::StatusInfo status(EH) const override { return {}; }
  int get_halfedge_id(VH) override { return -1; }
  int get_halfedge_id(FH) override { return -1; }
  int get_next_halfedge_id(HH) override { return -1; }
  int get_to_vertex_id(HH) override { return -1; }
  int get_face_id(HH) override { return -1; }
  OpenMesh::Attributes::StatusInfo status(HH) const override { return {}; }

  size_t n_vertices() const override { return m_.vertexCount(); }
  size_t n_faces() const override { return m_.triangleCount(); }
  size_t n_edges() const override { return 0; }
  bool is_triangle_mesh() const override { return true; }
  bool has_vertex_normals() const override { return !m_.normals.empty(); }
  bool has_vertex_colors() const override { return !m_.colors.empty(); }
  bool has_vertex_texcoords() const override { return !m_.uvs.empty(); }
  bool has_face_normals() const override { return true; }
  bool has_face_colors() const override { return !m_.materialIds.empty(); }
  // The PLY writer walks the kernel's custom properties: give it an empty one.
  const OpenMesh::BaseKernel* kernel() override { return &noProperties_; }

 private:
  void tick() const {
    if (progress_ && (++calls_ & 0xFFFF) == 0) progress_->advance(0x10000);
  }
  const TriMesh& m_;
  Progress* progress_;
  mutable std::uint64_t calls_ = 0;
  OpenMesh::BaseKernel noProperties_;
};

OpenMesh::IO::Options writeOptions(MeshFormat format, const TriMesh& m) {
  using O = OpenMesh::IO::Options;
  O opt;
  if (format == MeshFormat::kPly || format == MeshFormat::kStl) opt += O::Binary;
  if (format == MeshFormat::kPly) opt += O::LSB;
  if (format != MeshFormat::kStl) {
    if (!m.normals.empty()) opt += O::VertexNormal;
    if (!m.uvs.empty() && format != MeshFormat::kOff) opt += O::VertexTexCoord;
    if (!m.colors.empty() && format != MeshFormat::kObj) opt += O::VertexColor;
  }
  if (format == MeshFormat::kObj && !m.materialIds.empty()) opt += O::FaceColor;
  return opt;
}

void writeWithOpenMesh(const std::string& path, MeshFormat format, const TriMesh& m, ProgressSink* sink) {
  quietOpenMesh();
  // Writers may visit vertices and faces more than once (STL: 3 per face).
  Progress progress(sink, "write", std::int64_t(m.vertexCount() + m.triangleCount()));
  ArrayExporter exporter(m, &progress);
  const auto opt = writeOptions(format, m);
  if (format == MeshFormat::kObj && !m.materialIds.empty()) {
    // OpenMesh writes <name>.mtl beside the OBJ and names it inside: write both
    // under their final names in a temporary folder, then move them out.
    checkWritable(path);
    const fs::path finalObj(path);
    const fs::path folder = finalObj.parent_path().empty() ? fs::path(".") : finalObj.parent_path();
    const fs::path tmpDir = folder / cat(".", finalObj.stem().string(), ".tmp-", ::getpid(), ".d");
    fs::create_directory(tmpDir);
    const int dirSlot = registerTempFile(tmpDir.string());
    const fs::path tmpObj = tmpDir / finalObj.filename();
    // OpenMesh names the material file <stem>.mat; we ship the usual .mtl.
    const fs::path tmpMat = tmpDir / (finalObj.stem().string() + ".mat");
    const fs::path finalMtl = folder / (finalObj.stem().string() + ".mtl");
    const int objSlot = registerTempFile(tmpObj.string());
    const int matSlot = registerTempFile(tmpMat.string());
    auto cleanup = [&] {
      std::error_code ec;
      fs::remove_all(tmpDir, ec);
      unregisterTempFile(objSlot);
      unregisterTempFile(matSlot);
      unregisterTempFile(dirSlot);
    };
    if (!OpenMesh::IO::IOManager().write(tmpObj.string(), exporter, opt, 17)) {
      cleanup();
      throwIo(path, ": cannot write OBJ");
    }
    // "mtllib <stem>.mat" → "mtllib <stem>.mtl": same length, patched in place.
    {
      std::fstream obj(tmpObj, std::ios::in | std::ios::out | std::ios::binary);
      std::string head(4096, '\0');
      obj.read(head.data(), std::streamsize(head.size()));
      head.resize(std::size_t(obj.gcount()));
      const std::string from = "mtllib " + tmpMat.filename().string();
      const std::size_t at = head.find(from);
      if (at != std::string::npos) {
        obj.clear();
        obj.seekp(std::streamoff(at + from.size() - 3));
        obj.write("mtl", 3);
      }
    }
    std::error_code ec;
    fs::rename(tmpMat, finalMtl, ec);
    if (!ec) fs::rename(tmpObj, finalObj, ec);
    cleanup();
    if (ec) throwIo(path, ": cannot write: ", ec.message());
    return;
  }
  AtomicFile file(path);
  if (!OpenMesh::IO::IOManager().write(file.tempPath(), exporter, opt, 17))
    throwIo(path, ": cannot write ", lowerExtension(path).substr(1));
  file.commit();
}

// ---- glTF binary --------------------------------------------------------------

constexpr std::uint64_t kGlbJsonAllowance = 64 * 1024;

std::uint64_t pad4(std::uint64_t n) { return (n + 3) & ~std::uint64_t{3}; }

int addView(tinygltf::Model& model, std::vector<unsigned char>& bin, const void* data, std::size_t bytes,
            int target) {
  const std::size_t offset = bin.size();
  bin.resize(pad4(offset + bytes));
  std::memcpy(bin.data() + offset, data, bytes);
  tinygltf::BufferView view;
  view.buffer = 0;
  view.byteOffset = offset;
  view.byteLength = bytes;
  view.target = target;
  model.bufferViews.push_back(view);
  return int(model.bufferViews.size() - 1);
}

int addAccessor(tinygltf::Model& model, int view, int componentType, std::size_t count, int type,
                bool normalized = false) {
  tinygltf::Accessor a;
  a.bufferView = view;
  a.componentType = componentType;
  a.count = count;
  a.type = type;
  a.normalized = normalized;
  model.accessors.push_back(a);
  return int(model.accessors.size() - 1);
}

void writeGlb(const std::string& path, const TriMesh& m, const Metadata& metadata) {
  checkGlbSize(m.vertexCount(), m.triangleCount(), !m.normals.empty(), !m.uvs.empty(), !m.colors.empty());
  tinygltf::Model model;
  model.asset.version = "2.0";
  model.asset.generator = cat("libproc ", kVersion);
  tinygltf::Value::Object extras;
  for (const auto& [k, v] : metadata) extras[k] = tinygltf::Value(v);
  if (!extras.empty()) model.asset.extras = tinygltf::Value(extras);

  std::vector<unsigned char> bin;
  bin.reserve(
      glbBytes(m.vertexCount(), m.triangleCount(), !m.normals.empty(), !m.uvs.empty(), !m.colors.empty()));
  tinygltf::Primitive base;
  base.mode = TINYGLTF_MODE_TRIANGLES;
  {
    const int view = addView(model, bin, m.positions.data(), m.positions.size() * sizeof(vec3),
                             TINYGLTF_TARGET_ARRAY_BUFFER);
    const int acc =
        addAccessor(model, view, TINYGLTF_COMPONENT_TYPE_FLOAT, m.vertexCount(), TINYGLTF_TYPE_VEC3);
    const auto [lo, hi] = mesh::localBounds(m);
    model.accessors[acc].minValues = {lo.x, lo.y, lo.z};
    model.accessors[acc].maxValues = {hi.x, hi.y, hi.z};
    base.attributes["POSITION"] = acc;
  }
  if (!m.normals.empty()) {
    const int view =
        addView(model, bin, m.normals.data(), m.normals.size() * sizeof(vec3), TINYGLTF_TARGET_ARRAY_BUFFER);
    base.attributes["NORMAL"] =
        addAccessor(model, view, TINYGLTF_COMPONENT_TYPE_FLOAT, m.vertexCount(), TINYGLTF_TYPE_VEC3);
  }
  if (!m.uvs.empty()) {
    // glTF puts v = 0 at the image top; ours is OpenGL's (v = 0 at the bottom).
    std::vector<vec2> uv(m.uvs);
    for (auto& t : uv) t.y = 1.0f - t.y;
    const int view = addView(model, bin, uv.data(), uv.size() * sizeof(vec2), TINYGLTF_TARGET_ARRAY_BUFFER);
    base.attributes["TEXCOORD_0"] =
        addAccessor(model, view, TINYGLTF_COMPONENT_TYPE_FLOAT, m.vertexCount(), TINYGLTF_TYPE_VEC2);
  }
  if (!m.colors.empty()) {
    const int view =
        addView(model, bin, m.colors.data(), m.colors.size() * sizeof(u8vec4), TINYGLTF_TARGET_ARRAY_BUFFER);
    base.attributes["COLOR_0"] = addAccessor(model, view, TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE,
                                             m.vertexCount(), TINYGLTF_TYPE_VEC4, true);
  }

  // One primitive per material (triangles grouped by material id).
  std::vector<mesh::Material> materials = m.materials;
  if (materials.empty()) materials.push_back(mesh::Material{});
  std::vector<std::vector<std::uint32_t>> groups(materials.size());
  for (std::size_t t = 0; t < m.triangleCount(); ++t) {
    const std::size_t id = m.materialIds.empty() ? 0 : m.materialIds[t];
    groups[id].insert(groups[id].end(), m.indices.begin() + std::ptrdiff_t(3 * t),
                      m.indices.begin() + std::ptrdiff_t(3 * t + 3));
  }
  tinygltf::Mesh gm;
  for (std::size_t id = 0; id < materials.size(); ++id) {
    if (groups[id].empty() && !(id == 0 && m.triangleCount() == 0)) continue;
    tinygltf::Material mat;
    mat.name = materials[id].name;
    const vec3 d = materials[id].diffuse;
    mat.pbrMetallicRoughness.baseColorFactor = {d.r, d.g, d.b, materials[id].opacity};
    mat.pbrMetallicRoughness.metallicFactor = 0.0;
    // Phong exponent → roughness (Walter et al.'s Beckmann mapping α² = 2 / (n + 2)).
    mat.pbrMetallicRoughness.roughnessFactor =
        std::clamp(std::sqrt(std::sqrt(2.0 / (materials[id].shininess + 2.0))), 0.0, 1.0);
    if (materials[id].opacity < 1.0f) mat.alphaMode = "BLEND";
    model.materials.push_back(mat);
    tinygltf::Primitive prim = base;
    prim.material = int(model.materials.size() - 1);
    const int view = addView(model, bin, groups[id].data(), groups[id].size() * sizeof(std::uint32_t),
                             TINYGLTF_TARGET_ELEMENT_ARRAY_BUFFER);
    prim.indices = addAccessor(model, view, TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT, groups[id].size(),
                               TINYGLTF_TYPE_SCALAR);
    gm.primitives.push_back(prim);
  }
  model.meshes.push_back(gm);

  tinygltf::Buffer buffer;
  buffer.data = std::move(bin);
  model.buffers.push_back(std::move(buffer));
  tinygltf::Node node;
  node.mesh = 0;
  node.name = fs::path(path).stem().string();
  if (m.origin != dvec3(0.0)) node.translation = {m.origin.x, m.origin.y, m.origin.z};
  model.nodes.push_back(node);
  tinygltf::Scene scene;
  scene.nodes = {0};
  model.scenes.push_back(scene);
  model.defaultScene = 0;

  AtomicFile file(path);
  {
    std::ofstream out(file.tempPath(), std::ios::binary);
    tinygltf::TinyGLTF writer;
    if (!writer.WriteGltfSceneToStream(&model, out, false, true) || !out.flush())
      throwIo(path, ": cannot write GLB");
  }
  file.commit();
}

TriMesh readGlb(const std::string& path) {
  tinygltf::Model model;
  tinygltf::TinyGLTF loader;
  std::string err, warn;
  if (!loader.LoadBinaryFromFile(&model, &err, &warn, path)) throwIo(path, ": cannot read GLB: ", err);
  TriMesh out;
  std::map<int, std::uint32_t> loadedVertices;
  for (const auto& node : model.nodes) {
    if (node.mesh < 0) continue;
    if (node.translation.size() == 3)
      out.origin = dvec3(node.translation[0], node.translation[1], node.translation[2]);
    for (const auto& prim : model.meshes[std::size_t(node.mesh)].primitives) {
      auto read = [&](int accessor, auto sink) {
        const auto& a = model.accessors[std::size_t(accessor)];
        const auto& v = model.bufferViews[std::size_t(a.bufferView)];
        const unsigned char* base =
            model.buffers[std::size_t(v.buffer)].data.data() + v.byteOffset + a.byteOffset;
        sink(a, base);
      };
      if (!prim.attributes.count("POSITION")) continue;
      // Our primitives share one vertex array (one accessor): load it once.
      const int posAccessor = prim.attributes.at("POSITION");
      if (!loadedVertices.count(posAccessor)) {
        loadedVertices[posAccessor] = std::uint32_t(out.positions.size());
        read(posAccessor, [&](const tinygltf::Accessor& a, const unsigned char* p) {
          const auto* f = reinterpret_cast<const float*>(p);
          for (std::size_t i = 0; i < a.count; ++i)
            out.positions.emplace_back(f[3 * i], f[3 * i + 1], f[3 * i + 2]);
        });
        if (prim.attributes.count("NORMAL"))
          read(prim.attributes.at("NORMAL"), [&](const tinygltf::Accessor& a, const unsigned char* p) {
            const auto* f = reinterpret_cast<const float*>(p);
            for (std::size_t i = 0; i < a.count; ++i)
              out.normals.emplace_back(f[3 * i], f[3 * i + 1], f[3 * i + 2]);
          });
        if (prim.attributes.count("TEXCOORD_0"))
          read(prim.attributes.at("TEXCOORD_0"), [&](const tinygltf::Accessor& a, const unsigned char* p) {
            const auto* f = reinterpret_cast<const float*>(p);
            for (std::size_t i = 0; i < a.count; ++i) out.uvs.emplace_back(f[2 * i], 1.0f - f[2 * i + 1]);
          });
      }
      const std::uint32_t first = loadedVertices[posAccessor];
      if (prim.indices >= 0)
        read(prim.indices, [&](const tinygltf::Accessor& a, const unsigned char* p) {
          for (std::size_t i = 0; i < a.count; ++i) {
            std::uint32_t idx = 0;
            if (a.componentType == TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT)
              idx = reinterpret_cast<const std::uint32_t*>(p)[i];
            else if (a.componentType == TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT)
              idx = reinterpret_cast<const std::uint16_t*>(p)[i];
            else
              idx = p[i];
            out.indices.push_back(first + idx);
          }
        });
    }
    break;  // one node: what writeMesh produces
  }
  return out;
}

struct ReadTraits : OpenMesh::DefaultTraits {
  using Point = OpenMesh::Vec3d;
  using Normal = OpenMesh::Vec3f;
};
using ReadMesh = OpenMesh::PolyMesh_ArrayKernelT<ReadTraits>;

TriMesh readWithOpenMesh(const std::string& path) {
  quietOpenMesh();
  ReadMesh om;
  om.request_vertex_normals();
  om.request_vertex_texcoords2D();
  om.request_vertex_colors();
  OpenMesh::IO::Options opt;
  opt += OpenMesh::IO::Options::VertexNormal;
  opt += OpenMesh::IO::Options::VertexTexCoord;
  opt += OpenMesh::IO::Options::VertexColor;
  if (!OpenMesh::IO::read_mesh(om, path, opt)) throwIo(path, ": cannot read mesh");
  TriMesh out;
  dvec3 lo(std::numeric_limits<double>::infinity()), hi(-std::numeric_limits<double>::infinity());
  for (auto v : om.vertices()) {
    const auto p = om.point(v);
    lo = glm::min(lo, dvec3(p[0], p[1], p[2]));
    hi = glm::max(hi, dvec3(p[0], p[1], p[2]));
  }
  if (om.n_vertices() > 0) out.origin = 0.5 * (lo + hi);
  for (auto v : om.vertices()) {
    const auto p = om.point(v);
    out.positions.push_back(vec3(dvec3(p[0], p[1], p[2]) - out.origin));
    if (opt.check(OpenMesh::IO::Options::VertexNormal)) {
      const auto n = om.normal(v);
      out.normals.emplace_back(n[0], n[1], n[2]);
    }
    if (opt.check(OpenMesh::IO::Options::VertexTexCoord)) {
      const auto t = om.texcoord2D(v);
      out.uvs.emplace_back(t[0], t[1]);
    }
    if (opt.check(OpenMesh::IO::Options::VertexColor)) {
      const auto c = om.color(v);
      out.colors.emplace_back(c[0], c[1], c[2], 255);
    }
  }
  for (auto f : om.faces()) {
    std::vector<std::uint32_t> ring;
    for (auto v : om.fv_range(f)) ring.push_back(std::uint32_t(v.idx()));
    for (std::size_t k = 1; k + 1 < ring.size(); ++k) {
      out.indices.push_back(ring[0]);
      out.indices.push_back(ring[k]);
      out.indices.push_back(ring[k + 1]);
    }
  }
  return out;
}

}  // namespace

std::optional<MeshFormat> meshFormatFromPath(const std::string& path) {
  const std::string ext = lowerExtension(path);
  if (ext == ".obj") return MeshFormat::kObj;
  if (ext == ".ply") return MeshFormat::kPly;
  if (ext == ".stl") return MeshFormat::kStl;
  if (ext == ".off") return MeshFormat::kOff;
  if (ext == ".glb") return MeshFormat::kGlb;
  return std::nullopt;
}

std::string_view meshExtensions() { return ".obj, .ply, .stl, .off, .glb"; }

std::uint64_t glbBytes(std::uint64_t vertices, std::uint64_t triangles, bool normals, bool uvs, bool colors) {
  std::uint64_t perVertex = 12 + (normals ? 12 : 0) + (uvs ? 8 : 0) + (colors ? 4 : 0);
  return addSat(addSat(28 + kGlbJsonAllowance, mulSat(vertices, perVertex)), mulSat(triangles, 12));
}

void checkGlbSize(std::uint64_t vertices, std::uint64_t triangles, bool normals, bool uvs, bool colors) {
  const std::uint64_t bytes = glbBytes(vertices, triangles, normals, uvs, colors);
  if (bytes > std::numeric_limits<std::uint32_t>::max())
    throwInput("the GLB would be ", formatBytes(bytes), " (", vertices, " vertices, ", triangles,
               " triangles); a glTF binary holds at most 4 GiB — decimate, tile with --window, "
               "or write .ply/.obj");
}

void writeMesh(const std::string& path, const TriMesh& mesh, const Metadata& metadata,
               ProgressSink* progress) {
  const auto format = meshFormatFromPath(path);
  if (!format)
    throw Error(ErrorKind::kUsage, cat(path, ": unknown mesh format (use ", meshExtensions(), ")"));
  mesh::validateMesh(mesh);
  if (*format == MeshFormat::kGlb)
    writeGlb(path, mesh, metadata);
  else
    writeWithOpenMesh(path, *format, mesh, progress);
}

TriMesh readMesh(const std::string& path) {
  const auto format = meshFormatFromPath(path);
  if (!format)
    throw Error(ErrorKind::kUsage, cat(path, ": unknown mesh format (use ", meshExtensions(), ")"));
  struct stat st;
  if (::stat(path.c_str(), &st) != 0) throwIo(path, ": no such file");
  return *format == MeshFormat::kGlb ? readGlb(path) : readWithOpenMesh(path);
}

}  // namespace proc::io
